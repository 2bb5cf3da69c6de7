"""Running one planned episode in a scene and scoring it.

Each backend builds the episode's scene, puts it in the paper's start state, asks the policy for
a plan from the grippers' present tips at the scene's fixtures, executes it, opens the jaws,
lets the thread settle and scores the suture (:func:`surgsim.scoring.score_suture`).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError
from surgsim.evaluation.config import EvalConfig
from surgsim.evaluation.episodes import EpisodeSpec
from surgsim.evaluation.result import EpisodeResult, failure_cause
from surgsim.policy import Fixtures, HandByFallPolicy, PolicyPlan, ReplayPolicy, SkillPolicy
from surgsim.scoring import KnotScoreConfig, SecurityConfig, SutureScore, score_suture

if TYPE_CHECKING:
    from surgsim.sim.light import LightConfig, LightScene

__all__ = [
    "cut_plan",
    "failed_result",
    "light_config",
    "light_start_poses",
    "run_light",
    "run_robot",
]

_SIDES = ("left", "right")

#: Called with (model, data) at a fixed simulated frame rate.
FrameCallback = Callable[[mujoco.MjModel, mujoco.MjData], None]


def cut_plan(plan: PolicyPlan, time_limit: float | None) -> dict[str, ArmTrack]:
    """The plan's ``left`` and ``right`` tracks, cut at ``time_limit`` seconds (None: whole)."""
    missing = [s for s in _SIDES if s not in plan.tracks]
    if missing:
        raise SurgsimError(f"episode: the skill has no arm(s) {missing}; expected left and right")
    out = {}
    for side in _SIDES:
        tr = plan.tracks[side]
        if time_limit is not None and tr.t[-1] > time_limit:
            keep = tr.t <= time_limit
            keep[:2] = True
            tr = tr.select(keep)
        out[side] = tr
    return out


def failed_result(
    spec: EpisodeSpec, cause: str, message: str, clock: float, **figures: float
) -> EpisodeResult:
    """A failed episode's result; ``figures`` (e.g. ``time_to_tie``) replace NaN fields;
    ``clock``: its ``time.perf_counter()`` at the start."""
    nan = float("nan")
    base = dict(
        knot_name="", knot_type="", held=False, slip=nan, loop_length=nan, slack=nan,
        time_to_tie=nan, peak_tissue_force=nan, peak_trocar_force=nan, peak_port_offset=nan,
    )  # fmt: skip
    base.update(figures)
    return EpisodeResult(
        index=spec.index, success=False, failure=cause, message=message,
        obstacle=spec.obstacle is not None, wall_seconds=time.perf_counter() - clock, **base,
    )  # fmt: skip


def _scored(
    spec: EpisodeSpec, score: SutureScore, config: EvalConfig, time_to_tie: float, clock: float
) -> EpisodeResult:
    sec = score.security
    held = sec is not None and bool(sec.held)
    safety = score.safety
    trocar = (
        max((f for _, f in safety.peak_trocar_forces), default=float("nan"))
        if safety
        else float("nan")
    )
    offsets = [] if safety is None else [d for _, d in safety.peak_port_offsets]
    offset = max(offsets) if offsets else float("nan")
    cause = failure_cause(score.knot.name, config.target, held)
    if sec is not None and sec.diverged:
        cause = "unstable"
    return EpisodeResult(
        index=spec.index,
        success=cause is None,
        failure=cause,
        message="" if cause is None else f"read {score.knot.name!r} ({score.knot.knot_type})",
        knot_name=score.knot.name,
        knot_type=score.knot.knot_type,
        held=held,
        slip=float("nan") if sec is None else float(sec.slip),
        loop_length=float(score.tightness.loop_length),
        slack=float(score.tightness.slack),
        time_to_tie=float(time_to_tie),
        peak_tissue_force=float("nan") if safety is None else float(safety.peak_tissue_force),
        peak_trocar_force=float(trocar),
        peak_port_offset=float(offset),
        obstacle=spec.obstacle is not None,
        wall_seconds=time.perf_counter() - clock,
    )


def _fixtures(spec: EpisodeSpec, scene_config) -> Fixtures:
    return Fixtures.from_scene_config(scene_config)


def run_robot(
    policy: SkillPolicy | ReplayPolicy | HandByFallPolicy,
    spec: EpisodeSpec,
    config: EvalConfig,
    on_frame: FrameCallback | None = None,
) -> EpisodeResult:
    """The episode in the full scene through the controllers (:mod:`surgsim.tasks.robot`);
    ``on_frame(model, data)`` is called at 30 simulated frames per second (e.g. for video)."""
    from surgsim.control.placement import place_tool
    from surgsim.sim.scene import Obstacle, SceneConfig
    from surgsim.tasks import robot

    clock = time.perf_counter()
    if isinstance(policy, HandByFallPolicy):
        policy = policy.choose(Fixtures(spec.tissue_pos, spec.tissue_quat))
    if isinstance(policy, SkillPolicy) and (
        policy.config.aim_winds > 0 or policy.config.retry_throws > 0
    ):
        return failed_result(
            spec, "plan", "PolicyConfig.aim_winds and retry_throws (the closed loop) run in the "
            "light backend only; the robot backend runs plans open loop (set both 0)", clock,
        )  # fmt: skip
    obstacles = ()
    if spec.obstacle is not None:
        obstacles = (Obstacle("sphere", spec.obstacle[0], (spec.obstacle[1],)),)
    scene_config = dataclasses.replace(
        SceneConfig(), tissue_pos=spec.tissue_pos, tissue_quat=spec.tissue_quat,
        obstacles=obstacles,
    )  # fmt: skip
    security = SecurityConfig() if config.pull_test else None
    settle = config.settle_seconds()
    knot_config = robot.RobotKnotConfig(scene=scene_config, security=security, settle=settle)
    try:
        start = robot.start_robots(knot_config)
    except SurgsimError as exc:
        return failed_result(spec, "start", str(exc), clock)
    model, data = start.scene.model, start.data
    right = start.controllers[robot.SIDE_ARMS["right"]]
    if np.any(spec.start_offset):
        pos, quat = right.tip_pose(data)
        placed = place_tool(model, data, right, pos + np.asarray(spec.start_offset), quat)
        if not placed.converged:
            return failed_result(
                spec, "start", f"right gripper offset unreachable ({placed})", clock
            )
        mujoco.mj_forward(model, data)
        for ctl in start.controllers:
            ctl.reset(model, data)
    starts = {side: start.controllers[k].tip_pose(data) for side, k in robot.SIDE_ARMS.items()}
    try:
        plan = policy.plan(_fixtures(spec, scene_config), starts, progress=False)
        tracks = cut_plan(plan, config.time_limit)
    except SurgsimError as exc:
        return failed_result(spec, "plan", str(exc), clock)
    # The monitor of surgsim.tasks.robot (tissue, trocars, ribcage contact).
    monitor = robot.safety_monitor(start.scene)
    rate = start.controllers[0].config.target_rate
    run = robot.execute_plan(
        start, Demonstration(tracks, rate), monitor=monitor, on_frame=on_frame, progress=False
    )
    hold = _open_and_hold(
        {side: start.controllers[k] for side, k in robot.SIDE_ARMS.items()},
        data,
        settle,
        rate,
    )
    robot.execute_plan(start, Demonstration(hold, rate), monitor=monitor, on_frame=on_frame,
                       progress=False, first_frame=False)  # fmt: skip
    if _unstable(data):
        return failed_result(spec, "unstable", _unstable(data), clock, time_to_tie=run.duration)
    knot = KnotScoreConfig(use_topoly=config.use_topoly)
    score = score_suture(
        model, data, start.scene.suture, knot=knot, security=security, safety=monitor
    )
    result = _scored(spec, score, config, run.duration, clock)
    return dataclasses.replace(result, obstacle_shaped=_obstacle_shaped(plan))


def _obstacle_shaped(plan: object) -> int:
    """Primitives of ``plan`` whose flow was solved around an obstacle (a ReplayPolicy's plan
    has no flow: 0)."""
    segments = getattr(plan, "segments", ())
    return sum(1 for seg in segments if seg.kind == "primitive" and seg.obstacle_cells > 0)


def _unstable(data: mujoco.MjData) -> str:
    """Why the simulation counts as unstable ("" if it does not): non-finite state, or MuJoCo
    flagged bad accelerations (it then resets the state, which would hide the blow-up)."""
    if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
        return "non-finite state after the plan"
    bad = int(data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)
    if bad:
        t = float(data.warning[mujoco.mjtWarning.mjWARN_BADQACC].lastinfo)
        return f"MuJoCo flagged bad accelerations {bad} time(s) (last at DOF {t:.0f})"
    return ""


def _open_and_hold(
    controllers, data: mujoco.MjData, seconds: float, rate: float
) -> dict[str, ArmTrack]:
    """Tracks that hold each gripper's present tip pose and open its jaws over 0.2 s, so that
    no grasp takes the pull test's load."""
    t = np.arange(0.0, seconds + 0.5 / rate, 1.0 / rate)
    opening = np.clip(t / 0.2, 0.0, 1.0)
    out = {}
    for side, ctl in controllers.items():
        pos, quat = ctl.tip_pose(data)
        closure = 1.0 - float(data.ctrl[ctl.jaw_actuator_id])
        out[side] = ArmTrack(
            t, np.repeat(pos[None], len(t), 0), np.repeat(quat[None], len(t), 0),
            closure * (1.0 - opening),
        )  # fmt: skip
    return out


def light_start_poses(scene: LightScene) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each gripper's commanded tool pose now: side -> (position (3,) m, quaternion (4,)
    w x y z), read from its mocap target ``<side>/target``.

    (The gripper bodies are free bodies welded to those targets; their own ``mocapid`` is -1,
    which indexes the last target, the right one, for both sides.)
    """
    model, data = scene.model, scene.data
    out = {}
    for side in _SIDES:
        k = int(model.body(f"{side}/target").mocapid[0])
        out[side] = (data.mocap_pos[k].copy(), data.mocap_quat[k].copy())
    return out


def light_config(spec: EpisodeSpec) -> LightConfig:
    """The light scene of episode ``spec``: its stitch pose, and the right gripper started at
    its home (stitch frame) moved by the episode's start offset (world, m)."""
    from surgsim.policy.fixtures import quat_wxyz_to_matrix
    from surgsim.sim.light import LightConfig

    turn = quat_wxyz_to_matrix(spec.tissue_quat)
    home = np.asarray(LightConfig().right_start)
    right_start = home + turn.T @ np.asarray(spec.start_offset)
    return LightConfig(
        stitch_pos=spec.tissue_pos,
        stitch_quat=spec.tissue_quat,
        right_start=tuple(float(v) for v in right_start),
    )


def run_light(
    policy: SkillPolicy | ReplayPolicy | HandByFallPolicy,
    spec: EpisodeSpec,
    config: EvalConfig,
    on_frame: FrameCallback | None = None,
) -> EpisodeResult:
    """The episode in the light scene (mocap grippers, :mod:`surgsim.tasks.mocap`).

    The light scene has no robots, ribcage or obstacle bodies: the peak forces are NaN and the
    obstacle only shapes the plan. ``on_frame(model, data)`` is called at 30 simulated frames
    per second through the plan and the settling with open jaws (the pull test runs on a copy
    of the state and is not filmed).
    """
    from surgsim.flow import Sphere
    from surgsim.sim.light import LightScene
    from surgsim.tasks.aiming import execute_aimed
    from surgsim.tasks.mocap import execute_plan, rest

    clock = time.perf_counter()
    try:
        scene = LightScene(light_config(spec))
    except SurgsimError as exc:
        return failed_result(spec, "start", str(exc), clock)
    model, data = scene.model, scene.data
    starts = light_start_poses(scene)
    obstacles = () if spec.obstacle is None else (Sphere(spec.obstacle[0], spec.obstacle[1]),)
    fixtures = Fixtures(spec.tissue_pos, spec.tissue_quat, obstacles)
    hand = ""
    if isinstance(policy, HandByFallPolicy):
        chosen = policy.choose(fixtures)
        hand = "mirrored" if chosen is policy.mirrored else "usual"
        policy = chosen
    try:
        plan = policy.plan(fixtures, starts, False)
        tracks = cut_plan(plan, config.time_limit)
    except SurgsimError as exc:
        return dataclasses.replace(failed_result(spec, "plan", str(exc), clock), hand=hand)
    every = max(1, round(1.0 / (30.0 * model.opt.timestep)))  # steps per video frame

    def film(k: int) -> None:
        if on_frame is not None and k % every == 0:
            on_frame(model, data)

    aim, retries = (
        (policy.config.aim_winds, policy.config.retry_throws)
        if isinstance(policy, SkillPolicy)
        else (0.0, 0)
    )
    aimed = retried = 0
    if aim > 0 or retries > 0:
        # Closed loop: each wind aimed at the strand seen as it begins; each throw that has
        # not caught once drawn run back and made again.
        closed = execute_aimed(
            scene, Demonstration(tracks, plan.rate_hz), np.asarray(spec.tissue_quat), aim,
            retries=retries, target=config.target, time_limit=config.time_limit, on_step=film,
        )  # fmt: skip
        run, aimed = closed.result, sum(a.moved for a in closed.aims)
        retried = sum(c.retried for c in closed.checks)
    else:
        run = execute_plan(scene, Demonstration(tracks, plan.rate_hz), progress=False, on_step=film)
    for side, (pos, quat) in light_start_poses(scene).items():
        scene.set_gripper(side, pos, quat, 1.0)  # open where they are
    rest(scene, config.settle_seconds(), on_step=None if on_frame is None else film)
    if _unstable(data):
        result = failed_result(spec, "unstable", _unstable(data), clock)
    else:
        security = SecurityConfig() if config.pull_test else None
        knot = KnotScoreConfig(use_topoly=config.use_topoly)
        score = score_suture(model, data, scene.suture, knot=knot, security=security)
        result = _scored(spec, score, config, run.steps * model.opt.timestep, clock)
    return dataclasses.replace(
        result,
        hand=hand,
        winds_aimed=aimed,
        throws_retried=retried,
        obstacle_shaped=_obstacle_shaped(plan),
    )
