"""The shipped square-knot skills (skills/knot with its mirrored hand, skills/knot_one_shot):
they load, and plan in the light scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from surgsim.evaluation import EvalConfig, draw_episode, load_policy, own_scene
from surgsim.evaluation.backends import light_start_poses
from surgsim.policy import Fixtures, HandByFallPolicy, SkillPolicy

SKILLS = Path(__file__).resolve().parents[1] / "skills"
SKILL = SKILLS / "knot"


@pytest.fixture(scope="module")
def knot():
    policy = load_policy(SKILL)
    assert isinstance(policy, HandByFallPolicy)
    for hand in (policy.usual, policy.mirrored):
        assert isinstance(hand, SkillPolicy) and hand.reference is not None
        assert hand.config.aim_winds == 0.012  # both roll out closed loop
        assert hand.config.retry_throws == 3  # and make a throw not caught again
    return policy


def test_shipped_knot_ties_with_the_mirrored_hand_where_the_tissue_falls_to_minus_y(
    knot,
) -> None:
    cfg = EvalConfig(backend="light")
    for index, hand in ((0, "usual"), (16, "mirrored"), (28, "usual"), (42, "mirrored")):
        spec = draw_episode(0, index, cfg)
        chosen = knot.choose(Fixtures(spec.tissue_pos, spec.tissue_quat))
        assert chosen is getattr(knot, hand), (index, spec.slope)


def _light_starts(spec):
    from surgsim.sim.light import LightConfig, LightScene

    scene = LightScene(LightConfig(stitch_pos=spec.tissue_pos, stitch_quat=spec.tissue_quat))
    return light_start_poses(scene)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["knot", "knot/mirrored", "knot_one_shot"])
def test_shipped_knot_plans_its_demonstration_in_its_own_scene(name: str) -> None:
    knot = load_policy(SKILLS / name)
    if isinstance(knot, HandByFallPolicy):
        knot = knot.usual  # its own scene is level: the usual hand ties
    assert isinstance(knot, SkillPolicy) and knot.reference is not None
    spec = own_scene(SKILLS / name)
    starts = _light_starts(spec)
    plan = knot.plan(Fixtures(spec.tissue_pos, spec.tissue_quat), starts, progress=False)
    ref = knot.reference
    assert set(plan.tracks) == {"left", "right"}
    assert abs(plan.duration - (ref.duration + knot.config.lead_in)) < 0.3
    for arm, tr in plan.tracks.items():
        rec = ref.arms[arm]
        assert np.allclose(tr.position[0], starts[arm][0], atol=1e-9)
        # Where and when the demonstration was (tremor 0.3 mm RMS per axis is not replayed).
        td = plan.demo_time[arm]
        want = np.column_stack([np.interp(td, rec.t, rec.position[:, k]) for k in range(3)])
        err = np.linalg.norm(tr.position - want, axis=1)
        assert np.median(err) < 1e-3 and err.max() < 3e-3, (arm, np.median(err), err.max())
        # The grips close and open when the demonstration's did.
        grip = np.interp(td, rec.t, rec.gripper)
        assert np.abs(tr.gripper - grip).max() < 0.05
        assert tr.gripper.max() > 0.95


@pytest.mark.slow
def test_shipped_knot_plans_in_a_drawn_scene_with_an_obstacle(knot) -> None:
    cfg = EvalConfig(backend="light")
    spec = draw_episode(0, 1, cfg)  # odd episodes carry the ball
    assert spec.obstacle is not None
    from surgsim.flow import Sphere

    fx = Fixtures(spec.tissue_pos, spec.tissue_quat, (Sphere(*spec.obstacle),))
    plan = knot.plan(fx, _light_starts(spec), progress=False)
    assert knot.choose(fx) is knot.mirrored  # it falls towards the stitch's -y and -x
    for tr in plan.tracks.values():
        assert np.isfinite(tr.position).all() and np.all(np.diff(tr.t) > 0)
        # The plan stays in the grippers' workspace about the stitch (10 cm cube).
        assert np.abs(tr.position - np.asarray(spec.tissue_pos)).max() < 0.1


def test_the_one_shot_skill_is_learned_from_one_demonstration() -> None:
    from surgsim.skill import Skill

    assert Skill.load(SKILLS / "knot_one_shot").n_demonstrations == 1
    assert Skill.load(SKILL).n_demonstrations > 1
    assert Skill.load(SKILL / "mirrored").n_demonstrations > 1
