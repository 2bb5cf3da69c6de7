"""Paper step 1 (II-C 1): significant points, and a spline that keeps them while removing tremor.

Significant points are (a) places where the tip stayed within ``dwell_radius`` (1.5 mm) for
more than ``dwell_time`` (0.2 s): by the steering law (eq. 1-2) slow motion marks precise
motion; (b) samples where the gripper opens or closes. Dwell points are placed on a raster of
``raster`` (3 mm) along the path so that a slow stretch gives one point per raster step. A
gripper change while the tip dwells (at a pick-up edge) is placed at that dwell's centroid.

The spline is a cubic smoothing spline of the path against its chord length ``u``: the
significant points are among its breakpoints and carry a large weight, so it passes within
0.2 mm of each, while its smoothing removes waves shorter than ``smoothing_wavelength``
(tremor) everywhere else. Where the path turns sharply at a significant point (an edge, such
as the pick-up edge: more than ``edge_angle`` between the directions in and out), the spline is
broken there: continuous in position, free in direction, so the edge stays sharp.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, make_smoothing_spline

from surgsim.demonstration.track import ArmTrack
from surgsim.errors import SurgsimError
from surgsim.learning.config import LearningConfig

__all__ = [
    "PiecewiseSpline",
    "SignificantPoints",
    "SmoothedTrack",
    "significant_points",
    "smooth_track",
]


@dataclass(frozen=True, eq=False)
class PiecewiseSpline:
    """Cubic splines joined end to end: ``pieces[k]`` covers ``breaks[k]..breaks[k + 1]``.

    Attributes:
        breaks: (P + 1,) increasing parameter values (m), from the first to the last datum.
        pieces: P splines u (m) -> (3,) m, each continuous with the next at its break.
    """

    breaks: np.ndarray
    pieces: tuple[BSpline, ...]

    def __call__(self, u: np.ndarray | float) -> np.ndarray:
        """Positions (..., 3) at parameters u (...), metres."""
        u = np.asarray(u, dtype=float)
        flat = u.reshape(-1)
        which = np.clip(
            np.searchsorted(self.breaks, flat, side="right") - 1, 0, len(self.pieces) - 1
        )
        out = np.empty((len(flat), 3))
        for k, piece in enumerate(self.pieces):
            sel = which == k
            if np.any(sel):
                out[sel] = piece(flat[sel])
        return out.reshape(*u.shape, 3)


@dataclass(frozen=True, eq=False)
class SignificantPoints:
    """Significant points of one track, in time order.

    Attributes:
        time: (S,) seconds.
        position: (S, 3) metres: the centroid of a dwell's samples, or the sample where the
            gripper changed (the centroid of the dwell it happened in, if any: pinned at the
            one sample, 0.1-0.6 mm from the dwell's pinned centroid, the two set the spline's
            direction from tremor and it swung up to 2.6 mm off the path beside the edge).
        orientation: (S, 4) wxyz, of the sample nearest in time (for drawing cones).
        kind: (S,) ``"dwell"`` or ``"gripper"``.
        u: (S,) chord-length parameter of the point along the track, metres (a gripper change
            in a dwell: the dwell's).
    """

    time: np.ndarray
    position: np.ndarray
    orientation: np.ndarray
    kind: np.ndarray
    u: np.ndarray

    def __len__(self) -> int:
        return len(self.time)


@dataclass(frozen=True, eq=False)
class SmoothedTrack:
    """A track's spline representation.

    Attributes:
        track: the (filtered) samples it was fitted to.
        u: (N,) chord-length parameter of each sample, metres, non-decreasing from 0.
        spline: piecewise cubic spline u (m) -> position (3,) m, broken at edges.
        significant: the significant points used as breakpoints.
        breakpoints: (S,) u of the significant points (the breakpoints that matter), metres.
    """

    track: ArmTrack
    u: np.ndarray
    spline: PiecewiseSpline
    significant: SignificantPoints
    breakpoints: np.ndarray

    @property
    def length(self) -> float:
        """Chord length of the samples, metres."""
        return float(self.u[-1])

    def u_at_time(self, t: np.ndarray) -> np.ndarray:
        """Parameter u (m) at times t (s), linear between samples."""
        return np.interp(t, self.track.t, self.u)

    def time_at_u(self, u: np.ndarray) -> np.ndarray:
        """Time (s) at parameters u (m); the earliest time where u is constant (a dwell)."""
        return np.interp(u, self.u, self.track.t)

    def position_at_time(self, t: np.ndarray) -> np.ndarray:
        """(K, 3) spline positions at times (K,) s."""
        return self.spline(self.u_at_time(np.asarray(t, dtype=float)))


def _chord(position: np.ndarray) -> np.ndarray:
    return np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(position, axis=0), axis=1))]


def significant_points(track: ArmTrack, config: LearningConfig | None = None) -> SignificantPoints:
    """The significant points of ``track`` (see the module docstring)."""
    cfg = LearningConfig() if config is None else config
    p, t, n = track.position, track.t, len(track)
    u = _chord(p)
    # last[i]: the last sample j such that every sample in [i, j] lies within dwell_radius of
    # sample i. Grown one lag at a time over all i at once; with the 1 mm filter a dwell is a
    # handful of samples, so this loop is short.
    last = np.arange(n)
    alive = np.ones(n, dtype=bool)
    lag = 1
    while alive.any() and lag < n:
        i = np.flatnonzero(alive[: n - lag])
        inside = np.linalg.norm(p[i + lag] - p[i], axis=1) <= cfg.dwell_radius
        last[i[inside]] = i[inside] + lag
        alive[:] = False
        alive[i[inside]] = True
        lag += 1
    windows = np.flatnonzero(t[last] - t > cfg.dwell_time)
    times, positions, kinds, us = [], [], [], []
    last_kept: np.ndarray | None = None
    kept: list[tuple[int, int, np.ndarray, float]] = []  # window, centroid, u of each dwell
    for i in windows:
        centroid = p[i : last[i] + 1].mean(axis=0)
        if last_kept is not None and np.linalg.norm(centroid - last_kept) < cfg.raster:
            continue  # one dwell point per raster step
        last_kept = centroid
        times.append(0.5 * (t[i] + t[last[i]]))
        positions.append(centroid)
        kinds.append("dwell")
        us.append(0.5 * (u[i] + u[last[i]]))
        kept.append((int(i), int(last[i]), centroid, us[-1]))
    closed = track.gripper >= cfg.gripper_threshold
    for i in np.flatnonzero(closed[1:] != closed[:-1]) + 1:
        times.append(t[i])
        kinds.append("gripper")
        # A change while the tip dwells (a sample of a dwell point's window) happens where the
        # tip stayed: the dwell's centroid, not the one sample, which carries the tremor.
        stay = next((d for d in kept if d[0] <= i <= d[1]), None)
        positions.append(p[i] if stay is None else stay[2])
        us.append(u[i] if stay is None else stay[3])
    order = np.argsort(np.asarray(times, dtype=float), kind="stable")
    time = np.asarray(times, dtype=float)[order]
    nearest = np.clip(np.searchsorted(t, time), 0, n - 1)
    return SignificantPoints(
        time=time,
        position=np.asarray(positions, dtype=float).reshape(-1, 3)[order],
        orientation=track.orientation[nearest].reshape(-1, 4),
        kind=np.asarray(kinds, dtype=str)[order],
        u=np.asarray(us, dtype=float)[order],
    )


def _edges(
    position: np.ndarray, u: np.ndarray, sig: SignificantPoints, cfg: LearningConfig
) -> list[float]:
    """u of the significant points where the path turns by more than ``edge_angle``.

    Directions in and out are chords over ``edge_span`` of the samples either side. Pieces
    shorter than the span, or with fewer than 5 data, are not cut off.
    """
    edges: list[float] = []
    span = cfg.edge_span
    for us, p in zip(sig.u, sig.position, strict=True):
        before = (u >= us - span) & (u < us - 0.5e-3)
        after = (u > us + 0.5e-3) & (u <= us + span)
        if not before.any() or not after.any():
            continue
        d_in = p - position[before][0]
        d_out = position[after][-1] - p
        n_in, n_out = np.linalg.norm(d_in), np.linalg.norm(d_out)
        if n_in < 0.5 * span or n_out < 0.5 * span:
            continue  # the tip hardly moved: a pause, not an edge
        angle = np.arccos(np.clip(d_in @ d_out / (n_in * n_out), -1.0, 1.0))
        last = edges[-1] if edges else 0.0
        enough = np.count_nonzero((u > last) & (u < us)) >= 5 and np.count_nonzero(u > us) >= 5
        if angle > cfg.edge_angle and us - last > span and enough:
            edges.append(float(us))
    return edges


def smooth_track(track: ArmTrack, config: LearningConfig | None = None) -> SmoothedTrack:
    """Fit the spline of paper II-C 1) to ``track`` (at least 8 samples and 2 mm of path).

    A cubic smoothing spline per coordinate against chord length u (scipy's
    ``make_smoothing_spline``): it minimises ``sum w_i |p_i - s(u_i)|^2 + lam * int |s''|^2``
    with a breakpoint at every datum. Its frequency response on samples spaced h apart is
    ``1 / (1 + lam * h * omega^4)``, so ``lam = 1 / (h * (2 pi / smoothing_wavelength)^4)``
    halves the wave of length ``smoothing_wavelength`` and removes shorter ones (tremor).
    Significant points are extra data with weight ``significant_weight``.
    """
    cfg = LearningConfig() if config is None else config
    if len(track) < 8:
        raise SurgsimError(f"track: {len(track)} samples, expected at least 8 to smooth")
    u = _chord(track.position)
    if u[-1] < 2e-3:
        raise SurgsimError(f"track: the path is {u[-1] * 1e3:.2f} mm long, expected >= 2 mm")
    if np.any(np.diff(u) <= 0):
        bad = int(np.argmax(np.diff(u) <= 0)) + 1
        raise SurgsimError(
            f"track: sample {bad} repeats the previous position; record with "
            "the 1 mm filter (min_distance) or drop repeated samples"
        )
    sig = significant_points(track, cfg)
    x = np.r_[u, sig.u]
    y = np.vstack([track.position, sig.position])
    w = np.r_[np.ones(len(u)), np.full(len(sig), cfg.significant_weight)]
    order = np.argsort(x, kind="stable")
    x, y, w = x[order], y[order], w[order]
    # A significant point may share u with a sample: separate them by a nanometre.
    for i in np.flatnonzero(np.diff(x) <= 0) + 1:
        x[i] = x[i - 1] + 1e-9
    h = u[-1] / (len(u) - 1)
    lam = 1.0 / (h * (2.0 * np.pi / cfg.smoothing_wavelength) ** 4)
    edges = _edges(track.position, u, sig, cfg)
    # Each piece runs from one edge to the next and holds the edge's (pinned) datum at both
    # ends, so neighbouring pieces meet there.
    bounds = [0.0, *edges, float(x[-1])]
    pieces = []
    for lo, hi in itertools.pairwise(bounds):
        sel = (x >= lo - 1e-12) & (x <= hi + 1e-12)
        pieces.append(make_smoothing_spline(x[sel], y[sel], w=w[sel], lam=lam, axis=0))
    spline = PiecewiseSpline(np.asarray(bounds), tuple(pieces))
    return SmoothedTrack(track, u, spline, sig, np.sort(sig.u))
