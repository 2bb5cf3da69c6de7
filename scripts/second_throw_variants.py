"""Try a variation of the scripted knot's second throw from the state after the first.

    .venv/bin/python scripts/second_throw_variants.py --tail-lay 0.045 -0.012 0.003 \\
        --seeds 0-19 [--workers 2]

For each seed of ``python -m surgsim.tasks.mocap`` (its tissue pose and the plan's variation)
it runs the open-loop plan up to the second throw, reads the knot (seeds whose first throw
did not take are reported and skipped), saves the scene (:meth:`LightScene.checkpoint`), and
runs the second throw from there twice: as planned, and with the variation; each run ends as
``tie_light_knot`` ends (jaws opened, 1 s to settle, knot read, 1 N pull test). The variation
changes nothing before the second throw (checked on the plan), so the two runs start from the
same state and differ only by it.

The variation is where the right hand lays the tail before the long end is carried over it
(``--tail-lay``, m, in the first throw's stitch frame, mirrored in x for the second throw as
the plan mirrors it): an experiment's knob, the plan's private ``_TAIL_LAY``, not a parameter
of :class:`surgsim.tasks.scripted.KnotParams`. One JSON line per seed, then the totals.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager

import numpy as np


def _seeds(text: str) -> list[int]:
    """``"0-19"`` or ``"1,4,5"`` as a list of seeds."""
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out.extend(range(int(lo), int(hi or lo) + 1))
    return out


@contextmanager
def _tail_lay(point: np.ndarray | None) -> Iterator[None]:
    import surgsim.tasks.scripted as scripted

    saved = scripted._TAIL_LAY
    if point is not None:
        scripted._TAIL_LAY = np.asarray(point, dtype=float)
    try:
        yield
    finally:
        scripted._TAIL_LAY = saved


def _run(seed: int, tail_lay: tuple[float, float, float]) -> dict[str, object]:
    from surgsim.scoring import SecurityConfig, score_knot, score_suture
    from surgsim.sim.light import LightScene
    from surgsim.tasks.mocap import execute_plan, light_knot_plan, open_jaws, rest, varied_config
    from surgsim.tasks.scripted import KnotParams

    params = KnotParams(seed=seed)
    scene = LightScene(varied_config(seed))
    # Both plans from the scene's start state, before it runs.
    planned = light_knot_plan(scene, params)
    with _tail_lay(np.asarray(tail_lay)):
        varied = light_knot_plan(scene, params)
    lay = next(p.start for p in planned.phases if p.name == "throw1/lay")
    n = int(np.searchsorted(planned.plan.arms["left"].t, lay))
    for side in ("left", "right"):
        a, b = planned.plan.arms[side], varied.plan.arms[side]
        if not np.array_equal(a.position[:n], b.position[:n]):
            raise RuntimeError(f"seed {seed}: the variation changed the plan before throw1/lay")
    execute_plan(scene, planned.plan, until=lay, progress=False)
    first = score_knot(scene.thread_points()).name
    row: dict[str, object] = {"seed": seed, "first_throw": first}
    if first != "half knot":
        return row
    saved = scene.checkpoint()
    for name, knot in (("planned", planned), ("varied", varied)):
        scene.restore(saved)
        run = execute_plan(scene, knot.plan, since=lay, progress=False)
        open_jaws(scene)
        rest(scene, 1.0)
        score = score_suture(scene.model, scene.data, scene.suture, security=SecurityConfig())
        held = bool(score.security.held) if score.security is not None else False
        row[name] = {
            "knot": score.knot.name,
            "held": held,
            "square_and_held": score.knot.name == "square" and held,
            "unstable": run.unstable,
        }
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tail-lay", type=float, nargs=3, required=True, metavar=("X", "Y", "Z"))
    parser.add_argument("--seeds", default="0-19", help='e.g. "0-19" or "1,4,5"')
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    try:
        seeds = _seeds(args.seeds)
    except ValueError:
        print(f"--seeds: expected e.g. 0-19 or 1,4,5, got {args.seeds!r}", file=sys.stderr)
        return 2
    if args.workers < 1:
        print(f"--workers: expected at least 1, got {args.workers}", file=sys.stderr)
        return 2
    rows = []
    with ProcessPoolExecutor(args.workers) as pool:
        for row in pool.map(_run, seeds, [tuple(args.tail_lay)] * len(seeds)):
            rows.append(row)
            print(json.dumps(row), flush=True)
    both = [r for r in rows if "planned" in r]
    tied = {
        kind: sorted(r["seed"] for r in both if r[kind]["square_and_held"])  # type: ignore[index]
        for kind in ("planned", "varied")
    }
    print(
        json.dumps(
            {
                "tail_lay": args.tail_lay,
                "first_throw_took": len(both),
                "planned_square_and_held": len(tied["planned"]),
                "varied_square_and_held": len(tied["varied"]),
                "gained": sorted(set(tied["varied"]) - set(tied["planned"])),
                "lost": sorted(set(tied["planned"]) - set(tied["varied"])),
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
