"""Evaluation at scale: a skill rolled out over randomised scenes, scored, aggregated.

* :func:`evaluate` -- ``episodes`` seeded episodes over a spawn process pool (or Ray).
* :func:`run_episode` / :func:`draw_episode` -- one episode and its scene.
* :class:`EvalConfig` -- the scene family (tissue pose, start offsets, obstacles) and backend.
* :class:`EpisodeResult`, :class:`EvalReport` -- the figures.
"""

from __future__ import annotations

from surgsim.evaluation.config import BACKENDS, EvalConfig
from surgsim.evaluation.episodes import NOMINAL_STITCH, EpisodeSpec, draw_episode
from surgsim.evaluation.pool import evaluate
from surgsim.evaluation.report import EvalReport, aggregate, wilson_interval
from surgsim.evaluation.result import FAILURE_CAUSES, EpisodeResult, failure_cause
from surgsim.evaluation.runner import (
    FIXTURES_NAME,
    POLICY_NAME,
    REFERENCE_NAME,
    load_policy,
    own_scene,
    run_episode,
)

__all__ = [
    "BACKENDS",
    "FAILURE_CAUSES",
    "FIXTURES_NAME",
    "NOMINAL_STITCH",
    "POLICY_NAME",
    "REFERENCE_NAME",
    "EpisodeResult",
    "EpisodeSpec",
    "EvalConfig",
    "EvalReport",
    "aggregate",
    "draw_episode",
    "evaluate",
    "failure_cause",
    "load_policy",
    "own_scene",
    "run_episode",
    "wilson_interval",
]
