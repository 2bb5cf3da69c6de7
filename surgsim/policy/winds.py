"""Winds in a planned tip track, and aiming them at the strand seen (a closed-loop rollout).

A learned knot winds one instrument's jaws about the strand the other instrument holds (the
instrument tie). The skill stores no thread, so its plan winds about where the strand lay in
the demonstration, moved with the scene's fixtures; in a new scene the strand may lie
millimetres off (it slides down a tilted tissue). :func:`find_winds` reads the winds from the
plan itself (a stretch where the tip circles an axis at least ``min_sweep`` radians on a
circle of ``radius_range``), so any policy's plan can be aimed; :func:`aimed` moves the rest
of a track so that a wind circles a strand seen ``shift`` off its centre, eased in over the
wind's first quarter turn and out over ``ease_out`` seconds after the tip leaves the circle,
as the scripted expert's closed loop does (:func:`surgsim.tasks.mocap.tie_scripted`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from surgsim.demonstration import ArmTrack
from surgsim.errors import SurgsimError
from surgsim.policy.retime import min_jerk, moving_average, odd_samples

__all__ = ["Wind", "aimed", "find_winds"]


class Wind(NamedTuple):
    """One wind in a track (indices into the track's samples).

    ``start``: where the tip begins to turn about the axis (it has presented; read within
    ``turn_tolerance`` of the turning); ``end``: where it stops; ``leave``: the last sample
    still on the circle (the dwell after the wind included); ``centre`` (3,) m and unit
    ``axis`` (3,) of the fitted circle, ``radius`` m; ``turns``: full turns from ``start`` to
    ``end`` (signed by the right-hand rule about ``axis``).
    """

    start: int
    end: int
    leave: int
    centre: NDArray[np.float64]
    axis: NDArray[np.float64]
    radius: float
    turns: float


def _window_sweeps(
    t: NDArray, pos: NDArray, window: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Per sample i, over the samples in [t_i, t_i + window]: the angle swept about their
    centroid in their best plane (rad), their mean distance from it (m) and its coefficient
    of variation. Windows of fewer than 8 samples get 0."""
    n = len(t)
    sweep, radius, spread = np.zeros(n), np.zeros(n), np.full(n, np.inf)
    ends = np.searchsorted(t, t + window, side="right")
    for i in range(n):
        pts = pos[i : ends[i]]
        if len(pts) < 8:
            continue
        rel = pts - pts.mean(axis=0)
        basis = np.linalg.svd(rel, full_matrices=False)[2][:2]
        xy = rel @ basis.T
        r = np.linalg.norm(xy, axis=1)
        ang = np.unwrap(np.arctan2(xy[:, 1], xy[:, 0]))
        sweep[i] = abs(ang[-1] - ang[0])
        radius[i] = r.mean()
        spread[i] = r.std() / max(r.mean(), 1e-12)
    return sweep, radius, spread


def _circle(pts: NDArray) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Centre (3,), unit axis (3,) and radius of the circle fitted to ``pts`` (K, 3), ordered
    along the path. The axis is the path's area vector (the sum of the cross products of
    successive points about their mean): a wind that advances along its axis is a helix,
    whose best plane by PCA tilts by the advance (16 degrees for the scripted wind's 3 mm per
    turn), while its area vector does not. Then the algebraic (Kasa) fit in the plane across
    it."""
    mean = pts.mean(axis=0)
    rel = pts - mean
    area = np.cross(rel[:-1], rel[1:]).sum(axis=0)
    if float(np.linalg.norm(area)) < 1e-15:
        area = np.linalg.svd(rel, full_matrices=False)[2][2]
    axis = area / np.linalg.norm(area)
    e1 = np.linalg.svd(rel - np.outer(rel @ axis, axis), full_matrices=False)[2][0]
    basis = np.vstack([e1, np.cross(axis, e1)])
    xy = rel @ basis.T
    a = np.column_stack([2.0 * xy, np.ones(len(xy))])
    sol = np.linalg.lstsq(a, (xy**2).sum(axis=1), rcond=None)[0]
    centre = mean + sol[:2] @ basis
    return centre, axis, float(np.sqrt(max(sol[2] + sol[:2] @ sol[:2], 0.0)))


def find_winds(
    track: ArmTrack,
    *,
    window: float = 2.5,
    min_sweep: float = 1.5 * np.pi,
    radius_range: tuple[float, float] = (0.002, 0.010),
    max_spread: float = 0.35,
    band: float = 0.4,
    max_height: float = 0.003,
    step: int = 5,
    turn_tolerance: float = 0.1,
) -> list[Wind]:
    """The winds of ``track``, in time order.

    A wind is found where the tip's samples over ``window`` seconds sweep at least
    ``min_sweep`` radians about their centroid at a mean distance within ``radius_range`` (m)
    varying by at most ``max_spread`` (relative). A circle is fitted to the window sweeping
    most; the wind is the stretch about it where the tip stays within ``band`` (relative) of
    its radius and ``max_height`` (m) of its plane, and it runs between the still moments
    about it (0.2 s over which the tip's angle about the axis changes less than
    ``turn_tolerance``, rad). Sweeps are measured every ``step`` samples.

    Args:
        track: an arm's planned or recorded tip track (positions (N, 3) m at times (N,) s).

    Returns:
        The winds (:class:`Wind`); none where the track does not circle.

    Raises:
        SurgsimError: for a non-positive ``window``, ``min_sweep`` or ``step``, or a radius
            range that is not 0 < low < high.
    """
    lo, hi = radius_range
    if not (window > 0 and min_sweep > 0 and step >= 1 and 0 < lo < hi):
        raise SurgsimError(
            f"find_winds: expected window > 0, min_sweep > 0, step >= 1 and 0 < radius_range[0]"
            f" < radius_range[1]; got window={window!r}, min_sweep={min_sweep!r}, "
            f"step={step!r}, radius_range={radius_range!r}"
        )
    t, raw = np.asarray(track.t, dtype=float), np.asarray(track.position, dtype=float)
    if len(t) < 2:
        return []
    dt = max(float(np.median(np.diff(t))), 1e-9)
    # Positions averaged over one tremor period (0.1 s; 8-12 Hz in the scripted and human
    # hands): a tremor's 0.3-0.6 mm would otherwise throw single samples off the circle.
    pos = np.column_stack([moving_average(raw[:, j], odd_samples(0.1 / dt)) for j in range(3)])
    sub = np.arange(0, len(t), step)
    sweep, radius, spread = _window_sweeps(t[sub], pos[sub], window)
    hit = (sweep >= min_sweep) & (radius >= lo) & (radius <= hi) & (spread <= max_spread)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], hit.astype(int), [0]])))
    winds: list[Wind] = []
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        best = a + int(np.argmax(sweep[a:b]))
        i0 = int(sub[best])
        i1 = int(np.searchsorted(t, t[i0] + window, side="right"))
        centre, axis, r = _circle(pos[i0:i1])
        rel = pos - centre
        height = rel @ axis
        flat = rel - np.outer(height, axis)
        on = (np.abs(np.linalg.norm(flat, axis=1) - r) <= band * r) & (np.abs(height) <= max_height)
        mid = (i0 + i1) // 2
        if not on[mid]:
            continue
        off_before, off_after = np.flatnonzero(~on[:mid]), np.flatnonzero(~on[mid:])
        first = int(off_before[-1]) + 1 if len(off_before) else 0
        last = mid + int(off_after[0]) - 1 if len(off_after) else len(t) - 1
        if winds and first <= winds[-1].leave:
            continue  # the same wind seen from a neighbouring window
        e1 = flat[mid] / max(float(np.linalg.norm(flat[mid])), 1e-12)
        e2 = np.cross(axis, e1)
        ang = np.unwrap(np.arctan2(flat[first : last + 1] @ e2, flat[first : last + 1] @ e1))
        # The angle averaged over two tremor periods (8-12 Hz), in the wind's sense. The wind
        # runs between the still moments around the window's middle: the latest before it and
        # the earliest after it over which the angle changes less than ``turn_tolerance`` for
        # 0.2 s (the presented tip's dwell, the wound tip's); without one, from the lowest
        # angle before the middle to the highest after it.
        k = odd_samples(0.2 / dt)
        smooth = moving_average(ang, k)
        at = mid - first
        turned = smooth if smooth[-1] >= smooth[0] else -smooth
        start, end = first + int(np.argmin(turned[: at + 1])), first + at
        end += int(np.argmax(turned[at:]))
        for i in range(at, k - 1, -1):
            if np.ptp(turned[i - k + 1 : i + 1]) <= turn_tolerance:
                start = first + i
                break
        for i in range(at, len(turned) - k + 1):
            if np.ptp(turned[i : i + k]) <= turn_tolerance:
                end = first + i
                break
        turns = float(ang[end - first] - ang[start - first]) / (2.0 * np.pi)
        if 2.0 * np.pi * abs(turns) < min_sweep:
            continue  # circles about the window's centroid, but not about its fitted circle
        winds.append(Wind(start, end, last, centre, axis, r, turns))
    return winds


def aimed(track: ArmTrack, wind: Wind, shift: NDArray, ease_out: float = 3.0) -> ArmTrack:
    """``track`` with ``wind`` moved by ``shift`` (3,) m: from the wind's start (unmoved
    there, so the track stays continuous and what ran before is untouched) eased in over its
    first quarter turn (by the angle turned), held to the sample it leaves the circle, and
    eased out over ``ease_out`` seconds after it (minimum jerk).

    Raises:
        SurgsimError: for a non-finite ``shift`` of another shape or ``ease_out`` <= 0.
    """
    delta = np.asarray(shift, dtype=float)
    if delta.shape != (3,) or not np.isfinite(delta).all():
        raise SurgsimError(f"aimed: shift must be 3 finite numbers (m), got {shift!r}")
    if not (np.isfinite(ease_out) and ease_out > 0):
        raise SurgsimError(f"aimed: ease_out {ease_out!r}, expected > 0 s")
    t, pos = np.asarray(track.t, dtype=float), np.asarray(track.position, dtype=float)
    weight = np.zeros(len(t))
    span = slice(wind.start, wind.leave + 1)
    rel = pos[span] - wind.centre
    flat = rel - np.outer(rel @ wind.axis, wind.axis)
    e1 = flat[0] / max(float(np.linalg.norm(flat[0])), 1e-12)
    e2 = np.cross(wind.axis, e1)
    ang = np.unwrap(np.arctan2(flat @ e2, flat @ e1))
    turned = np.maximum.accumulate(np.abs(ang - ang[0]))
    weight[span] = min_jerk(np.clip(turned / (0.5 * np.pi), 0.0, 1.0))
    after = t > t[wind.leave]
    gone = (t[after] - t[wind.leave]) / ease_out
    weight[after] = weight[wind.leave] * (1.0 - min_jerk(np.clip(gone, 0.0, 1.0)))
    moved = pos + weight[:, None] * delta
    return ArmTrack(track.t.copy(), moved, track.orientation.copy(), track.gripper.copy())
