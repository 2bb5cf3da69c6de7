"""Paper step 3 (II-C 3): matching primitives against groups, merging, majority breakpoints.

Each new primitive, resampled to ``match_points`` congruent points in its own plane frame, is
matched against every group's merged curve by the similarity of eq. 5-9 (mirrored or not,
``surgsim.learning.similarity``). If the best RMS error, relative to the group curve's RMS
radius, is at most ``match_threshold`` (if need be after moving its ends by up to
``end_tolerance``: ``match_trimmed``) it joins that group, and the group's curve becomes the
running mean of its members' mapped congruent points (linear interpolation between congruent
points, every member counting once). Otherwise it founds a new group, whose canonical frame is
its own plane frame. Once all have joined, each member is mapped again onto the final curve
(optionally refined on closest points, ``match_refine``), and the curve becomes the per-point
median of the members (robust to one member cut a few millimetres off).

Then members whose error against that median curve is clearly above the group's median
(``_OUTLIER`` times) have their cut ends moved along their own smoothed path (``_refit_ends``):
decomposition now and then takes in millimetres of chunk that lie in the primitive's plane,
and for shapes whose map is fixed by their ends only (the rotation of a near-circular loop,
the scale of an edge of two straight legs) that moves the similarity by percents or degrees.
The move with the least error, plus a small price on moving (which decides in the flat
valleys where a longer leg and a larger scale fit alike), is kept if it cuts the member's
error below ``end_refit_ratio`` of what it was; then, of the moves that fit about as well,
the smallest (a higher price): in such a valley the member's own cut decides what the shape
cannot, instead of the noise along the valley. The curve is merged again and every member
mapped onto it once more. The primitive's boundaries and times are not changed: the refit
only decides its map.

A breakpoint is kept in a group if more than half of its members show one within
``breakpoint_window`` of the path length there. Each member keeps its recorded samples mapped
into the canonical frame (the "original trajectories", for speeds in step 4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from surgsim.learning.config import LearningConfig
from surgsim.learning.segmentation import Plane, Segment
from surgsim.learning.similarity import Similarity, match, match_trimmed, refine, resample
from surgsim.learning.smoothing import SmoothedTrack
from surgsim.skill import GroupMember, PrimitiveGroup

__all__ = ["Candidate", "GroupedPrimitive", "group_primitives"]

_REFIT_SPACING = 0.25e-3  # metres: the path is sampled this finely when its ends move
_MOVE_PRICE = 0.02  # RMS error (m) a member's end may cost per metre it moves in _refit_ends
# Once a refit is found to fit clearly better, its moves are chosen again with a higher price,
# and kept if they fit within _SETTLE_SLACK times the error of the best moves: of the moves
# that fit about as well, the smallest. Chosen on the 8 accuracy sets (members within 1 %/1 deg
# 77 -> 81 %) and checked on 8 others (seeds 40-79: 71 -> 74 %).
_SETTLE_PRICE = 0.1
_SETTLE_SLACK = 1.25
_OUTLIER = 1.5  # a member fitting its group this many times worse than the median is refitted
_REFIT_REACH = 2.0  # an outlying member's ends move by up to this many end_tolerance


@dataclass(frozen=True, eq=False)
class Candidate:
    """A primitive found in a demonstration, with what grouping needs from it.

    Attributes:
        demo: demonstration index.
        arm: arm name.
        index: position in the arm's sequence.
        segment: the decomposition result.
        breakpoints: (B, 3) world positions of its significant points, metres.
        t: (K,) recorded sample times inside it, s.
        position: (K, 3) recorded samples, world, metres.
        gripper: (K,) gripper closure of those samples.
        smoothed: the arm's smoothed path it was cut from; with it, grouping may move the
            cut ends of an outlying member against its group (``end_refit_ratio``).
    """

    demo: int
    arm: str
    index: int
    segment: Segment
    breakpoints: np.ndarray
    t: np.ndarray
    position: np.ndarray
    gripper: np.ndarray
    smoothed: SmoothedTrack | None = None


@dataclass(frozen=True, eq=False)
class GroupedPrimitive:
    """Where a candidate went: its group, member index, similarity and (mirrored) plane.

    ``canonical = similarity.scale * R @ plane.to_plane(world) + similarity.translation``.
    """

    candidate: Candidate
    group: int
    member: int
    similarity: Similarity
    plane: Plane


def _rms_radius(curve: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((curve - curve.mean(axis=0)) ** 2, axis=1))))


def _proper(sim: Similarity) -> Similarity:
    """The same map without the mirror flag (for points already in the mirrored plane)."""
    return Similarity(sim.scale, sim.rotation, sim.translation, sim.error, False)


def _majority_breakpoints(
    path: np.ndarray, member_points: list[np.ndarray], window: float
) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints (B, 2) shown by more than half of the members, and their path indices."""
    n = len(path)
    entries = []  # (fraction along the path, member, xy)
    for m, pts in enumerate(member_points):
        for xy in pts:
            idx = int(np.argmin(np.sum((path - xy) ** 2, axis=1)))
            entries.append((idx / (n - 1), m, xy))
    entries.sort(key=lambda e: e[0])
    kept_xy, kept_idx = [], []
    i = 0
    while i < len(entries):
        j = i
        while j + 1 < len(entries) and entries[j + 1][0] - entries[i][0] <= window:
            j += 1
        cluster = entries[i : j + 1]
        if 2 * len({e[1] for e in cluster}) > len(member_points):
            xy = np.mean([e[2] for e in cluster], axis=0)
            kept_xy.append(xy)
            kept_idx.append(int(np.argmin(np.sum((path - xy) ** 2, axis=1))))
        i = j + 1
    return np.asarray(kept_xy, dtype=float).reshape(-1, 2), np.asarray(kept_idx, dtype=int)


def _procrustes_errors(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """RMS error (K,) of the least-squares similarity (eq. 5-9, no mirroring) mapping each of
    K point sets p (K, n, 2) onto q (n, 2): ``sqrt(sigma_Q - (s_1 + d s_2)^2 / sigma_P)``."""
    pc = p - p.mean(axis=1, keepdims=True)
    qc = q - q.mean(axis=0)
    sigma_p = np.maximum(np.mean(np.sum(pc**2, axis=2), axis=1), 1e-30)
    sigma_q = float(np.mean(np.sum(qc**2, axis=1)))
    cov = np.einsum("ja,kjb->kab", qc, pc) / q.shape[0]
    u, sv, vt = np.linalg.svd(cov)
    d = np.sign(np.linalg.det(u @ vt))
    d[d == 0] = 1.0
    explained = (sv[:, 0] + d * sv[:, 1]) ** 2 / sigma_p
    return np.sqrt(np.maximum(sigma_q - explained, 0.0))


def _refit_ends(
    cand: Candidate, path: np.ndarray, current: Similarity, cfg: LearningConfig
) -> tuple[np.ndarray, Similarity] | None:
    """Move a member's cut ends so that it fits its group's (median) curve, if that helps a lot.

    Decomposition finds a boundary to about a millimetre, but now and then takes in a few
    millimetres of chunk that happen to lie in the primitive's plane (a hand overshooting the
    plane on its way in), or stops a few short. Such a member maps onto the group curve with
    a clearly larger error than the others, and its similarity is off by percents. Each end is
    moved along the member's own smoothed path by up to twice ``end_tolerance`` (grid search,
    1 mm then 0.25 mm steps), minimising the squared congruent-point RMS error plus a price on
    the moves; the ends are kept unless the error falls below ``end_refit_ratio`` of what it
    was. The moves are then chosen again with the higher ``_SETTLE_PRICE`` (the smallest of
    those that fit within ``_SETTLE_SLACK`` of that error). Returns the new congruent points
    (n, 2) (in the segment's plane, not mirrored) and map, or None.
    """
    sm, seg = cand.smoothed, cand.segment
    if sm is None or cfg.end_refit_ratio <= 0 or cfg.end_tolerance <= 0:
        return None
    n, reach = len(path), _REFIT_REACH * cfg.end_tolerance
    # The member's path from `reach` before its cut to `reach` after, sampled once, finely.
    u_lo, u_hi = max(0.0, seg.u_start - reach), min(sm.length, seg.u_end + reach)
    u = np.linspace(u_lo, u_hi, max(8, int((u_hi - u_lo) / _REFIT_SPACING) + 1))
    xy = seg.plane.to_plane(sm.spline(u))
    flip = np.array([1.0, -1.0]) if current.mirrored else np.ones(2)
    xy_m = xy * flip
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))]
    shortest = 0.5 * (seg.u_end - seg.u_start)
    frac = np.linspace(0.0, 1.0, n)

    def points(ab: np.ndarray, xy_: np.ndarray) -> np.ndarray:
        """Congruent points (K, n, 2) of the sub-paths with end moves ab (K, 2)."""
        s0 = np.interp(seg.u_start + ab[:, 0], u, arc)
        s1 = np.interp(seg.u_end + ab[:, 1], u, arc)
        t = s0[:, None] + (s1 - s0)[:, None] * frac[None]
        return np.stack([np.interp(t, arc, xy_[:, 0]), np.interp(t, arc, xy_[:, 1])], axis=-1)

    def squared_errors(ab: np.ndarray) -> np.ndarray:
        """Squared congruent-point RMS error (K,) of the sub-paths with end moves ab (K, 2)
        against the group curve; inf where they leave the sampled path or get too short."""
        lo, hi = seg.u_start + ab[:, 0], seg.u_end + ab[:, 1]
        inside = (lo >= u[0] - 1e-12) & (hi <= u[-1] + 1e-12) & (hi - lo >= shortest)
        return np.where(inside, _procrustes_errors(points(ab, xy_m), path) ** 2, np.inf)

    coarse_offsets = np.arange(-reach, reach + 1e-12, 1e-3)
    coarse = np.stack(np.meshgrid(coarse_offsets, coarse_offsets, indexing="ij"), axis=-1)
    coarse = coarse.reshape(-1, 2)
    coarse_errors = squared_errors(coarse)

    def search(price: float) -> np.ndarray:
        """The end moves (2,) minimising the squared error plus ``price``^2 |moves|^2: every
        pair on a 1 mm grid, then on a 0.25 mm grid about the best (the cost has long valleys,
        in which a search one end at a time stops early). Where moves and a different map fit
        equally well (a valley: rotating a loop and sliding both ends along it), the price
        makes the smallest move win, so the member's own cut decides what the shape cannot."""
        best = coarse[int(np.argmin(coarse_errors + price**2 * np.sum(coarse**2, axis=1)))]
        offs = np.arange(-1e-3, 1e-3 + 1e-12, 0.25e-3)
        grid = best + np.stack(np.meshgrid(offs, offs, indexing="ij"), axis=-1).reshape(-1, 2)
        grid = grid[np.all(np.abs(grid) <= reach + 1e-12, axis=1)]
        costs = squared_errors(grid) + price**2 * np.sum(grid**2, axis=1)
        return grid[int(np.argmin(costs))]

    if not np.isfinite(coarse_errors).any():
        return None
    own = points(search(_MOVE_PRICE)[None], xy)[0]
    sim = match(own, path)
    if sim.error >= cfg.end_refit_ratio * current.error:
        return None
    # The member fits clearly better with moved ends; which moves, is decided again with the
    # price _SETTLE_PRICE, 5x higher: the smallest moves that fit about as well (within
    # _SETTLE_SLACK of the error), so that in the valley of a near-circular loop, where both
    # ends slide along it together and rotate its map, its own cut decides, not the noise.
    settled = points(search(_SETTLE_PRICE)[None], xy)[0]
    settled_sim = match(settled, path)
    if settled_sim.error <= _SETTLE_SLACK * sim.error:
        return settled, settled_sim
    return own, sim


def group_primitives(
    candidates: list[Candidate], config: LearningConfig | None = None
) -> tuple[list[PrimitiveGroup], list[GroupedPrimitive]]:
    """Match and merge ``candidates`` in order; returns the groups and where each went."""
    cfg = LearningConfig() if config is None else config
    n = cfg.match_points
    paths: list[np.ndarray] = []
    counts: list[int] = []
    placed: list[GroupedPrimitive] = []
    for cand in candidates:
        own = resample(cand.segment.xy, n)
        best: tuple[float, int, Similarity] | None = None
        for g, path in enumerate(paths):
            sim = match(own, path)
            rel = sim.error / max(_rms_radius(path), 1e-12)
            if best is None or rel < best[0]:
                best = (rel, g, sim)
        if best is not None and best[0] > cfg.match_threshold and cfg.end_tolerance > 0:
            # Not alike as cut: perhaps alike once an end cut a few millimetres off is allowed.
            for g, path in enumerate(paths):
                sim, rel = match_trimmed(
                    cand.segment.xy, path, n, cfg.end_tolerance, cfg.end_tolerance / 2
                )
                if rel < best[0]:
                    best = (rel, g, sim)
        if best is not None and best[0] <= cfg.match_threshold:
            _, g, sim = best
            if cfg.match_refine:
                sim = refine(own, paths[g], sim, cfg.match_trim)
            mapped = sim.apply(own)
            paths[g] = (counts[g] * paths[g] + mapped) / (counts[g] + 1)
            member = counts[g]
            counts[g] += 1
        else:
            g, member = len(paths), 0
            sim = Similarity(1.0, np.eye(2), np.zeros(2), 0.0)
            paths.append(own)
            counts.append(1)
        plane = cand.segment.plane.mirrored() if sim.mirrored else cand.segment.plane
        placed.append(GroupedPrimitive(cand, g, member, _proper(sim), plane))

    # Second pass: each member's map against the final merged curve, not the curve as it was
    # when the member joined (which leans on the first members' cuts); then the curve again,
    # as the per-point median of the mapped congruent points: for two members that is the
    # paper's linear interpolation, for more it ignores a member cut a few mm off. In the
    # middle sweep a member whose ends do not fit the median curve has them moved (see
    # ``_refit_ends``); the last sweep maps every member onto the curve as it ends up.
    owns = [resample(p.candidate.segment.xy, n) for p in placed]
    for sweep in range(3):
        for g in range(len(paths)):
            idx = [i for i, p in enumerate(placed) if p.group == g]
            if len(idx) < 2:
                continue
            mapped = []
            errors = [p.similarity.error for p in (placed[i] for i in idx)]
            gate = _OUTLIER * float(np.median(errors))
            for i in idx:
                p = placed[i]
                start = p.similarity
                if p.plane is not p.candidate.segment.plane:  # mirrored: own coordinates flip
                    start = Similarity(start.scale, start.rotation, start.translation, 0.0, True)
                if cfg.match_refine:
                    sim = refine(owns[i], paths[g], start, cfg.match_trim)
                else:
                    sim = match(owns[i], paths[g])
                if sweep == 1 and len(idx) >= 3 and sim.error > gate:
                    refit = _refit_ends(p.candidate, paths[g], sim, cfg)
                    if refit is not None:
                        owns[i], sim = refit
                seg_plane = p.candidate.segment.plane
                plane = seg_plane.mirrored() if sim.mirrored else seg_plane
                placed[i] = GroupedPrimitive(p.candidate, g, p.member, _proper(sim), plane)
                mapped.append(sim.apply(owns[i]))
            paths[g] = np.median(mapped, axis=0)

    groups = []
    for g, path in enumerate(paths):
        entries = [p for p in placed if p.group == g]
        members, bps = [], []
        for p in entries:
            c, sim = p.candidate, p.similarity
            xy = sim.apply(p.plane.to_plane(c.position))
            bps.append(sim.apply(p.plane.to_plane(c.breakpoints)))
            members.append(
                GroupMember(
                    demo=c.demo,
                    arm=c.arm,
                    t=c.t,
                    xy=xy,
                    gripper=c.gripper,
                    scale=sim.scale,
                    rotation=sim.angle,
                    translation=sim.translation,
                )
            )
        bp_xy, bp_idx = _majority_breakpoints(path, bps, cfg.breakpoint_window)
        groups.append(PrimitiveGroup(g, path, bp_xy, bp_idx, tuple(members)))
    return groups, placed
