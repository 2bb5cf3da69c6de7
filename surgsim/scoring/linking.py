"""How two strands of thread wind about each other, and how close the thread comes to itself.

Diagnostics for a throw in progress, where the knot type alone says only whether it took:

- :func:`gauss_linking`: the Gauss linking integral of two polylines. For two closed curves
  it is their linking number (an integer); for two open strands, such as the tail and the
  long end of a suture from the knot to the jaws holding each, it is a real number that
  changes by about 1 per full turn of one strand about the other, and continuously as the
  strands move, unless they pass through each other.
- :func:`closest_approach`: the smallest distance between two segments of one polyline that
  are not neighbours. A thread of radius r passing through itself shows it below 2 r.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from surgsim.errors import SurgsimError

__all__ = ["Approach", "closest_approach", "gauss_linking"]


def _polyline(points: object, name: str, minimum: int = 2) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < minimum or not np.all(np.isfinite(p)):
        raise SurgsimError(
            f"{name}: expected a finite (N, 3) array with N >= {minimum}, "
            f"got shape {np.shape(points)}"
        )
    return p


def gauss_linking(a: np.ndarray, b: np.ndarray) -> float:
    """Gauss linking integral of polylines ``a`` (n, 3) and ``b`` (m, 3), any length unit.

    Summed over segment pairs at their midpoints, (1 / 4 pi) sum (ra - rb) . (da x db) /
    |ra - rb|^3, which converges to the integral when the segments are short against the
    strands' distance. Close a polyline by repeating its first vertex at the end. Its sign
    follows the right-hand rule of the two directions.

    Raises:
        SurgsimError: for input that is not two finite (N, 3) arrays of 2 or more vertices,
            or strands that touch (a zero distance between midpoints).
    """
    pa, pb = _polyline(a, "gauss_linking: a"), _polyline(b, "gauss_linking: b")
    ma, mb = 0.5 * (pa[1:] + pa[:-1]), 0.5 * (pb[1:] + pb[:-1])
    da, db = np.diff(pa, axis=0), np.diff(pb, axis=0)
    r = ma[:, None, :] - mb[None, :, :]
    dist = np.linalg.norm(r, axis=2)
    if np.any(dist == 0):
        raise SurgsimError("gauss_linking: the strands touch (a midpoint of each coincides)")
    cross = np.cross(da[:, None, :], db[None, :, :])
    return float(np.sum(np.einsum("ijk,ijk->ij", r, cross) / dist**3) / (4 * np.pi))


class Approach(NamedTuple):
    """The closest approach of two non-neighbouring segments ``i`` < ``j`` of a polyline:
    their ``distance`` (the polyline's unit)."""

    distance: float
    i: int
    j: int


def _segment_distances(
    p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray
) -> np.ndarray:
    """Exact distances between segments p0-p1 and q0-q1, broadcast over leading axes."""
    u, v, w = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("...k,...k->...", u, u)
    b = np.einsum("...k,...k->...", u, v)
    c = np.einsum("...k,...k->...", v, v)
    d = np.einsum("...k,...k->...", u, w)
    e = np.einsum("...k,...k->...", v, w)
    den = a * c - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 1e-300, (b * e - c * d) / den, 0.0)
    s = np.clip(s, 0.0, 1.0)
    # The nearest point on q for that s, clamped; then s again for the clamped t.
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(c > 1e-300, (b * s + e) / c, 0.0)
    t = np.clip(t, 0.0, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(a > 1e-300, np.clip((b * t - d) / a, 0.0, 1.0), 0.0)
    gap = w + s[..., None] * u - t[..., None] * v
    return np.linalg.norm(gap, axis=-1)


def closest_approach(points: np.ndarray, skip: int = 2) -> Approach:
    """The closest approach between segments of the polyline ``points`` (n, 3) that are at
    least ``skip`` + 1 apart along it (segments i and j with j - i > ``skip``; 2 by default,
    so that the bends of a thread, whose near neighbours always touch, do not count).

    Raises:
        SurgsimError: for points that are not a finite (N, 3) array with enough vertices for
            one such pair, or a negative ``skip``.
    """
    if not isinstance(skip, int) or skip < 0:
        raise SurgsimError(f"closest_approach: skip must be an integer >= 0, got {skip!r}")
    p = _polyline(points, "closest_approach: points", minimum=skip + 3)
    i, j = np.triu_indices(len(p) - 1, skip + 1)
    dist = _segment_distances(p[i], p[i + 1], p[j], p[j + 1])
    k = int(np.argmin(dist))
    return Approach(float(dist[k]), int(i[k]), int(j[k]))
