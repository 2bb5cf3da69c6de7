"""How the thread lies on a tilted tissue pad: its drift over the pad with the grippers still.

    .venv/bin/python scripts/thread_on_slope.py --episode 1
    .venv/bin/python scripts/thread_on_slope.py --episode 1 --pad-condim 6
    .venv/bin/python scripts/thread_on_slope.py --episode 1 --gravity-with-tissue
    .venv/bin/python scripts/thread_on_slope.py --free-rod --slope 0.1

With ``--episode N`` the light scene of episode ``N`` of ``surgsim eval --seed 0`` (its tissue
tilted as drawn) starts in the paper's start state and rests for ``--seconds`` with both
grippers where they start; every 0.1 s it prints how far the tail's end and the most-moved
vertex of the tail have drifted in the tissue plane (mm, the stitch frame's x and y).
``--gravity-with-tissue`` turns gravity with the tissue (the level scene, turned).

``--pad-condim 6`` gives the thread's contacts with the pad rolling friction
(:func:`surgsim.sim.light.resist_rolling_on_pad`: MuJoCo's condim 6 for those contacts
only). Each thread edge carries a twist hinge (MuJoCo's rod), and with condim 3 only that
hinge's inertia and the rod's twist stiffness resist rolling: a thread lying across the slope
rolls down it, the free rod without end.

``--free-rod`` puts a straight 75 mm rod of the suture's material (41 vertices, 10 % of its weight
acting, as in the scene) alone on a pad tilted by ``--slope`` (rise over run), once lying
across the slope and once along it, and prints its largest in-plane drift.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np


def scene_drift(
    episode: int, seconds: float, pad_condim: int, gravity_with_tissue: bool
) -> list[tuple[float, float, float]]:
    """(time s, tail end's drift mm, the tail's largest drift mm) every 0.1 s, in the pad plane."""
    from surgsim.evaluation import EvalConfig, draw_episode
    from surgsim.evaluation.backends import light_config
    from surgsim.policy.fixtures import quat_wxyz_to_matrix
    from surgsim.sim.light import LightScene, resist_rolling_on_pad

    spec = draw_episode(0, episode, EvalConfig())
    config = light_config(spec)
    frame = quat_wxyz_to_matrix(spec.tissue_quat)
    if gravity_with_tissue:
        turned = frame @ np.asarray(config.gravity)
        config = dataclasses.replace(config, gravity=tuple(float(v) for v in turned))
    scene = LightScene(config)
    if pad_condim == 6:
        resist_rolling_on_pad(scene)
    tail = slice(0, scene.suture.held_vertices[0])
    start = scene.thread_points()
    rows = []
    per_row = round(0.1 / scene.model.opt.timestep)
    for k in range(round(seconds / 0.1)):
        scene.step(per_row)
        moved = ((scene.thread_points() - start) @ frame)[tail, :2]
        size = np.linalg.norm(moved, axis=1) * 1e3
        rows.append((round((k + 1) * 0.1, 3), float(size[0]), float(size.max())))
    return rows


def rod_drift(slope: float, seconds: float, across: bool) -> float:
    """Largest in-plane drift (mm) of a free straight rod of the suture's material resting
    ``seconds`` on a pad tilted by ``slope``, lying across the slope or along it."""
    import mujoco

    from surgsim.sim.suture import SutureConfig, set_solver_options, thread_flexcomp

    cfg = SutureConfig()
    n = 41
    points = np.stack([np.linspace(-0.0375, 0.0375, n), np.zeros(n), np.full(n, cfg.radius)], 1)
    tilt = float(np.arctan(slope))
    euler = f"{tilt} 0 0" if across else f"0 {tilt} 0"  # about the rod's axis, or across it
    xml = f"""<mujoco><worldbody><body name="pad" euler="{euler}">
      <geom type="box" size="0.07 0.06 0.005" pos="0 0 -0.005" friction="{cfg.friction}"/>
      {thread_flexcomp(cfg, points)}
    </body></worldbody></mujoco>"""
    spec = mujoco.MjSpec.from_string(xml)
    set_solver_options(spec)
    m = spec.compile()
    d = mujoco.MjData(m)
    vertices = [b for b in range(m.nbody) if m.body(b).name.startswith("thread_")]
    m.body_gravcomp[vertices] = 1.0 - cfg.weight_fraction
    mujoco.mj_forward(m, d)
    start = d.xpos[vertices].copy()
    frame = d.xmat[m.body("pad").id].reshape(3, 3)
    for _ in range(round(seconds / m.opt.timestep)):
        mujoco.mj_step(m, d)
    return float(np.abs((d.xpos[vertices] - start) @ frame)[:, :2].max() * 1e3)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episode", type=int, default=1, help="episode of eval --seed 0 (1)")
    parser.add_argument("--seconds", type=float, default=1.0, help="how long it rests (1 s)")
    parser.add_argument("--pad-condim", type=int, choices=(3, 6), default=3)
    parser.add_argument("--gravity-with-tissue", action="store_true")
    parser.add_argument("--free-rod", action="store_true", help="a free rod instead of the scene")
    parser.add_argument("--slope", type=float, default=0.1, help="with --free-rod (0.1)")
    args = parser.parse_args(argv)
    if not np.isfinite(args.seconds) or not 0 < args.seconds <= 60:
        parser.error(f"--seconds: expected a duration in (0, 60] s, got {args.seconds}")
    if args.episode < 0:
        parser.error(f"--episode: expected an index >= 0, got {args.episode}")
    if not np.isfinite(args.slope) or not 0 <= args.slope <= 0.5:
        parser.error(f"--slope: expected a rise over run in [0, 0.5], got {args.slope}")
    if args.free_rod:
        for across in (True, False):
            drift = rod_drift(args.slope, args.seconds, across)
            side = "across the slope" if across else "along the slope"
            print(f"free rod {side}, slope {args.slope}: {drift:.3f} mm in {args.seconds} s")
        return 0
    for t, end, most in scene_drift(
        args.episode, args.seconds, args.pad_condim, args.gravity_with_tissue
    ):
        print(f"{t:4.1f} s  tail end {end:.3f} mm  tail at most {most:.3f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
