"""How well learning recovers the synthetic ground truth: grouping and the similarity maps.

The truth places template points p at ``world = R_i (s_i p, 0) + c_i``; the skill places
canonical points q at ``world = T_i (f_i q, 0, 1)``. The canonical frame of a group is its first
member's plane, so only relative maps are comparable: for a member i and the group's first
member r, the recovered relative scale ``f_i / f_r`` against the true ``s_i / s_r``, and the
recovered relative rotation ``T_i T_r^T`` (3x3 parts) against the true ``R_i R_r^T``. The
rotation error is given in the plane (the angle of eq. 8's R) and in full 3D (with the PCA
plane normals). This is the issue's figure; it compounds two members' errors and leans on
the first member's.

A member's own error is measured against the gauge that fits the whole group best
(:func:`member_errors`): the map canonical -> template recovered through member i,
``G_i = truth_i^-1 o skill_i``, is the same for every member when every map is right; each
``G_i`` is compared with the group's mean (geometric mean scale, chordal mean rotation).

Where the errors come from: ``--cuts truth`` cuts every primitive at the smoothed-path points
nearest its true ends (:func:`true_cut_candidates`) instead of decomposing, and groups those;
``--tremor 0`` makes the demonstrations without tremor. :func:`end_sensitivity` gives how far
the map of a noise-free template moves when one of its ends is cut 0.1 mm short: for the loop's
rotation and the pick-up edge's scale only the ends fix the map.

``python -m surgsim.learning.accuracy [--sets 0 5 10 ...] [--cuts found|truth] [--tremor M]``
learns from 5 synthetic demonstrations per set (seeds ``set .. set + 4``) and prints the figures
as JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from surgsim.demonstration.synthetic import (
    PRIMITIVE_LABELS,
    SyntheticDemonstration,
    TruePrimitive,
    template,
)
from surgsim.errors import SurgsimError
from surgsim.learning.config import LearningConfig
from surgsim.learning.grouping import Candidate
from surgsim.learning.learn import ArmAnalysis
from surgsim.learning.similarity import resample, similarity_transform
from surgsim.skill import PrimitiveInstance, Skill

__all__ = [
    "SimilarityError",
    "end_offsets",
    "end_sensitivity",
    "learn_true_cuts",
    "member_errors",
    "similarity_errors",
    "summary",
    "true_cut_candidates",
]


class SimilarityError(NamedTuple):
    """One member's recovered map against the truth, relative to its group's first member.

    Attributes:
        label: the true primitive type.
        demo, arm: where it was performed.
        scale: |recovered relative scale / true relative scale - 1|, dimensionless.
        in_plane: in-plane rotation error, radians.
        full: 3D rotation error, radians.
    """

    label: str
    demo: int
    arm: str
    scale: float
    in_plane: float
    full: float


def _truth(sets: Sequence[SyntheticDemonstration], p: PrimitiveInstance) -> TruePrimitive | None:
    """The true primitive overlapping the instance most in time."""
    best, overlap = None, 0.0
    for tp in sets[p.demo].truth[p.arm].primitives:
        ov = min(p.end_time, tp.end_time) - max(p.start_time, tp.start_time)
        if ov > overlap:
            best, overlap = tp, ov
    return best


def similarity_errors(
    sets: Sequence[SyntheticDemonstration], skill: Skill
) -> tuple[bool, list[SimilarityError]]:
    """Whether grouping is correct (every group one type, every type one group, every
    instance a true primitive), and each non-first member's errors."""
    truths = [_truth(sets, p) for p in skill.primitives]
    correct = all(t is not None for t in truths)
    labels: list[str] = []
    errors = []
    for g in skill.groups:
        ids = [i for i, p in enumerate(skill.primitives) if p.group == g.id]
        kinds = {t.label for t in (truths[i] for i in ids) if t is not None}
        correct = correct and len(kinds) == 1
        labels.extend(kinds)
        ref, tr = skill.primitives[ids[0]], truths[ids[0]]
        if tr is None:
            continue
        frame = ref.transform[:3, :3]
        for i in ids[1:]:
            p, tp = skill.primitives[i], truths[i]
            if tp is None:
                continue
            scale = abs((p.scale / ref.scale) / (tp.scale / tr.scale) - 1.0)
            r_est = p.transform[:3, :3] @ frame.T
            r_true = tp.rotation @ tr.rotation.T
            e = frame.T @ r_est.T @ r_true @ frame  # the residual rotation, in the ref's plane
            in_plane = abs(float(np.arctan2(e[1, 0] - e[0, 1], e[0, 0] + e[1, 1])))
            full = float(np.arccos(np.clip((np.trace(e) - 1.0) / 2.0, -1.0, 1.0)))
            errors.append(SimilarityError(tp.label, p.demo, p.arm, scale, in_plane, full))
    all_labels = {tp.label for s in sets for tr in s.truth.values() for tp in tr.primitives}
    correct = correct and sorted(labels) == sorted(all_labels)
    return correct, errors


def _mean_rotation(rotations: Sequence[np.ndarray]) -> np.ndarray:
    """Chordal mean of (3, 3) rotations: the rotation nearest their sum."""
    u, _, vt = np.linalg.svd(np.sum(rotations, axis=0))
    return u @ np.diag([1.0, 1.0, float(np.sign(np.linalg.det(u @ vt)))]) @ vt


def member_errors(sets: Sequence[SyntheticDemonstration], skill: Skill) -> list[SimilarityError]:
    """Every member's scale and rotation error against its group's best-fitting gauge."""
    truths = [_truth(sets, p) for p in skill.primitives]
    out = []
    for g in skill.groups:
        ids = [i for i, p in enumerate(skill.primitives) if p.group == g.id]
        ids = [i for i in ids if truths[i] is not None]
        if len(ids) < 2:
            continue
        scales = np.array([skill.primitives[i].scale / truths[i].scale for i in ids])
        rots = [truths[i].rotation.T @ skill.primitives[i].transform[:3, :3] for i in ids]
        mean_scale = float(np.exp(np.mean(np.log(scales))))
        mean_rot = _mean_rotation(rots)
        for i, f, r in zip(ids, scales, rots, strict=True):
            p, tp = skill.primitives[i], truths[i]
            e = mean_rot.T @ r  # canonical frame: (x, y) in plane, z its normal
            in_plane = abs(float(np.arctan2(e[1, 0] - e[0, 1], e[0, 0] + e[1, 1])))
            full = float(np.arccos(np.clip((np.trace(e) - 1.0) / 2.0, -1.0, 1.0)))
            out.append(
                SimilarityError(tp.label, p.demo, p.arm, abs(f / mean_scale - 1.0), in_plane, full)
            )
    return out


def summary(errors: Sequence[SimilarityError]) -> dict[str, dict[str, float]]:
    """Median, 95th percentile and worst of scale (%) and rotation (degrees) errors."""
    out = {}
    columns = {
        "scale_percent": [100.0 * e.scale for e in errors],
        "in_plane_deg": [np.degrees(e.in_plane) for e in errors],
        "full_deg": [np.degrees(e.full) for e in errors],
    }
    for name, values in columns.items():
        v = np.asarray(values, dtype=float)
        out[name] = {
            "median": round(float(np.median(v)), 3),
            "p95": round(float(np.percentile(v, 95)), 3),
            "worst": round(float(v.max()), 3),
        }
    return out


def end_sensitivity(curve: np.ndarray, shift: float, n: int = 100) -> tuple[float, float]:
    """How the similarity (eq. 5-9, ``n`` congruent points) of a curve onto itself moves when its
    start is cut ``shift`` metres short (along it): (relative scale change, rotation in radians).

    A straight segment of length L gives exactly ``(L / (L - shift) - 1, 0)``. Args: curve
    (K, 2) polyline, metres; shift in [0, its length).
    """
    curve = np.asarray(curve, dtype=float)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))]
    if not 0 <= shift < s[-1]:
        raise SurgsimError(f"shift: {shift} m, expected in [0, {s[-1]}) (the curve's length)")
    t = np.linspace(shift, s[-1], max(len(curve), 2 * n))
    cut = np.stack([np.interp(t, s, curve[:, k]) for k in range(2)], axis=1)
    sim = similarity_transform(resample(cut, n), resample(curve, n))
    return sim.scale - 1.0, sim.angle


def end_offsets(
    sets: Sequence[SyntheticDemonstration], analyses: Sequence[ArmAnalysis]
) -> np.ndarray:
    """Signed offsets (P, 2) in metres, along the true path, of every found primitive's start
    and end from the true ones: positive where the cut lies inside the primitive (short),
    negative where it took in chunk. Each found primitive is compared with the true one it
    overlaps most in time; the direction is the true curve's over its first (last) 1 mm."""
    out = []
    for an in analyses:
        truth = sets[an.demo].truth[an.arm].primitives
        for seg in an.segments:
            tp = max(
                truth,
                key=lambda p: min(p.end_time, seg.end_time) - max(p.start_time, seg.start_time),
            )
            world = tp.scale * template(tp.label).points @ tp.rotation[:, :2].T + tp.translation
            k = max(1, round(1e-3 / (tp.scale * 2e-4)))  # template points are 0.2 mm apart
            t0, t1 = world[k] - world[0], world[-1] - world[-1 - k]
            p0, p1 = an.smoothed.spline(np.array([seg.u_start, seg.u_end]))
            out.append(
                (
                    float((p0 - tp.start) @ t0 / np.linalg.norm(t0)),
                    float((tp.end - p1) @ t1 / np.linalg.norm(t1)),
                )
            )
    return np.asarray(out, dtype=float).reshape(-1, 2)


def true_cut_candidates(
    sets: Sequence[SyntheticDemonstration], config: LearningConfig | None = None
) -> list[Candidate]:
    """Every true primitive as a grouping candidate, cut at the points of its arm's smoothed
    path nearest its true ends (to 0.01 mm along the path), in demo, arm, time order. Without
    the smoothed path (no end refit), so the cuts stay where the truth put them."""
    from surgsim.learning.segmentation import segment_between
    from surgsim.learning.smoothing import smooth_track

    cfg = LearningConfig() if config is None else config
    out = []
    for d, s in enumerate(sets):
        for arm, track in s.demonstration.arms.items():
            sm = smooth_track(track, cfg)
            u = np.linspace(0.0, sm.length, max(2, int(sm.length / 1e-5) + 1))
            curve = sm.spline(u)
            for k, tp in enumerate(s.truth[arm].primitives):
                u0 = u[np.argmin(np.linalg.norm(curve - tp.start, axis=1))]
                u1 = u[np.argmin(np.linalg.norm(curve - tp.end, axis=1))]
                times = sm.time_at_u(np.array([u0, u1]))
                seg = segment_between(sm, float(times[0]), float(times[1]), cfg)
                inside = (track.t >= seg.start_time) & (track.t <= seg.end_time)
                out.append(
                    Candidate(
                        d,
                        arm,
                        k,
                        seg,
                        sm.spline(seg.seeds).reshape(-1, 3),
                        track.t[inside],
                        track.position[inside],
                        track.gripper[inside],
                    )
                )
    return out


def learn_true_cuts(
    sets: Sequence[SyntheticDemonstration], config: LearningConfig | None = None
) -> Skill:
    """Step 3 alone on the true cuts (:func:`true_cut_candidates`): a skill without chunks,
    enough for :func:`similarity_errors` and :func:`member_errors`."""
    from surgsim.learning.grouping import group_primitives
    from surgsim.learning.learn import _instance

    cfg = LearningConfig() if config is None else config
    groups, placed = group_primitives(true_cut_candidates(sets, cfg), cfg)
    arms = sets[0].demonstration.arm_names
    return Skill(
        arms=arms,
        groups=tuple(groups),
        primitives=tuple(_instance(p) for p in placed),
        chunks=(),
        reference_demo=0,
        n_demonstrations=len(sets),
        rate_hz=sets[0].demonstration.rate_hz,
        config=cfg.to_dict(),
    )


def _spread(offsets: list[np.ndarray]) -> dict[str, float] | None:
    """Mean and SD of :func:`end_offsets` arrays (m), and 95th percentile of their size; mm."""
    if not offsets:
        return None
    mm = 1e3 * np.vstack(offsets)
    return {
        "mean": round(float(np.mean(mm)), 3),
        "sd": round(float(np.std(mm)), 3),
        "p95_abs": round(float(np.percentile(np.abs(mm), 95)), 3),
    }


def _cut_short(label: str) -> dict[str, float]:
    """:func:`end_sensitivity` of a template cut 0.1 mm short, in percent and degrees."""
    scale, angle = end_sensitivity(template(label).points, 1e-4)
    return {
        "scale_percent": round(100.0 * scale, 3),
        "rotation_deg": round(float(np.degrees(angle)), 3),
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Learn each set end to end and print the figures as JSON."""
    from surgsim.demonstration.synthetic import SyntheticConfig, synthetic_demonstrations
    from surgsim.learning.learn import learn

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", type=int, nargs="+", default=[0, 5, 10, 15, 20, 25, 30, 35])
    parser.add_argument("--demos", type=int, default=5)
    parser.add_argument(
        "--cuts",
        choices=("found", "truth"),
        default="found",
        help="found: learn end to end; truth: cut each primitive at its true ends, then group",
    )
    parser.add_argument(
        "--tremor", type=float, default=None, help="tremor RMS in mm (default: the generator's)"
    )
    args = parser.parse_args(argv)
    synth = (
        SyntheticConfig() if args.tremor is None else SyntheticConfig(tremor_rms=args.tremor * 1e-3)
    )
    errors: list[SimilarityError] = []
    own: list[SimilarityError] = []
    correct = []
    offsets = []
    for base in args.sets:
        sets = synthetic_demonstrations(args.demos, seed=base, config=synth)
        if args.cuts == "truth":
            skill = learn_true_cuts(sets)
        else:
            result = learn([s.demonstration for s in sets])
            skill = result.skill
            offsets.append(end_offsets(sets, result.analyses))
        ok, errs = similarity_errors(sets, skill)
        correct.append(ok)
        errors.extend(errs)
        own.extend(member_errors(sets, skill))

    def within(errs: Sequence[SimilarityError]) -> float:
        return round(float(np.mean([e.scale < 0.01 and e.full < np.deg2rad(1.0) for e in errs])), 3)

    report = {
        "sets": args.sets,
        "demonstrations_per_set": args.demos,
        "cuts": args.cuts,
        "tremor_rms_mm": synth.tremor_rms * 1e3,
        "members_compared": len(errors),
        "grouping_correct": [bool(c) for c in correct],
        "relative_to_first_member": {"within_1_percent_and_1_degree": within(errors)}
        | summary(errors),
        "member_against_group_gauge": {"within_1_percent_and_1_degree": within(own)} | summary(own),
        "found_ends_along_path_mm": _spread(offsets),
        "one_end_cut_0.1_mm_short": {label: _cut_short(label) for label in PRIMITIVE_LABELS},
    }
    json.dump(report, sys.stdout, indent=2)
    print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
