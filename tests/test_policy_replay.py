"""ReplayPolicy: the demonstration itself, moved rigidly with the stitch (the control)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from surgsim.demonstration.synthetic import synthetic_demonstration
from surgsim.errors import SurgsimError
from surgsim.policy import Fixtures, ReplayPolicy, reanchor
from surgsim.policy.fixtures import pose_matrix


@pytest.fixture(scope="module")
def demo():
    return synthetic_demonstration(2).demonstration


def test_replay_in_its_own_scene_is_the_demonstration(demo) -> None:
    source = ((0.004, -0.002, 1.0), (0.99, 0.0, 0.0, -0.1))
    plan = ReplayPolicy(demo, *source).plan(Fixtures(*source))
    for arm, rec in demo.arms.items():
        tr = plan.tracks[arm]
        # Bit for bit, not to rounding: the tie is chaotic at that scale, and the control
        # experiment in its own scene must do what the demonstration did.
        assert np.array_equal(tr.t, rec.t) and np.array_equal(tr.gripper, rec.gripper)
        assert np.array_equal(tr.position, rec.position)
        assert np.array_equal(tr.orientation, rec.orientation)
        assert tr.position is not rec.position  # a copy: the plan can be changed safely
    # A stitch a rounding error away is a move, made as any other.
    moved = ReplayPolicy(demo, *source).plan(Fixtures((0.004, -0.002, 1.0 + 1e-12), source[1]))
    offset = moved.tracks["left"].position - demo.arms["left"].position
    assert np.abs(offset[:, 2] - 1e-12).max() < 1e-13 and not np.array_equal(offset, 0 * offset)


def test_replay_moves_rigidly_with_the_stitch(demo) -> None:
    quat = Rotation.from_rotvec([0.0, 0.1, 0.4]).as_quat()[[3, 0, 1, 2]]
    target = Fixtures((0.01, 0.005, 1.003), tuple(quat))
    plan = ReplayPolicy(demo).plan(target)
    move = reanchor(pose_matrix((0, 0, 1), (1, 0, 0, 0)), target.stitch_pose)
    for arm, rec in demo.arms.items():
        want = rec.position @ move[:3, :3].T + move[:3, 3]
        assert np.abs(plan.tracks[arm].position - want).max() < 1e-12
        got = Rotation.from_quat(plan.tracks[arm].orientation[:, [1, 2, 3, 0]])
        turn = Rotation.from_matrix(move[:3, :3])
        base = Rotation.from_quat(rec.orientation[:, [1, 2, 3, 0]])
        assert np.max((got * (turn * base).inv()).magnitude()) < 1e-9


def test_replay_refuses_bad_input(demo) -> None:
    with pytest.raises(SurgsimError, match="must be a Demonstration"):
        ReplayPolicy("demo.npz")  # type: ignore[arg-type]
    with pytest.raises(SurgsimError, match="quaternion"):
        ReplayPolicy(demo, (0, 0, 1), (0, 0, 0, 0))
    with pytest.raises(SurgsimError, match="fixtures must be Fixtures"):
        ReplayPolicy(demo).plan((0, 0, 1))  # type: ignore[arg-type]
