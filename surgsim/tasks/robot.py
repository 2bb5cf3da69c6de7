"""Run a scripted knot on the robots: the full scene, through the operational-space controllers.

:func:`tie_knot` builds the scene (``surgsim.sim.scene``: gantry, four ceiling arms, ribcage
ports, heart and tissue, suture), puts the paper's start state in it (the left instrument's
jaws closed on the needle, the right instrument open), asks :func:`surgsim.tasks.scripted.
scripted_knot` for a plan from that state, and executes the plan's two tip tracks with
:func:`surgsim.control.execute_tracks`: every arm under its :class:`~surgsim.control.ArmController`
(trocar first, then tip position and orientation), the assist instrument and the endoscope
holding still. Grasps engage and release with the jaws (:class:`surgsim.sim.grasp.Grasp`,
updated after every physics step). While it runs:

- a :class:`surgsim.demonstration.Recorder` (the paper's 1 mm filter) records, at the
  controllers' target rate, the *executed* tool-tip poses of both instruments and their
  commanded jaw closure (0 open .. 1 closed), as a ``Demonstration`` with arms ``left`` and
  ``right`` (times from the start of the plan, s);
- a :class:`surgsim.scoring.SafetyMonitor` tracks the peak force on the tissue, the offset of
  each instrument's shaft from its port point, and any instrument contact with the ribcage;
- an optional frame callback receives the data at a fixed simulated frame rate (video).

At the end both jaws open (so no grasp takes the pull), the thread settles, and
:func:`surgsim.scoring.score_suture` reads the knot and runs the pull test.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import mujoco
import numpy as np

from surgsim.control import ArmController, ControlConfig, ExecutionReport, execute_tracks
from surgsim.control.placement import place_tool
from surgsim.control.so3 import mat_to_quat
from surgsim.demonstration import ArmTrack, Demonstration, Recorder
from surgsim.errors import SurgsimError
from surgsim.scoring import (
    PortProbe,
    SafetyMonitor,
    SecurityConfig,
    SutureScore,
    score_suture,
    tissue_probe,
)
from surgsim.sim.grasp import Grasp, GraspConfig
from surgsim.sim.scene import Scene, SceneConfig, build_scene
from surgsim.tasks.scripted import KnotParams, ScriptedKnot, scripted_knot, target_name

__all__ = [
    "BITE_YAW",
    "JAW_REACH",
    "SIDE_ARMS",
    "Infeasible",
    "PlanRun",
    "RobotKnotConfig",
    "RobotKnotResult",
    "RobotStart",
    "TissueVariation",
    "above_tissue",
    "build_knot_scene",
    "episode_config",
    "execute_plan",
    "knot_inputs",
    "knot_scene_config",
    "plan_feasibility",
    "safety_monitor",
    "scripted_plan",
    "start_robots",
    "tie_knot",
]

#: Which arm of the default scene each working gripper of a plan is (see ``DEFAULT_ARMS``).
SIDE_ARMS = {"left": 0, "right": 1}

#: How long the thread settles with the jaws open after the plan, before it is scored (s).
SETTLE_S = 0.5

#: Turn of the bite about the tissue normal in the robots' knot scene (rad). The scripted
#: plan points the right jaws along the bite, and the right instrument comes through port 1
#: from -y: with the bite along world x its jaws would be 76-86 degrees off the shaft in the
#: first throw, beyond the wrist's 75 degree cone (``plan_feasibility``: 11 phases clamped);
#: turned 20 to 45 degrees towards the right instrument, every target is within reach.
BITE_YAW = math.radians(30.0)


def _yaw_quat(angle: float) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of a turn by ``angle`` rad about world z."""
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def knot_scene_config() -> SceneConfig:
    """The default scene with the bite turned by :data:`BITE_YAW` (stitch at the nominal
    point): the scene the robots tie the scripted knot in."""
    return SceneConfig(tissue_quat=_yaw_quat(BITE_YAW))


FrameCallback = Callable[[mujoco.MjModel, mujoco.MjData], None]

# Jaw angle (rad) at which the closed jaws touch the 0.8 mm needle wire at the grasp point
# (faces 0.1 mm off the mid-plane when shut, grasp point 6 mm from the hinge).
_JAW_ON_NEEDLE = 0.05
_JAW_OPEN = 0.5  # rad, the instrument's fully open jaw (models/instrument)
#: Distance from the instrument's ``tool_tip`` site to its jaw tips along the tool's +z (m):
#: the jaws reach from 4 to 14 mm beyond the wrist, the site is at 10 mm (models/instrument).
JAW_REACH = 0.004
# More of the instrument's end (models/instrument/instrument.xml), for keeping it off the
# tissue: jaw hinges 6 mm behind the tip site, jaws 1.5 mm wide either side of their plane,
# the wrist's yaw joint 10 mm behind the tip (clevis about 3.5 mm across), the pitch link 8 mm
# long with a 3.8 mm capsule.
_JAW_HINGE_BEHIND = 0.006
_JAW_HALF_WIDTH = 0.0015
_YAW_JOINT_BEHIND = 0.010
_CLEVIS_HALF_SIZE = 0.0035
_PITCH_LINK = 0.008
_PITCH_RADIUS = 0.0038


@dataclass(frozen=True)
class RobotKnotConfig:
    """One scripted knot on the robots.

    Attributes:
        scene: the scene (tissue pose, arms, ports, suture); by default the default scene
            with the bite turned by :data:`BITE_YAW` (:func:`knot_scene_config`).
        knot: the plan's parameters; its ``stitch_pos`` / ``stitch_quat`` are replaced by the
            scene's tissue pose.
        control: gains and limits of every arm's controller.
        grasp: when closing jaws grasp the thread or the needle. The tolerance is wider than
            the light scene's: the instrument's jaw tips reach 4 mm beyond its ``tool_tip``
            site (2.5 mm on the light scene's grippers), so jaws pointing down at a thread
            that lies on the tissue stop with the tip site about 3.6 mm from it.
        pad_size: half sizes (x, y) of the tissue pad in the stitch frame (m), or ``None`` for
            the heart model's own (20 x 20 mm). The scripted choreography lays the tail and
            the slack of the long end on the tissue up to about 5 cm from the stitch (as the
            light scene's 140 x 120 mm pad allows); on the heart model's pad they slide off onto
            the ventricle.
        jaw_clearance: the plan's tip targets are raised along the tissue normal where needed
            so that the jaw tips stay this far above the tissue surface (m): the plans come from
            grippers that pass through the tissue, the instruments do not.
        security: the pull test after the knot; ``None`` skips it.
        safety_every: physics steps between safety monitor updates (its peaks are sampled
            there): every step costs about as much as the physics itself.
        settle: time with the jaws open after the plan, before scoring (s).
        frame_rate: simulated frames per second handed to the frame callback (Hz).
        strand_offset: edges beyond the long end's exit of the thread point the left gripper
            takes after putting the needle down.
        tail_vertex: thread vertex (from the tail end) the right gripper takes.
    """

    scene: SceneConfig = field(default_factory=knot_scene_config)
    knot: KnotParams = field(default_factory=KnotParams)
    control: ControlConfig = field(default_factory=ControlConfig)
    grasp: GraspConfig = field(default_factory=lambda: GraspConfig(tolerance=0.0045))
    security: SecurityConfig | None = field(default_factory=SecurityConfig)
    pad_size: tuple[float, float] | None = (0.07, 0.06)
    jaw_clearance: float = 0.0005
    safety_every: int = 5
    settle: float = SETTLE_S
    frame_rate: float = 30.0
    strand_offset: int = 21
    tail_vertex: int = 3

    def __post_init__(self) -> None:
        if self.scene.variant != "full" or self.scene.suture is None:
            raise SurgsimError(
                "RobotKnotConfig.scene: expected the full scene with a suture, got variant "
                f"{self.scene.variant!r}, suture {self.scene.suture!r}"
            )
        tools = tuple(arm.tool for arm in self.scene.arms)
        for side, k in SIDE_ARMS.items():
            if len(tools) <= k or tools[k] != "instrument":
                raise SurgsimError(
                    f"RobotKnotConfig.scene.arms: the {side} gripper is arm {k}, which must carry "
                    f"an instrument; arms carry {tools}"
                )
        if self.pad_size is not None and (
            len(self.pad_size) != 2 or not all(np.isfinite(v) and v > 0 for v in self.pad_size)
        ):
            raise SurgsimError(
                f"RobotKnotConfig.pad_size: expected two positive half sizes (m) or None, got "
                f"{self.pad_size!r}"
            )
        if not np.isfinite(self.jaw_clearance) or self.jaw_clearance < 0:
            raise SurgsimError(
                f"RobotKnotConfig.jaw_clearance: expected >= 0 m, got {self.jaw_clearance!r}"
            )
        if isinstance(self.safety_every, bool) or not (
            isinstance(self.safety_every, int) and self.safety_every >= 1
        ):
            raise SurgsimError(
                f"RobotKnotConfig.safety_every: expected an integer >= 1, got {self.safety_every!r}"
            )
        for name in ("settle", "frame_rate"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise SurgsimError(
                    f"RobotKnotConfig.{name}: expected a positive number, got {value}"
                )
        n = self.scene.suture.segments + 1
        if not 0 <= self.tail_vertex < n:
            raise SurgsimError(
                f"RobotKnotConfig.tail_vertex: expected 0 .. {n - 1}, got {self.tail_vertex}"
            )
        if self.strand_offset < 1:
            raise SurgsimError(
                f"RobotKnotConfig.strand_offset: expected >= 1 edge, got {self.strand_offset}"
            )


@dataclass(frozen=True, eq=False)
class RobotStart:
    """The scene in the paper's start state with its controllers and grasps.

    Attributes:
        scene: the compiled scene.
        data: its state (the needle in the left jaws, the right jaws open).
        controllers: one per arm, in the scene's arm order.
        grasps: ``left`` and ``right`` grasps.
    """

    scene: Scene
    data: mujoco.MjData
    controllers: tuple[ArmController, ...]
    grasps: dict[str, Grasp]


@dataclass(frozen=True, eq=False)
class RobotKnotResult:
    """What one scripted knot on the robots did.

    Attributes:
        score: the knot, tightness, pull test and safety peaks (``score_suture``).
        demonstration: the executed tool-tip tracks (``left``, ``right``), 1 mm filtered.
        plan: the scripted plan that was executed.
        execution: the controllers' figures (trocar and tip errors per arm name); ``None``
            when the simulation went unstable during the plan.
        grasp_log: (time s, side, what was grasped: ``thread``/``needle``, or ``""`` released).
        sim_seconds: simulated time of the plan and the settling (s).
        wall_seconds: wall-clock time of the whole run, scoring included (s).
        unstable: why the simulation went unstable (the run stopped there), ``""`` if not.
        infeasible: the plan's phases the instruments could not follow through their ports
            (:func:`plan_feasibility`); the controllers clamped those targets.
    """

    score: SutureScore
    demonstration: Demonstration
    plan: ScriptedKnot
    execution: ExecutionReport | None
    grasp_log: tuple[tuple[float, str, str], ...]
    sim_seconds: float
    wall_seconds: float
    unstable: str = ""
    infeasible: tuple[Infeasible, ...] = ()

    @property
    def knot_name(self) -> str:
        """Common name of the knot read from the thread (``square``, ``granny``, ...)."""
        return self.score.knot.name

    @property
    def held(self) -> bool:
        """Whether the pull test held (False when it was not run)."""
        return self.score.security is not None and self.score.security.held

    @property
    def success(self) -> bool:
        """The knot is the plan's target and held the pull test."""
        ok = not self.unstable
        return ok and self.knot_name == target_name(self.plan.params) and self.held

    def summary(self) -> dict[str, object]:
        """JSON-serialisable figures of the run."""
        ex = self.execution
        sec = self.score.security

        def per_arm(values: dict[str, float] | None, scale: float = 1e3) -> dict | None:
            return None if values is None else {k: scale * v for k, v in values.items()}

        safety = self.score.safety
        return {
            "knot_type": self.score.knot.knot_type,
            "knot_name": self.knot_name,
            "target": target_name(self.plan.params),
            "held": self.held,
            "success": self.success,
            "slip_mm": None if sec is None else _finite(sec.slip_mm),
            "loop_length_mm": _finite(1e3 * self.score.tightness.loop_length),
            "slack_mm": _finite(1e3 * self.score.tightness.slack),
            "unstable": self.unstable,
            "infeasible_phases": [
                {
                    "phase": r.phase,
                    "side": r.side,
                    "fraction": r.fraction,
                    "wrist_angle_deg": float(np.degrees(r.wrist_angle)),
                }
                for r in self.infeasible
            ],
            "trocar_error_rms_mm": per_arm(ex and ex.trocar_error_rms),
            "trocar_error_max_mm": per_arm(ex and ex.trocar_error_max),
            "tip_error_max_mm": per_arm(ex and ex.tip_error_max),
            "clamped_steps": None if ex is None else dict(ex.clamped_steps),
            "peak_tissue_force_n": None if safety is None else safety.peak_tissue_force,
            "ribcage_contact": None if safety is None else safety.ribcage_contact,
            "grasps": [list(g) for g in self.grasp_log],
            "samples": {k: len(v) for k, v in self.demonstration.arms.items()},
            "sim_seconds": self.sim_seconds,
            "wall_seconds": self.wall_seconds,
        }


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def _needle_grip_quat(model: mujoco.MjModel, data: mujoco.MjData, scene: Scene, port: np.ndarray):
    """Left tool orientation (4,) wxyz on the needle: jaws along the port-to-needle line, the
    closing direction across the needle (the needle's axis along the tool's x)."""
    handles = scene.suture
    grip = data.site_xpos[model.site(handles.needle_grasp_site).id]
    z = grip - port
    z /= np.linalg.norm(z)
    tangent = data.xmat[model.body(handles.needle_body).id].reshape(3, 3)[:, 0]
    x = tangent - (tangent @ z) * z
    x /= np.linalg.norm(x)
    return mat_to_quat(np.column_stack([x, np.cross(z, x), z]))


def _set_jaw(model: mujoco.MjModel, data: mujoco.MjData, prefix: str, angle: float) -> None:
    for name in ("jaw_left_hinge", "jaw_right_hinge"):
        data.qpos[model.jnt_qposadr[model.joint(prefix + name).id]] = angle


def build_knot_scene(config: RobotKnotConfig) -> Scene:
    """The scene of ``config.scene`` with the tissue pad resized to ``config.pad_size``."""
    return build_scene(dataclasses.replace(config.scene, pad_size=config.pad_size))


def start_robots(config: RobotKnotConfig) -> RobotStart:
    """Build the scene and put it in the start state: the left instrument's jaws closed on
    the needle (placed there by inverse kinematics through its port), the right open at its
    home pose, every controller holding its present pose.

    Raises:
        SurgsimError: when the left instrument cannot reach the needle through its port.
    """
    scene = build_knot_scene(config)
    model = scene.model
    data = scene.make_data()
    controllers = tuple(
        ArmController(
            model, scene.arm_prefix(k), port_site=f"port_{arm.port}", config=config.control
        )
        for k, arm in enumerate(config.scene.arms)
    )
    left = controllers[SIDE_ARMS["left"]]
    grip = data.site_xpos[model.site(scene.suture.needle_grasp_site).id].copy()
    quat = _needle_grip_quat(model, data, scene, left.port_point(data))
    placed = place_tool(model, data, left, grip, quat)
    if not placed.converged:
        raise SurgsimError(
            f"tissue pose {config.scene.tissue_pos}, {config.scene.tissue_quat}: the left "
            f"instrument cannot reach the needle through port {config.scene.arms[0].port} "
            f"({placed})"
        )
    left_prefix = scene.arm_prefix(SIDE_ARMS["left"])
    right_prefix = scene.arm_prefix(SIDE_ARMS["right"])
    _set_jaw(model, data, left_prefix, _JAW_ON_NEEDLE)
    _set_jaw(model, data, right_prefix, _JAW_OPEN)
    data.ctrl[left.jaw_actuator_id] = 0.0
    data.ctrl[controllers[SIDE_ARMS["right"]].jaw_actuator_id] = 1.0
    mujoco.mj_forward(model, data)
    grasps = {side: scene.grasp(k, config.grasp) for side, k in SIDE_ARMS.items()}
    held = grasps["left"].engage(model, data)
    if held is None or held.kind != "needle":
        raise SurgsimError("start_robots: the left jaws did not close on the needle")
    for grasp in grasps.values():
        grasp.update(model, data)
    for ctl in controllers:
        ctl.reset(model, data)
    return RobotStart(scene, data, controllers, grasps)


def knot_inputs(
    start: RobotStart, config: RobotKnotConfig
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The scripted plan's inputs read from the start state: each gripper's tip pose and the
    strand and tail points (position, direction along the thread), world frame."""
    model, data, scene = start.scene.model, start.data, start.scene
    ids = [model.body(b).id for b in scene.suture.vertex_bodies]
    points = data.xpos[ids]
    exit_vertex = scene.suture.held_vertices[-1]
    k_strand = min(exit_vertex + config.strand_offset, len(points) - 2)
    k_tail = min(max(config.tail_vertex, 1), len(points) - 2)

    def at(k: int) -> tuple[np.ndarray, np.ndarray]:
        return points[k].copy(), points[k + 1] - points[k - 1]

    return {
        "left_start": start.controllers[SIDE_ARMS["left"]].tip_pose(data),
        "right_start": start.controllers[SIDE_ARMS["right"]].tip_pose(data),
        "strand_point": at(k_strand),
        "tail_point": at(k_tail),
    }


def safety_monitor(scene: Scene) -> SafetyMonitor:
    """A monitor of the scene's tissue force, port offsets and instrument-ribcage contact."""
    model = scene.model
    ports = []
    instrument_geoms = []
    for k, arm in enumerate(scene.config.arms):
        prefix = scene.arm_prefix(k)
        ports.append(
            PortProbe(
                name=f"port_{arm.port}",
                port_site=f"port_{arm.port}",
                shaft_sites=(f"{prefix}shaft_top", f"{prefix}shaft_end"),
            )
            if arm.tool == "instrument"
            else PortProbe(
                name=f"port_{arm.port}",
                port_site=f"port_{arm.port}",
                shaft_sites=(f"{prefix}shaft_top", f"{prefix}tool_tip"),
            )
        )
        root = model.body(f"{prefix}instrument").id if arm.tool == "instrument" else None
        for g in range(model.ngeom):
            body = int(model.geom_bodyid[g])
            if model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0:
                continue
            if root is not None and _descends(model, body, root):
                instrument_geoms.append(g)
    ribcage = model.body("ribcage").id
    rib_geoms = [
        g
        for g in range(model.ngeom)
        if _descends(model, int(model.geom_bodyid[g]), ribcage)
        and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]
    return SafetyMonitor(
        model,
        tissue_probe(model, scene.suture),
        ports=ports,
        instrument_geoms=instrument_geoms,
        ribcage_geoms=rib_geoms,
    )


def _descends(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return root == 0


class Infeasible(NamedTuple):
    """A stretch of a plan one instrument cannot follow through its port: the plan's phase,
    the side, the fraction of the phase's samples that are infeasible, and the largest angle
    between the planned jaws' axis and the shaft (the port-to-tip line) in the phase (rad)."""

    phase: str
    side: str
    fraction: float
    wrist_angle: float


def plan_feasibility(start: RobotStart, knot: ScriptedKnot) -> tuple[Infeasible, ...]:
    """The phases of ``knot`` whose tip targets lie outside an instrument's feasible set
    (:func:`surgsim.control.clamp_tip_target`: insertion range, port cone, wrist cone), for
    the ports and controller limits of ``start``; empty when the robots can follow all of it.
    The controllers would clamp these targets, so the instruments would not go where the plan
    says. Checks the targets only (no simulation)."""
    from surgsim.control import clamp_tip_target
    from surgsim.control.so3 import quat_to_mat

    out = []
    for side, k in SIDE_ARMS.items():
        ctl = start.controllers[k]
        cfg = ctl.config
        port, axis = ctl.port_point(start.data), ctl.port_axis(start.data)
        track = knot.plan.arms[side]
        bad = np.zeros(len(track), dtype=bool)
        angle = np.zeros(len(track))
        for i in range(len(track)):
            res = clamp_tip_target(
                track.position[i],
                track.orientation[i],
                port,
                axis,
                min_insertion=cfg.min_insertion,
                max_insertion=ctl.max_insertion,
                max_port_angle=cfg.max_port_angle,
                max_wrist_angle=cfg.max_wrist_angle,
            )
            bad[i] = res.position_clamped or res.orientation_clamped
            shaft = track.position[i] - port
            shaft /= np.linalg.norm(shaft)
            jaws = quat_to_mat(track.orientation[i])[:, 2]
            angle[i] = float(np.arccos(np.clip(jaws @ shaft, -1.0, 1.0)))
        for phase in knot.phases:
            sel = (track.t >= phase.start - 1e-9) & (track.t < phase.end - 1e-9)
            if bad[sel].any():
                out.append(
                    Infeasible(phase.name, side, float(bad[sel].mean()), float(angle[sel].max()))
                )
    return tuple(out)


class PlanRun(NamedTuple):
    """What :func:`execute_plan` did: the controllers' figures (``None`` when the run stopped
    unstable), the grasp changes (time from the plan's start s, side, ``thread``/``needle`` or
    ``""`` released), the simulated duration (s), and why the simulation went unstable
    (``""`` if it did not)."""

    execution: ExecutionReport | None
    grasp_log: tuple[tuple[float, str, str], ...]
    duration: float
    unstable: str = ""


class _Unstable(Exception):
    """Raised inside the step callback to stop a run whose simulation went unstable."""


def execute_plan(
    start: RobotStart,
    plan: Demonstration,
    *,
    recorder: Recorder | None = None,
    monitor: SafetyMonitor | None = None,
    on_frame: FrameCallback | None = None,
    frame_rate: float = 30.0,
    progress: bool | None = False,
    first_frame: bool = True,
    monitor_every: int = 1,
) -> PlanRun:
    """Execute a plan's ``left`` and ``right`` tracks from the present state of ``start``.

    Both instruments follow their tracks through their controllers, the other arms hold; the
    grasps are updated after every physics step, the monitor too; the recorder gets each
    instrument's executed tip pose and commanded jaw closure at the controllers' target rate;
    ``on_frame(model, data)`` runs at ``frame_rate`` simulated frames per second (also at the
    start when ``first_frame``); the monitor is updated every ``monitor_every`` steps.

    Raises:
        SurgsimError: when the plan lacks the ``left`` or ``right`` arm.
    """
    for side in SIDE_ARMS:
        if side not in plan.arms:
            raise SurgsimError(f"execute_plan: plan has no arm {side!r} (has {plan.arm_names})")
    model, data = start.scene.model, start.data
    sides = {side: start.controllers[k] for side, k in SIDE_ARMS.items()}
    extra = tuple(c for k, c in enumerate(start.controllers) if k not in SIDE_ARMS.values())
    t0 = float(data.time)
    period = 1.0 / start.controllers[0].config.target_rate
    frame_period = 1.0 / frame_rate
    ticks = {"record": 0, "frame": 0, "step": 0}
    log: list[tuple[float, str, str]] = []
    held = {side: start.grasps[side].held(model, data) for side in sides}
    if on_frame is not None and first_frame:
        on_frame(model, data)
    if on_frame is not None:
        ticks["frame"] = 1

    bad_qacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
    warnings = int(data.warning[bad_qacc].number)
    last_time = [float(data.time)]

    def observe(d: mujoco.MjData, _reports: object) -> None:
        # MuJoCo resets the state when the accelerations go bad: the clock jumps back.
        if int(d.warning[bad_qacc].number) > warnings or float(d.time) < last_time[0]:
            raise _Unstable(f"MuJoCo reset the state at t = {last_time[0] - t0:.3f} s (bad qacc)")
        if not np.all(np.isfinite(d.qpos)):
            raise _Unstable(f"non-finite state at t = {float(d.time) - t0:.3f} s")
        last_time[0] = float(d.time)
        for side in sides:
            now = start.grasps[side].update(model, d)
            if now != held[side]:
                log.append((float(d.time) - t0, side, now.kind if now else ""))
                held[side] = now
        ticks["step"] += 1
        if monitor is not None and ticks["step"] % monitor_every == 0:
            monitor.update(d)
        t = float(d.time) - t0
        if recorder is not None and t >= ticks["record"] * period - 1e-9:
            for side, ctl in sides.items():
                pos, quat = ctl.tip_pose(d)
                closure = float(np.clip(1.0 - d.ctrl[ctl.jaw_actuator_id], 0.0, 1.0))
                recorder.add(side, t, pos, quat, closure)
            ticks["record"] += 1
        if on_frame is not None and t >= ticks["frame"] * frame_period - 1e-9:
            on_frame(model, d)
            ticks["frame"] += 1

    try:
        execution = execute_tracks(
            model,
            data,
            sides,
            {side: plan.arms[side] for side in sides},
            extra=extra,
            on_step=observe,
            progress=progress,
        )
    except _Unstable as exc:
        return PlanRun(None, tuple(log), last_time[0] - t0, str(exc))
    return PlanRun(execution, tuple(log), float(data.time) - t0)


def scripted_plan(start: RobotStart, config: RobotKnotConfig) -> tuple[ScriptedKnot, Demonstration]:
    """The scripted knot for the start state (``config.knot`` at the scene's stitch pose), and
    the plan the robots execute: its tip targets raised off the tissue (:func:`above_tissue`
    with ``config.jaw_clearance``)."""
    tissue_quat = np.asarray(config.scene.tissue_quat, dtype=float)
    params = dataclasses.replace(
        config.knot,
        stitch_pos=tuple(float(v) for v in config.scene.tissue_pos),
        stitch_quat=tuple(float(v) for v in tissue_quat / np.linalg.norm(tissue_quat)),
    )
    knot = scripted_knot(params, **knot_inputs(start, config))
    ports = {side: start.controllers[k].port_point(start.data) for side, k in SIDE_ARMS.items()}
    return knot, above_tissue(knot.plan, params, config.jaw_clearance, ports)


def tie_knot(
    config: RobotKnotConfig | None = None,
    *,
    on_frame: FrameCallback | None = None,
    progress: bool | None = None,
) -> RobotKnotResult:
    """Tie the scripted knot on the robots in the full scene and score it.

    Args:
        config: scene, plan parameters, controller, grasp and pull-test settings.
        on_frame: called with (model, data) at ``config.frame_rate`` frames per simulated
            second, from the start state to the end of the settling (e.g. to render video).
        progress: tqdm bar of the execution; ``None`` shows it only on a terminal.

    Returns:
        The score, the recorded demonstration, the plan and the control figures.

    Raises:
        SurgsimError: on a bad configuration or a tissue pose the left gripper cannot reach.
    """
    clock = time.perf_counter()
    config = config or RobotKnotConfig()
    start = start_robots(config)
    scene, data = start.scene, start.data
    knot, plan = scripted_plan(start, config)
    infeasible = plan_feasibility(start, ScriptedKnot(plan, knot.phases, knot.params))
    recorder = Recorder(rate_hz=config.control.target_rate)
    monitor = safety_monitor(scene)
    run = execute_plan(
        start,
        plan,
        recorder=recorder,
        monitor=monitor,
        on_frame=on_frame,
        frame_rate=config.frame_rate,
        progress=progress,
        monitor_every=config.safety_every,
    )
    if run.unstable:
        # The state was reset or is not finite: nothing to settle or pull on.
        return RobotKnotResult(
            score=score_suture(scene.model, data, scene.suture, safety=monitor),
            demonstration=recorder.demonstration(),
            plan=knot,
            execution=None,
            grasp_log=run.grasp_log,
            sim_seconds=run.duration,
            wall_seconds=time.perf_counter() - clock,
            unstable=run.unstable,
            infeasible=infeasible,
        )
    # Open both jaws and let the thread settle, so no grasp takes the pull test's load.
    settle = execute_plan(
        start,
        Demonstration(_hold_tracks(start, data, config.settle), config.control.target_rate),
        monitor=monitor,
        on_frame=on_frame,
        frame_rate=config.frame_rate,
        progress=False,
        first_frame=False,
        monitor_every=config.safety_every,
    )
    score = score_suture(scene.model, data, scene.suture, security=config.security, safety=monitor)
    return RobotKnotResult(
        score=score,
        demonstration=recorder.demonstration(),
        plan=knot,
        execution=run.execution,
        grasp_log=run.grasp_log
        + tuple((t + run.duration, side, what) for t, side, what in settle.grasp_log),
        sim_seconds=run.duration + settle.duration,
        wall_seconds=time.perf_counter() - clock,
        unstable=settle.unstable,
        infeasible=infeasible,
    )


def above_tissue(
    plan: Demonstration,
    params: KnotParams,
    clearance: float,
    ports: dict[str, np.ndarray] | None = None,
) -> Demonstration:
    """The plan with each tip target raised along the tissue normal where the instrument's end
    would come closer than ``clearance`` (m) to the tissue plane through the stitch
    (``params.stitch_pos``, ``stitch_quat``).

    The instrument's end, from the tip target's pose and jaw closure (models/instrument): the
    jaw tips (``JAW_REACH`` ahead of the tip, and, as the jaws open, swung out along the
    closing axis about hinges 6 mm behind the tip by up to 0.5 rad), the wrist's yaw joint
    10 mm behind the tip and, when ``ports`` (side -> (3,) port point) are given, the 3.8 mm
    pitch capsule 8 mm further back towards the port. The plans come from grippers that pass
    through the tissue; the instruments do not.
    """
    normal = _quat_to_mat(np.asarray(params.stitch_quat, dtype=float))[:, 2]
    origin = np.asarray(params.stitch_pos, dtype=float)
    arms = {}
    for side, track in plan.arms.items():
        frames = np.array([_quat_to_mat(q) for q in track.orientation])  # (N, 3, 3)
        x_tool, y_tool, z_tool = frames[:, :, 0], frames[:, :, 1], frames[:, :, 2]
        # How far the boxes' edges reach below their centre lines, along the normal.
        jaw_edge = _JAW_HALF_WIDTH * np.abs(x_tool @ normal)
        clevis_edge = _CLEVIS_HALF_SIZE * np.hypot(x_tool @ normal, y_tool @ normal)
        angle = _JAW_OPEN * (1.0 - track.gripper)[:, None]  # (N, 1) each jaw's opening
        hinge = track.position - _JAW_HINGE_BEHIND * z_tool
        reach = JAW_REACH + _JAW_HINGE_BEHIND
        lowest = [track.position + JAW_REACH * z_tool]
        for sign in (1.0, -1.0):
            lowest.append(hinge + reach * (np.cos(angle) * z_tool + sign * np.sin(angle) * y_tool))
        heights = [(p - origin) @ normal - jaw_edge for p in lowest]
        yaw_joint = track.position - _YAW_JOINT_BEHIND * z_tool
        heights.append((yaw_joint - origin) @ normal - clevis_edge)
        if ports is not None and side in ports:
            back = np.asarray(ports[side], dtype=float) - yaw_joint
            back /= np.linalg.norm(back, axis=1, keepdims=True)
            pitch = yaw_joint + 0.5 * _PITCH_LINK * back
            heights.append((pitch - origin) @ normal - _PITCH_RADIUS)
        lift = np.clip(clearance - np.min(heights, axis=0), 0.0, None)
        arms[side] = ArmTrack(
            track.t, track.position + lift[:, None] * normal, track.orientation, track.gripper
        )
    return Demonstration(arms, plan.rate_hz)


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, q / np.linalg.norm(q))
    return mat.reshape(3, 3)


def _hold_tracks(start: RobotStart, data: mujoco.MjData, seconds: float) -> dict[str, ArmTrack]:
    """Tracks that hold each gripper's present tip pose and open its jaws over 0.2 s."""
    rate = start.controllers[0].config.target_rate
    t = np.arange(0.0, seconds + 0.5 / rate, 1.0 / rate)
    opening = np.clip(t / 0.2, 0.0, 1.0)
    tracks = {}
    for side, k in SIDE_ARMS.items():
        pos, quat = start.controllers[k].tip_pose(data)
        closure = 1.0 - float(data.ctrl[start.controllers[k].jaw_actuator_id])
        tracks[side] = ArmTrack(
            t,
            np.repeat(pos[None], len(t), 0),
            np.repeat(quat[None], len(t), 0),
            closure * (1.0 - opening),
        )
    return tracks


@dataclass(frozen=True)
class TissueVariation:
    """Seeded variation of the tissue pose between episodes.

    The stitch moves uniformly within ``pos_range`` of ``RobotKnotConfig.scene.tissue_pos``
    (per world axis, m) and the tissue turns about its own x, y and z axes by uniform angles
    within ``rot_range`` (rad): x and y tilt the tissue surface, z turns the bite about its
    normal. The positions are the gymnasium env's (``surgsim.envs``); the turns are narrower
    (env: 0.1, 0.1, 0.3) so that the bite stays within the 20-45 degrees where the scripted
    plan is within the instruments' reach (:data:`BITE_YAW`).
    """

    pos_range: tuple[float, float, float] = (0.01, 0.01, 0.005)
    rot_range: tuple[float, float, float] = (0.05, 0.05, 0.15)

    def __post_init__(self) -> None:
        for name in ("pos_range", "rot_range"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (3,) or not np.all(np.isfinite(value)) or np.any(value < 0):
                raise SurgsimError(
                    f"TissueVariation.{name}: expected 3 non-negative numbers, got "
                    f"{getattr(self, name)!r}"
                )


def episode_config(
    seed: int, base: RobotKnotConfig | None = None, variation: TissueVariation | None = None
) -> RobotKnotConfig:
    """The configuration of episode ``seed``: ``base`` with the tissue pose drawn from
    ``variation`` and the plan's variation seeded by ``seed`` (same seed, same episode)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise SurgsimError(f"episode_config: seed must be an integer >= 0, got {seed!r}")
    base = base or RobotKnotConfig()
    variation = variation or TissueVariation()
    rng = np.random.default_rng([int(seed), 0x6B6E6F74])  # "knot": apart from the plan's seed
    pos = np.asarray(base.scene.tissue_pos) + rng.uniform(-1, 1, 3) * variation.pos_range
    rotvec = rng.uniform(-1, 1, 3) * np.asarray(variation.rot_range)
    tilt = np.zeros(4)
    angle = float(np.linalg.norm(rotvec))
    if angle > 0:
        mujoco.mju_axisAngle2Quat(tilt, rotvec / angle, angle)
    else:
        tilt[0] = 1.0
    quat = np.zeros(4)
    base_quat = np.asarray(base.scene.tissue_quat, dtype=float)
    mujoco.mju_mulQuat(quat, base_quat / np.linalg.norm(base_quat), tilt)
    scene = dataclasses.replace(
        base.scene,
        tissue_pos=tuple(float(v) for v in pos),
        tissue_quat=tuple(float(v) for v in quat),
    )
    return dataclasses.replace(
        base, scene=scene, knot=dataclasses.replace(base.knot, seed=int(seed))
    )
