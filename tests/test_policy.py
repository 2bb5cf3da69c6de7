"""SkillPolicy: one-shot reproduction, re-anchoring at the stitch, obstacles, grip, errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from surgsim.demonstration.synthetic import synthetic_demonstration
from surgsim.errors import SurgsimError
from surgsim.flow import Sphere
from surgsim.learning import learn_skill
from surgsim.policy import Fixtures, PolicyConfig, SkillPolicy, reanchor
from surgsim.policy.fixtures import pose_matrix
from surgsim.sim.scene import Obstacle, SceneConfig


@pytest.fixture(scope="module")
def one_shot():
    demo = synthetic_demonstration(3).demonstration
    skill = learn_skill([demo])
    policy = SkillPolicy(skill, reference=demo)
    return demo, skill, policy, policy.plan()


def _primitive_windows(plan, arm):
    tr = plan.tracks[arm]
    for seg in plan.segments:
        if seg.arm == arm and seg.kind == "primitive":
            yield seg, (tr.t >= seg.start) & (tr.t <= seg.end)


@pytest.mark.slow
def test_one_shot_plan_reproduces_the_demonstration(one_shot) -> None:
    demo, skill, _, plan = one_shot
    assert set(plan.tracks) == set(demo.arms)
    for arm, tr in plan.tracks.items():
        rec = demo.arms[arm]
        assert np.allclose(np.diff(tr.t), 1.0 / 150.0, atol=1e-9)
        n_prims = 0
        for _, w in _primitive_windows(plan, arm):
            n_prims += 1
            # Same place at the same demonstrated moment: within 3 mm (tremor 0.3 mm RMS,
            # flow lead of 1-2 cells of about 1 mm).
            td = plan.demo_time[arm][w]
            want = np.column_stack([np.interp(td, rec.t, rec.position[:, k]) for k in range(3)])
            err = np.linalg.norm(tr.position[w] - want, axis=1)
            assert err.max() < 3e-3, (arm, err.max())
            # The demonstrated gripper states are replayed at those moments.
            grip = np.interp(td, rec.t, rec.gripper)
            assert np.abs(grip - tr.gripper[w]).max() < 0.05
        assert n_prims == len(skill.sequence(arm))
        # Between primitives too: a chunk keeps the demonstrated schedule (it waits where the
        # demonstration waited, a dwell at a primitive's end included) and a chunk that is no
        # straight line is replayed along its recording, so the whole plan stays within 3 mm.
        td = plan.demo_time[arm]
        want = np.column_stack([np.interp(td, rec.t, rec.position[:, k]) for k in range(3)])
        err = np.linalg.norm(tr.position - want, axis=1)
        assert err.max() < 3e-3, (arm, err.max())
        # After the lead-in, plan time is demonstration time + 0.5 s (within the few targets
        # a primitive is delayed by its predecessor's end).
        after = (tr.t > 0.5 + skill.sequence(arm)[0].start_time + 0.5) & (td < rec.t[-1] - 0.1)
        assert np.abs(tr.t[after] - 0.5 - td[after]).max() < 0.3
        # The demonstrated schedule is kept (plan time = demo time + lead-in).
        assert abs(plan.duration - (demo.duration + 0.5)) < 0.05
    # Most primitives follow the flow's particle; the rest its preset path (reported).
    sources = [s.source for s in plan.segments if s.kind == "primitive"]
    assert set(sources) <= {"particle", "path"}
    assert sources.count("particle") >= len(sources) / 2


@pytest.mark.slow
def test_plan_moves_rigidly_with_the_stitch(one_shot) -> None:
    _demo, skill, policy, base = one_shot
    quat = Rotation.from_rotvec([0.2, -0.3, 0.5]).as_quat()[[3, 0, 1, 2]]
    moved = Fixtures((0.03, -0.02, 1.01), tuple(quat))
    plan = policy.plan(moved)
    move = reanchor(Fixtures().stitch_pose, moved.stitch_pose)
    for arm in skill.arms:
        want = base.tracks[arm].position @ move[:3, :3].T + move[:3, 3]
        assert np.abs(plan.tracks[arm].position - want).max() < 1e-6
        # Orientations turn with the stitch, grips are unchanged.
        r_base = Rotation.from_quat(base.tracks[arm].orientation[:, [1, 2, 3, 0]])
        r_new = Rotation.from_quat(plan.tracks[arm].orientation[:, [1, 2, 3, 0]])
        turn = Rotation.from_matrix(move[:3, :3])
        assert np.max((r_new * (turn * r_base).inv()).magnitude()) < 1e-6
        assert np.allclose(plan.tracks[arm].gripper, base.tracks[arm].gripper, atol=1e-6)


@pytest.mark.slow
def test_obstacle_on_a_primitive_is_bypassed(one_shot) -> None:
    _, _skill, policy, base = one_shot
    # A ball of 3 mm radius on the middle of the left arm's loop primitive.
    seg, w = max(_primitive_windows(base, "left"), key=lambda sw: sw[0].end - sw[0].start)
    path = base.tracks["left"].position[w]
    centre = path[len(path) // 2]
    ball = Sphere(tuple(centre), 0.003)
    plan = policy.plan(Fixtures(obstacles=(ball,)))
    hit = [s for s in plan.segments if s.obstacle_cells > 0]
    assert any(s.arm == "left" and s.index == seg.index for s in hit)
    tr = plan.tracks["left"]
    inside = (tr.t >= seg.start) & (tr.t <= seg.end)
    clearance = np.linalg.norm(tr.position[inside] - centre, axis=1).min()
    assert clearance > ball.radius, clearance
    # The base plan went through it.
    assert np.linalg.norm(path - centre, axis=1).min() < ball.radius
    # The evaluation counts the primitives it shaped; a ball far from the plan shapes none.
    from surgsim.evaluation.backends import _obstacle_shaped

    assert _obstacle_shaped(plan) == len([s for s in hit if s.kind == "primitive"]) >= 1
    far = Sphere(tuple(np.add(centre, (0.0, 0.0, 0.2))), 0.003)
    assert _obstacle_shaped(policy.plan(Fixtures(obstacles=(far,)))) == 0
    assert _obstacle_shaped(base) == 0


def test_start_pose_is_where_the_plan_begins(one_shot) -> None:
    _, _skill, policy, base = one_shot
    off = base.tracks["left"].position[0] + np.array([0.004, -0.003, 0.002])
    quat = base.tracks["left"].orientation[0]
    plan = policy.plan(start={"left": (off, quat)})
    assert np.allclose(plan.tracks["left"].position[0], off)
    # The offset only changes the first direct connection.
    first = next(s for s in plan.segments if s.arm == "left" and s.kind == "primitive")
    after = plan.tracks["left"].t >= first.start
    assert np.allclose(plan.tracks["left"].position[after], base.tracks["left"].position[after])


def test_fixtures_from_scene_config() -> None:
    cfg = SceneConfig(
        variant="light",
        tissue_pos=(0.01, 0.02, 1.0),
        tissue_quat=(2.0, 0.0, 0.0, 0.0),
        obstacles=(Obstacle("sphere", (0.0, 0.0, 1.03), (0.004,)),
                   Obstacle("box", (0.01, 0.0, 1.02), (0.002, 0.003, 0.004))),
        suture=None,
    )  # fmt: skip
    fx = Fixtures.from_scene_config(cfg)
    assert fx.stitch_quat == (1.0, 0.0, 0.0, 0.0)
    assert isinstance(fx.obstacles[0], Sphere) and fx.obstacles[0].radius == 0.004
    assert fx.obstacles[1].half_extents == (0.002, 0.003, 0.004)
    assert np.allclose(fx.stitch_pose, pose_matrix((0.01, 0.02, 1.0), (1, 0, 0, 0)))


def test_bad_input_is_refused(one_shot) -> None:
    _, _skill, policy, _ = one_shot
    with pytest.raises(SurgsimError, match="skill must be a Skill"):
        SkillPolicy("skills/knot")  # type: ignore[arg-type]
    with pytest.raises(SurgsimError, match="start names arm 'middle'"):
        policy.plan(start={"middle": ((0, 0, 1), (1, 0, 0, 0))})
    with pytest.raises(SurgsimError, match="position"):
        policy.plan(start={"left": ((0, 0), (1, 0, 0, 0))})
    with pytest.raises(SurgsimError, match="fixtures must be Fixtures"):
        policy.plan(fixtures=(0, 0, 1))  # type: ignore[arg-type]
    with pytest.raises(SurgsimError, match=r"PolicyConfig\.rate_hz"):
        PolicyConfig(rate_hz=0.0)
    with pytest.raises(SurgsimError, match="source_stitch_quat"):
        PolicyConfig(source_stitch_quat=(0.0, 0.0, 0.0, 0.0))
    with pytest.raises(SurgsimError, match=r"Fixtures\.obstacles"):
        Fixtures(obstacles=("ball",))  # type: ignore[arg-type]
    with pytest.raises(SurgsimError, match="no primitive 99"):
        policy.fixture_of("left", 99)


@pytest.mark.slow
def test_plane_offset_restores_what_the_planes_drop(one_shot) -> None:
    demo, skill, _, with_offset = one_shot
    flat = SkillPolicy(skill, PolicyConfig(plane_offset=False), reference=demo).plan()

    def mean_error(plan, arm):
        tr, rec = plan.tracks[arm], demo.arms[arm]
        td = plan.demo_time[arm]
        want = np.column_stack([np.interp(td, rec.t, rec.position[:, k]) for k in range(3)])
        return float(np.linalg.norm(tr.position - want, axis=1).mean())

    for arm in skill.arms:
        # The recording's distance from each primitive's plane (tremor, up to the 1 mm
        # tolerance) is put back: the plan comes nearer the recording.
        assert mean_error(with_offset, arm) < mean_error(flat, arm)
