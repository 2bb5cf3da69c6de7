"""Aggregating episode results: success rate, knots seen, slip, tightness, forces, failures."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from surgsim.evaluation.episodes import EpisodeSpec
from surgsim.evaluation.result import FAILURE_CAUSES, EpisodeResult

__all__ = ["FALL_BAND", "EvalReport", "aggregate", "fall_side", "wilson_interval"]


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95 % by default); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def _stats(values: Sequence[float]) -> dict[str, float | None]:
    v = np.asarray([x for x in values if math.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"mean": None, "median": None, "max": None, "n": 0}
    return {
        "mean": float(v.mean()), "median": float(np.median(v)), "max": float(v.max()),
        "n": int(v.size),
    }  # fmt: skip


@dataclass(frozen=True, eq=False)
class EvalReport:
    """An evaluation's figures.

    Attributes:
        episodes: the results, in episode order.
        seed: the evaluation's seed.
        workers: processes (or Ray tasks in flight) used.
        wall_seconds: wall-clock time of the whole evaluation.
        settings: the configuration as plain values (skill, backend, target, ...).
        scenes: each episode's scene, in episode order (empty when not known): the per-episode
            results then carry it, and the summary breaks the success rate down by tilt and
            by the way the tissue falls.
    """

    episodes: tuple[EpisodeResult, ...]
    seed: int
    workers: int
    wall_seconds: float
    settings: dict[str, object]
    scenes: tuple[EpisodeSpec, ...] = ()

    @property
    def n(self) -> int:
        """Number of episodes."""
        return len(self.episodes)

    @property
    def successes(self) -> int:
        """Episodes whose knot was the target and held."""
        return sum(e.success for e in self.episodes)

    @property
    def success_rate(self) -> float:
        """``successes / n`` (NaN for no episodes)."""
        return self.successes / self.n if self.n else float("nan")

    def as_dict(self) -> dict[str, object]:
        """JSON-serialisable summary and per-episode results."""
        eps = self.episodes
        lo, hi = wilson_interval(self.successes, self.n)
        failures = Counter(e.failure for e in eps if e.failure is not None)
        with_obstacle = [e for e in eps if e.obstacle]
        without = [e for e in eps if not e.obstacle]
        succ = [e for e in eps if e.success]
        scenes = {spec.index: spec for spec in self.scenes}
        results = [e.as_dict() for e in eps]
        for r in results:
            if r["index"] in scenes:
                r["scene"] = scenes[r["index"]].as_dict()
        return {
            "settings": self.settings,
            "seed": self.seed,
            "episodes": self.n,
            "workers": self.workers,
            "successes": self.successes,
            "success_rate": None if not self.n else self.success_rate,
            "success_rate_ci95": [lo, hi],
            "success_rate_with_obstacle": _rate(with_obstacle),
            "success_rate_without_obstacle": _rate(without),
            # Half the scenes have a ball, but it lies near few plans: those with a primitive
            # whose flow was solved around it are the test of the flow's detour.
            "obstacle_in_flow": sum(1 for e in with_obstacle if e.obstacle_shaped),
            "success_rate_obstacle_in_flow": _rate([e for e in with_obstacle if e.obstacle_shaped]),
            "knot_types": dict(Counter(e.knot_name or "none" for e in eps).most_common()),
            "slip_mm": _mm(_stats([e.slip for e in eps])),
            "loop_length_mm": _mm(_stats([e.loop_length for e in eps])),
            "slack_mm": _mm(_stats([e.slack for e in eps])),
            "time_to_tie_s": _stats([e.time_to_tie for e in succ]),
            "peak_tissue_force_n": _stats([e.peak_tissue_force for e in eps]),
            "peak_trocar_force_n": _stats([e.peak_trocar_force for e in eps]),
            "peak_port_offset_mm": _mm(_stats([e.peak_port_offset for e in eps])),
            "failures": {c: failures[c] for c in FAILURE_CAUSES if failures[c]},
            "success_by_tilt": _by_tilt(eps, scenes),
            "success_by_fall": _by_fall(eps, scenes),
            "success_by_hand": _by_hand(eps),
            "winds_aimed": sum(e.winds_aimed for e in eps),
            # Throws that had not caught once drawn, run back and made again, and how the
            # episodes with one ended.
            "throws_retried": sum(e.throws_retried for e in eps),
            "episodes_retried": sum(1 for e in eps if e.throws_retried),
            "success_rate_retried": _rate([e for e in eps if e.throws_retried]),
            "wall_seconds": self.wall_seconds,
            "episodes_per_second": self.n / self.wall_seconds if self.wall_seconds > 0 else None,
            "results": results,
        }


#: Width of the tilt bins of the success rate's breakdown (degrees).
TILT_BIN_DEG = 2.0


def _by_tilt(
    eps: Sequence[EpisodeResult], scenes: dict[int, EpisodeSpec]
) -> list[dict[str, object]]:
    """Successes and episodes per :data:`TILT_BIN_DEG` band of the tissue's tilt, lowest
    first, bands without episodes left out; empty when the scenes are not known. A tilt
    turns gravity into the tissue plane, which the light scene's tie is sensitive to."""
    counts: dict[int, list[int]] = {}
    for e in eps:
        if e.index in scenes:
            band = int(scenes[e.index].tilt_deg // TILT_BIN_DEG)
            counts.setdefault(band, [0, 0])
            counts[band][0] += int(e.success)
            counts[band][1] += 1
    return [
        {"tilt_deg": [b * TILT_BIN_DEG, (b + 1) * TILT_BIN_DEG], "successes": k, "episodes": n}
        for b, (k, n) in sorted(counts.items())
    ]


#: The fall line's part (the sine of the tilt towards the stitch frame's x or y) beyond which
#: the success rate's breakdown by fall counts a scene as falling that way: with the issue's
#: tilts (up to 0.1 rad about each axis) about three scenes in ten fall by more than this to
#: each side of each axis (29 to -y and 30 to +y of `surgsim eval --seed 0`'s first 100).
FALL_BAND = 0.04

#: The three classes of each fall part, in the breakdown's order.
FALL_SIDES = ("-", "0", "+")


def fall_side(part: float) -> str:
    """``"-"``, ``"0"`` or ``"+"``: a fall line's part (see :attr:`EpisodeSpec.slope`)
    beyond -:data:`FALL_BAND`, within it, or beyond +:data:`FALL_BAND`."""
    return "-" if part < -FALL_BAND else "+" if part > FALL_BAND else "0"


def _by_fall(
    eps: Sequence[EpisodeResult], scenes: dict[int, EpisodeSpec]
) -> list[dict[str, object]]:
    """Successes, episodes and the knots read per class of the tissue's fall line (which way
    is downhill in the stitch frame's x and y, :func:`fall_side`), classes without episodes
    left out; empty when the scenes are not known. The light scene's tie fails where the
    tissue falls towards -x and -y (docs/knot_notes.md), which a breakdown by tilt hides."""
    groups: dict[tuple[str, str], list[EpisodeResult]] = {}
    for e in eps:
        if e.index in scenes:
            sx, sy = scenes[e.index].slope
            groups.setdefault((fall_side(sx), fall_side(sy)), []).append(e)
    return [
        {
            "fall_x": x, "fall_y": y,
            "successes": sum(e.success for e in group), "episodes": len(group),
            "knots": dict(Counter(e.knot_name or "none" for e in group).most_common()),
        }
        for (x, y), group in sorted(
            groups.items(), key=lambda item: tuple(FALL_SIDES.index(s) for s in item[0])
        )
    ]  # fmt: skip


def _by_hand(eps: Sequence[EpisodeResult]) -> dict[str, dict[str, int]]:
    """Successes and episodes per hand rolled out (``EpisodeResult.hand``); empty for a skill
    of one hand."""
    out: dict[str, dict[str, int]] = {}
    for e in eps:
        if e.hand:
            entry = out.setdefault(e.hand, {"successes": 0, "episodes": 0})
            entry["successes"] += int(e.success)
            entry["episodes"] += 1
    return out


def _rate(eps: Sequence[EpisodeResult]) -> float | None:
    return sum(e.success for e in eps) / len(eps) if eps else None


def _mm(stats: dict[str, float | None]) -> dict[str, float | None]:
    return {k: (v * 1e3 if isinstance(v, float) and k != "n" else v) for k, v in stats.items()}


def aggregate(
    results: Sequence[EpisodeResult], seed: int, workers: int, wall_seconds: float,
    settings: dict[str, object], scenes: Sequence[EpisodeSpec] = (),
) -> EvalReport:  # fmt: skip
    """The report of ``results`` (sorted by episode index), with the episodes' ``scenes``
    when given."""
    ordered = tuple(sorted(results, key=lambda e: e.index))
    return EvalReport(
        ordered, int(seed), int(workers), float(wall_seconds), dict(settings),
        tuple(sorted(scenes, key=lambda s: s.index)),
    )  # fmt: skip
