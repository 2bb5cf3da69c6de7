"""``surgsim rollout``: one episode of a skill in a randomised scene, scored, optionally filmed."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from surgsim.provenance import software_versions

COMMAND = "rollout"
HELP = "roll a learned skill out once in a randomised scene and score the knot"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "skill", type=Path, metavar="SKILL", help="skill folder (optionally with reference.npz)"
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="S",
        help="scene seed (episode 0 of evaluation seed S)",
    )
    parser.add_argument("--obstacle", action="store_true", help="put an obstacle near the tissue")
    parser.add_argument(
        "--own-scene",
        action="store_true",
        help="the scene the skill was demonstrated in (its fixtures.json stitch pose, no "
        "obstacle, no start offset) instead of a drawn one",
    )
    parser.add_argument(
        "--replay",
        action="store_true",
        help="roll out the skill's reference demonstration (reference.npz) moved rigidly with "
        "the stitch instead of the skill: the control experiment",
    )
    parser.add_argument(
        "--backend",
        choices=("robot", "light"),
        default="robot",
        help="robot: full scene (default); light: mocap grippers",
    )
    parser.add_argument("--target", default="square", help="knot that counts as success")
    parser.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="SECONDS",
        help="cut the plan after this simulated time",
    )
    parser.add_argument(
        "--video",
        type=Path,
        default=None,
        metavar="FILE.mp4",
        help="film the overview camera at 30 frames/s",
    )
    parser.add_argument("--force", action="store_true", help="overwrite --video")
    parser.add_argument("--no-pull-test", action="store_true", help="skip the security pull test")
    parser.add_argument(
        "--no-topoly",
        action="store_true",
        help="read knots with the built-in invariants only (faster start per worker)",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    from surgsim.errors import SurgsimError
    from surgsim.evaluation import EvalConfig, draw_episode, load_policy, own_scene, run_episode

    if args.seed < 0:
        raise SurgsimError(f"--seed: expected an integer >= 0, got {args.seed}")
    if args.video is not None:
        if args.video.suffix.lower() != ".mp4":
            raise SurgsimError(f"--video: expected a .mp4 file name, got {args.video}")
        if args.video.exists() and not args.force:
            raise SurgsimError(f"--video: {args.video} exists; pass --force to overwrite it")
    if args.own_scene and args.obstacle:
        raise SurgsimError("--own-scene and --obstacle: the demonstrated scene has no obstacle")
    # A bad skill folder fails here, naming the file and field.
    load_policy(args.skill, replay=args.replay)
    config = EvalConfig(
        backend=args.backend,
        target=args.target,
        time_limit=args.time_limit,
        obstacle_fraction=1.0 if args.obstacle else 0.0,
        use_topoly=not args.no_topoly,
        pull_test=not args.no_pull_test,
    )
    spec = own_scene(args.skill) if args.own_scene else draw_episode(args.seed, 0, config)
    frames: list = []
    holder: dict = {}

    def on_frame(model, data) -> None:
        from surgsim.render import FrameRenderer

        if "renderer" not in holder:
            holder["renderer"] = FrameRenderer(model, "overview", shadows=False)
        frames.append(holder["renderer"].render(data))

    try:
        result = run_episode(
            args.skill,
            args.seed,
            0,
            config,
            on_frame=on_frame if args.video else None,
            replay=args.replay,
            spec=spec,
        )
    finally:
        if "renderer" in holder:
            holder["renderer"].close()
    if args.video is not None and frames:
        import imageio_ffmpeg
        import mediapy

        # The ffmpeg executable shipped in the imageio-ffmpeg wheel (no system ffmpeg needed).
        mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
        args.video.parent.mkdir(parents=True, exist_ok=True)
        mediapy.write_video(str(args.video), frames, fps=30)
    out = {
        "scene": spec.as_dict(),
        "result": result.as_dict(),
        "video": None if args.video is None else str(args.video),
        "versions": software_versions(),
    }
    if args.json:
        json.dump(out, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        r = result
        verdict = "succeeded" if r.success else f"failed ({r.failure}: {r.message})"
        what = "replay of the demonstration of" if args.replay else "rollout of"
        where = "its own scene" if args.own_scene else f"seed {args.seed}"
        print(
            f"{what} {args.skill} ({where}, {'with' if spec.obstacle else 'no'} obstacle): "
            f"{verdict}"
        )
        print(
            f"knot: {r.knot_name or 'none'} {r.knot_type}, held {r.held}, "
            f"slack {1e3 * r.slack:.1f} mm, {r.wall_seconds:.0f} s wall"
        )
        if r.winds_aimed or r.throws_retried:
            print(
                f"closed loop: {r.winds_aimed} wind(s) aimed, {r.throws_retried} throw(s) "
                "made again"
            )
        if args.video is not None:
            print(f"video: {args.video}")
    return 0
