"""``surgsim demo``: the main job, on defaults shipped in the repo.

Default (``make demo``): the whole loop in the light scene (:func:`surgsim.pipeline.knot_demo`):
the scripted expert ties the square knot for a few seeds, the skill is learned from the
demonstrations that tied and held, rolled out through the flow in a new randomised scene with
an obstacle, filmed (stereo endoscope above the overview) and scored; video, plots and a JSON
report go under ``--out``.

``--synthetic``: the learning pipeline alone on synthetic demonstrations (fixed seed) ->
learned skill -> Fig. 5 and a flow-field plot and a JSON report.

``--scripted``: the scripted square knot tied by the robots in the default scene, through the
operational-space controllers (``surgsim.tasks.robot``); writes a video (the endoscope's stereo
pair above the overview camera) and prints the knot's score.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from surgsim.provenance import software_versions

COMMAND = "demo"
HELP = "the main job: record the scripted knot, learn it, roll it out in a new scene, film it"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, default=Path("out"), help="output folder (out)")
    parser.add_argument("--force", action="store_true", help="overwrite earlier demo output")
    parser.add_argument(
        "--seed",
        type=int,
        default=None,
        help="with --synthetic, the seed of the synthetic demos (0); with --scripted, the episode "
        "(tissue pose and plan variation as in surgsim record; 0: the default scene)",
    )
    parser.add_argument(
        "--demos", type=int, default=None, help="with --synthetic: how many demonstrations (5)"
    )
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument(
        "--demo-seeds",
        default=None,
        help="seeds of the scripted demonstrations, comma-separated (0,1: seeds that tie)",
    )
    parser.add_argument(
        "--mirrored-seeds",
        default=None,
        help="seeds of the mirrored hand's demonstrations, comma-separated ('' for none; 0,1)",
    )
    parser.add_argument(
        "--scene-seed",
        type=int,
        default=None,
        help="seed of the new scene the skill is rolled out in (1)",
    )
    parser.add_argument(
        "--workers", type=int, default=None, help="processes recording the demos (2)"
    )
    parser.add_argument(
        "--synthetic",
        action="store_true",
        help="only the learning pipeline, on synthetic demonstrations (--seed, --demos)",
    )
    parser.add_argument(
        "--scripted",
        action="store_true",
        help="tie the scripted square knot on the robots in the default scene, write a video "
        "and print the score",
    )
    parser.add_argument(
        "--video",
        type=Path,
        default=None,
        help="with --scripted: the .mp4 to write (default OUT/scripted_knot.mp4)",
    )
    parser.add_argument(
        "--no-pull-test", action="store_true", help="with --scripted: skip the security pull test"
    )


def run(args: argparse.Namespace) -> int:
    from surgsim.errors import SurgsimError

    if args.scripted and args.synthetic:
        raise SurgsimError("--scripted and --synthetic: choose one")
    # Options of one mode given in another are refused, not ignored.
    knot_only = {"--demo-seeds": args.demo_seeds, "--mirrored-seeds": args.mirrored_seeds,
                 "--scene-seed": args.scene_seed, "--workers": args.workers}  # fmt: skip
    misplaced = [name for name, v in knot_only.items() if v is not None]
    if (args.scripted or args.synthetic) and misplaced:
        raise SurgsimError(f"{misplaced[0]}: only for the knot demo (without --synthetic)")
    if args.demos is not None and not args.synthetic:
        raise SurgsimError("--demos: only with --synthetic")
    if args.seed is not None and not (args.synthetic or args.scripted):
        raise SurgsimError("--seed: only with --synthetic or --scripted (the knot demo takes "
                           "--demo-seeds and --scene-seed)")  # fmt: skip
    args.seed = 0 if args.seed is None else args.seed
    args.demos = 5 if args.demos is None else args.demos
    if args.scripted:
        return _run_scripted(args)
    if args.video is not None:
        raise SurgsimError("--video: only with --scripted")
    if not args.synthetic:
        return _run_knot(args)
    from surgsim.cli.learn import print_table, summary
    from surgsim.demonstration import save_demonstration
    from surgsim.demonstration.synthetic import synthetic_demonstrations
    from surgsim.learning import learn
    from surgsim.pipeline import most_winding_group, plot_flow_of
    from surgsim.plots.learning import plot_learning

    if args.demos < 1:
        raise SurgsimError(f"--demos: {args.demos}, expected at least 1")
    out: Path = args.out
    demo_paths = [out / "demos" / f"synthetic_{k}.npz" for k in range(args.demos)]
    skill_dir, plot_path, report_path = out / "skill", out / "learning.png", out / "demo.json"
    flow_path = out / "flow.png"
    targets = [*demo_paths, skill_dir / "skill.json", plot_path, flow_path, report_path]
    existing = [str(p) for p in targets if p.exists()]
    if existing and not args.force:
        raise SurgsimError(
            f"--out: {out} already holds demo output ({existing[0]}, ...); pass --force"
        )
    log = sys.stderr if args.json else sys.stdout
    print(f"1. generating {args.demos} synthetic demonstrations (seed {args.seed}) ...", file=log)
    sets = synthetic_demonstrations(args.demos, seed=args.seed)
    for path, s in zip(demo_paths, sets, strict=True):
        save_demonstration(s.demonstration, path, force=args.force)
    print(f"   written to {demo_paths[0].parent}/", file=log)
    print("2. learning a skill (smoothing, decomposition, grouping) ...", file=log)
    result = learn([s.demonstration for s in sets], progress=None)
    result.skill.save(skill_dir, force=args.force)
    report = summary(result, skill_dir)
    print_table(report, log)
    print(f"   skill written to {skill_dir}/", file=log)
    print("3. drawing Fig. 5 (trajectory, significant points, spline) ...", file=log)
    plot_learning(result, plot_path, force=args.force)
    print(f"   plot written to {plot_path}", file=log)
    report["plot"] = str(plot_path)
    winding = most_winding_group(result.skill)
    print(
        f"4. replaying group {winding} (the winding loop) as a 2D flow (paper Fig. 7) ...", file=log
    )
    report["flow"] = plot_flow_of(result.skill, winding, flow_path)
    print(f"   flow field written to {flow_path}", file=log)
    report["demonstration_files"] = [str(p) for p in demo_paths]
    report["seed"] = args.seed
    report_path.parent.mkdir(parents=True, exist_ok=True)
    report_path.write_text(json.dumps(report, indent=1) + "\n")
    print(f"5. report written to {report_path}", file=log)
    if args.json:
        print(json.dumps(report, indent=1))
    return 0


VIDEO_FPS = 15  # the knot moves slowly; each frame is three CPU-rendered images


def _run_scripted(args: argparse.Namespace) -> int:
    """The scripted knot on the robots, a video and the score."""
    import dataclasses

    from surgsim.errors import SurgsimError

    video: Path = args.video if args.video is not None else args.out / "scripted_knot.mp4"
    if video.suffix.lower() != ".mp4":
        raise SurgsimError(f"--video: expected a .mp4 file name, got {video}")
    if video.exists() and not args.force:
        raise SurgsimError(f"--video: {video} exists; pass --force to overwrite it")
    from surgsim import render
    from surgsim.tasks.robot import RobotKnotConfig, build_knot_scene, episode_config, tie_knot

    render._mujoco()  # a clear error now when no OpenGL backend starts
    config = RobotKnotConfig(frame_rate=float(VIDEO_FPS))
    if args.seed:
        config = episode_config(args.seed, config)
    if args.no_pull_test:
        config = dataclasses.replace(config, security=None)
    log = sys.stderr if args.json else sys.stdout
    video.parent.mkdir(parents=True, exist_ok=True)
    # The renderers need the compiled model before tie_knot builds its own: the same config
    # builds the same model, so frames of tie_knot's data render with this one.
    model = build_knot_scene(config).model
    print(f"tying the scripted knot on the robots (seed {args.seed}) ...", file=log)
    with render.StereoOverviewVideo(model, video, fps=VIDEO_FPS) as film:
        result = tie_knot(config, on_frame=lambda _model, data: film.add(data), progress=None)
    report = {
        "video": str(video),
        "seed": args.seed,
        **result.summary(),
        "versions": software_versions(),
    }
    print(
        f"knot: {report['knot_name']} ({report['knot_type']}), held the pull test: "
        f"{report['held']}, slip: {report['slip_mm']} mm",
        file=log,
    )
    for bad in report["infeasible_phases"]:
        print(
            f"  out of the {bad['side']} instrument's reach: {bad['phase']} "
            f"({100 * bad['fraction']:.0f} % of it, jaws up to {bad['wrist_angle_deg']:.0f} deg "
            "off the shaft)",
            file=log,
        )
    if report["unstable"]:
        print(f"the simulation went unstable: {report['unstable']}", file=log)
    else:
        rms = ", ".join(f"{k} {v:.3f}" for k, v in report["trocar_error_rms_mm"].items())
        print(f"trocar error RMS (mm): {rms}", file=log)
    print(f"video written to {video}", file=log)
    if args.json:
        print(json.dumps(report, indent=1))
    return 0


def _run_knot(args: argparse.Namespace) -> int:
    """The whole loop in the light scene (:func:`surgsim.pipeline.knot_demo`)."""
    from surgsim.errors import SurgsimError
    from surgsim.pipeline import KnotDemoConfig, knot_demo

    defaults = KnotDemoConfig()

    def seeds(option: str, value: str | None, default: tuple[int, ...]) -> tuple[int, ...]:
        if value is None:
            return default
        try:
            return tuple(int(s) for s in value.split(",") if s.strip())
        except ValueError:
            raise SurgsimError(
                f"{option}: expected comma-separated integers, got {value!r}"
            ) from None

    config = KnotDemoConfig(
        demo_seeds=seeds("--demo-seeds", args.demo_seeds, defaults.demo_seeds),
        mirrored_seeds=seeds("--mirrored-seeds", args.mirrored_seeds, defaults.mirrored_seeds),
        scene_seed=defaults.scene_seed if args.scene_seed is None else args.scene_seed,
        workers=defaults.workers if args.workers is None else args.workers,
    )
    log = sys.stderr if args.json else sys.stdout
    report = knot_demo(args.out, config, force=args.force, log=log)
    if args.json:
        print(json.dumps(report, indent=1))
    return 0
