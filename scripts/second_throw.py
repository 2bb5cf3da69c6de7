"""Watch the scripted knot's second throw: how the tail winds about the long end, and whether
the thread passes through itself.

    .venv/bin/python scripts/second_throw.py --seed 4 [--plot out/second_throw_4.png]

Runs the open-loop scripted tie of ``python -m surgsim.tasks.mocap`` for one seed (its tissue
pose and variation) up to the end of the second throw. From the second throw's lift on it
samples, every 0.25 s of plan time, the Gauss linking integral between the tail and the long
end, each taken from the tissue to the vertex its jaws hold
(:func:`surgsim.scoring.gauss_linking`), and the knot read (:func:`surgsim.scoring.score_knot`)
on the whole thread and on the thread between the jaws;
through the pull and tighten it takes the thread's closest approach to itself at every physics
step (:func:`surgsim.scoring.closest_approach`; below the thread's 0.8 mm diameter by more
than the contacts' give, the thread would be passing through itself). As the wind begins it
notes where the long end lies: its height over the pad where it crosses the planned wind
circle's plane, and the tail vertices it lies on (``at_wind_start``; on the seeds that fail,
the long end lies on the tail's slack there). It prints one JSON object; ``--plot`` draws the
linking against time with the phases marked, and the thread as the wind begins, from above and
from the side (stitch frame; the long-end vertices lying on the tail circled, the tail vertices
under them crossed).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument(
        "--plot",
        type=Path,
        default=None,
        help="PNG: the linking over time, the thread at the wind's start",
    )
    args = parser.parse_args()

    from surgsim.control.so3 import quat_to_mat
    from surgsim.scoring import closest_approach, gauss_linking, score_knot
    from surgsim.sim.light import LightScene
    from surgsim.tasks.mocap import (
        execute_plan,
        held_thread_vertex,
        light_knot_plan,
        long_end_offset,
        varied_config,
    )
    from surgsim.tasks.scripted import KnotParams, wrap_circle

    scene = LightScene(varied_config(args.seed))
    knot = light_knot_plan(scene, KnotParams(seed=args.seed))
    phases = {p.name: p for p in knot.phases}
    end = min(phases["throw1/dwell_tight"].end, float(knot.plan.arms["left"].t[-1]))
    entry, exit_ = scene.suture.held_vertices[0], scene.suture.held_vertices[-1]
    dt = scene.model.opt.timestep
    radius = scene.suture.config.radius

    def at_wind_start() -> tuple[dict[str, object], dict[str, np.ndarray | int]]:
        """Where the long end lies as the wind begins: its height over the pad where it
        crosses the planned circle's plane, and the tail vertices it lies on; and, for the
        plot, the thread (stitch frame, m), the left jaws' vertex and the circle's centre."""
        rot = quat_to_mat(np.asarray(knot.params.stitch_quat, dtype=float))
        local = (scene.thread_points() - np.asarray(knot.params.stitch_pos)) @ rot
        centre = rot.T @ (wrap_circle(knot.params, 1)[0] - np.asarray(knot.params.stitch_pos))
        offset = long_end_offset(scene, knot.params, 1)
        left = held_thread_vertex(scene, "left")
        left = len(local) - 1 if left is None else left
        # Beyond the first knot's loop (its 10 vertices past the exit), up to the left jaws.
        long_end = range(exit_ + 10, left + 1)
        tail = local[: entry + 1]
        on_tail = []
        for i in long_end:
            gap = np.linalg.norm(tail[:, :2] - local[i, :2], axis=1)
            j = int(np.argmin(gap))
            # A tail vertex within a thread diameter sideways and below: the long end lies on it.
            if gap[j] < 2 * radius and tail[j, 2] < local[i, 2] - radius:
                on_tail.append([i, j, round(1e3 * float(local[i, 2]), 2)])
        report = {
            "long_end_height_at_wrap_mm": None
            if offset is None
            else round(1e3 * float(centre[2] + offset[2]), 2),
            "long_end_on_tail": on_tail,
        }
        return report, {"local": local, "left": left, "centre": centre}

    def sample(t: float) -> dict[str, object]:
        """Linking of the tail and the long end (each from the tissue to its jaws; the long
        end to the needle when the left jaws hold no thread) and the knots read."""
        pts = scene.thread_points()
        right = held_thread_vertex(scene, "right") or 0
        left = held_thread_vertex(scene, "left")
        left = len(pts) - 1 if left is None else left
        return {
            "t": round(t, 2),
            "phase": next(p.name for p in knot.phases if p.start <= t < p.end),
            "linking": round(gauss_linking(pts[right : entry + 1], pts[exit_ : left + 1]), 3),
            "knot": score_knot(pts).knot_type,
            # The thread between the jaws only: what the hands' strands tie, without the long
            # end's free part beyond the left jaws.
            "knot_between_jaws": score_knot(pts[right : left + 1]).knot_type,
        }

    start = phases["throw1/lift"].start
    pull = phases["throw1/pull"].start
    execute_plan(scene, knot.plan, until=start, progress=False)
    closest = {"distance_mm": np.inf, "t": None}

    def watch(k: int) -> None:
        if (k + 1) * dt >= pull:
            a = closest_approach(scene.thread_points())
            if a.distance * 1e3 < closest["distance_mm"]:
                closest.update(distance_mm=a.distance * 1e3, t=round((k + 1) * dt, 3))

    series = []
    since = start
    wind = phases["throw1/wind"].start
    wind_start: dict[str, object] = {}
    shape: dict[str, np.ndarray | int] = {}  # the thread at the wind's start, for the plot
    for t in np.arange(start + 0.25, end, 0.25):
        if since < wind <= t:
            execute_plan(scene, knot.plan, since=since, until=wind, progress=False)
            since = wind
            wind_start, shape = at_wind_start()
        execute_plan(scene, knot.plan, since=since, until=float(t), progress=False, on_step=watch)
        since = float(t)
        series.append(sample(float(t)))
    report = {
        "seed": args.seed,
        "linking_at_lift": series[0]["linking"],
        "linking_at_wind_end": next(
            s["linking"] for s in reversed(series) if s["t"] <= phases["throw1/wind"].end
        ),
        "linking_at_end": series[-1]["linking"],
        "knot_at_end": series[-1]["knot"],
        "at_wind_start": wind_start,
        "closest_approach_in_pull_mm": round(closest["distance_mm"], 3),
        "closest_approach_at_s": closest["t"],
        "series": series,
    }
    print(json.dumps(report))
    if args.plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(9, 6.4))
        ax = fig.add_subplot(2, 1, 1)
        ax.plot([s["t"] for s in series], [s["linking"] for s in series], "-o", ms=3)
        for p in knot.phases:
            kind = p.name.split("/")[-1]
            if p.name.startswith("throw1/") and p.start >= start and not kind.startswith("dwell"):
                ax.axvline(p.start, color="0.8", lw=0.8)
                ax.text(p.start, ax.get_ylim()[1], kind, fontsize=7, va="top")
        ax.set_xlim(start, end)
        ax.set_xlabel("plan time (s)")
        ax.set_ylabel("linking, tail / long end")
        ax.set_title(f"seed {args.seed}: second throw, knot at its end {series[-1]['knot']}")
        # The thread as the wind begins, in the stitch frame: from above and from the side.
        pts, left = 1e3 * np.asarray(shape["local"]), int(shape["left"])
        centre = 1e3 * np.asarray(shape["centre"])
        views = ((1, "from above", "y (mm)", (-20, 8)), (2, "from the side", "z (mm)", (-1, 10)))
        for col, (b, title, ylabel, ylim) in enumerate(views):
            a = 0  # the stitch frame's x on the horizontal axis
            ax = fig.add_subplot(2, 2, 3 + col)
            ax.plot(pts[: entry + 1, a], pts[: entry + 1, b], "-", color="tab:red", label="tail")
            ax.plot(pts[entry : exit_ + 1, a], pts[entry : exit_ + 1, b], "-k", label="bite")
            ax.plot(
                pts[exit_ : left + 1, a], pts[exit_ : left + 1, b], "-", color="tab:blue",
                label="long end to the left jaws",
            )  # fmt: skip
            ax.plot(centre[a], centre[b], "+", color="0.3", ms=9, label="planned wrap's centre")
            for i, j, _ in wind_start["long_end_on_tail"]:  # type: ignore[union-attr]
                ax.plot(*pts[i, [a, b]], "o", mfc="none", color="tab:blue", ms=7)
                ax.plot(*pts[j, [a, b]], "x", color="tab:red", ms=6)
            ax.set_xlim(-30, 10)
            ax.set_ylim(*ylim)
            ax.set_aspect("equal")
            ax.grid(alpha=0.3)
            ax.set_xlabel("x (mm)")
            ax.set_ylabel(ylabel)
            ax.set_title(f"at the wind's start, {title}", fontsize=9)
            if col == 0:
                ax.legend(fontsize=7, loc="lower right")
        fig.tight_layout()
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
