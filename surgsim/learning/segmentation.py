"""Paper step 2 (II-C 2): decomposition into planar primitives and chunk sections (eq. 3-4).

The smoothed path is resampled every ``segment_spacing`` along its parameter. Divide and
conquer over these time-ordered points: from every significant point (a seed, paper: "the
breakpoints ... will be seed points") grow the largest contiguous set of points whose PCA plane
(first two principal components) leaves every point within ``plane_tolerance``; the largest set
of all seeds becomes a primitive if it is at least ``min_primitive_length`` long, and the
procedure recurses on the parts before and after it. What no primitive covers are the chunk
sections X_j, replaced on replay by direct connections.

Growing assumes the planar error grows as a set is extended (true for a planar section followed
by motion leaving its plane), so each side is extended by doubling and halving steps: O(log n)
plane fits per side instead of n. The ends are then placed against the plane of the set's core,
and neighbours whose cores are coplanar are joined (see ``_refine``, ``_merge_coplanar``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from surgsim.errors import SurgsimError
from surgsim.learning.config import LearningConfig
from surgsim.learning.smoothing import SmoothedTrack

__all__ = [
    "Plane",
    "Segment",
    "decompose",
    "fit_plane",
    "planar_error",
    "sample_plane",
    "segment_between",
]

_CORE_TRIM = 0.15  # fraction of a grown set's points left out of each end's plane
_EXIT_RUN = 2  # points in a row beyond the tolerance that mark leaving the plane
_MERGE_GAP = 8  # points: neighbours closer than this may be one primitive cut in two
_SAMPLE_REJECT = 2.5  # robust standard deviations beyond which a sample is not in the plane
_CROSSING_LOBE = 0.25  # fraction of plane_tolerance: a chunk crossing the plane rises this far
_CROSSING_SPAN = 15e-3  # metres inside an end searched for the crossing chunk
_CROSSING_SLOPE = 0.2  # the chunk's flank of such a lobe rises at least this steeply (m/m)
_CROSSING_STEP = 0.25e-3  # metres between the spline points of that search (and _settled_end's)
_END_LEVEL = 0.6  # fraction of plane_tolerance: a primitive ends where the spline rises past it
_END_SPAN = 4e-3  # metres inside an end searched by _settled_end


@dataclass(frozen=True, eq=False)
class Plane:
    """A plane frame: ``origin`` (3,) m and ``axes`` (3, 3) whose rows are e1, e2 (in plane)
    and e3 = e1 x e2 (normal): a right-handed orthonormal frame."""

    origin: np.ndarray
    axes: np.ndarray

    def to_plane(self, points: np.ndarray) -> np.ndarray:
        """World points (K, 3) -> plane coordinates (K, 2), metres."""
        return (np.asarray(points) - self.origin) @ self.axes[:2].T

    def matrix(self) -> np.ndarray:
        """(4, 4) rigid transform, plane frame -> world."""
        m = np.eye(4)
        m[:3, :3] = self.axes.T
        m[:3, 3] = self.origin
        return m

    def mirrored(self) -> Plane:
        """The same plane seen from its other side: e2 and e3 negated (still right-handed);
        plane coordinates (x, y) become (x, -y)."""
        return Plane(self.origin, self.axes * np.array([[1.0], [-1.0], [-1.0]]))


def fit_plane(points: np.ndarray) -> Plane:
    """Least-squares plane of points (K, 3), K >= 1, by PCA (paper II-C 2).

    A degenerate set (a straight line or a point) has no unique plane; then e2 is the unit
    vector perpendicular to e1 closest to the world z axis (or x), so the choice is repeatable.
    """
    pts = np.asarray(points, dtype=float)
    origin = pts.mean(axis=0)
    centred = pts - origin
    e1, second = np.array([1.0, 0.0, 0.0]), None
    if len(pts) >= 2 and np.abs(centred).max() > 1e-12:
        vals, vecs = np.linalg.eigh(centred.T @ centred)  # ascending eigenvalues
        e1 = vecs[:, 2]
        if vals[1] > 1e-12 * vals[2]:
            second = vecs[:, 1]
    if second is None:
        second = np.array([0.0, 0.0, 1.0]) if abs(e1[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e2 = second - e1 * (second @ e1)
    e2 = _unit(e2)
    e3 = np.cross(e1, e2)
    return Plane(origin, np.stack([e1, e2, e3]))


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


@numba.njit(cache=True)
def _planar_error_range(points: np.ndarray, a: int, b: int) -> float:  # pragma: no cover
    """Largest distance of points[a..b] (inclusive) from their PCA plane (compiled)."""
    k = b - a + 1
    if k < 4:
        return 0.0
    mean = np.zeros(3)
    for i in range(a, b + 1):
        mean += points[i]
    mean /= k
    scatter = np.zeros((3, 3))
    for i in range(a, b + 1):
        d = points[i] - mean
        scatter += np.outer(d, d)
    _, vecs = np.linalg.eigh(scatter)
    normal = vecs[:, 0]  # eigenvector of the smallest eigenvalue
    worst = 0.0
    for i in range(a, b + 1):
        dist = abs(np.dot(points[i] - mean, normal))
        if dist > worst:
            worst = dist
    return worst


def _core_plane(points: np.ndarray) -> Plane:
    """The plane of a primitive from its core (``_CORE_TRIM`` off each end): the smoothing
    blends the first and last millimetres with the chunk beside them, which would tilt it."""
    trim = int(_CORE_TRIM * (len(points) - 1))
    core = points[trim : len(points) - trim] if len(points) - 2 * trim >= 3 else points
    return fit_plane(core)


def sample_plane(smoothed: SmoothedTrack, u_start: float, u_end: float) -> Plane:
    """The plane of the primitive between spline parameters u_start..u_end (m), by PCA of the
    recorded samples inside it, robust to the chunk at its ends.

    The recorded samples, equally weighted, fix the plane better than the spline: at the slow
    precise parts the 1 mm filter leaves few samples, the spline follows their significant
    points closely (weight ``significant_weight``) and its off-plane wobble tilted the plane of
    a needle-driving stitch by up to 2.1 degrees (240 primitives found on the 8 synthetic sets
    of ``surgsim.learning.accuracy``; the samples: 1.1). Samples farther from the plane than
    ``_SAMPLE_REJECT`` robust standard deviations (the first millimetre of a chunk leaving it,
    within ``plane_tolerance``) are left out and the plane fitted again, three times; this
    does better than trimming a fixed length off the ends, which costs leverage. Fewer than 6
    samples: the plane of the spline's core (``_core_plane``).
    """
    u, pos = smoothed.u, smoothed.track.position
    inside = (u >= u_start) & (u <= u_end)
    if np.count_nonzero(inside) < 6:
        n = max(4, int(np.ceil((u_end - u_start) / 1e-3)) + 1)
        return _core_plane(smoothed.spline(np.linspace(u_start, u_end, n)))
    pts = pos[inside]
    plane = fit_plane(pts)
    for _ in range(3):
        dist = np.abs((pts - plane.origin) @ plane.axes[2])
        sigma = max(1.4826 * float(np.median(dist)), 1e-5)
        keep = dist <= _SAMPLE_REJECT * sigma
        if np.count_nonzero(keep) < 6 or keep.all():
            break
        plane = fit_plane(pts[keep])
    return plane


def planar_error(points: np.ndarray) -> float:
    """Largest distance (m) of points (K, 3) from their PCA plane (0 for K < 4)."""
    pts = np.ascontiguousarray(points, dtype=np.float64)
    if len(pts) < 4:
        return 0.0
    return float(_planar_error_range(pts, 0, len(pts) - 1))


@dataclass(frozen=True, eq=False)
class Segment:
    """A primitive found in one arm's path.

    Attributes:
        start, end: indices into the resampled points (inclusive).
        u_start, u_end: the spline parameter at its ends, metres.
        start_time, end_time: seconds.
        points: (K, 3) smoothed points, world, metres.
        plane: its PCA plane frame (of the recorded samples inside it: ``sample_plane``).
        xy: (K, 2) the points in the plane frame, metres.
        error: largest distance from the plane, metres.
        seeds: (S,) u of the significant points inside it (its breakpoints), metres.
    """

    start: int
    end: int
    u_start: float
    u_end: float
    start_time: float
    end_time: float
    points: np.ndarray
    plane: Plane
    xy: np.ndarray
    error: float
    seeds: np.ndarray

    @property
    def length(self) -> float:
        """Arc length of the smoothed points, metres."""
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))


def _grow(points: np.ndarray, seed: int, lo: int, hi: int, tol: float) -> tuple[int, int]:
    """The largest interval [a, b] within [lo, hi] about ``seed`` that is planar within tol.

    Both ends grow in turn, by steps that double while the set stays planar and halve when
    it does not, so the plane is fixed by the points on both sides of the seed before either
    end reaches a chunk (a straight part alone is coplanar with anything beside it).
    """
    a, b = max(lo, seed - 1), min(hi, seed + 1)
    steps = [1, 1]  # left, right
    done = [a <= lo, b >= hi]
    while not all(done):
        for side in (0, 1):
            if done[side]:
                continue
            cand_a = max(lo, a - steps[side]) if side == 0 else a
            cand_b = min(hi, b + steps[side]) if side == 1 else b
            if _planar_error_range(points, cand_a, cand_b) <= tol:
                a, b = cand_a, cand_b
                steps[side] *= 2
                done[side] = (a <= lo) if side == 0 else (b >= hi)
            elif steps[side] == 1:
                done[side] = True
            else:
                steps[side] //= 2
    return a, b


def _refine(
    points: np.ndarray, a: int, b: int, lo: int, hi: int, cfg: LearningConfig
) -> tuple[int, int]:
    """Place the ends of the grown set [a, b] against the plane of its core.

    A set grown up to the tolerance can tilt its plane to take in the first millimetres of
    the chunk that follows. The core (the set less ``_CORE_TRIM`` of each end) fixes the plane
    instead; each end is then the last point, walking out from the core within lo..hi, before
    the points leave that plane by more than ``plane_tolerance`` for good (``_EXIT_RUN``
    points in a row, so a single noisy point does not cut the primitive).
    """
    trim = int(_CORE_TRIM * (b - a))
    plane = fit_plane(points[a + trim : b - trim + 1])
    dist = np.abs((points[lo : hi + 1] - plane.origin) @ plane.axes[2])
    outside = dist > cfg.plane_tolerance

    def walk(start: int, step: int, stop: int) -> int:
        i, run = start, 0
        while i != stop:
            j = i + step
            run = run + 1 if outside[j - lo] else 0
            if run >= _EXIT_RUN:
                return j - step * _EXIT_RUN
            i = j
        # Reached the bound: the plane holds there, unless the last points left it.
        return stop - step * run

    return walk(a + trim, -1, lo), walk(b - trim, +1, hi)


def _merge_coplanar(
    points: np.ndarray, sets: list[tuple[int, int]], seeds: np.ndarray, cfg: LearningConfig
) -> list[tuple[int, int]]:
    """Join neighbouring sets whose cores lie in one plane.

    A primitive with straight parts (the approach and retreat of a pick-up edge) can be cut
    in two when a straight part and the chunk beside it happen to be coplanar and outgrow the
    whole. Their cores (each set less ``_CORE_TRIM`` of each end) together are still planar,
    which a set spanning a real chunk section is not; joined, the ends are placed again. Only
    sets that hold a breakpoint each are joined: one without is a piece of chunk.
    """
    out = list(sets)
    k = 0
    while k + 1 < len(out):
        (a1, b1), (a2, b2) = out[k], out[k + 1]
        t1, t2 = int(_CORE_TRIM * (b1 - a1)), int(_CORE_TRIM * (b2 - a2))
        core = np.r_[a1 + t1 : b1 - t1 + 1, a2 + t2 : b2 - t2 + 1]
        seeded = all(np.any((seeds >= a) & (seeds <= b)) for a, b in out[k : k + 2])
        if seeded and a2 - b1 <= _MERGE_GAP and planar_error(points[core]) <= cfg.plane_tolerance:
            lo = out[k - 1][1] + 1 if k > 0 else 0
            hi = out[k + 2][0] - 1 if k + 2 < len(out) else len(points) - 1
            out[k : k + 2] = [_refine(points, a1, b2, lo, hi, cfg)]
        else:
            k += 1
    return out


def _crossing_end(
    smoothed: SmoothedTrack, plane: Plane, u_end: float, side: int, bound: float, tol: float
) -> float | None:
    """Where the primitive really ends, if the chunk beyond ``u_end`` crossed its plane.

    A chunk that arrives at a primitive from one side of its plane may first pass through it,
    overshoot to the other side by less than ``tol`` and come back (or leave it that way): then
    the set grown within ``tol`` takes in millimetres of chunk, and for shapes whose map only
    their ends fix (a near-circular loop, two straight legs) the similarity is off by degrees
    or percents. Walking inwards from the end, the spline's distance from the plane then
    changes sign and shows a lobe on the side opposite the departure, of at least
    ``_CROSSING_LOBE * tol``, that comes back (to a tenth of its height) within
    ``_CROSSING_SPAN``. The primitive ends on
    the lobe's inner flank where it has fallen to half its height (the smoothing spline
    rounds the chunk's steep arrival, so neither its peak nor its foot is the corner).

    Args:
        smoothed: the arm's spline.
        plane: the primitive's plane.
        u_end: the end found within ``tol`` (m along the spline).
        side: +1 for the primitive's end, -1 for its start.
        bound: the spline parameter the search outwards may not pass (a neighbour), m.
        tol: the plane tolerance, m.

    Returns the new end (m along the spline, inside the old one), or None.
    """
    beyond = float(np.clip(u_end + side * 2e-3, min(bound, u_end), max(bound, u_end)))
    departure = float((smoothed.spline(np.array([beyond]))[0] - plane.origin) @ plane.axes[2])
    if abs(departure) < 0.5 * tol:
        return None  # the path does not clearly leave the plane there (the track's end)
    ui = u_end - side * np.arange(0.0, _CROSSING_SPAN + 1e-12, _CROSSING_STEP)
    d = ((smoothed.spline(ui) - plane.origin) @ plane.axes[2]) * np.sign(departure)
    other = np.flatnonzero(d < 0)  # on the side opposite the departure
    if len(other) == 0:
        return None
    first = int(other[0])
    last = first
    while last + 1 < len(d) and d[last + 1] < 0:
        last += 1
    peak = first + int(np.argmin(d[first : last + 1]))
    height = -float(d[peak])
    # The lobe comes back once it is within a tenth of its height of the plane again.
    back = np.flatnonzero(-d[peak:] < 0.1 * height)
    if height < _CROSSING_LOBE * tol or len(back) == 0:
        return None  # no lobe, or none that comes back within the span: a tilt, no crossing
    # The chunk arrives steeply, and even smoothed its flank towards the primitive rises by
    # more than _CROSSING_SLOPE per unit of path; a primitive bending gently off its plane near
    # its end (a lobe all its own) does not.
    flank = np.abs(np.diff(d[peak : peak + int(back[0]) + 1])) / _CROSSING_STEP
    if len(flank) == 0 or flank.max() < _CROSSING_SLOPE:
        return None
    k = peak
    while -d[k] > 0.5 * height:
        k += 1
    return float(ui[k])


def _settled_end(
    smoothed: SmoothedTrack, plane: Plane, u_end: float, side: int, tol: float
) -> float | None:
    """The end moved inwards to where the spline is ``_END_LEVEL * tol`` from the plane.

    Sets are grown up to ``tol`` (1 mm) on a 1 mm raster, so an end takes in the chunk's
    first millimetre or two where it leaves the plane, and more where it leaves at a shallow
    angle (1-1.5 mm in the plane at 7 of 480 ends on the synthetic sets). Where the chunk leaves
    steeply the smoothing spline rounds the corner, which then lies about half way up to the
    tolerance; 0.6 tol on a 0.25 mm raster (interpolated) placed the ends best, chosen on the
    8 sets of ``surgsim.learning.accuracy`` and checked on 8 others (seeds 40-79): members
    within 1 %/1 deg 69 -> 77 % and 62 -> 72 %. Searched up to ``_END_SPAN`` inwards;
    None if the spline is already within that level at the end, or not within the span.
    """
    ui = u_end - side * np.arange(0.0, _END_SPAN + 1e-12, _CROSSING_STEP)
    d = np.abs((smoothed.spline(ui) - plane.origin) @ plane.axes[2])
    level = _END_LEVEL * tol
    below = np.flatnonzero(d <= level)
    if len(below) == 0 or below[0] == 0:
        return None
    k = int(below[0])
    f = (d[k - 1] - level) / max(float(d[k - 1] - d[k]), 1e-12)
    return float(ui[k - 1] + (ui[k] - ui[k - 1]) * f)


def _place_end(
    smoothed: SmoothedTrack, plane: Plane, u_end: float, side: int, bound: float, tol: float
) -> float:
    """An end grown within ``tol`` placed again: out of a chunk crossing the plane
    (``_crossing_end``), then down to ``_END_LEVEL`` (``_settled_end``). Metres along the
    spline; ``side`` +1 for the primitive's end, -1 for its start; ``bound``: a neighbour."""
    crossed = _crossing_end(smoothed, plane, u_end, side, bound, tol)
    here = u_end if crossed is None else crossed
    settled = _settled_end(smoothed, plane, here, side, tol)
    return here if settled is None else settled


def decompose(smoothed: SmoothedTrack, config: LearningConfig | None = None) -> list[Segment]:
    """The primitives of one smoothed arm path, in time order (paper II-C 2)."""
    cfg = LearningConfig() if config is None else config
    length = smoothed.length
    n = max(2, int(np.ceil(length / cfg.segment_spacing)) + 1)
    u = np.linspace(0.0, length, n)
    points = smoothed.spline(u)
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    times = smoothed.time_at_u(u)
    seed_u = np.unique(smoothed.significant.u)
    seeds = np.unique(np.clip(np.round(seed_u / length * (n - 1)).astype(int), 0, n - 1))

    found: list[tuple[int, int]] = []
    # Free ranges still to decompose, each with its candidate intervals (cached per seed).
    stack: list[tuple[int, int]] = [(0, n - 1)]
    while stack:
        lo, hi = stack.pop()
        inside = seeds[(seeds >= lo) & (seeds <= hi)]
        best: tuple[int, int] | None = None
        best_score = (-1, -1.0)
        for s in inside:
            a, b = _grow(points, int(s), lo, hi, cfg.plane_tolerance)
            # Largest first: by the breakpoints it explains, then by the time the hand spent in
            # it. Chunks hold no breakpoints and are fast (steering law), so a set that takes
            # in chunk rather than primitive loses.
            score = (int(np.count_nonzero((inside >= a) & (inside <= b))), times[b] - times[a])
            if score > best_score:
                best, best_score = (a, b), score
        if best is None or arc[best[1]] - arc[best[0]] < cfg.min_primitive_length:
            continue  # no seed grows a primitive here: all of it is chunk
        found.append(best)
        if best[0] - 1 > lo:
            stack.append((lo, best[0] - 1))
        if best[1] + 1 < hi:
            stack.append((best[1] + 1, hi))
    found.sort()
    refined: list[tuple[int, int]] = []
    for k, (a, b) in enumerate(found):
        lo = refined[-1][1] + 1 if refined else 0
        hi = found[k + 1][0] - 1 if k + 1 < len(found) else n - 1
        refined.append(_refine(points, a, b, lo, hi, cfg))
    refined = _merge_coplanar(points, refined, seeds, cfg)
    segments = []
    for k, (a, b) in enumerate(refined):
        inside = seed_u[(seed_u >= u[a]) & (seed_u <= u[b])]
        if arc[b] - arc[a] < cfg.min_primitive_length or len(inside) == 0:
            continue  # placing the ends can shrink a set below a primitive: it is chunk
        u0, u1 = float(u[a]), float(u[b])
        pts = points[a : b + 1]
        plane = sample_plane(smoothed, u0, u1)
        lo_u = float(u[refined[k - 1][1]]) if k > 0 else 0.0
        hi_u = float(u[refined[k + 1][0]]) if k + 1 < len(refined) else length
        v0 = _place_end(smoothed, plane, u0, -1, lo_u, cfg.plane_tolerance)
        v1 = _place_end(smoothed, plane, u1, +1, hi_u, cfg.plane_tolerance)
        if (v0, v1) != (u0, u1):
            kept = seed_u[(seed_u >= v0) & (seed_u <= v1)]
            if v1 - v0 >= max(0.5 * (u1 - u0), cfg.min_primitive_length) and len(kept) > 0:
                u0, u1, inside = v0, v1, kept
                a = int(np.clip(np.searchsorted(u, u0), 0, n - 1))
                b = int(np.clip(np.searchsorted(u, u1) - 1, a, n - 1))
                count = max(4, int(np.ceil((u1 - u0) / cfg.segment_spacing)) + 1)
                pts = smoothed.spline(np.linspace(u0, u1, count))
                plane = sample_plane(smoothed, u0, u1)
        segments.append(
            Segment(
                start=a,
                end=b,
                u_start=u0,
                u_end=u1,
                start_time=float(smoothed.time_at_u(u0)),
                end_time=float(smoothed.time_at_u(u1)),
                points=pts,
                plane=plane,
                xy=plane.to_plane(pts),
                error=planar_error(pts),
                seeds=inside,
            )
        )
    return segments


def segment_between(
    smoothed: SmoothedTrack,
    start_time: float,
    end_time: float,
    config: LearningConfig | None = None,
) -> Segment:
    """The primitive between two given times (s) of a smoothed path: a manual cut, or a cut
    from ground truth. Raises ``SurgsimError`` unless ``start_time < end_time`` lie in the
    track."""
    cfg = LearningConfig() if config is None else config
    t = smoothed.track.t
    if not t[0] <= start_time < end_time <= t[-1]:
        raise SurgsimError(
            f"start_time, end_time: {start_time}, {end_time}, expected within {t[0]}..{t[-1]} s "
            "and start < end"
        )
    u0, u1 = smoothed.u_at_time(np.array([start_time, end_time]))
    n = max(4, int(np.ceil((u1 - u0) / cfg.segment_spacing)) + 1)
    u = np.linspace(u0, u1, n)
    pts = smoothed.spline(u)
    plane = sample_plane(smoothed, float(u0), float(u1))
    seed_u = smoothed.significant.u
    return Segment(
        start=0,
        end=n - 1,
        u_start=float(u0),
        u_end=float(u1),
        start_time=float(start_time),
        end_time=float(end_time),
        points=pts,
        plane=plane,
        xy=plane.to_plane(pts),
        error=planar_error(pts),
        seeds=seed_u[(seed_u >= u0) & (seed_u <= u1)],
    )
