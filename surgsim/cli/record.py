"""``surgsim record``: scripted knots on the robots, saved as demonstrations.

Episode ``k`` ties the scripted square knot (``surgsim.tasks.robot``; with ``--scene light``
the light scene's mocap grippers, ``surgsim.tasks.mocap.tie_light_knot``) with seed ``seed + k``:
the tissue pose (stitch position and orientation) is drawn from that seed within the
workspace, and so is the plan's human-like variation. Each episode's executed tool-tip tracks
are written to ``OUT/episode_<seed+k>.npz`` (``surgsim.demonstration`` format), and a summary
with every episode's knot score to ``OUT/record.json``. Every episode's file is written; the
summary says which tied the target knot and held (learn from those).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from surgsim.provenance import software_versions

COMMAND = "record"
HELP = "tie the scripted knot on the robots in seeded scenes and save the demonstrations"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from surgsim.tasks.scripted import add_lift_swing_argument, add_needle_lay_argument

    parser.add_argument("--episodes", type=int, default=5, help="how many episodes (5)")
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode (0)")
    parser.add_argument("--force", action="store_true", help="overwrite earlier recordings")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument(
        "--throws",
        default="half,half",
        help="the knot's throws, comma-separated: half or surgeon (default half,half: a square "
        "knot, the second throw wound the other way)",
    )
    parser.add_argument(
        "--speed", type=float, default=1.0, help="scale of the plan's motion speeds (1)"
    )
    parser.add_argument(
        "--first-wind",
        type=int,
        default=1,
        choices=(1, -1),
        help="winding direction of the first throw, 1 or -1 (the later throws alternate, so "
        "either ties the square knot, one the mirror image of the other's hand motions)",
    )
    add_lift_swing_argument(parser)
    add_needle_lay_argument(parser)
    parser.add_argument(
        "--no-pull-test", action="store_true", help="skip the security pull test (faster)"
    )
    parser.add_argument(
        "--scene",
        choices=("robots", "light"),
        default="robots",
        help="robots: the full scene through the trocar-constrained controller (default); "
        "light: the tissue pad and two mocap grippers, where the scripted knot ties today",
    )
    parser.add_argument(
        "--tries",
        type=int,
        default=1,
        help="light scene: the expert looks ahead in the simulator and tries each throw up to "
        "this many times, keeping the first that reads right (1: open loop, the default)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def episode_path(out: Path, seed: int) -> Path:
    """Where episode ``seed``'s demonstration goes."""
    return out / f"episode_{seed:04d}.npz"


def run(args: argparse.Namespace) -> int:
    from surgsim.errors import SurgsimError

    if args.episodes < 1:
        raise SurgsimError(f"--episodes: {args.episodes}, expected at least 1")
    if args.seed < 0:
        raise SurgsimError(f"--seed: {args.seed}, expected >= 0")
    out: Path = args.out
    if out.exists() and not out.is_dir():
        raise SurgsimError(f"--out: {out} exists and is not a folder")
    throws = tuple(t.strip() for t in args.throws.split(","))
    from surgsim.tasks.scripted import THROWS, lift_swing_from_mm, needle_lay_from_mm

    if not all(t in THROWS for t in throws):
        raise SurgsimError(
            f"--throws: {args.throws!r}, expected comma-separated {' or '.join(sorted(THROWS))}"
        )
    if not args.speed > 0:
        raise SurgsimError(f"--speed: {args.speed}, expected a positive scale")
    lift_swing_from_mm(args.lift_swing, len(throws))  # refused here, before anything is recorded
    if any(args.lift_swing) and args.scene != "light":
        raise SurgsimError("--lift-swing: measured in the light scene only (pass --scene light)")
    needle_lay_from_mm(args.needle_lay)  # refused here, before anything is recorded
    if args.needle_lay is not None and args.scene != "light":
        raise SurgsimError("--needle-lay: measured in the light scene only (pass --scene light)")
    if args.tries < 1:
        raise SurgsimError(f"--tries: {args.tries}, expected at least 1")
    if args.tries > 1 and args.scene != "light":
        raise SurgsimError(
            "--tries: the looking-ahead expert runs in the light scene only (pass --scene light)"
        )
    seeds = list(range(args.seed, args.seed + args.episodes))
    targets = [episode_path(out, s) for s in seeds] + [out / "record.json"]
    existing = [str(p) for p in targets if p.exists()]
    if existing and not args.force:
        raise SurgsimError(f"--out: {existing[0]} exists; pass --force to overwrite")

    import dataclasses

    from tqdm import tqdm

    from surgsim.demonstration import save_demonstration

    if args.scene == "light":
        return _run_light(args, out, seeds, throws)
    from surgsim.tasks.robot import RobotKnotConfig, episode_config, tie_knot

    base = RobotKnotConfig()
    knot = dataclasses.replace(
        base.knot, throws=throws, speed=args.speed, first_wind=args.first_wind
    )
    base = dataclasses.replace(base, knot=knot)
    if args.no_pull_test:
        base = dataclasses.replace(base, security=None)
    out.mkdir(parents=True, exist_ok=True)
    log = sys.stderr if args.json else sys.stdout
    episodes = []
    bar = tqdm(seeds, desc="record", unit="episode", disable=True if args.no_progress else None)
    for seed in bar:
        config = episode_config(seed, base)
        result = tie_knot(config, progress=False)
        path = save_demonstration(result.demonstration, episode_path(out, seed), force=args.force)
        entry = {
            "seed": seed,
            "file": str(path),
            "tissue_pos": list(config.scene.tissue_pos),
            "tissue_quat": list(config.scene.tissue_quat),
            **result.summary(),
        }
        episodes.append(entry)
        bar.set_postfix(knot=result.knot_name, held=result.held)
        trocar = entry["trocar_error_max_mm"]
        trocar_text = "n/a" if trocar is None else f"{max(trocar.values()):.3f} mm"
        unstable = f", UNSTABLE: {entry['unstable']}" if entry["unstable"] else ""
        if entry["infeasible_phases"]:
            unstable += f", {len(entry['infeasible_phases'])} phases out of the instruments' reach"
        print(
            f"episode {seed}: {entry['knot_name']} ({entry['knot_type']}), "
            f"held {entry['held']}, slip {_mm(entry['slip_mm'])}, trocar max {trocar_text}"
            f"{unstable}, {entry['wall_seconds']:.0f} s -> {path}",
            file=log,
        )
    return _finish(args, out, episodes, throws, log)


def _run_light(args: argparse.Namespace, out: Path, seeds: list[int], throws: tuple) -> int:
    """``--scene light``: the scripted knot with the light scene's mocap grippers."""
    from tqdm import tqdm

    from surgsim.demonstration import save_demonstration
    from surgsim.tasks.mocap import tie_light_knot
    from surgsim.tasks.scripted import KnotParams, lift_swing_from_mm, needle_lay_from_mm

    params = KnotParams(
        throws=throws,
        speed=args.speed,
        first_wind=args.first_wind,
        lift_swing=lift_swing_from_mm(args.lift_swing),
        needle_lay=needle_lay_from_mm(args.needle_lay),
    )
    out.mkdir(parents=True, exist_ok=True)
    log = sys.stderr if args.json else sys.stdout
    episodes = []
    bar = tqdm(seeds, desc="record", unit="episode", disable=True if args.no_progress else None)
    for seed in bar:
        result = tie_light_knot(
            seed, params, pull_test=not args.no_pull_test, tries=args.tries, progress=False
        )
        path = save_demonstration(result.demonstration, episode_path(out, seed), force=args.force)
        entry = {
            "seed": seed,
            "file": str(path),
            "scene": "light",
            "tissue_pos": list(result.stitch_pos),
            "tissue_quat": list(result.stitch_quat),
            **result.summary(),
        }
        episodes.append(entry)
        bar.set_postfix(knot=result.knot_name, held=result.held)
        unstable = ", UNSTABLE" if entry["unstable"] else ""
        print(
            f"episode {seed}: {entry['knot_name']} ({entry['knot_type']}), held {entry['held']}, "
            f"slip {_mm(entry['slip_mm'])}{unstable}, {entry['wall_seconds']:.0f} s -> {path}",
            file=log,
        )
    return _finish(args, out, episodes, throws, log)


def _finish(
    args: argparse.Namespace, out: Path, episodes: list[dict], throws: tuple, log: object
) -> int:
    """Write ``record.json``, say how many tied and held, print the summary with ``--json``."""
    # The options the demonstrations were made with, so a folder says how to make it again.
    options = {
        "scene": args.scene,
        "seed": args.seed,
        "episodes": args.episodes,
        "throws": list(throws),
        "speed": args.speed,
        "first_wind": args.first_wind,
        "lift_swing_mm": args.lift_swing,
        "needle_lay_mm": args.needle_lay,
        "tries": args.tries,
        "pull_test": not args.no_pull_test,
    }
    summary = {**_summary(episodes), "options": options, "versions": software_versions()}
    (out / "record.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(
        f"{summary['successes']}/{summary['episodes']} episodes tied the target knot and held; "
        f"summary in {out / 'record.json'}",
        file=log,
    )
    if args.json:
        print(json.dumps(summary, indent=1))
    return 0


def _mm(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f} mm"


def _summary(episodes: list[dict]) -> dict:
    """Counts and the trocar figures over every episode, and the episodes themselves."""
    import numpy as np

    stable = [e for e in episodes if e.get("trocar_error_rms_mm") is not None]
    rms = [v for e in stable for v in e["trocar_error_rms_mm"].values()]
    peak = [v for e in stable for v in e["trocar_error_max_mm"].values()]
    names: dict[str, int] = {}
    for e in episodes:
        names[e["knot_name"]] = names.get(e["knot_name"], 0) + 1
    return {
        "episodes": len(episodes),
        "successes": sum(bool(e["success"]) for e in episodes),
        "knots": names,
        "held": sum(bool(e["held"]) for e in episodes),
        "unstable": sum(bool(e["unstable"]) for e in episodes),
        # Over the episodes that stayed stable (an unstable one stops early, unmeasured).
        "trocar_error_rms_mm": float(np.sqrt(np.mean(np.square(rms)))) if rms else None,
        "trocar_error_max_mm": float(np.max(peak)) if peak else None,
        "wall_seconds_per_episode": float(np.mean([e["wall_seconds"] for e in episodes])),
        "per_episode": episodes,
    }
