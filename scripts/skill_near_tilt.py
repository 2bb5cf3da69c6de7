"""A one-shot skill learned in a tilted scene, rolled out in scenes tilted nearly as much.

    .venv/bin/python scripts/skill_near_tilt.py --episode 0 --scenes 12 --radius 0.01 \\
        --work out/skill_near_tilt --workers 2 [--force]

``skills/knot`` replays a demonstration recorded on level tissue. Over the first 20 scenes of
``surgsim eval --seed 0`` it ties 16 with the tilt zeroed (``--rot-range 0 0 0.3``), 16 with
the tilt drawn within +-0.01 rad and 10 within +-0.03 rad: the gravity it meets in the tissue's
frame must stay within about a degree of its demonstration's. This script asks whether the
same holds around a tilted demonstration, which a library of demonstrations over the tilts
would need:

1. The looking-ahead expert (``--tries`` per throw) ties the knot in the tissue pose of episode
   ``--episode`` of ``surgsim eval --seed 0`` (the right gripper at its home, no start
   offset), and the demonstration is saved under ``--work``.
2. A one-shot skill is learned from it (``--work``/skill, made rollout-ready as
   ``scripts/make_knot_skill.py`` makes its skills: reference, stitch pose, policy).
3. ``--scenes`` scenes near that pose: the tissue turned by up to the eval's 0.3 rad about
   the world's vertical (which leaves the tissue's slope as it was), tilted further by a
   rotation vector in the tissue's plane drawn uniformly in a disc of ``--radius`` rad, moved
   as the eval moves the stitch (+-1 cm, +-5 mm in height) and with the right gripper started
   up to 5 mm off, seeded by ``--seed``. The one-shot skill and ``--control`` (``skills/knot``)
   are rolled out in each and scored as ``surgsim eval`` scores (``run_episode``).

One JSON line per scene, then the totals.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from functools import partial
from pathlib import Path

import numpy as np


def record_and_learn(episode: int, tries: int, work: Path, force: bool = False) -> dict:
    """Steps 1-2: the demonstration in episode ``episode``'s tissue pose and its skill, written
    under ``work`` (over earlier ones only with ``force``)."""
    from surgsim.demonstration import save_demonstration
    from surgsim.evaluation import EvalConfig, draw_episode
    from surgsim.learning import learn_skill
    from surgsim.pipeline import KNOT_POLICY, finish_skill
    from surgsim.sim.light import LightConfig
    from surgsim.tasks.mocap import tie_light_knot

    spec = draw_episode(0, episode, EvalConfig())
    config = LightConfig(stitch_pos=spec.tissue_pos, stitch_quat=spec.tissue_quat)
    result = tie_light_knot(episode, config=config, tries=tries, progress=False)
    work.mkdir(parents=True, exist_ok=True)
    demo = save_demonstration(result.demonstration, work / "demonstration.npz", force=force)
    summary = {"episode": episode, "slope": list(spec.slope), **result.summary()}
    if result.success:
        skill = learn_skill(result.demonstration)
        folder = skill.save(work / "skill", force=force)
        finish_skill(folder, demo, result.stitch_pos, result.stitch_quat, KNOT_POLICY)
    return summary


def near_scenes(episode: int, count: int, radius: float, seed: int) -> list:
    """Step 3's scenes (EpisodeSpec, indices 0..count-1)."""
    from scipy.spatial.transform import Rotation

    from surgsim.evaluation import EpisodeSpec, EvalConfig, draw_episode

    eval_cfg = EvalConfig()
    base = draw_episode(0, episode, eval_cfg)
    w, x, y, z = base.tissue_quat
    tissue = Rotation.from_quat([x, y, z, w])
    out = []
    for i in range(count):
        rng = np.random.default_rng([seed, i])
        yaw = Rotation.from_rotvec([0.0, 0.0, rng.uniform(-1, 1) * eval_cfg.rot_range[2]])
        r, phi = radius * np.sqrt(rng.uniform()), rng.uniform(0, 2 * np.pi)
        tilt = Rotation.from_rotvec([r * np.cos(phi), r * np.sin(phi), 0.0])  # tissue frame
        q = (yaw * tissue * tilt).as_quat()
        nominal = np.asarray(draw_episode(seed, i, eval_cfg).tissue_pos)  # the eval's position
        direction = rng.normal(size=3)
        offset = (
            direction / np.linalg.norm(direction) * eval_cfg.start_offset * rng.uniform() ** (1 / 3)
        )
        out.append(
            EpisodeSpec(
                index=i,
                seed=seed,
                tissue_pos=tuple(float(v) for v in nominal),
                tissue_quat=(float(q[3]), float(q[0]), float(q[1]), float(q[2])),
                start_offset=tuple(float(v) for v in offset),
                obstacle=None,
            )
        )
    return out


def _roll(spec, skills: Sequence[str]) -> dict:
    from surgsim.evaluation import EvalConfig
    from surgsim.evaluation.runner import run_episode

    row: dict = {"index": spec.index, "slope": [round(v, 4) for v in spec.slope]}
    for name in skills:
        r = run_episode(name, spec.seed, spec.index, EvalConfig(), spec=spec)
        row[name] = {"success": bool(r.success), "knot": r.knot_name, "failure": r.failure}
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episode", type=int, default=0, help="eval seed 0's episode (0)")
    parser.add_argument("--tries", type=int, default=4, help="the expert's tries per throw (4)")
    parser.add_argument("--scenes", type=int, default=12, help="scenes near its tilt (12)")
    parser.add_argument("--radius", type=float, default=0.01, help="extra tilt, rad (0.01)")
    parser.add_argument("--seed", type=int, default=100, help="seed of those scenes (100)")
    parser.add_argument("--control", default="skills/knot", help="the skill compared with")
    parser.add_argument("--work", type=Path, default=Path("out/skill_near_tilt"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--force", action="store_true", help="overwrite an earlier --work run")
    args = parser.parse_args(argv)
    for name, least in (("episode", 0), ("tries", 1), ("scenes", 1), ("seed", 0), ("workers", 1)):
        if getattr(args, name) < least:
            parser.error(f"--{name}: expected >= {least}, got {getattr(args, name)}")
    if not np.isfinite(args.radius) or not 0 <= args.radius <= 0.2:
        parser.error(f"--radius: expected 0 .. 0.2 rad, got {args.radius}")
    if not (Path(args.control) / "skill.json").is_file():
        parser.error(f"--control: {args.control} is not a skill folder (no skill.json)")
    earlier = [p for p in (args.work / "demonstration.npz", args.work / "skill") if p.exists()]
    if earlier and not args.force:
        parser.error(f"--work: {earlier[0]} exists; give --force to overwrite it")
    demo = record_and_learn(args.episode, args.tries, args.work, args.force)
    print(json.dumps({"demonstration": demo}), flush=True)
    if not demo["success"]:
        print(f"episode {args.episode}: the expert did not tie it; no skill", file=sys.stderr)
        return 1
    skills = [str(args.work / "skill"), args.control]
    scenes = near_scenes(args.episode, args.scenes, args.radius, args.seed)
    rows = []
    with ProcessPoolExecutor(args.workers) if args.workers > 1 else nullcontext() as pool:
        roll = partial(_roll, skills=skills)
        for row in map(roll, scenes) if pool is None else pool.map(roll, scenes):
            rows.append(row)
            print(json.dumps(row), flush=True)
    print(
        json.dumps(
            {
                "scenes": len(rows),
                "radius": args.radius,
                **{f"tied_{Path(s).name}": sum(r[s]["success"] for r in rows) for s in skills},
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
