"""Regenerate the shipped square-knot skill (``skills/knot``) from the scripted light demos.

Everything goes through the ``surgsim`` CLI, so the skill's README can list the exact commands:

1. ``surgsim record --scene light``: the scripted expert ties the square knot in the light scene
   for seeds ``FIRST .. FIRST+EPISODES-1`` (tissue pose, tremor and timing drawn per seed);
   ``record.json`` says which tied the square knot and held the pull test.
2. ``surgsim learn`` on the successful demonstrations only: the skill (``OUT``), and a one-shot
   skill from the first success alone, or from ``--one-shot-seed``'s (``WORK/one_shot``).
   Each skill folder gets the demonstration its sequence replays (``reference.npz``:
   orientations, grips, timing), that demonstration's stitch pose (``fixtures.json``) and the
   policy parameters (``policy.json``).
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
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

from surgsim.errors import SurgsimError
from surgsim.pipeline import KNOT_POLICY
from surgsim.tasks.scripted import (
    add_lift_swing_argument,
    add_needle_lay_argument,
    lift_swing_from_mm,
    needle_lay_from_mm,
)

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


def _record(args: argparse.Namespace, log: list[str]) -> dict:
    """Every seed's scripted tie (``surgsim record --scene light``), in runs of consecutive
    seeds under ``WORK/demos/``; with ``--reuse`` the seeds any earlier run's ``record.json``
    there holds are not recorded again. Returns the merged summary (``per_episode`` in seed
    order, ``knots`` and ``successes`` counted over them)."""
    demos = args.work / "demos"
    wanted = list(range(args.first, args.first + args.episodes))
    have: dict[int, dict] = {}
    # Recordings of the looking-ahead expert go to their own folders; only those of the same
    # expert are reused.
    suffix = f"_tries{args.tries}" if args.tries > 1 else ""
    expert = ["--tries", str(args.tries)] if args.tries > 1 else []  # its ``surgsim record`` flags
    if args.first_wind != 1:
        # Recordings of the mirrored hand go to their own folders (``_wind-1``).
        suffix += f"_wind{args.first_wind}"
        expert += ["--first-wind", str(args.first_wind)]
    if any(args.lift_swing):
        # Recordings with the lifts' swings too go to their own folders (``_swing-5_5``).
        suffix += "_swing" + "_".join(f"{v:g}" for v in args.lift_swing)
        expert += ["--lift-swing", *(f"{v:g}" for v in args.lift_swing)]
    if args.needle_lay is not None:
        # And with the needle laid down before it is let go (``_lay12``).
        suffix += f"_lay{args.needle_lay:g}"
        expert += ["--needle-lay", f"{args.needle_lay:g}"]
    if args.reuse:
        for path in sorted(demos.glob("seeds_*/record.json")):
            if not re.fullmatch(r"seeds_\d{4}_\d{4}" + re.escape(suffix), path.parent.name):
                continue
            for e in json.loads(path.read_text())["per_episode"]:
                if e["seed"] in wanted and Path(e["file"]).is_file():
                    have[e["seed"]] = e
        for path in sorted({str(Path(e["file"]).parent) for e in have.values()}):
            seeds = sorted(e["seed"] for e in have.values() if str(Path(e["file"]).parent) == path)
            log.append(
                f"surgsim record --scene light --episodes {seeds[-1] - seeds[0] + 1} --seed "
                f"{seeds[0]} --out {path} {' '.join([*expert, ''])}--no-progress --force"
                "  # (an earlier run; reused)"
            )
    missing = [seed for seed in wanted if seed not in have]
    runs: list[list[int]] = []
    for seed in missing:
        if runs and runs[-1][-1] == seed - 1:
            runs[-1].append(seed)
        else:
            runs.append([seed])
    for run in runs:
        out = demos / f"seeds_{run[0]:04d}_{run[-1]:04d}{suffix}"
        _surgsim(
            ["record", "--scene", "light", "--episodes", str(len(run)), "--seed", str(run[0]),
             "--out", str(out), *expert, "--no-progress", "--force"],
            log, capture=False,
        )  # fmt: skip
        for e in json.loads((out / "record.json").read_text())["per_episode"]:
            have[e["seed"]] = e
    episodes = [have[seed] for seed in wanted]
    return {
        "episodes": len(episodes),
        "successes": sum(bool(e["success"]) for e in episodes),
        "knots": dict(Counter(e["knot_name"] for e in episodes)),
        "per_episode": episodes,
    }


def _finish_skill(folder: Path, demos: list[dict], policy: dict[str, float]) -> dict:
    """Make a learned skill folder rollout-ready (:func:`surgsim.pipeline.finish_skill`: the
    reference demonstration and its stitch pose) and add the policy parameters."""
    from surgsim.pipeline import finish_skill

    skill = json.loads((folder / "skill.json").read_text())
    ref = demos[int(skill["reference_demo"])]
    finish_skill(folder, Path(ref["file"]), ref["tissue_pos"], ref["tissue_quat"], policy)
    return ref


def _policy(args: argparse.Namespace) -> dict[str, float]:
    """``policy.json`` of both skills: :data:`KNOT_POLICY`, with the closed loop's fields where
    asked for (left out at 0, the PolicyConfig defaults, so the file stays as before)."""
    policy: dict[str, float] = dict(KNOT_POLICY)
    if args.aim_winds:
        policy["aim_winds"] = args.aim_winds / 1000.0
    if args.retry_throws:
        policy["retry_throws"] = args.retry_throws
    return policy


#: ``surgsim eval`` flags of the scene families: ``issue``, the evaluation's defaults (stitch
#: +-1 cm, tissue tilted and turned by up to 0.1/0.1/0.3 rad, the right gripper started up to
#: 5 mm off, a ball near the tissue in every other episode); ``demos``, the family the
#: demonstrations were recorded in (stitch +-5 mm in the tissue plane, turned by up to 25 deg
#: about its normal, nothing else).
FAMILIES = {
    "issue": [],
    "demos": ["--pos-range", "0.005", "0.005", "0", "--rot-range", "0", "0", "0.4363",
              "--start-offset", "0", "--obstacle-fraction", "0"],
}  # fmt: skip


def _step(args: list[str], log: list[str], cache: Path, reuse: bool, key: str | None) -> dict:
    """``surgsim ARGS --json``'s result (its ``key`` entry, or all), kept in ``cache``; with
    ``reuse`` an earlier one is read back (the command is listed all the same)."""
    if reuse and cache.is_file():
        log.append("surgsim " + " ".join(shlex.quote(a) for a in args))
        print(f"(reusing {cache} for {log[-1]})", flush=True)
        return json.loads(cache.read_text())
    out = json.loads(_surgsim(args, log))
    result = out if key is None else out[key]
    cache.write_text(json.dumps(result, indent=1) + "\n")
    return result


def _identity(folder: Path) -> str:
    """A short hash of a skill folder's files: a cached result is reused only for the same
    skill (learned from the same demonstrations, with the same policy parameters)."""
    import hashlib

    digest = hashlib.sha1()
    for name in ("skill.json", "arrays.npz", "reference.npz", "fixtures.json", "policy.json"):
        path = folder / name
        digest.update(path.read_bytes() if path.is_file() else b"-")
    return digest.hexdigest()[:10]


def _own_scene(folder: Path, replay: bool) -> list[str]:
    args = ["rollout", str(folder), "--backend", "light", "--own-scene", "--json"]
    return [*args, "--replay"] if replay else args


def _eval(folder: Path, episodes: int, seed: int, family: str, replay: bool) -> list[str]:
    args = ["eval", "--skill", str(folder), "--backend", "light", "--episodes", str(episodes)]
    args += ["--seed", str(seed), *FAMILIES[family], "--json", "--no-progress"]
    args += ["--workers", str(min(2, os.cpu_count() or 1))]  # episodes are independent
    return [*args, "--replay"] if replay else args


def _verdict(result: dict) -> str:
    if result["success"]:
        return f"**{result['knot_name']}, held** (slip {1e3 * (result['slip'] or 0):.2f} mm)"
    return f"{result['knot_name'] or 'none'} ({result['failure']})"


def _rate(report: dict) -> str:
    lo, hi = report["success_rate_ci95"]
    knots = ", ".join(f"{k} {v}" for k, v in report["knot_types"].items())
    with_obstacle = report.get("success_rate_with_obstacle")
    without = report.get("success_rate_without_obstacle")
    split = (
        f"; with an obstacle {100 * with_obstacle:.0f} %, without {100 * without:.0f} %"
        if with_obstacle is not None and without is not None
        else ""
    )
    return (
        f"{report['successes']}/{report['episodes']} "
        f"({100 * report['success_rate']:.0f} %, 95 % CI {100 * lo:.0f}-{100 * hi:.0f} %){split}; "
        f"knots seen: {knots}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--first", type=int, default=0, help="first recorded seed (0)")
    parser.add_argument("--episodes", type=int, default=20, help="seeds to record (20)")
    parser.add_argument("--out", type=Path, default=Path("skills/knot"), help="skill folder")
    parser.add_argument("--work", type=Path, default=Path("out/knot_skill"), help="work folder")
    parser.add_argument("--config", type=Path, default=None, help="LearningConfig JSON")
    parser.add_argument(
        "--tries",
        type=int,
        default=1,
        help="record with the looking-ahead expert, each throw tried up to this many times (1)",
    )
    parser.add_argument(
        "--first-wind",
        type=int,
        default=1,
        choices=(1, -1),
        help="record with the first throw wound this way (-1: the mirrored hand; as surgsim "
        "record)",
    )
    add_lift_swing_argument(
        parser, "record with these swings of the right jaws' lifts, mm (as surgsim record)"
    )
    add_needle_lay_argument(
        parser, "record with the needle lowered to this height (mm) before it is let go"
    )
    parser.add_argument(
        "--reuse",
        action="store_true",
        help="reuse what WORK holds from an earlier run (recordings, checks, evaluations)",
    )
    parser.add_argument("--no-checks", action="store_true", help="skip the own-scene rollouts")
    parser.add_argument(
        "--eval", type=int, default=0, help="eval episodes of the skill, issue's family (0)"
    )
    parser.add_argument(
        "--eval-demos", type=int, default=0, help="... of the skill, demonstrations' family"
    )
    parser.add_argument(
        "--eval-one-shot", type=int, default=0, help="... of the one-shot skill, demos' family"
    )
    parser.add_argument(
        "--eval-replay",
        type=int,
        default=0,
        help="... of the skill's reference demonstration replayed, demos' family (the control)",
    )
    parser.add_argument("--eval-seed", type=int, default=0, help="eval seed (0)")
    parser.add_argument(
        "--one-shot-seed",
        type=int,
        default=None,
        help="learn the one-shot skill from this recorded seed (default: the first that tied)",
    )
    parser.add_argument(
        "--aim-winds",
        type=float,
        default=0.0,
        metavar="MM",
        help="policy.json aim_winds: each wind aimed at the strand seen up to MM mm (0: open "
        "loop; skills/knot: 12)",
    )
    parser.add_argument(
        "--retry-throws",
        type=int,
        default=0,
        metavar="N",
        help="policy.json retry_throws: a throw not caught run back and made again up to N "
        "times (0; skills/knot: 3)",
    )
    parser.add_argument("--force", action="store_true", help="overwrite OUT and WORK")
    args = parser.parse_args(argv)
    for name, least in (("episodes", 1), ("tries", 1), ("first", 0), ("retry_throws", 0)):
        if getattr(args, name) < least:
            parser.error(
                f"--{name.replace('_', '-')}: expected >= {least}, got {getattr(args, name)}"
            )
    try:  # refused here, with the option's name, before anything is recorded
        lift_swing_from_mm(args.lift_swing, 2)  # the square knot's two throws
        needle_lay_from_mm(args.needle_lay)
    except SurgsimError as exc:
        parser.error(str(exc))
    if not (math.isfinite(args.aim_winds) and args.aim_winds >= 0):
        parser.error(f"--aim-winds: expected a distance >= 0 (mm), got {args.aim_winds}")
    policy = _policy(args)
    last = args.first + args.episodes - 1
    if args.one_shot_seed is not None and not args.first <= args.one_shot_seed <= last:
        parser.error(f"--one-shot-seed: expected a recorded seed, {args.first}..{last}")
    for folder in (args.out, args.work):
        if folder.exists() and any(folder.iterdir()) and not (args.force or args.reuse):
            parser.error(f"{folder} exists and is not empty; pass --force to overwrite")
    clock = time.perf_counter()
    log: list[str] = []
    summary = _record(args, log)
    episodes = summary["per_episode"]
    good = [e for e in episodes if e["success"]]
    print(f"{len(good)}/{len(episodes)} demonstrations tied the square knot and held", flush=True)
    if not good:
        raise SystemExit("make_knot_skill: no successful demonstration to learn from")
    config = ["--config", str(args.config)] if args.config is not None else []
    one_shot = args.work / "one_shot"
    if args.one_shot_seed is None:
        chosen = good[:1]
    else:
        chosen = [e for e in good if e["seed"] == args.one_shot_seed]
    if not chosen:
        raise SystemExit(
            f"make_knot_skill: --one-shot-seed {args.one_shot_seed}: expected one of the seeds "
            f"that tied and held, {[e['seed'] for e in good]}"
        )
    _surgsim(["learn", chosen[0]["file"], "--out", str(one_shot), "--force", *config], log)
    one_ref = _finish_skill(one_shot, chosen, policy)
    if args.out.exists():
        shutil.rmtree(args.out)  # no stale files of an earlier skill
    _surgsim(["learn", *[e["file"] for e in good], "--out", str(args.out), "--force", *config], log)
    ref = _finish_skill(args.out, good, policy)
    checks: dict[str, dict] = {}
    work = args.work
    if not args.no_checks:
        runs = [
            ("one-shot skill: its reference demonstration replayed", one_shot, True),
            ("one-shot skill", one_shot, False),
            ("skill: its reference demonstration replayed", args.out, True),
            ("skill", args.out, False),
        ]
        if ref["seed"] == one_ref["seed"]:
            runs.pop(2)  # the same demonstration as the one-shot skill's
        for k, (name, folder, replay) in enumerate(runs):
            cache = work / f"check_{k}_{_identity(folder)}.json"
            checks[name] = _step(_own_scene(folder, replay), log, cache, args.reuse, "result")
    evals: dict[str, dict] = {}
    plan = [
        ("skill", args.out, args.eval, "issue", False),
        ("skill, demonstrations' family", args.out, args.eval_demos, "demos", False),
        ("one-shot skill, demonstrations' family", one_shot, args.eval_one_shot, "demos", False),
        ("reference demonstration replayed, demonstrations' family", args.out, args.eval_replay,
         "demos", True),
    ]  # fmt: skip
    for k, (name, folder, n, family, replay) in enumerate(plan):
        if n:
            cmd = _eval(folder, n, args.eval_seed, family, replay)
            cache = work / f"eval_{k}_{family}_{n}_{args.eval_seed}_{_identity(folder)}.json"
            evals[name] = _step(cmd, log, cache, args.reuse, None)
    _write_readme(args, summary, good, ref, one_ref, checks, evals, log, policy)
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
    checks: dict[str, dict], evals: dict[str, dict], log: list[str], policy: dict[str, float],
) -> None:  # fmt: skip
    recorded = [e["seed"] for e in summary["per_episode"]]
    seeds = f"{min(recorded)}..{max(recorded)}" if len(recorded) > 1 else str(recorded[0])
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
        f"(tissue yaw +-25 deg and position +-5 mm, tremor and timing drawn per seed"
        + (
            f"; the expert tried each throw up to {args.tries} times in the simulator and kept "
            "the first that read right, `surgsim.tasks.lookahead`"
            if args.tries > 1
            else ""
        )
        + f"); read: {knots}; {summary['successes']} square and held.",
        f"- Learned from those {len(good)} (seeds {', '.join(str(e['seed']) for e in good)}) "
        f"with `surgsim learn` ({'default LearningConfig' if args.config is None else args.config}"
        f"); the policy replays the sequence of seed {ref['seed']}, whose plan is "
        f"`reference.npz` and stitch pose `fixtures.json`; `policy.json` = {policy}.",
        f"- The one-shot skill (`{args.work / 'one_shot'}`, not shipped) is learned from seed "
        f"{one_ref['seed']} alone.",
        "",
    ]
    if checks:
        lines += ["Rolled out in the scene each was demonstrated in (`--own-scene`):", ""]
        lines += [f"- {name}: {_verdict(r)}" for name, r in checks.items()]
        lines.append("")
    if evals:
        from surgsim.provenance import software_versions

        v = software_versions()
        lines += [
            f"Evaluated with `surgsim eval --backend light` (commands above; MuJoCo {v['mujoco']},"
            f" surgsim {v['surgsim']}):",
            "",
        ]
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
