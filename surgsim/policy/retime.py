"""Retiming a primitive's targets by its recording: path progress, monotone times, speed limit.

The flow gives a primitive's shape (and its detours); the instance's own recording gives when
each part of it was performed. These helpers map one onto the other without jumps.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

__all__ = [
    "densify",
    "farthest",
    "interp_monotone",
    "isotonic",
    "limit_speed",
    "min_jerk",
    "moving_average",
    "odd_samples",
    "path_progress",
    "path_progress_fit",
    "strictly_increasing",
]


def min_jerk(s: NDArray) -> NDArray[np.float64]:
    """The minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 of progress ``s`` (n,) in [0, 1]."""
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def odd_samples(samples: float) -> int:
    """The odd number of samples nearest ``samples`` (at least 1): a centred window's length."""
    return max(1, round(samples)) | 1


def moving_average(values: NDArray, n: int) -> NDArray[np.float64]:
    """The moving average of ``values`` (N,) over ``n`` (odd) samples, centred, the ends held
    (edge-padded): (N,)."""
    return np.convolve(np.pad(values, n // 2, mode="edge"), np.full(n, 1.0 / n), "valid")


def interp_monotone(x: NDArray, xp: NDArray, fp: NDArray) -> NDArray:
    """``np.interp`` on a non-decreasing ``xp`` with repeats (a dwell: time passes, the path
    does not): the first time a fraction is reached."""
    keep = np.concatenate([[True], np.diff(xp) > 0])
    return np.interp(x, xp[keep], fp[keep])


def path_progress(points: NDArray, path: NDArray, reach: float = 0.002) -> NDArray:
    """Fraction of ``path`` (M, 2) reached by each of ``points`` (K, 2), non-decreasing, 0 .. 1.

    Each point's nearest path point is searched only from the previous one up to three times
    the step between the points (at least ``reach``, m) ahead along the path, so that a path
    passing near itself (a loop, an approach and retreat) does not make the progress jump.
    Tremor and dwells add no progress, unlike the points' own arc length."""
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    total = max(float(s[-1]), 1e-12)
    out = np.zeros(len(points))
    last = 0
    for k, q in enumerate(points):
        step = 0.0 if k == 0 else float(np.linalg.norm(q - points[k - 1]))
        ahead = s[last] + max(3.0 * step, reach)
        hi = max(last + 2, int(np.searchsorted(s, ahead, side="right")))
        lo = max(0, last - 1)
        i = lo + int(np.argmin(np.linalg.norm(path[lo:hi] - q, axis=1)))
        last = max(last, i)
        out[k] = s[last] / total
    return out


def isotonic(y: NDArray) -> NDArray[np.float64]:
    """The non-decreasing sequence nearest ``y`` (K,) in least squares (pool adjacent
    violators): a run that goes back is replaced by its mean."""
    values: list[float] = []
    counts: list[int] = []
    for v in np.asarray(y, dtype=float):
        values.append(float(v))
        counts.append(1)
        while len(values) > 1 and values[-2] > values[-1]:
            n = counts[-2] + counts[-1]
            values[-2] = (values[-2] * counts[-2] + values[-1] * counts[-1]) / n
            counts[-2] = n
            values.pop()
            counts.pop()
    return np.repeat(values, counts)


def path_progress_fit(
    points: NDArray,
    path: NDArray,
    reach: float = 0.002,
    back: float = 0.003,
    window: int = 1,
    guide: NDArray | None = None,
) -> NDArray[np.float64]:
    """Like :func:`path_progress`, for densely sampled ``points`` (K, 2) with tremor: each
    point's nearest path point is searched from ``back`` (m) behind the farthest point
    reached so far to ``reach`` (or three steps) ahead of it, and the progress is the
    least-squares non-decreasing fit of those (:func:`isotonic`). Where the tip dwells, its
    progress is then that of its mean place, not of the farthest forward its tremor took it
    (which a running maximum gives: about two tremor amplitudes ahead). The fit is a
    staircase where tremor runs against the motion; a moving mean over ``window`` points
    (odd; 1: none) smooths the steps and keeps it non-decreasing.

    ``guide`` (K,): a coarse progress of the same points (e.g. :func:`path_progress` of sparser
    samples, interpolated), 0 .. 1: the search is then centred on it instead of on the
    farthest point reached, so a detour of the path that the points do not follow (a
    smoothing spur at a corner, longer than ``reach``) cannot hold the progress back."""
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    total = max(float(s[-1]), 1e-12)
    raw = np.zeros(len(points))
    ahead = 0  # the farthest point reached: the window never slides back from it
    for k, q in enumerate(points):
        step = 0.0 if k == 0 else float(np.linalg.norm(q - points[k - 1]))
        if guide is not None:
            ahead = int(np.clip(np.searchsorted(s, guide[k] * total), 0, len(s) - 1))
        hi = max(ahead + 2, int(np.searchsorted(s, s[ahead] + max(3.0 * step, reach), "right")))
        lo = int(np.searchsorted(s, s[ahead] - back, side="left"))
        i = lo + int(np.argmin(np.linalg.norm(path[lo:hi] - q, axis=1)))
        ahead = max(ahead, i)
        raw[k] = s[i] / total
    fit = isotonic(raw)
    if window > 1 and len(fit) > 1:
        half = window // 2
        padded = np.concatenate([np.full(half, fit[0]), fit, np.full(half, fit[-1])])
        fit = np.convolve(padded, np.full(2 * half + 1, 1.0 / (2 * half + 1)), mode="valid")
    return np.clip(fit, 0.0, 1.0)


def limit_speed(tau: NDArray, pos: NDArray, vmax: float) -> NDArray:
    """``tau`` (K,) s delayed where ``pos`` (K, 3) m would move faster than ``vmax`` m/s
    between targets (a fast stretch is slowed down; the delay carries on to later targets)."""
    dt = np.diff(tau)
    need = np.linalg.norm(np.diff(pos, axis=0), axis=1) / vmax
    return tau[0] + np.concatenate([[0.0], np.cumsum(np.maximum(dt, need))])


def densify(xy: NDArray, k: int) -> NDArray:
    """Polyline (N, 2) with ``k - 1`` points inserted evenly in every edge."""
    s = np.linspace(0.0, 1.0, k, endpoint=False)
    mids = xy[:-1, None, :] + s[None, :, None] * (xy[1:] - xy[:-1])[:, None, :]
    return np.concatenate([mids.reshape(-1, 2), xy[-1:]])


def farthest(points: NDArray, curve: NDArray) -> float:
    """Largest distance from any of ``points`` (K, 3) to the nearest of ``curve`` (M, 3) (m)."""
    return float(cKDTree(curve).query(points)[0].max())


def strictly_increasing(t: NDArray, eps: float, tail: float) -> NDArray:
    """Non-decreasing ``t`` made strictly increasing without drifting: each run of equal
    values is spread evenly up to the next distinct value; the last run (the particle reaching
    the end after the flow's clock) by ``eps`` a step, over at most ``tail`` seconds."""
    out = np.array(t, dtype=float)
    n = len(out)
    k = 0
    while k < n:
        j = k + 1
        while j < n and out[j] <= out[k]:
            j += 1
        if j - k > 1:
            nxt = out[j] if j < n else out[k] + min(eps * (j - k), tail)
            out[k:j] = out[k] + (nxt - out[k]) * np.arange(j - k) / (j - k)
        k = j
    return out
