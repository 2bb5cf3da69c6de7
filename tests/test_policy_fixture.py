"""The second fixture point: a winding about a still gripper follows that gripper's plan."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.learning import learn_skill
from surgsim.policy import PolicyConfig, SkillPolicy

RATE = 150.0
POST = np.array([0.0, 0.005, 1.03])  # the right gripper's jaws, wound about


def _track(t: np.ndarray, pos: np.ndarray, grip: float) -> ArmTrack:
    return ArmTrack(t, pos, np.tile([1.0, 0.0, 0.0, 0.0], (len(t), 1)), np.full(len(t), grip))


def _winding_demo() -> Demonstration:
    """Left: approach, dwell, 1.15 turns in the x-z plane about the right jaws, dwell, leave.
    Right: holds still at the post for 11 s, then leaves on a non-planar curve."""
    rng = np.random.default_rng(0)
    centre = POST - np.array([0.0, 0.005, 0.0])
    t1 = np.arange(0, 2, 1 / RATE)
    a, b = centre + np.array([-0.04, 0.01, 0.02]), centre + np.array([-0.012, 0.0, 0.0])
    s = t1 / 2
    s = s * s * (3 - 2 * s)
    p1 = a + (b - a) * s[:, None] + np.array([0, 0.015, 0]) * np.sin(np.pi * s)[:, None]
    dwell1 = np.arange(2, 2.5, 1 / RATE)
    t2 = np.arange(2.5, 8.5, 1 / RATE)
    phi = np.pi + (t2 - 2.5) / 6 * 2.3 * np.pi
    p2 = centre + 0.012 * np.column_stack([np.cos(phi), np.zeros_like(phi), np.sin(phi)])
    dwell2 = np.arange(8.5, 9.0, 1 / RATE)
    t3 = np.arange(9.0, 11.0, 1 / RATE)
    s = (t3 - 9) / 2
    p3 = p2[-1] + np.array([0.03, 0.02, 0.02]) * s[:, None]
    p3[:, 2] += 0.01 * np.sin(np.pi * s)
    tl = np.concatenate([t1, dwell1, t2, dwell2, t3])
    pl = np.concatenate(
        [p1, np.tile(b, (len(dwell1), 1)), p2, np.tile(p2[-1], (len(dwell2), 1)), p3]
    )
    tr0 = np.arange(0, 11, 1 / RATE)
    tr1 = np.arange(11, 15, 1 / RATE)
    ph = (tr1 - 11) / 4 * np.pi
    r1 = POST + 0.02 * np.column_stack([1 - np.cos(ph), np.sin(ph), np.sin(2 * ph)])
    tr = np.concatenate([tr0, tr1])
    pr = np.concatenate([np.tile(POST, (len(tr0), 1)), r1])
    left = _track(tl, pl + rng.normal(0, 1e-4, pl.shape), 1.0)
    right = _track(tr, pr + rng.normal(0, 1e-4, pr.shape), 0.0)
    return Demonstration({"left": left, "right": right}, RATE)


@pytest.mark.slow
def test_winding_follows_the_gripper_wound_about() -> None:
    skill = learn_skill([_winding_demo()])
    policy = SkillPolicy(skill)
    wound = [p for p in skill.sequence("left") if policy.fixture_of("left", p.index) == "right"]
    assert wound, "the winding was not anchored to the right gripper"
    assert all(policy.fixture_of("right", p.index) is None for p in skill.sequence("right"))
    # The left hand's windings move with the right gripper's plan: by the difference between
    # its planned tip (its own flow, which lags the demonstration by a fraction of a mm) and
    # its demonstrated tip over each winding's time; nothing else changes. (A ball at the
    # post cannot show it here: the right's primitive starts there, which the flow refuses.)
    start = {"right": (POST + np.array([0.004, 0.0, 0.0]), (1.0, 0.0, 0.0, 0.0))}
    anchored = policy.plan(start=start)
    stitch_only = SkillPolicy(skill, PolicyConfig(gripper_fixture=False)).plan(start=start)
    assert np.array_equal(anchored.tracks["right"].position, stitch_only.tracks["right"].position)
    t = anchored.tracks["left"].t
    moved = False
    for seg in anchored.segments:
        if seg.arm != "left" or seg.kind != "primitive":
            continue
        w = (t >= seg.start) & (t <= seg.end)
        shift = anchored.tracks["left"].position[w] - stitch_only.tracks["left"].position[w]
        p = skill.sequence("left")[seg.index]
        if seg.anchor == "gripper:right":
            assert np.ptp(shift, axis=0).max() < 1e-9  # a rigid translation
            # Over the right's targets that replay the winding's demonstrated time, each
            # against the right's recorded tip at the same demonstrated moment.
            td = anchored.demo_time["right"]
            win = (td >= p.start_time) & (td <= p.end_time)
            hist = policy._history["right"]
            demo = np.column_stack([np.interp(td[win], hist.t, hist.position[:, k])
                                    for k in range(3)])  # fmt: skip
            planned = anchored.tracks["right"].position[win]
            assert np.allclose(shift[0], (planned - demo).mean(axis=0), atol=1e-9)
            moved |= bool(np.linalg.norm(shift[0]) > 1e-4)
        else:
            assert np.abs(shift).max() < 1e-9
    assert moved, "the right gripper's offset should have moved a winding"
