"""Retiming helpers against hand-computed cases."""

from __future__ import annotations

import numpy as np

from surgsim.policy.retime import (
    densify,
    farthest,
    interp_monotone,
    isotonic,
    limit_speed,
    path_progress,
    path_progress_fit,
    strictly_increasing,
)


def test_strictly_increasing_spreads_runs_without_drift() -> None:
    out = strictly_increasing(np.array([0.0, 1.0, 1.0, 1.0, 2.0, 3.0, 3.0]), 0.01, 0.1)
    assert np.allclose(out, [0.0, 1.0, 1 + 1 / 3, 1 + 2 / 3, 2.0, 3.0, 3.01])
    tail = strictly_increasing(np.array([0.0, 1.0] + [1.0] * 100), 0.01, 0.1)
    assert np.all(np.diff(tail) > 0) and tail[-1] < 1.1  # the tail is capped


def test_limit_speed_slows_only_the_fast_stretch() -> None:
    tau = np.array([0.0, 1.0, 1.1, 2.1])
    pos = np.array([[0, 0, 0], [0.01, 0, 0], [0.05, 0, 0], [0.06, 0, 0]], dtype=float)
    out = limit_speed(tau, pos, 0.1)  # 4 cm in 0.1 s would be 0.4 m/s: takes 0.4 s instead
    assert np.allclose(out, [0.0, 1.0, 1.4, 2.4])


def test_path_progress_ignores_tremor_and_dwells_and_does_not_jump() -> None:
    path = np.column_stack([np.linspace(0, 0.05, 501), np.zeros(501)])
    x = np.concatenate([np.linspace(0, 0.02, 40), np.full(30, 0.02), np.linspace(0.02, 0.05, 60)])
    rng = np.random.default_rng(0)
    pts = np.column_stack([x, np.zeros_like(x)]) + rng.normal(0, 1e-4, (len(x), 2))
    frac = path_progress(pts, path)
    assert np.all(np.diff(frac) >= 0)
    assert np.abs(frac - np.maximum.accumulate(np.clip(x / 0.05, 0, 1))).max() < 0.01
    # A hairpin: out along y = 0, back along y = 1 mm; the way back is not taken for the way out.
    out = np.column_stack([np.linspace(0, 0.03, 300), np.zeros(300)])
    back = np.column_stack([np.linspace(0.03, 0, 300), np.full(300, 0.001)])
    hairpin = np.concatenate([out, back])
    walk = hairpin[::10] + np.array([0.0, 0.0004])  # nearer the way back at every point
    frac = path_progress(walk, hairpin)
    assert np.abs(frac[:30] - np.arange(30) * 10 / 599).max() < 0.01


def test_interp_monotone_densify_farthest() -> None:
    assert np.allclose(interp_monotone(np.array([0.5]), np.array([0, 0.5, 0.5, 1]),
                                       np.array([0, 1, 2, 3])), [1.0])  # fmt: skip
    d = densify(np.array([[0.0, 0.0], [1.0, 0.0]]), 4)
    assert np.allclose(d[:, 0], [0, 0.25, 0.5, 0.75, 1.0])
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.003, 0.0]])
    curve = np.column_stack([np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)])
    assert abs(farthest(pts, curve) - 0.003) < 1e-12


def test_isotonic_pools_adjacent_violators() -> None:
    # Hand-computed: (3, 2) pool to 2.5; (5, 1, 3) pool to 3.
    assert np.allclose(isotonic(np.array([1.0, 3.0, 2.0, 4.0])), [1.0, 2.5, 2.5, 4.0])
    assert np.allclose(isotonic(np.array([0.0, 5.0, 1.0, 3.0, 6.0])), [0, 3, 3, 3, 6])
    y = np.random.default_rng(1).normal(size=200).cumsum()
    fit = isotonic(y)
    assert np.all(np.diff(fit) >= 0) and abs(fit.sum() - y.sum()) < 1e-9  # pools keep means


def test_path_progress_fit_puts_a_dwell_at_its_mean_place() -> None:
    # 150 Hz: 10 mm at 20 mm/s, a 2 s dwell at x = 10 mm, 10 mm more; tremor 0.3 mm RMS.
    path = np.column_stack([np.linspace(0, 0.02, 2001), np.zeros(2001)])
    x = np.concatenate([np.linspace(0, 0.01, 75), np.full(300, 0.01), np.linspace(0.01, 0.02, 75)])
    rng = np.random.default_rng(0)
    pts = np.column_stack([x, np.zeros_like(x)]) + rng.normal(0, 3e-4, (len(x), 2))
    dwell = slice(100, 350)
    fit = path_progress_fit(pts, path, window=15)
    assert np.all(np.diff(fit) >= 0)
    assert abs(0.02 * fit[dwell].mean() - 0.01) < 1e-4  # the dwell's place, within 0.1 mm
    # The running maximum of path_progress sits ahead by about two tremor amplitudes.
    ratchet = path_progress(pts, path)
    assert 0.02 * ratchet[dwell].mean() - 0.01 > 4e-4


def test_path_progress_fit_guided_steps_over_a_spur_the_tip_never_took() -> None:
    # The path runs 10 mm along x, out and back along a 2 mm spur in y, then 10 mm more in x;
    # the tip goes straight along x (dense, tremor-free).
    spur = np.column_stack([np.full(21, 0.01), np.linspace(0, 0.002, 21)])
    path = np.concatenate([
        np.column_stack([np.linspace(0, 0.01, 101), np.zeros(101)]), spur[1:], spur[::-1][1:],
        np.column_stack([np.linspace(0.01, 0.02, 101), np.zeros(101)])[1:],
    ])  # fmt: skip
    pts = np.column_stack([np.linspace(0, 0.02, 400), np.zeros(400)])
    stuck = path_progress_fit(pts, path)
    assert stuck[-1] < 0.5  # the 4 mm of spur are beyond the 2 mm reach: it never gets past
    # Samples 2 mm apart (learning keeps >= 1 mm) reach three steps ahead and pass it.
    guide = np.interp(np.arange(400), np.arange(0, 400, 40), path_progress(pts[::40], path))
    fit = path_progress_fit(pts, path, guide=guide)
    assert fit[-1] > 0.99 and np.all(np.diff(fit) >= 0)
