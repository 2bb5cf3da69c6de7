"""Tie the scripted square knot in the light scene and write its video for the README.

    MUJOCO_GL=egl .venv/bin/python scripts/render_light_knot.py [--seed 0]

Fixed tissue pose (the light scene's default), the plan's variation drawn from ``--seed``. The
overview camera is rendered every 1/15 s of simulated time and played at 30 fps (twice real
time) into ``docs/light_square_knot.mp4``; the last frame goes to
``docs/img/light_square_knot.png``. It prints the knot read after the jaws open and the thread
settles. A video of a seed that does not tie says so in its printout; keep the one that does.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def main() -> None:
    os.environ.setdefault("MUJOCO_GL", "egl")  # a script, not library code: it may choose
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    import imageio_ffmpeg
    import mediapy
    import numpy as np

    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())  # the wheel's ffmpeg, as surgsim.render

    from surgsim.render import FrameRenderer
    from surgsim.scoring import score_knot
    from surgsim.sim.light import LightScene
    from surgsim.tasks.mocap import open_jaws, rest, tie_scripted
    from surgsim.tasks.scripted import KnotParams

    scene = LightScene()
    every = round(1.0 / 15.0 / scene.model.opt.timestep)
    frames: list[np.ndarray] = []
    with FrameRenderer(scene.model, "overview", width=480, height=360) as renderer:

        def grab(k: int) -> None:
            if k % every == 0:
                frames.append(renderer.render(scene.data))

        tie_scripted(scene, KnotParams(throws=("half", "half"), seed=args.seed), on_step=grab)
        open_jaws(scene)  # and let the thread settle
        rest(scene, 1.0)
        frames.extend([renderer.render(scene.data)] * 30)
    report = score_knot(scene.thread_points())
    (DOCS / "img").mkdir(parents=True, exist_ok=True)
    mediapy.write_video(DOCS / "light_square_knot.mp4", frames, fps=30)
    mediapy.write_image(DOCS / "img" / "light_square_knot.png", frames[-1])
    print(f"seed {args.seed}: {report.name} ({report.knot_type}), {len(frames)} frames")
    print(f"wrote {DOCS / 'light_square_knot.mp4'} and {DOCS / 'img' / 'light_square_knot.png'}")


if __name__ == "__main__":
    main()
