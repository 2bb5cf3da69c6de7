"""``surgsim eval``: a skill rolled out over randomised scenes, in parallel, with its figures."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from surgsim.provenance import software_versions

COMMAND = "eval"
HELP = "evaluate a skill over randomised scenes (success rate, knots, slip, forces, failures)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--skill",
        type=Path,
        required=True,
        metavar="SKILL",
        help="skill folder (optionally with reference.npz)",
    )
    parser.add_argument(
        "--episodes", type=int, default=100, metavar="N", help="number of episodes (default 100)"
    )
    parser.add_argument(
        "--workers", type=int, default=1, metavar="W", help="parallel worker processes (default 1)"
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="S",
        help="evaluation seed; episode i draws its scene from (S, i)",
    )
    parser.add_argument(
        "--backend",
        choices=("robot", "light"),
        default="robot",
        help="robot: full scene through the controllers (default); light: "
        "mocap grippers, no robots or obstacle bodies",
    )
    parser.add_argument("--target", default="square", help="knot that counts as success")
    parser.add_argument(
        "--obstacle-fraction",
        type=float,
        default=0.5,
        metavar="F",
        help="fraction of episodes with an obstacle (default 0.5)",
    )
    parser.add_argument(
        "--pos-range",
        type=float,
        nargs=3,
        default=None,
        metavar=("X", "Y", "Z"),
        help="the stitch moves within +-these of the nominal stitch, m (default 0.01 0.01 0.005)",
    )
    parser.add_argument(
        "--rot-range",
        type=float,
        nargs=3,
        default=None,
        metavar=("RX", "RY", "RZ"),
        help="the tissue turns within +-these about its x, y, z axes, rad (default 0.1 0.1 0.3)",
    )
    parser.add_argument(
        "--start-offset",
        type=float,
        default=None,
        metavar="M",
        help="the right gripper starts up to this far from its home, m (default 0.005)",
    )
    parser.add_argument(
        "--replay",
        action="store_true",
        help="roll out the skill's reference demonstration (reference.npz) moved rigidly with "
        "the stitch instead of the skill: the control experiment",
    )
    parser.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="SECONDS",
        help="cut every plan after this simulated time (a smoke test)",
    )
    parser.add_argument(
        "--no-pull-test",
        action="store_true",
        help="skip the security pull test (then nothing counts as held)",
    )
    parser.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="run the episodes on a Ray cluster (pip install surgsim[ray])",
    )
    parser.add_argument(
        "--no-topoly",
        action="store_true",
        help="read knots with the built-in invariants only (faster start per worker)",
    )
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="FILE.json",
        help="also write the JSON report (with every episode) here",
    )
    parser.add_argument("--force", action="store_true", help="overwrite --out")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from surgsim.errors import SurgsimError
    from surgsim.evaluation import EvalConfig, evaluate

    if args.out is not None and args.out.exists() and not args.force:
        raise SurgsimError(f"--out: {args.out} exists; pass --force to overwrite it")
    family = {}
    if args.pos_range is not None:
        family["pos_range"] = tuple(args.pos_range)
    if args.rot_range is not None:
        family["rot_range"] = tuple(args.rot_range)
    if args.start_offset is not None:
        family["start_offset"] = args.start_offset
    config = EvalConfig(
        **family,
        backend=args.backend,
        target=args.target,
        obstacle_fraction=args.obstacle_fraction,
        time_limit=args.time_limit,
        pull_test=not args.no_pull_test,
        use_topoly=not args.no_topoly,
    )
    report = evaluate(
        args.skill,
        args.episodes,
        workers=args.workers,
        seed=args.seed,
        config=config,
        ray_address=args.ray,
        progress=False if args.no_progress else None,
        replay=args.replay,
    )
    summary = {**report.as_dict(), "versions": software_versions()}
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(summary, indent=1) + "\n")
    if args.json:
        json.dump({k: v for k, v in summary.items() if k != "results"}, sys.stdout, indent=1)
        sys.stdout.write("\n")
        return 0
    print(_text(summary))
    return 0


def _fmt(stats: dict, unit: str) -> str:
    if not stats.get("n"):
        return "n/a"
    return f"mean {stats['mean']:.3g} {unit}, median {stats['median']:.3g}, max {stats['max']:.3g}"


def _tied(results: list[dict]) -> str:
    return f"{sum(r['success'] for r in results)}/{len(results)}"


def _text(s: dict) -> str:
    from surgsim.evaluation.report import FALL_BAND

    rate = s["success_rate"]
    lo, hi = s["success_rate_ci95"]
    lines = [
        f"skill {s['settings']['skill']}: {s['successes']}/{s['episodes']} succeeded "
        f"({100 * rate:.1f} %, 95 % CI {100 * lo:.0f}-{100 * hi:.0f} %)",
        f"knots seen: {', '.join(f'{k} {v}' for k, v in s['knot_types'].items())}",
        f"slip: {_fmt(s['slip_mm'], 'mm')}",
        f"slack (tightness): {_fmt(s['slack_mm'], 'mm')}",
        f"time to tie: {_fmt(s['time_to_tie_s'], 's')}",
        f"peak tissue force: {_fmt(s['peak_tissue_force_n'], 'N')}",
        f"peak trocar force: {_fmt(s['peak_trocar_force_n'], 'N')}",
        f"peak shaft offset from its port: {_fmt(s['peak_port_offset_mm'], 'mm')}",
        "failures: " + (", ".join(f"{k} {v}" for k, v in s["failures"].items()) or "none"),
        "by tissue tilt: "
        + ", ".join(
            f"{lo:g}-{hi:g} deg {b['successes']}/{b['episodes']}"
            for b in s["success_by_tilt"]
            for lo, hi in [b["tilt_deg"]]
        ),
        f"by fall (x, y; -, 0, + beyond +-{FALL_BAND:g}): "
        + ", ".join(
            f"{b['fall_x']}{b['fall_y']} {b['successes']}/{b['episodes']}"
            for b in s["success_by_fall"]
        ),
    ]
    with_ball = [r for r in s["results"] if r["obstacle"]]
    if with_ball:
        in_way = [r for r in with_ball if r["obstacle_shaped"]]
        without = [r for r in s["results"] if not r["obstacle"]]
        lines.append(
            f"with an obstacle {_tied(with_ball)}, without {_tied(without)}; in a primitive's "
            f"flow (solved around it) {_tied(in_way)}"
        )
    if s["success_by_hand"]:
        lines.append(
            "by hand: "
            + ", ".join(
                f"{h} {b['successes']}/{b['episodes']}" for h, b in s["success_by_hand"].items()
            )
        )
    if s["winds_aimed"]:
        lines.append(f"winds aimed at the strand seen: {s['winds_aimed']}")
    if s["throws_retried"]:
        again = [r for r in s["results"] if r["throws_retried"]]
        lines.append(
            f"throws made again (not caught once drawn): {s['throws_retried']} in "
            f"{len(again)} episode(s), which tied {_tied(again)}"
        )
    lines += [
        f"{s['episodes_per_second']:.3g} episodes/s with {s['workers']} worker(s), "
        f"{s['wall_seconds']:.0f} s",
    ]
    return "\n".join(lines)
