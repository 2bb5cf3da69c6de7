"""Winds read from a tip track, and a wind moved onto the strand seen (surgsim.policy.winds)."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.demonstration import ArmTrack
from surgsim.errors import SurgsimError
from surgsim.policy import PolicyConfig
from surgsim.policy.winds import aimed, find_winds

RATE = 150.0
CENTRE = np.array([0.01, -0.02, 1.01])
RADIUS = 0.004


def _frame(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    axis = axis / np.linalg.norm(axis)
    e1 = np.cross(axis, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    return axis, e1, np.cross(axis, e1)


def _track(axis: np.ndarray, turns: float = 1.0, tremor: float = 0.0) -> ArmTrack:
    """Approach along a line (2 s), dwell on the circle (1 s), wind ``turns`` about ``axis``
    in 3 s per turn, dwell (1 s), pull away along the axis and out (2 s)."""
    axis, e1, e2 = _frame(axis)
    start = CENTRE + RADIUS * e1
    far = start + np.array([0.03, 0.02, 0.02])
    pieces = []
    s = np.linspace(0.0, 1.0, int(2 * RATE), endpoint=False)[:, None]
    pieces.append(far + s * (start - far))
    pieces.append(np.repeat(start[None], int(RATE), axis=0))
    phi = np.linspace(0.0, 2 * np.pi * turns, int(3 * RATE * abs(turns)), endpoint=False)
    pieces.append(CENTRE + RADIUS * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2))
    end = CENTRE + RADIUS * (np.cos(phi[-1]) * e1 + np.sin(phi[-1]) * e2)
    pieces.append(np.repeat(end[None], int(RATE), axis=0))
    out = end + 0.02 * axis + np.array([0.02, 0.0, 0.0])
    pieces.append(end + s * (out - end))
    pos = np.vstack(pieces)
    t = np.arange(len(pos)) / RATE
    if tremor:
        pos = pos + tremor * np.sin(2 * np.pi * 10.0 * t)[:, None] * np.array([1.0, -0.5, 0.3])
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (len(t), 1))
    return ArmTrack(t, pos, quat, np.ones(len(t)))


@pytest.mark.parametrize("axis", [[1.0, 0.0, 0.0], [0.6, -0.3, 0.7]])
@pytest.mark.parametrize("turns", [1.0, -1.0, 2.0])
def test_find_winds_reads_a_circle_with_tremor(axis: list[float], turns: float) -> None:
    track = _track(np.asarray(axis), turns, tremor=0.0003)
    winds = find_winds(track)
    assert len(winds) == 1
    w = winds[0]
    unit = np.asarray(axis) / np.linalg.norm(axis)
    assert np.linalg.norm(w.centre - CENTRE) < 0.0005
    assert abs(abs(w.axis @ unit) - 1.0) < 1e-3
    assert abs(w.radius - RADIUS) < 0.0003
    # Signed about the fitted axis: the same sense as ``turns`` about ``unit``.
    assert w.turns * np.sign(w.axis @ unit) == pytest.approx(turns, abs=0.1)
    # Starts as the tip begins to turn (3 s in; the rate is averaged over 0.2 s), not during
    # the approach or early in the dwell.
    assert 2.85 <= track.t[w.start] <= 3.15
    assert track.t[w.leave] >= 3.0 + 3.0 * abs(turns) + 0.9  # the dwell after it is on it


def test_find_winds_sees_no_wind_in_lines_and_dwells() -> None:
    t = np.arange(0.0, 8.0, 1.0 / RATE)
    s = np.clip(t / 4.0, 0.0, 1.0)[:, None]
    pos = CENTRE + s * np.array([0.04, 0.01, 0.0])
    pos = pos + 0.0003 * np.sin(2 * np.pi * 9.0 * t)[:, None] * np.array([1.0, 1.0, 0.0])
    track = ArmTrack(t, pos, np.tile([1.0, 0.0, 0.0, 0.0], (len(t), 1)), np.zeros(len(t)))
    assert find_winds(track) == []


def test_find_winds_refuses_bad_arguments() -> None:
    track = _track(np.array([1.0, 0.0, 0.0]))
    with pytest.raises(SurgsimError, match="radius_range"):
        find_winds(track, radius_range=(0.01, 0.002))
    with pytest.raises(SurgsimError, match="window"):
        find_winds(track, window=0.0)


def test_aimed_moves_the_wind_and_nothing_before_it() -> None:
    track = _track(np.array([1.0, 0.0, 0.0]))
    (w,) = find_winds(track)
    shift = np.array([0.0, 0.003, -0.002])
    moved = aimed(track, w, shift, ease_out=2.0)
    diff = moved.position - track.position
    assert np.array_equal(diff[: w.start + 1], np.zeros((w.start + 1, 3)))
    # A quarter turn in (0.75 s of 3 s per turn, after the start read up to 0.1 s early) and on
    # to where it leaves: the whole shift.
    quarter = int(np.searchsorted(track.t, track.t[w.start] + 0.9))
    assert np.allclose(diff[quarter : w.leave + 1], shift, atol=1e-12)
    # Eased out: half-way after 1 s (minimum jerk), gone after 2 s.
    half = int(np.searchsorted(track.t, track.t[w.leave] + 1.0))
    assert np.linalg.norm(diff[half]) == pytest.approx(0.5 * np.linalg.norm(shift), rel=0.02)
    gone = track.t > track.t[w.leave] + 2.0
    assert np.allclose(diff[gone], 0.0, atol=1e-15)
    # Continuous: no step larger than the wind's own plus the shift's easing.
    assert np.linalg.norm(np.diff(moved.position, axis=0), axis=1).max() < 0.0005
    assert np.array_equal(moved.gripper, track.gripper)


def test_aimed_refuses_bad_shift() -> None:
    track = _track(np.array([1.0, 0.0, 0.0]))
    (w,) = find_winds(track)
    with pytest.raises(SurgsimError, match="shift"):
        aimed(track, w, np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(SurgsimError, match="ease_out"):
        aimed(track, w, np.zeros(3), ease_out=0.0)


@pytest.mark.parametrize("bad", [-0.001, float("nan"), float("inf")])
def test_policy_config_refuses_bad_aim(bad: float) -> None:
    with pytest.raises(SurgsimError, match="aim_winds"):
        PolicyConfig(aim_winds=bad)


@pytest.mark.parametrize("bad", [-1, 1.5, True, "2"])
def test_policy_config_refuses_bad_retry_throws(bad: object) -> None:
    with pytest.raises(SurgsimError, match="retry_throws"):
        PolicyConfig(retry_throws=bad)  # type: ignore[arg-type]
