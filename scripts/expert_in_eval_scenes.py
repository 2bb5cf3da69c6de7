"""The scripted expert, replanned in each scene of a ``surgsim eval`` run: the ceiling a skill
learned from it can reach in that scene family.

    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --episodes 20 --workers 2
    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --episodes 20 --rot-range 0 0 0.3

Episode ``i`` is the scene ``surgsim eval --seed S`` draws for it (``draw_episode``: stitch pose,
the right gripper's start offset; the ball is drawn too, but the light scene has no obstacle
bodies and the expert does not plan around it). The expert ties the square knot there open
loop and is scored as ``python -m surgsim.tasks.mocap`` scores its ties (``tie_light_knot``
with the episode's scene, ``light_config``, and plan seed ``i``: the jaws open, the thread rests
1 s, the knot is read and pulled at 1 N). ``--rot-range`` replaces the eval's tilt and turn
ranges (rad). The other draws stay the same, so ``0 0 0.3`` gives the same scenes with the
tissue level.

One JSON line per episode, then the totals. On 2026-12-18 (MuJoCo 4.1.0), the first 20 of
``--seed 0`` tied 10 as drawn and 19 with ``--rot-range 0 0 0.3``.
"""

from __future__ import annotations

import argparse
import functools
import json
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext


def tie_in_episode(index: int, seed: int, rot_range: tuple[float, float, float] | None) -> dict:
    """Episode ``index`` of the eval seeded ``seed``, tied by the expert and scored."""
    from surgsim.evaluation import EvalConfig, draw_episode
    from surgsim.evaluation.backends import light_config
    from surgsim.tasks.mocap import tie_light_knot

    config = EvalConfig() if rot_range is None else EvalConfig(rot_range=rot_range)
    spec = draw_episode(seed, index, config)
    result = tie_light_knot(index, config=light_config(spec), progress=False)
    return {"index": index, "obstacle": spec.obstacle is not None, **result.summary()}


def main(argv: list[str] | None = None) -> int:
    from surgsim.provenance import software_versions

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=0, help="the eval's seed (0)")
    parser.add_argument("--first", type=int, default=0, help="first episode (0)")
    parser.add_argument("--episodes", type=int, default=20, help="how many episodes (20)")
    parser.add_argument(
        "--rot-range", type=float, nargs=3, default=None, help="tilt and turn ranges (rad)"
    )
    parser.add_argument("--workers", type=int, default=1, help="episodes run in parallel")
    args = parser.parse_args(argv)
    for name, least in (("seed", 0), ("first", 0), ("episodes", 1), ("workers", 1)):
        if getattr(args, name) < least:
            parser.error(f"--{name}: expected >= {least}, got {getattr(args, name)}")
    rot = None if args.rot_range is None else tuple(args.rot_range)
    tie = functools.partial(tie_in_episode, seed=args.seed, rot_range=rot)
    indices = range(args.first, args.first + args.episodes)
    results = []
    # Each episode is its own scene and seed: the same lines for any number of workers.
    with ProcessPoolExecutor(args.workers) if args.workers > 1 else nullcontext() as pool:
        for r in map(tie, indices) if pool is None else pool.map(tie, indices):
            results.append(r)
            print(json.dumps(r), flush=True)
    total = {
        "episodes": len(results),
        "tied_and_held": sum(r["success"] for r in results),
        "knots": dict(Counter(r["knot_name"] for r in results)),
        "rot_range": rot,
        "versions": software_versions(),
    }
    print(json.dumps(total))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
