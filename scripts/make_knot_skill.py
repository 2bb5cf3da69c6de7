"""Regenerate the shipped square-knot skill (``skills/knot``) from the scripted light demos.

Everything goes through the ``surgsim`` CLI, so the skill's README can list the exact commands:

1. ``surgsim record --scene light``: the scripted expert ties the square knot in the light scene
   for seeds ``FIRST .. FIRST+EPISODES-1`` (tissue pose, tremor and timing drawn per seed);
   ``record.json`` says which tied the square knot and held the pull test.
2. ``surgsim learn`` on the successful demonstrations only: the skill (``OUT``), and a one-shot
   skill from the first success alone (``WORK/one_shot``). Each skill folder gets the
   demonstration its sequence replays (``reference.npz``: orientations, grips between
   primitives) and that demonstration's stitch pose (``fixtures.json``).
3. Checks in each skill's own scene (``surgsim rollout --backend light --own-scene``): the
   reference demonstration replayed (the control: it must tie as when recorded) and the skill.
4. With ``--eval N``: ``surgsim eval --backend light`` over N randomised episodes, for the
   skill and (``--eval-one-shot M``) the one-shot skill.
5. ``OUT/README.md``: how it was made (commands, seeds, counts) and the figures.

Usage::

    python scripts/make_knot_skill.py --first 0 --episodes 20 --out skills/knot \\
        --work out/knot_skill --eval 10 --force

One light episode takes about a minute of one core; the script runs one at a time.
"""

from __future__ import annotations

import argparse
import json
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _surgsim(args: list[str], log: list[str], capture: bool = True) -> str:
    """Run ``surgsim ARGS`` (this interpreter's package), note the command, return stdout."""
    shown = "surgsim " + " ".join(shlex.quote(a) for a in args)
    log.append(shown)
    print(f"$ {shown}", flush=True)
    done = subprocess.run(
        [sys.executable, "-m", "surgsim", *args],
        cwd=ROOT,
        check=False,
        text=True,
        stdout=subprocess.PIPE if capture else None,
    )
    if done.returncode != 0:
        raise SystemExit(f"make_knot_skill: `{shown}` exited {done.returncode}")
    return done.stdout or ""


def _finish_skill(folder: Path, demos: list[dict]) -> dict:
    """Put the reference demonstration and its stitch pose into a learned skill folder."""
    skill = json.loads((folder / "skill.json").read_text())
    ref = demos[int(skill["reference_demo"])]
    shutil.copyfile(ref["file"], folder / "reference.npz")
    fixtures = {"stitch_pos": ref["tissue_pos"], "stitch_quat": ref["tissue_quat"]}
    (folder / "fixtures.json").write_text(json.dumps(fixtures, indent=1) + "\n")
    return ref


def _own_scene(folder: Path, replay: bool, log: list[str]) -> dict:
    args = ["rollout", str(folder), "--backend", "light", "--own-scene", "--json"]
    out = _surgsim([*args, "--replay"] if replay else args, log)
    return json.loads(out)["result"]


def _eval(folder: Path, episodes: int, seed: int, out: Path, log: list[str]) -> dict:
    args = ["eval", "--skill", str(folder), "--backend", "light", "--episodes", str(episodes)]
    args += ["--seed", str(seed), "--json", "--no-progress", "--out", str(out), "--force"]
    return json.loads(_surgsim(args, log))


def _verdict(result: dict) -> str:
    if result["success"]:
        return f"**{result['knot_name']}, held** (slip {1e3 * (result['slip'] or 0):.2f} mm)"
    return f"{result['knot_name'] or 'none'} ({result['failure']})"


def _rate(report: dict) -> str:
    lo, hi = report["success_rate_ci95"]
    knots = ", ".join(f"{k} {v}" for k, v in report["knot_types"].items())
    return (
        f"{report['successes']}/{report['episodes']} "
        f"({100 * report['success_rate']:.0f} %, 95 % CI {100 * lo:.0f}-{100 * hi:.0f} %); "
        f"knots seen: {knots}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--first", type=int, default=0, help="first recorded seed (0)")
    parser.add_argument("--episodes", type=int, default=20, help="seeds to record (20)")
    parser.add_argument("--out", type=Path, default=Path("skills/knot"), help="skill folder")
    parser.add_argument("--work", type=Path, default=Path("out/knot_skill"), help="work folder")
    parser.add_argument("--config", type=Path, default=None, help="LearningConfig JSON")
    parser.add_argument("--reuse", action="store_true", help="reuse WORK/demos if recorded")
    parser.add_argument("--no-checks", action="store_true", help="skip the own-scene rollouts")
    parser.add_argument("--eval", type=int, default=0, help="eval episodes of the skill (0)")
    parser.add_argument("--eval-one-shot", type=int, default=0, help="... of the one-shot skill")
    parser.add_argument("--eval-seed", type=int, default=0, help="eval seed (0)")
    parser.add_argument("--force", action="store_true", help="overwrite OUT and WORK")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.first < 0:
        parser.error("--episodes must be >= 1 and --first >= 0")
    for folder in (args.out, args.work):
        if folder.exists() and any(folder.iterdir()) and not args.force:
            parser.error(f"{folder} exists and is not empty; pass --force to overwrite")
    clock = time.perf_counter()
    log: list[str] = []
    demos_dir = args.work / "demos"
    record = demos_dir / "record.json"
    if not (args.reuse and record.is_file()):
        _surgsim(
            ["record", "--scene", "light", "--episodes", str(args.episodes), "--seed",
             str(args.first), "--out", str(demos_dir), "--no-progress", "--force"],
            log, capture=False,
        )  # fmt: skip
    summary = json.loads(record.read_text())
    episodes = summary["per_episode"]
    good = [e for e in episodes if e["success"]]
    print(f"{len(good)}/{len(episodes)} demonstrations tied the square knot and held", flush=True)
    if not good:
        raise SystemExit("make_knot_skill: no successful demonstration to learn from")
    config = ["--config", str(args.config)] if args.config is not None else []
    one_shot = args.work / "one_shot"
    _surgsim(["learn", good[0]["file"], "--out", str(one_shot), "--force", *config], log)
    one_ref = _finish_skill(one_shot, good[:1])
    if args.out.exists():
        shutil.rmtree(args.out)
    _surgsim(["learn", *[e["file"] for e in good], "--out", str(args.out), *config], log)
    ref = _finish_skill(args.out, good)
    checks: dict[str, dict] = {}
    if not args.no_checks:
        checks["one-shot skill: its reference demonstration replayed"] = _own_scene(
            one_shot, True, log
        )
        checks["one-shot skill"] = _own_scene(one_shot, False, log)
        if ref["seed"] != one_ref["seed"]:
            checks["skill: its reference demonstration replayed"] = _own_scene(args.out, True, log)
        checks["skill"] = _own_scene(args.out, False, log)
    evals: dict[str, dict] = {}
    if args.eval:
        evals["skill"] = _eval(args.out, args.eval, args.eval_seed, args.work / "eval.json", log)
    if args.eval_one_shot:
        evals["one-shot skill"] = _eval(
            one_shot, args.eval_one_shot, args.eval_seed, args.work / "eval_one_shot.json", log
        )
    _write_readme(args, summary, good, ref, one_ref, checks, evals, log)
    report = {
        "recorded": len(episodes),
        "successful_seeds": [e["seed"] for e in good],
        "reference_seed": ref["seed"],
        "one_shot_seed": one_ref["seed"],
        "own_scene": {k: v["success"] for k, v in checks.items()},
        "eval": {
            k: {"successes": v["successes"], "episodes": v["episodes"]} for k, v in evals.items()
        },
        "wall_seconds": round(time.perf_counter() - clock, 1),
    }
    (args.work / "make_knot_skill.json").write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report, indent=1))
    return 0


def _write_readme(
    args: argparse.Namespace, summary: dict, good: list[dict], ref: dict, one_ref: dict,
    checks: dict[str, dict], evals: dict[str, dict], log: list[str],
) -> None:  # fmt: skip
    seeds = f"{args.first}..{args.first + args.episodes - 1}"
    knots = ", ".join(f"{k} {v}" for k, v in summary["knots"].items())
    lines = [
        "# knot: the square knot learned from scripted light-scene demonstrations",
        "",
        "Made by `python scripts/make_knot_skill.py "
        + " ".join(shlex.quote(a) for a in sys.argv[1:])
        + "`, which ran:",
        "",
        "```sh",
        *log,
        "```",
        "",
        f"- Recorded: {summary['episodes']} scripted ties in the light scene, seeds {seeds} "
        f"(tissue yaw +-25 deg and position +-5 mm, tremor and timing drawn per seed); read: "
        f"{knots}; {summary['successes']} square and held.",
        f"- Learned from those {len(good)} (seeds {', '.join(str(e['seed']) for e in good)}) "
        f"with `surgsim learn` ({'default LearningConfig' if args.config is None else args.config}"
        f"); the policy replays the sequence of seed {ref['seed']}, whose plan is "
        "`reference.npz` and stitch pose `fixtures.json`.",
        f"- The one-shot skill (`{args.work / 'one_shot'}`, not shipped) is learned from seed "
        f"{one_ref['seed']} alone.",
        "",
    ]
    if checks:
        lines += ["Rolled out in the scene each was demonstrated in (`--own-scene`):", ""]
        lines += [f"- {name}: {_verdict(r)}" for name, r in checks.items()]
        lines.append("")
    if evals:
        lines += ["Evaluated with `surgsim eval --backend light` (commands above):", ""]
        lines += [f"- {name}: {_rate(r)}" for name, r in evals.items()]
        lines.append("")
    lines += [
        "Roll it out: `surgsim rollout skills/knot --backend light --own-scene` (or `--seed S`",
        "for a drawn scene); evaluate: `surgsim eval --skill skills/knot --backend light`.",
        "",
    ]
    (args.out / "README.md").write_text("\n".join(lines))


if __name__ == "__main__":
    raise SystemExit(main())
