"""``surgsim learn``: demonstrations (.npz) -> a skill folder (paper steps 1-3)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from surgsim.provenance import software_versions

COMMAND = "learn"
HELP = "learn a skill from demonstration files (smoothing, decomposition, grouping)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "demos",
        nargs="+",
        type=Path,
        metavar="DEMO.npz",
        help="demonstration files (format surgsim-demonstration/1)",
    )
    parser.add_argument(
        "--out", type=Path, required=True, metavar="SKILL", help="skill folder to write"
    )
    parser.add_argument("--force", action="store_true", help="overwrite --out and --plot")
    parser.add_argument(
        "--json", action="store_true", help="print one JSON object (primitives, groups) on stdout"
    )
    parser.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="FILE.png",
        help="draw the paper's Fig. 5 for the first demonstration",
    )
    parser.add_argument(
        "--config",
        type=Path,
        default=None,
        metavar="CONFIG.json",
        help="LearningConfig fields to change, as a JSON object "
        '(e.g. {"plane_tolerance": 0.0015}); the rest keep the paper defaults',
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def load_config(path: Path | None) -> Any:
    """The LearningConfig from a JSON file of fields to change (None: the defaults)."""
    from surgsim.errors import SurgsimError
    from surgsim.learning import LearningConfig

    if path is None:
        return LearningConfig()
    try:
        values = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise SurgsimError(f"--config: {path}: not a readable JSON file ({exc})") from exc
    if not isinstance(values, dict):
        raise SurgsimError(f"--config: {path}: expected a JSON object of LearningConfig fields")
    try:
        return LearningConfig.from_dict(values)
    except (SurgsimError, TypeError) as exc:
        raise SurgsimError(f"--config: {path}: {exc}") from None


def summary(result: Any, skill_path: Path) -> dict[str, Any]:
    """The JSON report of a learning result (also used by ``surgsim demo``)."""
    skill = result.skill
    return {
        "skill": str(skill_path),
        "demonstrations": skill.n_demonstrations,
        "arms": list(skill.arms),
        "reference_demo": skill.reference_demo,
        "primitives": [
            {
                "demo": p.demo,
                "arm": p.arm,
                "index": p.index,
                "start_time": round(p.start_time, 4),
                "end_time": round(p.end_time, 4),
                "group": p.group,
                "scale": round(p.scale, 5),
            }
            for p in skill.primitives
        ],
        "groups": [
            {"id": g.id, "size": g.size, "breakpoints": len(g.breakpoints)} for g in skill.groups
        ],
        "significant_points": {
            f"{a.demo}/{a.arm}": len(a.smoothed.significant) for a in result.analyses
        },
        "versions": software_versions(),
    }


def print_table(report: dict[str, Any], out: Any) -> None:
    """A human-readable summary table."""
    print(f"{'demo':>4} {'arm':<8} {'#':>2} {'start s':>8} {'end s':>8} {'group':>5}", file=out)
    for p in report["primitives"]:
        print(
            f"{p['demo']:>4} {p['arm']:<8} {p['index']:>2} {p['start_time']:>8.2f} "
            f"{p['end_time']:>8.2f} {p['group']:>5}",
            file=out,
        )
    sizes = ", ".join(f"{g['id']}: {g['size']}" for g in report["groups"])
    print(
        f"{len(report['primitives'])} primitives in {len(report['groups'])} groups "
        f"(group: members) {sizes}",
        file=out,
    )


def run(args: argparse.Namespace) -> int:
    from surgsim.demonstration import load_demonstration
    from surgsim.errors import SurgsimError
    from surgsim.learning import learn
    from surgsim.skill import Skill

    if args.plot is not None and args.plot.exists() and not args.force:
        raise SurgsimError(f"--plot: {args.plot} exists; pass --force to overwrite it")
    if (args.out / "skill.json").exists() and not args.force:
        raise SurgsimError(f"--out: {args.out} already holds a skill; pass --force to overwrite it")
    config = load_config(args.config)
    demos = [load_demonstration(p) for p in args.demos]
    result = learn(demos, config, progress=None if not args.no_progress else False)
    skill: Skill = result.skill
    skill.save(args.out, force=args.force)
    report = summary(result, args.out)
    if args.plot is not None:
        from surgsim.plots.learning import plot_learning

        report["plot"] = str(plot_learning(result, args.plot, force=args.force))
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        print_table(report, sys.stdout)
        print(f"skill written to {args.out}")
        if args.plot is not None:
            print(f"plot written to {args.plot}")
    return 0
