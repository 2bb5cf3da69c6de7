"""The demonstration itself as a policy: the control experiment for a learned skill.

:class:`ReplayPolicy` plans a recorded demonstration moved rigidly from the stitch it was
recorded at to a scene's stitch, with no learning in between. Rolled out where it was recorded,
it must do what the demonstration did; over a scene family it measures how far the
demonstrated motion itself carries, the ceiling a skill learned from it can be compared with.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError
from surgsim.policy.fixtures import Fixtures, pose_matrix, reanchor
from surgsim.policy.skill_policy import PolicyPlan, StartPose

__all__ = ["ReplayPolicy"]


class ReplayPolicy:
    """Replays ``demonstration`` (arms with ``t`` from 0) at a scene's stitch.

    Args:
        demonstration: the recording (tool-tip targets per arm; the scripted expert's plan).
        source_stitch_pos: (3,) the stitch it was recorded at, world (m).
        source_stitch_quat: (4,) that stitch frame (w, x, y, z).
    """

    def __init__(
        self,
        demonstration: Demonstration,
        source_stitch_pos: Sequence[float] = (0.0, 0.0, 1.0),
        source_stitch_quat: Sequence[float] = (1.0, 0.0, 0.0, 0.0),
    ) -> None:
        if not isinstance(demonstration, Demonstration):
            raise SurgsimError(
                f"ReplayPolicy: demonstration must be a Demonstration, got "
                f"{type(demonstration).__name__}"
            )
        self.demonstration = demonstration
        self.source = pose_matrix(source_stitch_pos, source_stitch_quat)

    def plan(
        self,
        fixtures: Fixtures | None = None,
        start: Mapping[str, StartPose] | None = None,
        progress: bool | None = None,
    ) -> PolicyPlan:
        """The demonstration moved rigidly to ``fixtures``' stitch (obstacles are ignored;
        ``start`` and ``progress`` are accepted for the policy interface and unused: the plan
        starts where the demonstration started, moved with the stitch)."""
        fx = Fixtures() if fixtures is None else fixtures
        if not isinstance(fx, Fixtures):
            raise SurgsimError(f"plan: fixtures must be Fixtures, got {type(fx).__name__}")
        # At the demonstrated stitch itself the recording is replayed as it was: the move
        # would be the identity only to rounding (an inverse, quaternion round trips), and the
        # tie is chaotic enough that such rounding can end it in another knot. So rolled out in
        # its own scene the control experiment does what the demonstration did, step for step.
        move = reanchor(self.source, fx.stitch_pose)
        same = np.array_equal(fx.stitch_pose, self.source)
        turn = Rotation.from_matrix(move[:3, :3])
        tracks, demo_time = {}, {}
        for arm, tr in self.demonstration.arms.items():
            pos, quat = tr.position.copy(), tr.orientation.copy()
            if not same:
                pos = tr.position @ move[:3, :3].T + move[:3, 3]
                turned = (turn * Rotation.from_quat(tr.orientation[:, [1, 2, 3, 0]])).as_quat()
                quat = turned[:, [3, 0, 1, 2]]
            tracks[arm] = ArmTrack(tr.t.copy(), pos, quat, tr.gripper.copy())
            demo_time[arm] = tr.t.copy()
        rate = self.demonstration.rate_hz
        return PolicyPlan(tracks, demo_time, (), float(rate), 0.0)
