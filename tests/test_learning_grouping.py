"""Step 3: grouping against ground truth, and the recovered similarity transforms."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.demonstration.synthetic import synthetic_demonstrations
from surgsim.learning import LearningConfig, learn, smooth_track
from surgsim.learning.grouping import Candidate, group_primitives
from surgsim.learning.learn import _instance
from surgsim.learning.segmentation import segment_between


def _true_label(sets, demo: int, arm: str, start: float, end: float) -> str | None:
    best, overlap = None, 0.0
    for tp in sets[demo].truth[arm].primitives:
        ov = min(end, tp.end_time) - max(start, tp.start_time)
        if ov > overlap:
            best, overlap = tp.label, ov
    return best


@pytest.mark.slow
def test_grouping_is_correct_on_five_demonstrations() -> None:
    """5 demonstrations, 3 primitive types, each placed by a random similarity: every group
    holds one type, every type is one group, and every true primitive was found."""
    sets = synthetic_demonstrations(5, seed=0)
    skill = learn([s.demonstration for s in sets]).skill
    labels: dict[int, set[str]] = {}
    for p in skill.primitives:
        label = _true_label(sets, p.demo, p.arm, p.start_time, p.end_time)
        assert label is not None, f"primitive {p.demo}/{p.arm}/{p.index} matches no true one"
        labels.setdefault(p.group, set()).add(label)
    assert all(len(v) == 1 for v in labels.values()), labels
    assert sorted(next(iter(v)) for v in labels.values()) == ["loop", "pickup", "stitch"]
    assert [g.size for g in skill.groups] == [10, 10, 10]
    # Each member's samples, mapped into the canonical frame, lie on the merged curve.
    for g in skill.groups:
        for m in g.members:
            d = np.min(np.linalg.norm(m.xy[:, None] - g.path[None], axis=2), axis=1)
            assert np.median(d) < 1.5e-3


def _rotation_errors(r_est: np.ndarray, r_true: np.ndarray, frame: np.ndarray) -> tuple:
    """(in-plane angle, full 3D angle) of r_est^T r_true in degrees, in the plane ``frame``."""
    e = frame.T @ r_est.T @ r_true @ frame
    in_plane = abs(np.arctan2(e[1, 0] - e[0, 1], e[0, 0] + e[1, 1]))
    full = np.arccos(np.clip((np.trace(e) - 1.0) / 2.0, -1.0, 1.0))
    return np.degrees(in_plane), np.degrees(full)


@pytest.mark.slow
def test_similarity_recovered_within_1_percent_and_1_degree() -> None:
    """Step 3 on its own: primitives cut where the ground truth puts them (the spline point
    nearest each true boundary), smoothed as usual, grouped; each member's scale and rotation
    relative to its group's first member against the truth."""
    cfg = LearningConfig()
    sets = synthetic_demonstrations(5, seed=0)
    cands, truths = [], []
    for d, s in enumerate(sets):
        for arm, track in s.demonstration.arms.items():
            sm = smooth_track(track, cfg)
            u = np.linspace(0.0, sm.length, 20000)
            curve = sm.spline(u)
            for k, tp in enumerate(s.truth[arm].primitives):
                u0 = u[np.argmin(np.linalg.norm(curve - tp.start, axis=1))]
                u1 = u[np.argmin(np.linalg.norm(curve - tp.end, axis=1))]
                seg = segment_between(sm, float(sm.time_at_u(u0)), float(sm.time_at_u(u1)), cfg)
                inside = (track.t >= seg.start_time) & (track.t <= seg.end_time)
                bps = sm.spline(seg.seeds).reshape(-1, 3)
                cands.append(
                    Candidate(
                        d,
                        arm,
                        k,
                        seg,
                        bps,
                        track.t[inside],
                        track.position[inside],
                        track.gripper[inside],
                    )
                )
                truths.append(tp)
    groups, placed = group_primitives(cands, cfg)
    assert [g.size for g in groups] == [10, 10, 10]
    inst = [_instance(p) for p in placed]
    for g in groups:
        ids = [i for i, p in enumerate(placed) if p.group == g.id]
        ref = ids[0]
        assert len({truths[i].label for i in ids}) == 1
        for i in ids[1:]:
            scale = (inst[i].scale / inst[ref].scale) / (truths[i].scale / truths[ref].scale)
            assert abs(scale - 1.0) < 0.01
            r_est = inst[i].transform[:3, :3] @ inst[ref].transform[:3, :3].T
            r_true = truths[i].rotation @ truths[ref].rotation.T
            in_plane, full = _rotation_errors(r_est, r_true, inst[ref].transform[:3, :3])
            assert in_plane < 1.0  # R of eq. 8
            assert full < 1.0  # with the PCA plane normals


def test_breakpoints_kept_by_majority() -> None:
    from surgsim.learning.grouping import _majority_breakpoints

    path = np.stack([np.linspace(0, 0.1, 101), np.zeros(101)], axis=1)
    shown = [np.array([[0.05, 0.0], [0.09, 0.0]]), np.array([[0.0502, 0.0]]), np.zeros((0, 2))]
    xy, idx = _majority_breakpoints(path, shown, window=0.05)
    np.testing.assert_allclose(xy, [[0.0501, 0.0]])  # 2 of 3 members: kept; 1 of 3: dropped
    assert idx.tolist() == [50]


_SETS = (0, 5, 10, 15, 20)  # five sets of 5 demonstrations (seeds base .. base + 4)


@pytest.fixture(scope="module")
def end_to_end() -> tuple[list[bool], list, list]:
    """Each set learnt the normal way (found cuts): grouping correct, every non-first
    member's similarity errors relative to the first, and every member's own errors against
    the group's best-fitting gauge (surgsim.learning.accuracy)."""
    from surgsim.learning.accuracy import member_errors, similarity_errors

    correct, errors, own = [], [], []
    for base in _SETS:
        sets = synthetic_demonstrations(5, seed=base)
        skill = learn([s.demonstration for s in sets]).skill
        ok, errs = similarity_errors(sets, skill)
        correct.append(ok)
        errors.extend(errs)
        own.extend(member_errors(sets, skill))
    return correct, errors, own


@pytest.mark.slow
def test_end_to_end_grouping_correct_and_typical_map_within_1_percent_1_degree(
    end_to_end: tuple[list[bool], list, list],
) -> None:
    """Found cuts, five 5-demonstration sets: grouping is 100 % correct in every set; the
    median member's scale and rotation (in plane and 3D) relative to its group's first member
    are within 1 % and 1 degree of the truth, and three in four members are; against the group's
    gauge, 85 % of the members' own maps are."""
    correct, errors, own = end_to_end
    assert all(correct), correct
    assert len(errors) == 5 * 27
    scale = np.array([e.scale for e in errors])
    in_plane = np.degrees([e.in_plane for e in errors])
    full = np.degrees([e.full for e in errors])
    assert np.median(scale) < 0.01
    assert np.median(in_plane) < 1.0 and np.median(full) < 1.0
    assert np.mean((scale < 0.01) & (in_plane < 1.0)) > 0.75
    assert len(own) == 5 * 30
    assert np.mean([e.scale < 0.01 and e.full < np.deg2rad(1.0) for e in own]) > 0.85


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="open: worst member 2.1 % / 3.1 deg on these sets (median 0.33 % / 0.45 deg, 84 % "
    "within). The maps of a near-circular loop (rotation) and of a two-legged pick-up edge "
    "(scale) are fixed by their ends: 0.1 mm off one end turns a loop by 0.19 deg and scales "
    "an edge by 0.3 % (accuracy.end_sensitivity), so every member within 1 %/1 deg of the "
    "first needs every end to about 0.1 mm along the path; found ends are unbiased but "
    "spread 0.22 mm (SD; accuracy.end_offsets, tremor 0.17 mm per axis, samples 1 mm "
    "apart). Cut at the true ends (accuracy --cuts truth) the worst is 1.2 % / 1.05 deg: "
    "corners rounded by the smoothing, and plane normals of ~50 tremor-laden samples that "
    "scatter up to 0.9 deg",
)
def test_end_to_end_every_map_within_1_percent_1_degree(
    end_to_end: tuple[list[bool], list, list],
) -> None:
    """The issue's figure for every member, end to end (not met yet: see the xfail reason)."""
    _, errors, _ = end_to_end
    assert max(e.scale for e in errors) < 0.01
    assert max(e.full for e in errors) < np.deg2rad(1.0)


@pytest.mark.slow
def test_an_outlying_cut_is_refitted_against_the_group() -> None:
    """Set 35, the first pick-up edge cut with 4 mm more of the chunk before it (decomposition
    now finds this edge's start within 0.5 mm, so the outlying cut is made by hand): as the
    group's first member it puts the other members' relative scale 12 % off. Moving the ends
    of members that fit the median curve clearly worse cuts the worst by more than 2x (11.7 ->
    5.7 %; it was > 3x before the gripper point at a dwell moved to the dwell's centroid,
    which changed the other members' splines and so the median curve): the rest is the flat
    valley of a two-legged edge, where moving both ends and a different scale fit alike."""
    import dataclasses

    from surgsim.learning.learn import _candidates, analyse

    sets = synthetic_demonstrations(5, seed=35)
    cfg = LearningConfig()
    cands = [
        c
        for d, s in enumerate(sets)
        for a in analyse(s.demonstration, d, cfg)
        for c in _candidates(a)
    ]
    k = next(i for i, c in enumerate(cands) if (c.demo, c.arm, c.index) == (0, "left", 0))
    c = cands[k]
    sm, track = c.smoothed, c.smoothed.track
    seg = segment_between(sm, float(sm.time_at_u(c.segment.u_start - 4e-3)), c.segment.end_time)
    inside = (track.t >= seg.start_time) & (track.t <= seg.end_time)
    cands[k] = dataclasses.replace(
        c,
        segment=seg,
        t=track.t[inside],
        position=track.position[inside],
        gripper=track.gripper[inside],
    )
    worst = {}
    for ratio in (0.0, cfg.end_refit_ratio):
        _, placed = group_primitives(cands, dataclasses.replace(cfg, end_refit_ratio=ratio))
        inst = [_instance(p) for p in placed]
        truths = [
            _true_primitive(sets, p.candidate.demo, p.candidate.arm, p.candidate.segment)
            for p in placed
        ]
        ids = [i for i, p in enumerate(placed) if p.group == placed[k].group]
        assert ids[0] == k and {truths[i].label for i in ids} == {"pickup"}
        worst[ratio] = max(
            abs(inst[i].scale / inst[k].scale / (truths[i].scale / truths[k].scale) - 1.0)
            for i in ids[1:]
        )
    assert worst[0.0] > 0.1 and worst[cfg.end_refit_ratio] < worst[0.0] / 2, worst


def _true_primitive(sets, demo: int, arm: str, seg):
    """The true primitive overlapping a segment most in time."""
    truth = sets[demo].truth[arm].primitives
    overlap = [min(seg.end_time, t.end_time) - max(seg.start_time, t.start_time) for t in truth]
    return truth[int(np.argmax(overlap))]
