"""The whole loop in one call: record the scripted knot, learn it, roll it out in a new scene.

:func:`knot_demo` is what ``surgsim demo`` (``make demo``) runs, in the light scene (mocap
grippers; the robots cannot tie the scripted knot through the ribcage ports yet):

1. the scripted expert (:func:`surgsim.tasks.mocap.tie_light_knot`) ties the square knot for
   each demonstration seed, with the usual hand and (``mirrored_seeds``) with the mirrored
   hand, in parallel processes; its plans are the demonstrations (``surgsim-demonstration/1``
   files), and only the ones that tied the square knot and held the 1 N pull test are learned
   from;
2. learning (:func:`surgsim.learning.learn`, paper II-C 1-3) makes a skill of each hand's,
   saved with its reference demonstration and that demonstration's stitch pose, so it can be
   rolled out; the mirrored hand's goes into the usual's folder as ``mirrored/``, named by its
   ``by_fall.json`` (:class:`surgsim.policy.HandByFallPolicy`, as ``skills/knot``);
3. the skill is instantiated through the flow (:class:`surgsim.policy.SkillPolicy`) in a new
   randomised scene with an obstacle near the tissue (:func:`surgsim.evaluation.draw_episode`),
   with the hand the tissue's fall line calls for, its winds aimed at the long end
   (``aim_winds``) and each throw that has not caught made again (``retry_throws``), and
   rolled out (:func:`surgsim.evaluation.run_episode`), filmed from the
   stereo endoscope and the overview camera, and scored (knot type, the pull test,
   tightness);
4. plots: the demonstrations with their significant points and primitives (paper Fig. 5) and
   the winding primitive's flow field with its particle (Fig. 7).
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from surgsim.errors import SurgsimError
from surgsim.provenance import software_versions
from surgsim.render import EYE_SIZE

__all__ = [
    "KNOT_POLICY",
    "MIRRORED_SWING",
    "KnotDemoConfig",
    "finish_skill",
    "knot_demo",
    "most_winding_group",
    "output_files",
    "plot_flow_of",
    "record_light_demos",
]


#: PolicyConfig fields the knot skills are rolled out with (``policy.json``): every primitive
#: follows its flow's preset path, since the flow's particle strays by up to the default 3 mm
#: and the knot is lost by less.
KNOT_POLICY: dict[str, float] = {"max_deviation": 0.0005}

#: The mirrored hand's lift swings (m, one per throw; :attr:`KnotParams.lift_swing`), with its
#: first throw wound the other way (``first_wind`` -1): each swing towards the side its wind
#: starts from, as ``skills/knot/mirrored`` was recorded. Without them the mirrored tie of the
#: demo's seed 0 reads a half knot (2026-12-25).
MIRRORED_SWING: tuple[float, float] = (0.005, -0.005)


@dataclass(frozen=True)
class KnotDemoConfig:
    """What :func:`knot_demo` records, learns and rolls out.

    Attributes:
        demo_seeds: episode seeds of the scripted demonstrations (tissue pose, tremor and
            timing are drawn per seed, as ``python -m surgsim.tasks.mocap``); the defaults are
            seeds whose scripted square knot ties and holds.
        mirrored_seeds: episode seeds of the mirrored hand's demonstrations (first throw wound
            the other way, :data:`MIRRORED_SWING`), learned into the skill's ``mirrored/``; the
            rollout takes that hand where the tissue falls towards the stitch's -y
            (:class:`surgsim.policy.HandByFallPolicy`). Empty: the usual hand only.
        aim_winds: :attr:`surgsim.policy.PolicyConfig.aim_winds` of both skills (m; each
            wind aimed at the long end seen as it begins, moved at most this far; 0: open
            loop).
        retry_throws: :attr:`surgsim.policy.PolicyConfig.retry_throws` of both skills (each
            throw that has not caught once drawn run back and made again, up to this many
            times; 0: each throw once).
        scene_seed: seed of the new randomised scene the learned skill is rolled out in.
        workers: processes recording the demonstrations in parallel.
        video_fps: frames per second of the video, a divisor of 30 (episodes are filmed at 30
            simulated frames per second; each video frame renders three images).
        eye_size: (width, height) of each endoscope eye in pixels; the overview is twice that.
    """

    demo_seeds: tuple[int, ...] = (0, 1)
    mirrored_seeds: tuple[int, ...] = (0, 1)
    aim_winds: float = 0.012
    retry_throws: int = 3
    scene_seed: int = 1
    workers: int = 2
    video_fps: int = 15
    eye_size: tuple[int, int] = EYE_SIZE

    def __post_init__(self) -> None:
        if not self.demo_seeds or any(int(s) < 0 for s in self.demo_seeds):
            raise SurgsimError(
                f"KnotDemoConfig.demo_seeds: expected seeds >= 0, got {self.demo_seeds!r}"
            )
        if any(int(s) < 0 for s in self.mirrored_seeds):
            raise SurgsimError(
                f"KnotDemoConfig.mirrored_seeds: expected seeds >= 0, got {self.mirrored_seeds!r}"
            )
        if not (np.isfinite(self.aim_winds) and self.aim_winds >= 0):
            raise SurgsimError(
                f"KnotDemoConfig.aim_winds: expected a distance >= 0 (m), got {self.aim_winds!r}"
            )
        retries = self.retry_throws
        if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
            raise SurgsimError(
                f"KnotDemoConfig.retry_throws: expected a whole number >= 0, got {retries!r}"
            )
        if self.scene_seed < 0:
            raise SurgsimError(f"KnotDemoConfig.scene_seed: expected >= 0, got {self.scene_seed}")
        if self.workers < 1:
            raise SurgsimError(f"KnotDemoConfig.workers: expected >= 1, got {self.workers}")
        fps = self.video_fps
        if not (isinstance(fps, int) and 0 < fps <= 30) or 30 % fps:
            raise SurgsimError(
                f"KnotDemoConfig.video_fps: expected a divisor of 30, got {self.video_fps!r}"
            )


def output_files(out: Path, config: KnotDemoConfig) -> dict[str, Path]:
    """The files :func:`knot_demo` writes under ``out``, by role."""
    files = {f"demo_{s}": out / "demos" / f"light_{s}.npz" for s in config.demo_seeds}
    for s in config.mirrored_seeds:
        files[f"demo_mirrored_{s}"] = out / "demos" / f"light_mirrored_{s}.npz"
    files.update(skill=out / "skill" / "skill.json")
    if config.mirrored_seeds:
        files.update(mirrored_skill=out / "skill" / "mirrored" / "skill.json")
    files.update(
        learning_plot=out / "learning.png",
        flow_plot=out / "flow.png",
        video=out / "knot.mp4",
        report=out / "demo.json",
    )
    return files


def _tie(job: tuple[int, bool]) -> object:
    from surgsim.tasks.mocap import tie_light_knot
    from surgsim.tasks.scripted import KnotParams

    seed, mirrored = job
    params = KnotParams(first_wind=-1, lift_swing=MIRRORED_SWING) if mirrored else None
    return tie_light_knot(seed, params, progress=False)


def record_light_demos(
    seeds: Sequence[int], workers: int = 2, mirrored: Sequence[int] = ()
) -> list[object]:
    """The scripted square knot tied in the light scene of each seed, in ``workers`` processes:
    with the usual hand for ``seeds``, then with the mirrored hand (first throw wound the other
    way, :data:`MIRRORED_SWING`) for ``mirrored``.

    Returns:
        One :class:`surgsim.tasks.mocap.LightKnotResult` per seed, in that order.
    """
    jobs = [(int(s), False) for s in seeds] + [(int(s), True) for s in mirrored]
    if workers <= 1 or len(jobs) == 1:
        return [_tie(j) for j in jobs]
    import multiprocessing

    # Spawned, not forked: a forked child would inherit this process's OpenGL context.
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=ctx) as pool:
        return list(pool.map(_tie, jobs))


def knot_demo(
    out: Path,
    config: KnotDemoConfig | None = None,
    *,
    force: bool = False,
    log: TextIO | None = None,
) -> dict[str, object]:
    """Record, learn and roll out the square knot; write the files of :func:`output_files`.

    Args:
        out: output folder.
        config: seeds and video settings.
        force: overwrite earlier output (else a :class:`SurgsimError` names the first file).
        log: where progress lines go (default stdout).

    Returns:
        The report (also written as ``demo.json``): the demonstrations' outcomes, the skill,
        the new scene, the rollout's score, the files and the wall time of each step (s).

    Raises:
        SurgsimError: earlier output without ``force``; no demonstration tied the knot.
    """
    import dataclasses

    from surgsim.demonstration import save_demonstration
    from surgsim.evaluation import EvalConfig, draw_episode
    from surgsim.evaluation.runner import BY_FALL_NAME
    from surgsim.plots.learning import plot_learning

    cfg = config or KnotDemoConfig()
    log = log or sys.stdout
    files = output_files(out, cfg)
    # An old by_fall.json would roll an old mirrored skill out: it counts as earlier output.
    by_fall = files["skill"].parent / BY_FALL_NAME
    existing = [str(p) for p in [*files.values(), by_fall] if p.exists()]
    if existing and not force:
        raise SurgsimError(
            f"--out: {out} already holds demo output ({existing[0]}, ...); pass --force"
        )
    clock = time.perf_counter()
    timing: dict[str, float] = {}

    seeds = ", ".join(str(s) for s in cfg.demo_seeds)
    mirrored = ", ".join(str(s) for s in cfg.mirrored_seeds)
    hands = f"seeds {seeds}" + (f"; mirrored hand, seeds {mirrored}" if mirrored else "")
    print(f"1. the scripted expert ties the square knot (light scene, {hands}) ...", file=log)
    results = record_light_demos(cfg.demo_seeds, cfg.workers, cfg.mirrored_seeds)
    jobs = [("usual", s) for s in cfg.demo_seeds] + [("mirrored", s) for s in cfg.mirrored_seeds]
    demos = []
    for (hand, seed), r in zip(jobs, results, strict=True):
        path = files[f"demo_{seed}" if hand == "usual" else f"demo_mirrored_{seed}"]
        save_demonstration(r.demonstration, path, force=force)
        pose = {"tissue_pos": list(r.stitch_pos), "tissue_quat": list(r.stitch_quat)}
        demos.append({"seed": seed, "hand": hand, "file": str(path), **r.summary(), **pose})
        who = "" if hand == "usual" else " (mirrored hand)"
        print(
            f"   seed {seed}{who}: {r.knot_name} ({r.knot_type}), held {r.held} -> {path}",
            file=log,
        )
    timing["record"] = time.perf_counter() - clock
    good = {
        hand: [
            (d, r) for d, r in zip(demos, results, strict=True) if r.success and d["hand"] == hand
        ]
        for hand in ("usual", "mirrored")
    }
    if not good["usual"]:
        raise SurgsimError(
            f"demo: no scripted demonstration (seeds {seeds}) tied the square knot and held; "
            "nothing to learn from (choose other --demo-seeds)"
        )

    step = time.perf_counter()
    print(f"2. learning the skill from the {len(good['usual'])} that tied and held ...", file=log)
    policy = {
        **KNOT_POLICY,
        "aim_winds": float(cfg.aim_winds),
        "retry_throws": int(cfg.retry_throws),
    }
    skill_dir = files["skill"].parent
    learned, summary = _learn_into(good["usual"], skill_dir, policy, force)
    plot_learning(learned, files["learning_plot"], demo=learned.skill.reference_demo, force=force)
    groups = len(learned.skill.groups)
    print(f"   {groups} primitive groups -> {skill_dir}/, plot {files['learning_plot']}", file=log)
    skills = {"usual": summary}
    if good["mirrored"]:
        mirrored_dir = skill_dir / "mirrored"
        _, skills["mirrored"] = _learn_into(good["mirrored"], mirrored_dir, policy, force)
        by_fall.write_text(json.dumps({"mirrored": "mirrored"}, indent=1) + "\n")
        print(
            f"   the mirrored hand's skill, from the {len(good['mirrored'])} of its demonstrations "
            f"that tied and held ({skills['mirrored']['groups']} groups) -> {mirrored_dir}/",
            file=log,
        )
    elif by_fall.exists():
        by_fall.unlink()  # earlier output, overwritten with --force: no mirrored skill this time
    if cfg.mirrored_seeds and not good["mirrored"]:
        print(
            "   no mirrored-hand demonstration tied and held: the usual hand ties everywhere",
            file=log,
        )
    winding = most_winding_group(learned.skill)
    flow = plot_flow_of(learned.skill, winding, files["flow_plot"])
    print(f"   the winding primitive's flow (group {winding}) -> {files['flow_plot']}", file=log)
    timing["learn"] = time.perf_counter() - step

    step = time.perf_counter()
    eval_cfg = EvalConfig(backend="light", obstacle_fraction=1.0, use_topoly=False)
    spec = draw_episode(cfg.scene_seed, 0, eval_cfg)
    print(
        f"3. rolling the skill out through the flow in a new scene (seed {cfg.scene_seed}: "
        f"stitch at {np.round(spec.tissue_pos, 4).tolist()}, obstacle of radius "
        f"{1e3 * spec.obstacle[1]:.1f} mm) ...",
        file=log,
    )
    episode = _filmed_rollout(skill_dir, spec, eval_cfg, cfg, files["video"])
    timing["rollout"] = time.perf_counter() - step
    verdict = "tied and held" if episode.success else f"failed ({episode.failure})"
    hand = f", {episode.hand} hand" if episode.hand else ""
    shaped = f", the obstacle shaped {episode.obstacle_shaped} primitive(s)"
    if episode.throws_retried:
        shaped += f", {episode.throws_retried} throw(s) made again"
    print(
        f"   knot: {episode.knot_name or 'none'} ({episode.knot_type}), {verdict}{hand}, "
        f"{episode.winds_aimed} wind(s) aimed{shaped}; video {files['video']}",
        file=log,
    )
    timing["total"] = time.perf_counter() - clock
    report = {
        "demonstrations": demos,
        "learned_from": {hand: [d["seed"] for d, _ in g] for hand, g in good.items()},
        "skill": skills["usual"],
        "skills": skills,
        "flow": flow,
        "scene": spec.as_dict(),
        "rollout": episode.as_dict(),
        "files": {k: str(v) for k, v in files.items()},
        "wall_seconds": timing,
        "config": dataclasses.asdict(cfg),
        "versions": software_versions(),
    }
    files["report"].write_text(json.dumps(report, indent=1) + "\n")
    print(f"4. report -> {files['report']} ({timing['total']:.0f} s in all)", file=log)
    return report


def _learn_into(
    good: list, folder: Path, policy: dict[str, float], force: bool
) -> tuple[object, dict[str, object]]:
    """Learn a skill from the ``(summary, LightKnotResult)`` pairs ``good`` and save it, ready
    to roll out, to ``folder``. Returns the :class:`surgsim.learning.LearningResult` and the
    report's entry of the skill (its folder, groups and reference seed)."""
    from surgsim.learning import learn

    learned = learn([r.demonstration for _, r in good], progress=None)
    learned.skill.save(folder, force=force)
    ref = good[learned.skill.reference_demo][0]
    finish_skill(folder, Path(ref["file"]), ref["tissue_pos"], ref["tissue_quat"], policy)
    entry = {
        "folder": str(folder),
        "groups": len(learned.skill.groups),
        "reference_seed": ref["seed"],
    }
    return learned, entry


def finish_skill(
    folder: Path,
    reference: Path,
    stitch_pos: Sequence[float],
    stitch_quat: Sequence[float],
    policy: dict[str, float] | None = None,
) -> None:
    """Make a learned skill folder rollout-ready, as :func:`surgsim.evaluation.load_policy`
    reads it: copy its reference demonstration file (``reference.npz``), write that
    demonstration's stitch pose (``fixtures.json``: position (3,) m, quaternion (4,) wxyz) and,
    when given, the PolicyConfig fields it is rolled out with (``policy.json``, e.g.
    :data:`KNOT_POLICY`)."""
    import shutil

    from surgsim.evaluation.runner import FIXTURES_NAME, POLICY_NAME, REFERENCE_NAME

    shutil.copyfile(reference, folder / REFERENCE_NAME)
    fixtures = {
        "stitch_pos": [float(v) for v in stitch_pos],
        "stitch_quat": [float(v) for v in stitch_quat],
    }
    (folder / FIXTURES_NAME).write_text(json.dumps(fixtures, indent=1) + "\n")
    if policy is not None:
        (folder / POLICY_NAME).write_text(json.dumps(policy, indent=1) + "\n")


def _filmed_rollout(skill_dir: Path, spec, eval_cfg, cfg: KnotDemoConfig, video: Path):
    """Roll the skill out in ``spec``'s scene, filming the endoscope's pair above the overview."""
    import contextlib

    from surgsim.evaluation import run_episode
    from surgsim.render import StereoOverviewVideo

    video.parent.mkdir(parents=True, exist_ok=True)
    stride = 30 // cfg.video_fps  # run_episode calls on_frame at 30 simulated frames/s
    with contextlib.ExitStack() as stack:
        state: dict = {"n": 0}

        def frame(model, data) -> None:
            # The video needs the episode's model, which run_episode builds: open it at the
            # first frame; the stack closes it when the episode is over.
            if "video" not in state:
                state["video"] = stack.enter_context(
                    StereoOverviewVideo(model, video, fps=cfg.video_fps, eye_size=cfg.eye_size)
                )
            if state["n"] % stride == 0:
                state["video"].add(data)
            state["n"] += 1

        return run_episode(skill_dir, cfg.scene_seed, 0, eval_cfg, on_frame=frame, spec=spec)


def most_winding_group(skill: object) -> int:
    """Id of the group whose merged path turns the most (total absolute heading change)."""

    def turning(path: np.ndarray) -> float:
        d = np.diff(path, axis=0)
        heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
        return float(np.abs(np.diff(heading)).sum())

    return max(skill.groups, key=lambda g: turning(g.path)).id  # type: ignore[attr-defined]


def plot_flow_of(skill: object, group_id: int, out: Path) -> dict[str, float]:
    """Instantiate one group as a flow, draw its field mid-way (Fig. 7); return its figures."""
    from surgsim.flow import instantiate_group
    from surgsim.plots.flow import plot_flow

    group = skill.groups[group_id]  # type: ignore[attr-defined]
    instance = next(
        (p for arm in skill.arms for p in skill.sequence(arm) if p.group == group_id),  # type: ignore[attr-defined]
        None,
    )
    inst = instantiate_group(group, instance)
    traj = inst.trajectory()
    n = inst.samples.xy.shape[0]
    angles = np.linspace(0.0, 2 * np.pi, 6, endpoint=False)
    starts = [inst.samples.xy[0] + 0.005 * np.array([np.cos(a), np.sin(a)]) for a in angles]
    extra = [inst.trajectory(start=s) for s in starts]
    plot_flow(inst, traj, n // 2, out, path=group.path, starts=starts, extra=extra)
    # Distance of the replayed particle path from the merged primitive (mm).
    d = np.linalg.norm(traj.xy[:, None, :] - group.path[None, :, :], axis=2).min(axis=1)
    return {
        "group": group_id,
        "samples": int(n),
        "instantiate_wall_s": float(inst.seconds),
        "trajectory_s": float(traj.t[-1] - traj.t[0]),
        "path_deviation_mean_mm": float(d.mean() * 1e3),
        "path_deviation_max_mm": float(d.max() * 1e3),
    }
