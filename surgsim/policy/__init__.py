"""The learned-skill policy (paper II-C 4, III): a skill instantiated at a scene's fixtures.

* :class:`SkillPolicy` -- plans timed per-arm tip targets from a :class:`surgsim.skill.Skill`.
* :class:`PolicyPlan` / :class:`PlannedSegment` -- what it produces.
* :class:`PolicyConfig` -- its parameters.
* :class:`ReplayPolicy` -- a demonstration replayed rigidly at a scene's stitch (the control).
* :class:`Fixtures` -- a scene's stitch pose and obstacles (``Fixtures.from_scene_config``).
* :class:`HandByFallPolicy` -- a skill of each hand, the hand chosen by the tissue's fall.
"""

from __future__ import annotations

from surgsim.policy.by_fall import HandByFallPolicy, fall_line
from surgsim.policy.config import PolicyConfig
from surgsim.policy.fixtures import Fixtures, pose_matrix, reanchor
from surgsim.policy.history import DemonstratedPath, demonstrated_path
from surgsim.policy.replay import ReplayPolicy
from surgsim.policy.skill_policy import PlannedSegment, PolicyPlan, SkillPolicy, StartPose

__all__ = [
    "DemonstratedPath",
    "Fixtures",
    "HandByFallPolicy",
    "PlannedSegment",
    "PolicyConfig",
    "PolicyPlan",
    "ReplayPolicy",
    "SkillPolicy",
    "StartPose",
    "demonstrated_path",
    "fall_line",
    "pose_matrix",
    "reanchor",
]
