"""Step 2: PCA planes and the decomposition into primitives, against ground truth."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from surgsim.demonstration.synthetic import synthetic_demonstration
from surgsim.errors import SurgsimError
from surgsim.learning import LearningConfig, decompose, fit_plane, smooth_track
from surgsim.learning.segmentation import planar_error, segment_between


def test_fit_plane_recovers_a_known_plane() -> None:
    rng = np.random.default_rng(0)
    normal = np.array([1.0, 2.0, 2.0]) / 3.0
    a = np.cross(normal, [0.0, 0.0, 1.0])
    a /= np.linalg.norm(a)
    b = np.cross(normal, a)
    xy = rng.uniform(-0.02, 0.02, (200, 2))
    pts = xy[:, :1] * a + xy[:, 1:] * b + np.array([0.1, 0.0, 0.05])
    plane = fit_plane(pts)
    assert abs(abs(plane.axes[2] @ normal) - 1.0) < 1e-12
    np.testing.assert_allclose(plane.axes @ plane.axes.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(plane.axes) == pytest.approx(1.0)
    back = plane.to_plane(pts)
    lifted = back @ plane.axes[:2] + plane.origin
    np.testing.assert_allclose(lifted, pts, atol=1e-12)
    m = plane.mirrored()
    assert np.linalg.det(m.axes) == pytest.approx(1.0)
    np.testing.assert_allclose(m.to_plane(pts), back * [1.0, -1.0], atol=1e-12)


def test_fit_plane_of_a_straight_line_is_repeatable() -> None:
    line = np.outer(np.linspace(0, 0.05, 30), [1.0, 1.0, 0.0])
    p1, p2 = fit_plane(line), fit_plane(line.copy())
    np.testing.assert_array_equal(p1.axes, p2.axes)
    assert np.linalg.det(p1.axes) == pytest.approx(1.0)
    assert planar_error(line) < 1e-12


def test_planar_error_is_the_largest_distance() -> None:
    # Four corners of a square, two lifted by +d and two by -d in a checkerboard: the best
    # plane is z = 0 and every point lies d from it.
    d = 1e-3
    pts = np.array([[0, 0, d], [1, 0, -d], [1, 1, d], [0, 1, -d]], dtype=float) * [0.05, 0.05, 1]
    assert planar_error(pts) == pytest.approx(d, rel=1e-9)


def _matched(truth, segments):
    """For each true primitive, the found one overlapping it most in time (or None)."""
    out = []
    for tp in truth.primitives:
        best, overlap = None, 0.0
        for seg in segments:
            ov = min(seg.end_time, tp.end_time) - max(seg.start_time, tp.start_time)
            if ov > overlap:
                best, overlap = seg, ov
        out.append(best)
    return out


@pytest.mark.slow
def test_boundaries_found_within_5_mm() -> None:
    """The issue's figure: >= 95 % of true boundaries within 5 mm (start to start, end to
    end of the best-overlapping primitive), and no primitive shorter than the minimum."""
    cfg = LearningConfig()
    hits = total = 0
    for seed in range(12):
        s = synthetic_demonstration(seed)
        for arm, track in s.demonstration.arms.items():
            segments = decompose(smooth_track(track, cfg), cfg)
            assert all(seg.length >= cfg.min_primitive_length for seg in segments)
            for tp, seg in zip(
                s.truth[arm].primitives, _matched(s.truth[arm], segments), strict=True
            ):
                total += 2
                if seg is not None:
                    hits += np.linalg.norm(seg.points[0] - tp.start) <= 5e-3
                    hits += np.linalg.norm(seg.points[-1] - tp.end) <= 5e-3
    assert hits / total >= 0.95, f"{hits}/{total} boundaries within 5 mm"


def test_minimum_length_is_respected() -> None:
    cfg = LearningConfig(min_primitive_length=0.06)
    s = synthetic_demonstration(4)
    for track in s.demonstration.arms.values():
        segments = decompose(smooth_track(track, cfg), cfg)
        assert segments, "the loops are longer than 6 cm and must be found"
        assert all(seg.length >= 0.06 for seg in segments)


def test_segments_are_planar_and_ordered() -> None:
    cfg = LearningConfig()
    sm = smooth_track(synthetic_demonstration(5).demonstration.arms["right"], cfg)
    segments = decompose(sm, cfg)
    assert len(segments) == 3
    for a, b in itertools.pairwise(segments):
        assert a.end_time < b.start_time
    for seg in segments:
        assert planar_error(seg.points) <= cfg.plane_tolerance + 1e-12
        assert len(seg.seeds) >= 1


def test_segment_between_validates_times() -> None:
    sm = smooth_track(synthetic_demonstration(5).demonstration.arms["left"])
    seg = segment_between(sm, 2.0, 4.0)
    assert seg.start_time == 2.0 and seg.end_time == 4.0
    with pytest.raises(SurgsimError, match="start_time"):
        segment_between(sm, 4.0, 2.0)


def test_primitive_planes_from_the_samples_tilt_less_than_the_spline_core() -> None:
    """Each found primitive's plane (PCA of its recorded samples, ``sample_plane``) against
    the true plane, on five synthetic demonstrations (seeds 5-9, 30 primitives): within 0.8
    degrees, median 0.3; the plane of the spline's core tilted one needle-driving stitch by
    2.1 degrees there (the spline follows the few samples at slow precise parts closely)."""
    from surgsim.demonstration.synthetic import synthetic_demonstrations
    from surgsim.learning.segmentation import _core_plane

    cfg = LearningConfig()
    tilt, core_tilt = [], []
    for s in synthetic_demonstrations(5, seed=5):
        for arm, track in s.demonstration.arms.items():
            for seg in decompose(smooth_track(track, cfg), cfg):
                truth = s.truth[arm].primitives
                overlap = [
                    min(seg.end_time, t.end_time) - max(seg.start_time, t.start_time) for t in truth
                ]
                normal = truth[int(np.argmax(overlap))].rotation[:, 2]
                for out, plane in ((tilt, seg.plane), (core_tilt, _core_plane(seg.points))):
                    out.append(np.degrees(np.arccos(min(1.0, abs(plane.axes[2] @ normal)))))
    assert len(tilt) == 30
    assert max(tilt) < 0.8 and np.median(tilt) < 0.3, tilt
    assert max(core_tilt) > 1.5, core_tilt


def _end_errors(seeds: tuple[int, ...]) -> list[float]:
    """In-plane distances (m) of every found primitive's first and last point from the true
    ends, on the synthetic demonstrations of ``seeds``."""
    out = []
    for seed in seeds:
        s = synthetic_demonstration(seed)
        for arm, track in s.demonstration.arms.items():
            for seg in decompose(smooth_track(track)):
                truth = s.truth[arm].primitives
                overlap = [
                    min(seg.end_time, t.end_time) - max(seg.start_time, t.start_time) for t in truth
                ]
                tp = truth[int(np.argmax(overlap))]
                for xy, world in ((seg.xy[0], tp.start), (seg.xy[-1], tp.end)):
                    out.append(float(np.linalg.norm(xy - seg.plane.to_plane(world[None])[0])))
    return out


def test_a_chunk_crossing_the_plane_is_not_taken_into_the_primitive(monkeypatch) -> None:
    """Where the chunk beside a primitive passes through its plane and overshoots by less than
    the tolerance, the set grown within it takes in millimetres of chunk. On five synthetic
    demonstrations, six such ends lie over 3 mm off the truth (in the plane) without the
    crossing check (``_crossing_end``); with it they lie within 0.6 mm, and no other end is
    more than 0.05 mm worse (a moved end's primitive gets a new plane, so the other end's
    in-plane point moves a little)."""
    from surgsim.learning import segmentation

    seeds = (2, 16, 25, 32, 35)
    checked = _end_errors(seeds)
    monkeypatch.setattr(segmentation, "_CROSSING_LOBE", np.inf)
    unchecked = _end_errors(seeds)
    assert len(checked) == len(unchecked) == 2 * 6 * len(seeds)
    crossing = [i for i, e in enumerate(unchecked) if e > 3e-3]
    assert len(crossing) == 6, sorted(unchecked)[-8:]
    assert max(checked[i] for i in crossing) < 0.6e-3, [checked[i] for i in crossing]
    others = [i for i in range(len(checked)) if i not in crossing]
    assert all(checked[i] < unchecked[i] + 5e-5 for i in others)
    # Where a primitive bends gently off its plane near its end (a lobe of its own, no steep
    # chunk flank) nothing moves: these five demonstrations had ends cut 1.4-10.8 mm short
    # by a check without the flank's slope.
    gentle = (37, 44, 47, 67, 68)
    unchecked = _end_errors(gentle)
    monkeypatch.undo()
    checked = _end_errors(gentle)
    assert all(c < u + 5e-5 for c, u in zip(checked, unchecked, strict=True))


def test_ends_settle_where_the_spline_leaves_the_plane(monkeypatch) -> None:
    """Ends grown up to the 1 mm tolerance take in the chunk's first millimetre; moved in to
    where the spline is 0.6 mm from the plane (``_settled_end``), the 120 ends of ten synthetic
    demonstrations lie closer to the truth in the plane: mean 0.19 mm, 95 % within 0.45 mm
    (ends left where they were grown: mean 0.24 mm, 95 % within 0.67 mm)."""
    from surgsim.learning import segmentation

    seeds = tuple(range(10))
    settled = np.array(_end_errors(seeds))
    monkeypatch.setattr(segmentation, "_END_LEVEL", np.inf)
    grown = np.array(_end_errors(seeds))
    assert len(settled) == len(grown) == 120
    assert settled.mean() < 0.2e-3 and np.percentile(settled, 95) < 0.5e-3
    assert grown.mean() > 0.22e-3 and np.percentile(grown, 95) > 0.6e-3
