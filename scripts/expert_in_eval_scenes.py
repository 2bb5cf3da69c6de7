"""The scripted expert, replanned in each scene of a ``surgsim eval`` run: the ceiling a skill
learned from it can reach in that scene family.

    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --episodes 20 --workers 2
    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --episodes 20 --rot-range 0 0 0.3
    .venv/bin/python scripts/expert_in_eval_scenes.py --seed 0 --only 0 1 9 --gravity-with-tissue
    .venv/bin/python scripts/expert_in_eval_scenes.py --only 0 1 --gravity-with-tissue \
        --slope-on tail

Episode ``i`` is the scene ``surgsim eval --seed S`` draws for it (``draw_episode``: stitch pose,
the right gripper's start offset; the ball is drawn too, but the light scene has no obstacle
bodies and the expert does not plan around it). The expert ties the square knot there open
loop and is scored as ``python -m surgsim.tasks.mocap`` scores its ties (``tie_light_knot``
with the episode's scene, ``light_config``, and plan seed ``i``: the jaws open, the thread rests
1 s, the knot is read and pulled at 1 N). ``--rot-range`` replaces the eval's tilt and turn
ranges (rad). The other draws stay the same, so ``0 0 0.3`` gives the same scenes with the
tissue level. ``--gravity-with-tissue`` keeps the tilt and turns gravity with the tissue: the
level scene, turned (the scene's start state turns with its tissue), so it tells what the tilt
does through gravity from anything else it changes. ``--slope-on PART`` then puts the tilt's
in-plane gravity back on one part of the suture as an applied force (the tail, the long end up
to the left jaws' grasp, or the rest of the long end with the needle), to tell which part the
tilt acts through. ``--first-wind -1`` ties the mirror-handed square knot; ``--lift-swing MM [MM]``
swings the right jaws sideways in each throw's lift (``KnotParams.lift_swing``);
``--resist-rolling`` gives the thread's contacts with the pad rolling friction
(``resist_rolling_on_pad``: the thread no longer rolls down the tilted pad); ``--tremor MM``
replaces the expert's tremor (``--tremor 0``: none, as in a learned plan); ``--needle-lay MM``
lowers the needle to that height before the left jaws let it go (``KnotParams.needle_lay``);
``--closed-loop MM`` aims each wind at the long end seen as it begins, moving the circle at
most MM (``tie_light_knot``'s ``closed_loop`` and ``max_wrap_shift``); ``--hand-by-fall`` ties
with the other hand (``--first-wind`` and the swings mirrored) where the tissue falls towards
the stitch's -y by more than 0.04.

One JSON line per episode, then the totals. On 2026-12-18 (MuJoCo 4.1.0, the needle's start
turned with the tissue), the first 20 of ``--seed 0`` tied 9 as drawn and 17 with ``--rot-range
0 0 0.3``; of the 9 that tied level but not as drawn (0, 1, 9, 10, 11, 15, 16, 17, 19), 7 tied
with ``--gravity-with-tissue``. On 2026-12-20 (MuJoCo 4.2.0) the first 20 tied 8 as drawn
(docs/knot_notes.md has the day's experiments with ``--first-wind`` and ``--slope-on``). On
2026-12-23, without tremor and with swings of -10 then +5 mm (``--tremor 0 --lift-swing -10
5``), episodes 0, 2 and 8 read half knots; with -5 then +10 mm, episodes 1 and 16 unknots.
"""

from __future__ import annotations

import argparse
import functools
import json
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext

#: The parts of the suture ``--slope-on`` can put the tilt's in-plane gravity back on: the
#: tail (its end to the bite), the long end as far as the left jaws take it, and the rest of
#: the long end with the needle.
PARTS = ("tail", "long", "free")


def _part_bodies(scene, part: str) -> list[int]:
    """Body ids of one of :data:`PARTS` of the light scene's suture."""
    from surgsim.tasks.mocap import STRAND_OFFSET, TAIL_OFFSET, grasp_vertices

    m, suture = scene.model, scene.suture
    vertices = [m.body(name).id for name in suture.vertex_bodies]
    exit_vertex = suture.held_vertices[-1]
    held, _ = grasp_vertices(scene, STRAND_OFFSET, TAIL_OFFSET)  # the left jaws' vertex
    if part == "tail":
        return vertices[: suture.held_vertices[0]]
    if part == "long":
        return vertices[exit_vertex + 1 : held + 1]
    return [*vertices[held + 1 :], m.body(suture.needle_body).id]


def hand_for_fall(
    fall_y: float, first_wind: int, lift_swing: tuple[float, ...]
) -> tuple[int, tuple[float, ...]]:
    """The winding and swings to tie with where the tissue's fall line has the part ``fall_y``
    along the stitch's y (:attr:`surgsim.evaluation.EpisodeSpec.slope`): mirrored (the other
    hand) beyond -:data:`surgsim.evaluation.report.FALL_BAND`, as given elsewhere. On such
    slopes the usual hand's first throw catches in none of the 14 scenes of ``--seed 0`` tried,
    the mirrored hand's in all (docs/knot_notes.md, sessions 21 and 23)."""
    from surgsim.evaluation.report import fall_side

    if fall_side(fall_y) == "-":
        return -first_wind, tuple(-v for v in lift_swing)
    return first_wind, lift_swing


def tie_in_episode(
    index: int,
    seed: int,
    rot_range: tuple[float, float, float] | None,
    gravity_with_tissue: bool = False,
    first_wind: int = 1,
    slope_on: str | None = None,
    lift_swing: tuple[float, ...] = (),
    resist_rolling: bool = False,
    tremor: float | None = None,
    needle_lay: float | None = None,
    max_wrap_shift: float | None = None,
    hand_by_fall: bool = False,
) -> dict:
    """Episode ``index`` of the eval seeded ``seed``, tied by the expert and scored; with
    ``gravity_with_tissue``, gravity is turned with the tissue (the level scene, turned).
    ``slope_on`` (one of :data:`PARTS`, with ``gravity_with_tissue``) puts the in-plane part of
    the real gravity back on that part of the suture only, as an applied force.
    ``resist_rolling`` gives the thread's contacts with the pad rolling friction
    (:func:`surgsim.sim.light.resist_rolling_on_pad`). ``tremor`` (m RMS) replaces the
    expert's (:attr:`KnotParams.tremor`) where given. ``max_wrap_shift`` (m), where given,
    closes the loop (``tie_light_knot(closed_loop=True, max_wrap_shift=...)``). With
    ``hand_by_fall``, where the tissue falls towards the stitch's -y beyond the eval's
    :data:`~surgsim.evaluation.report.FALL_BAND` the knot is tied with the other hand: the
    winding and every lift's swing mirrored."""
    import dataclasses

    import numpy as np

    from surgsim.evaluation import EvalConfig, draw_episode
    from surgsim.evaluation.backends import light_config
    from surgsim.policy.fixtures import quat_wxyz_to_matrix
    from surgsim.sim.light import LightScene, resist_rolling_on_pad
    from surgsim.tasks.mocap import tie_light_knot
    from surgsim.tasks.scripted import KnotParams

    config = EvalConfig() if rot_range is None else EvalConfig(rot_range=rot_range)
    spec = draw_episode(seed, index, config)
    scene_config = light_config(spec)
    real = np.asarray(scene_config.gravity)
    turned = quat_wxyz_to_matrix(spec.tissue_quat) @ real
    if gravity_with_tissue:
        scene_config = dataclasses.replace(scene_config, gravity=tuple(float(v) for v in turned))
    scene = LightScene(scene_config)
    if resist_rolling:
        resist_rolling_on_pad(scene)
    if slope_on is not None:
        m, d = scene.model, scene.data
        for b in _part_bodies(scene, slope_on):
            weight = (1.0 - m.body_gravcomp[b]) * m.body_mass[b]  # what gravity acts on
            d.xfrc_applied[b, :3] = weight * (real - turned)
    if hand_by_fall:
        first_wind, lift_swing = hand_for_fall(spec.slope[1], first_wind, lift_swing)
    params = KnotParams(first_wind=first_wind, lift_swing=lift_swing, needle_lay=needle_lay)
    if tremor is not None:
        params = dataclasses.replace(params, tremor=tremor)
    loop = {} if max_wrap_shift is None else {"closed_loop": True, "max_wrap_shift": max_wrap_shift}
    result = tie_light_knot(index, params, scene=scene, progress=False, **loop)
    return {
        "index": index,
        "first_wind": first_wind,
        "obstacle": spec.obstacle is not None,
        "slope": [round(v, 4) for v in spec.slope],
        **result.summary(),
    }


def main(argv: list[str] | None = None) -> int:
    from surgsim.errors import SurgsimError
    from surgsim.evaluation.report import FALL_BAND
    from surgsim.provenance import software_versions
    from surgsim.tasks.scripted import (
        KnotParams,
        add_lift_swing_argument,
        add_needle_lay_argument,
        lift_swing_from_mm,
        needle_lay_from_mm,
    )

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
    parser.add_argument(
        "--slope-on",
        choices=PARTS,
        default=None,
        help="with --gravity-with-tissue: put the tilt's in-plane gravity back on this part of "
        "the suture only (tail; long: the long end up to the left jaws' grasp; free: the rest "
        "and the needle)",
    )
    parser.add_argument(
        "--first-wind", type=int, choices=(1, -1), default=1, help="the first throw's winding"
    )
    add_lift_swing_argument(parser)
    add_needle_lay_argument(parser)
    parser.add_argument(
        "--resist-rolling",
        action="store_true",
        help="give the thread's contacts with the pad rolling friction (an experiment)",
    )
    parser.add_argument(
        "--tremor",
        type=float,
        default=None,
        metavar="MM",
        help="the expert's tremor, mm RMS (default: KnotParams'; 0: none, as a learned plan)",
    )
    parser.add_argument(
        "--closed-loop",
        type=float,
        default=None,
        metavar="MM",
        help="aim each wind at the long end seen as it begins, moving the circle at most MM "
        "(tie_light_knot's closed_loop and max_wrap_shift; the expert's default cap is "
        "4 mm); off by default",
    )
    parser.add_argument(
        "--hand-by-fall",
        action="store_true",
        help=f"where the tissue falls towards the stitch's -y beyond {FALL_BAND:g}, tie with "
        "the other hand (the winding and the swings mirrored)",
    )
    parser.add_argument("--workers", type=int, default=1, help="episodes run in parallel")
    args = parser.parse_args(argv)
    if args.slope_on is not None and not args.gravity_with_tissue:
        parser.error("--slope-on: needs --gravity-with-tissue (the rest of the suture level)")
    if args.only is not None and args.first is not None:
        parser.error("--first: not with --only, which names the episodes")
    args.first = 0 if args.first is None else args.first
    args.episodes = 20 if args.episodes is None else args.episodes
    for name, least in (("seed", 0), ("first", 0), ("episodes", 1), ("workers", 1)):
        if getattr(args, name) < least:
            parser.error(f"--{name}: expected >= {least}, got {getattr(args, name)}")
    if args.only is not None and min(args.only) < 0:
        parser.error(f"--only: expected episode numbers >= 0, got {args.only}")
    try:  # refused here, with the option's name, rather than in every worker
        lift_swing = lift_swing_from_mm(args.lift_swing, 2)  # the square knot's two throws
        needle_lay = needle_lay_from_mm(args.needle_lay)
    except SurgsimError as exc:
        parser.error(str(exc))
    if args.closed_loop is not None and not args.closed_loop > 0:
        parser.error(f"--closed-loop: expected a cap > 0 mm, got {args.closed_loop}")
    tremor = None if args.tremor is None else args.tremor / 1000.0
    if tremor is not None:
        try:  # KnotParams' own bounds, refused here with the option's name
            KnotParams(tremor=tremor)
        except SurgsimError as exc:
            parser.error(f"--tremor {args.tremor} mm: {exc}")
    rot = None if args.rot_range is None else tuple(args.rot_range)
    tie = functools.partial(
        tie_in_episode,
        seed=args.seed,
        rot_range=rot,
        gravity_with_tissue=args.gravity_with_tissue,
        first_wind=args.first_wind,
        slope_on=args.slope_on,
        lift_swing=lift_swing,
        resist_rolling=args.resist_rolling,
        tremor=tremor,
        needle_lay=needle_lay,
        max_wrap_shift=None if args.closed_loop is None else args.closed_loop / 1000.0,
        hand_by_fall=args.hand_by_fall,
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
        "slope_on": args.slope_on,
        "first_wind": args.first_wind,
        "lift_swing_mm": args.lift_swing,
        "resist_rolling": args.resist_rolling,
        "tremor_mm": args.tremor,
        "needle_lay_mm": args.needle_lay,
        "closed_loop_cap_mm": args.closed_loop,
        "hand_by_fall": args.hand_by_fall,
        "versions": software_versions(),
    }
    print(json.dumps(total))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
