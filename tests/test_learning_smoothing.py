"""Step 1: significant points and the spline that keeps them while removing tremor."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from surgsim.demonstration import ArmTrack
from surgsim.demonstration.synthetic import SyntheticConfig, synthetic_demonstration
from surgsim.errors import SurgsimError
from surgsim.learning import LearningConfig, significant_points, smooth_track


def _line_track(
    speeds: np.ndarray, rate: float = 150.0, gripper: np.ndarray | None = None
) -> ArmTrack:
    """Straight motion along x at the given per-sample speeds (m/s)."""
    x = np.r_[0.0, np.cumsum(speeds[:-1] / rate)]
    n = len(x)
    pos = np.stack([x, 0.01 * np.sin(x / 0.02), np.zeros(n)], axis=1)
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    return ArmTrack(np.arange(n) / rate, pos, quat, np.zeros(n) if gripper is None else gripper)


def test_a_pause_is_one_significant_point() -> None:
    speeds = np.full(300, 0.03)
    speeds[140:200] = 0.0  # 0.4 s standing still at sample 140
    track = _line_track(speeds)
    sig = significant_points(track)
    assert list(sig.kind) == ["dwell"]
    assert sig.time[0] == pytest.approx(170 / 150.0, abs=0.25)
    np.testing.assert_allclose(sig.position[0], track.position[170], atol=1.5e-3)


def test_short_pauses_and_fast_motion_are_not_significant() -> None:
    speeds = np.full(300, 0.03)
    speeds[140:160] = 0.0  # 0.13 s: below the paper's 0.2 s
    assert len(significant_points(_line_track(speeds))) == 0


def test_gripper_changes_are_significant() -> None:
    grip = np.zeros(300)
    grip[100:] = 1.0
    sig = significant_points(_line_track(np.full(300, 0.03), gripper=grip))
    assert list(sig.kind) == ["gripper"]
    assert sig.time[0] == pytest.approx(100 / 150.0)


def test_noise_free_path_is_reproduced() -> None:
    # Analytic limit: without tremor the spline follows a smooth path to micrometres.
    track = _line_track(np.full(400, 0.03))
    sm = smooth_track(track)
    err = np.linalg.norm(sm.spline(sm.u) - track.position, axis=1)
    # 30 um: the natural end condition (zero curvature) bends the last millimetres slightly.
    assert err.max() < 3e-5
    assert np.median(err) < 2e-6


def _distance_to_clean(seed: int) -> tuple:
    s = synthetic_demonstration(seed)
    dense = synthetic_demonstration(seed, SyntheticConfig(tremor_rms=0.0, min_distance=0.0))
    return s, {arm: cKDTree(dense.truth[arm].clean) for arm in s.truth}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spline_keeps_significant_points_and_removes_tremor(seed: int) -> None:
    s, trees = _distance_to_clean(seed)
    for arm, track in s.demonstration.arms.items():
        sm = smooth_track(track)
        sig = sm.significant
        assert len(sig) >= 6
        # Within 0.2 mm of every significant point (the paper's edges kept).
        gap = np.linalg.norm(sm.spline(sig.u) - sig.position, axis=1)
        assert gap.max() < 0.2e-3
        # Elsewhere (more than a raster step from any significant point) the tremor is gone:
        # distance to the tremor-free path at most half that of the recorded samples.
        far = np.min(np.abs(sm.u[:, None] - sig.u[None, :]), axis=1) > 3e-3
        d_fit, _ = trees[arm].query(sm.spline(sm.u[far]))
        d_raw, _ = trees[arm].query(track.position[far])
        assert np.sqrt(np.mean(d_fit**2)) < 0.5 * np.sqrt(np.mean(d_raw**2))
        assert d_fit.max() < 0.8e-3


@pytest.mark.parametrize(("seed", "arm"), [(49, "right"), (36, "left"), (40, "right")])
def test_no_spike_where_a_dwell_and_a_gripper_change_are_pinned_together(
    seed: int, arm: str
) -> None:
    """At these pick-up edges the gripper closes during the dwell. Pinned at the one sample
    where it crossed 0.5, the gripper point lay 0.1-0.6 mm from the dwell's centroid, the two
    set the spline's direction from tremor, and it swung 1.3-2.6 mm off the path beside the
    edge. Marked at the dwell's centroid, the spline stays within 0.8 mm of the tremor-free
    path everywhere (the bound of the test above), and within 0.2 mm of every significant
    point."""
    s, trees = _distance_to_clean(seed)
    sm = smooth_track(s.demonstration.arms[arm])
    d, _ = trees[arm].query(sm.spline(np.linspace(0.0, sm.length, int(sm.length / 2e-4))))
    assert d.max() < 0.8e-3
    sig = sm.significant
    assert np.linalg.norm(sm.spline(sig.u) - sig.position, axis=1).max() < 0.2e-3


def test_pickup_edge_is_kept() -> None:
    cfg = LearningConfig()
    s = synthetic_demonstration(0)
    track = s.demonstration.arms["left"]
    pickup = next(p for p in s.truth["left"].primitives if p.label == "pickup")
    closing = (track.t > pickup.start_time) & (track.t < pickup.end_time) & (track.gripper > 0.5)
    edge = track.position[np.argmax(closing)]
    sm = smooth_track(track, cfg)
    curve = sm.spline(np.linspace(0, sm.length, 20000))
    assert np.min(np.linalg.norm(curve - edge, axis=1)) < 0.5e-3


def test_smoothing_refuses_too_little_data() -> None:
    with pytest.raises(SurgsimError, match="samples"):
        smooth_track(_line_track(np.full(5, 0.03)))
    with pytest.raises(SurgsimError, match="long"):
        smooth_track(_line_track(np.full(20, 1e-5)))


def test_config_validation() -> None:
    with pytest.raises(SurgsimError, match="dwell_radius"):
        LearningConfig(dwell_radius=-1.0)
    with pytest.raises(SurgsimError, match="match_points"):
        LearningConfig(match_points=3)
    with pytest.raises(SurgsimError, match="end_refit_ratio"):
        LearningConfig(end_refit_ratio=1.5)
    with pytest.raises(SurgsimError, match="unknown"):
        LearningConfig.from_dict({"dwell_radus": 1e-3})
    assert LearningConfig.from_dict(LearningConfig().to_dict()) == LearningConfig()
    assert LearningConfig().dwell_radius == 1.5e-3 and LearningConfig().dwell_time == 0.2
