"""The scripted expert, replanned in each scene of a ``surgsim eval`` run: the ceiling a skill
learned from it can reach in that scene family.

    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --episodes 20 --workers 2
    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --episodes 20 --rot-range 0 0 0.3
    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --only 0 1 9 --gravity-with-tissue

Episode ``i`` is the scene ``surgsim eval --seed S`` draws for it (``draw_episode``: stitch pose,
the right gripper's start offset; the ball is drawn too, but the light scene has no obstacle
bodies and the expert does not plan around it). The expert ties the square knot there open
loop and is scored as ``python -m surgsim.tasks.mocap`` scores its ties (``tie_light_knot``
with the episode's scene, ``light_config``, and plan seed ``i``: the jaws open, the thread rests
1 s, the knot is read and pulled at 1 N). ``--rot-range`` replaces the eval's tilt and turn
ranges (rad). The other draws stay the same, so ``0 0 0.3`` gives the same scenes with the
tissue level. ``--gravity-with-tissue`` keeps the tilt and turns gravity with the tissue: the
level scene, turned (the scene's start state turns with its tissue), so it tells what the tilt
does through gravity from anything else it changes.

One JSON line per episode, then the totals. On 2026-12-18 (MuJoCo 4.1.0, the needle's start
turned with the tissue), the first 20 of ``--seed 0`` tied 9 as drawn and 17 with ``--rot-range
0 0 0.3``; of the 9 that tied level but not as drawn (0, 1, 9, 10, 11, 15, 16, 17, 19), 7 tied
with ``--gravity-with-tissue``.
"""

from __future__ import annotations

import argparse
import functools
import json
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext


def tie_in_episode(
    index: int,
    seed: int,
    rot_range: tuple[float, float, float] | None,
    gravity_with_tissue: bool = False,
) -> dict:
    """Episode ``index`` of the eval seeded ``seed``, tied by the expert and scored; with
    ``gravity_with_tissue``, gravity is turned with the tissue (the level scene, turned)."""
    import dataclasses

    import numpy as np

    from surgsim.evaluation import EvalConfig, draw_episode
    from surgsim.evaluation.backends import light_config
    from surgsim.policy.fixtures import quat_wxyz_to_matrix
    from surgsim.tasks.mocap import tie_light_knot

    config = EvalConfig() if rot_range is None else EvalConfig(rot_range=rot_range)
    spec = draw_episode(seed, index, config)
    scene = light_config(spec)
    if gravity_with_tissue:
        g = quat_wxyz_to_matrix(spec.tissue_quat) @ np.asarray(scene.gravity)
        scene = dataclasses.replace(scene, gravity=tuple(float(v) for v in g))
    result = tie_light_knot(index, config=scene, progress=False)
    return {"index": index, "obstacle": spec.obstacle is not None, **result.summary()}


def main(argv: list[str] | None = None) -> int:
    from surgsim.provenance import software_versions

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=0, help="the eval's seed (0)")
    # --only names the episodes itself: given with --first or --episodes, one would be ignored.
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--only", type=int, nargs="+", default=None, help="these episodes")
    parser.add_argument("--first", type=int, default=None, help="first episode (0)")
    which.add_argument("--episodes", type=int, default=None, help="how many episodes (20)")
    parser.add_argument(
        "--rot-range", type=float, nargs=3, default=None, help="tilt and turn ranges (rad)"
    )
    parser.add_argument(
        "--gravity-with-tissue",
        action="store_true",
        help="turn gravity with the tissue: the level scene, turned (an experiment)",
    )
    parser.add_argument("--workers", type=int, default=1, help="episodes run in parallel")
    args = parser.parse_args(argv)
    if args.only is not None and args.first is not None:
        parser.error("--first: not with --only, which names the episodes")
    args.first = 0 if args.first is None else args.first
    args.episodes = 20 if args.episodes is None else args.episodes
    for name, least in (("seed", 0), ("first", 0), ("episodes", 1), ("workers", 1)):
        if getattr(args, name) < least:
            parser.error(f"--{name}: expected >= {least}, got {getattr(args, name)}")
    if args.only is not None and min(args.only) < 0:
        parser.error(f"--only: expected episode numbers >= 0, got {args.only}")
    rot = None if args.rot_range is None else tuple(args.rot_range)
    tie = functools.partial(
        tie_in_episode, seed=args.seed, rot_range=rot, gravity_with_tissue=args.gravity_with_tissue
    )
    indices = args.only if args.only is not None else range(args.first, args.first + args.episodes)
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
        "gravity_with_tissue": args.gravity_with_tissue,
        "versions": software_versions(),
    }
    print(json.dumps(total))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
