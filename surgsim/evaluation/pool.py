"""Running many episodes in parallel: a spawn process pool on one machine, or a Ray cluster.

Every episode draws its scene from ``(seed, index)`` alone and each worker loads the skill
itself, so the results are the same for any number of workers and on Ray.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from tqdm import tqdm

from surgsim.errors import SurgsimError
from surgsim.evaluation.config import EvalConfig
from surgsim.evaluation.episodes import draw_episode
from surgsim.evaluation.report import EvalReport, aggregate
from surgsim.evaluation.result import EpisodeResult
from surgsim.evaluation.runner import REFERENCE_NAME, load_policy, run_episode
from surgsim.policy import PolicyConfig

__all__ = ["evaluate"]


def _check(skill_dir: str | Path, episodes: int, workers: int, seed: int, replay: bool) -> Path:
    for name, value, low in (("episodes", episodes, 1), ("workers", workers, 1), ("seed", seed, 0)):
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise SurgsimError(f"evaluate: {name} must be an integer >= {low}, got {value!r}")
    folder = Path(skill_dir)
    load_policy(
        folder, replay=replay
    )  # fails here, with the file and field, rather than in every worker
    return folder.resolve()


def evaluate(
    skill_dir: str | Path,
    episodes: int,
    workers: int = 1,
    seed: int = 0,
    config: EvalConfig | None = None,
    policy: PolicyConfig | None = None,
    ray_address: str | None = None,
    progress: bool | None = None,
    replay: bool = False,
) -> EvalReport:
    """Roll the skill out in ``episodes`` randomised scenes and aggregate the scores.

    Args:
        skill_dir: a skill folder (``surgsim learn`` output; optional ``reference.npz``).
        episodes: number of episodes (indices 0 .. episodes - 1).
        workers: processes (spawned); 1 runs in this process. With Ray: tasks in flight.
        seed: the evaluation's seed (episode i draws from ``(seed, i)``).
        config: the scene family and backend (:class:`EvalConfig`).
        policy: the policy's parameters.
        ray_address: run on the Ray cluster at this address (``"auto"``, ``"ray://host:10001"``)
            instead of local processes; needs ``pip install surgsim[ray]``.
        progress: a tqdm bar (default: when stderr is a terminal).
        replay: roll out the skill's reference demonstration, moved rigidly with the stitch,
            instead of the skill (the control experiment; needs ``reference.npz``).

    Returns:
        The :class:`EvalReport`.
    """
    folder = _check(skill_dir, episodes, workers, seed, replay)
    cfg = EvalConfig() if config is None else config
    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(total=episodes, desc="episodes", disable=not show, unit="ep")
    clock = time.perf_counter()
    results: list[EpisodeResult] = []

    def done(result: EpisodeResult) -> None:
        results.append(result)
        bar.update()
        bar.set_postfix(success=f"{sum(r.success for r in results)}/{len(results)}")

    if ray_address is not None:
        _run_ray(ray_address, folder, episodes, workers, seed, cfg, policy, replay, done)
    elif workers == 1:
        for i in range(episodes):
            done(run_episode(folder, seed, i, cfg, policy, replay=replay))
    else:
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            futures = [
                pool.submit(run_episode, folder, seed, i, cfg, policy, None, replay)
                for i in range(episodes)
            ]
            for fut in as_completed(futures):
                done(fut.result())
    bar.close()
    settings = {
        "skill": str(skill_dir),
        "reference": (folder / REFERENCE_NAME).is_file(),
        "replay": replay,
        "config": _plain(dataclasses.asdict(cfg)),
        "settle_seconds": cfg.settle_seconds(),  # what ``settle`` None came to
        "policy": None if policy is None else _plain(dataclasses.asdict(policy)),
        "ray": ray_address,
        "cpu_count": os.cpu_count(),
    }
    # Each episode's scene, drawn again here (cheap, and the same as the workers drew), so
    # that the report can say which scenes failed.
    scenes = [draw_episode(seed, i, cfg) for i in range(episodes)]
    return aggregate(results, seed, workers, time.perf_counter() - clock, settings, scenes)


def _plain(value: object) -> object:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def _run_ray(
    address: str, folder: Path, episodes: int, workers: int, seed: int, cfg: EvalConfig,
    policy: PolicyConfig | None, replay: bool, done: Callable[[EpisodeResult], None],
) -> None:  # fmt: skip
    """The same episodes as Ray tasks, at most ``workers`` in flight; the skill folder must be
    readable at the same path on every node (a shared file system)."""
    try:
        import ray
    except ImportError:
        raise SurgsimError(
            "--ray: Ray is not installed; install the optional extra with "
            "`pip install surgsim[ray]`"
        ) from None
    ray.init(address=address, ignore_reinit_error=True)
    remote = ray.remote(run_episode)
    pending = []
    next_index = 0
    while next_index < episodes or pending:
        while next_index < episodes and len(pending) < workers:
            pending.append(remote.remote(folder, seed, next_index, cfg, policy, None, replay))
            next_index += 1
        ready, pending = ray.wait(pending, num_returns=1)
        done(ray.get(ready[0]))
