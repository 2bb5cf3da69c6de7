"""Linking of two strands and a thread's closest approach to itself, on analytic cases."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.scoring.curves import random_rotation
from surgsim.scoring.linking import closest_approach, gauss_linking


def _circle(centre: tuple, normal_axis: int, n: int = 400, radius: float = 1.0) -> np.ndarray:
    phi = np.linspace(0.0, 2 * np.pi, n + 1)  # closed: last vertex repeats the first
    ring = np.zeros((n + 1, 3))
    a, b = [k for k in range(3) if k != normal_axis]
    ring[:, a], ring[:, b] = radius * np.cos(phi), radius * np.sin(phi)
    return ring + np.asarray(centre, dtype=float)


def test_hopf_link_links_once_and_rings_apart_do_not() -> None:
    rot = random_rotation(np.random.default_rng(0))
    a = _circle((0, 0, 0), 2) @ rot.T
    b = _circle((1, 0, 0), 1) @ rot.T  # through a's disc: the Hopf link
    assert abs(gauss_linking(a, b)) == pytest.approx(1.0, abs=0.01)
    # Reversing one ring's direction flips the sign.
    assert gauss_linking(a, b[::-1]) == pytest.approx(-gauss_linking(a, b), abs=1e-9)
    far = _circle((3, 0, 0), 1) @ rot.T
    assert abs(gauss_linking(a, far)) < 0.01


def test_a_helix_about_a_long_line_links_once_per_turn() -> None:
    """An open strand wound n times about a long straight one: about n (Ampere's law for a
    closed loop about an infinite line gives exactly 1 per turn)."""
    z = np.linspace(-200.0, 200.0, 4001)
    line = np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1)
    for turns in (1, 3):
        phi = np.linspace(0.0, 2 * np.pi * turns, 200 * turns + 1)
        helix = np.stack([np.cos(phi), np.sin(phi), 0.05 * phi], axis=1)
        assert gauss_linking(helix, line) == pytest.approx(turns, abs=0.02)
    # Strands side by side, not wound: nothing.
    beside = np.stack([np.full(50, 2.0), np.zeros(50), np.linspace(-5, 5, 50)], axis=1)
    assert abs(gauss_linking(beside, line)) < 1e-6


def test_closest_approach_matches_a_dense_search() -> None:
    rng = np.random.default_rng(1)
    pts = np.cumsum(rng.normal(size=(12, 3)), axis=0)
    got = closest_approach(pts, skip=1)
    s = np.linspace(0.0, 1.0, 401)
    best = np.inf
    for i in range(len(pts) - 1):
        a = pts[i] + s[:, None] * (pts[i + 1] - pts[i])
        for j in range(i + 2, len(pts) - 1):
            b = pts[j] + s[:, None] * (pts[j + 1] - pts[j])
            best = min(best, float(np.min(np.linalg.norm(a[:, None] - b[None], axis=2))))
    assert got.distance == pytest.approx(best, abs=2e-3)
    assert got.distance <= best + 1e-12
    assert got.j - got.i > 1


def test_closest_approach_of_a_crossing_and_of_parallel_segments() -> None:
    # Two straight runs joined far away, one passing 0.3 above the other's middle.
    path = np.array(
        [[-1.0, 0, 0], [1.0, 0, 0], [5.0, 0, 0], [5.0, 5.0, 0], [0.0, 5.0, 0.3], [0.0, -1.0, 0.3]]
    )
    got = closest_approach(path)
    assert got.distance == pytest.approx(0.3) and (got.i, got.j) == (0, 4)
    hairpin = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 0.5, 0], [1, 0.5, 0], [0, 0.5, 0]])
    assert closest_approach(hairpin).distance == pytest.approx(0.5)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: gauss_linking(np.zeros((1, 3)), np.zeros((3, 3))), "gauss_linking: a"),
        (lambda: gauss_linking(np.zeros((3, 3)), np.full((3, 3), np.nan)), "gauss_linking: b"),
        (lambda: gauss_linking([[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [1, 0, 0]]), "touch"),
        (lambda: closest_approach(np.zeros((4, 3)), skip=2), "N >= 5"),
        (lambda: closest_approach(np.zeros((9, 3)), skip=-1), "skip"),
    ],
)
def test_bad_input_is_rejected(call: object, message: str) -> None:
    with pytest.raises(SurgsimError, match=message):
        call()
