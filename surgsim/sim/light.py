"""The light scene: tissue pad, suture and two mocap grippers; no robots, gantry or ribcage.

It is the fast test bed for the thread, the grasp and the scripted knot. Each gripper is a free
body (its frame is the tool frame: origin at the ``tool_tip`` site, +z out of the jaws) that
follows a mocap target ``<side>/target`` through a soft weld, with a shaft stub and two hinged
jaws that close along the tool's y axis. The jaw actuator
``<side>/jaw`` is a position actuator on the opening angle of each jaw (rad; the joint closes at
0 and opens to ``JAW_OPEN``; the closed command ``JAW_SQUEEZE`` lies below the limit so that
closed jaws are pressed shut); the right jaw follows the left by a joint equality.

``models/scenes/light.xml`` is this scene written by :func:`write_light_xml` (with a ``start``
keyframe and the left gripper's needle grasp active); tests check that it is up to date.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from surgsim.errors import SurgsimError
from surgsim.sim.grasp import Grasp, GraspConfig, GraspState, declare_grasp
from surgsim.sim.suture import (
    INSTRUMENT_CONTACT,
    TISSUE_CONTACT,
    SutureConfig,
    SutureHandles,
    add_suture,
    set_solver_options,
)

__all__ = [
    "JAW_LENGTH",
    "JAW_OPEN",
    "JAW_SQUEEZE",
    "PAD_ROLLING_FRICTION",
    "PAD_TORSIONAL_FRICTION",
    "SIDES",
    "LightCheckpoint",
    "LightConfig",
    "LightScene",
    "build_light_spec",
    "resist_rolling_on_pad",
    "write_light_xml",
]

SIDES = ("left", "right")
JAW_OPEN = 0.6  # rad, each jaw's fully open angle
JAW_LENGTH = 0.010  # m
JAW_SQUEEZE = -0.2  # rad, closed command: below the joint limit, so closed jaws are preloaded
_JAW_TIP_AHEAD = 0.0025  # m, jaw tips ahead of the tool_tip site
_GRIPPER_MASS = 0.05  # kg
_DRIVE_TIMECONST = 0.02  # s, of the weld from target to gripper (about 125 N/m)
LIGHT_XML = Path(__file__).resolve().parents[2] / "models" / "scenes" / "light.xml"


@dataclass(frozen=True)
class LightConfig:
    """Options of the light scene.

    Attributes:
        stitch_pos: (3,) stitch point on the tissue surface, world frame (m).
        stitch_quat: (4,) stitch frame (w, x, y, z); see :mod:`surgsim.sim.suture`.
        timestep: physics timestep (s).
        pad_size: half sizes of the tissue pad box (m).
        suture: thread and needle.
        grasp: grasp tolerances.
        right_start: (3,) start position of the right gripper's tip in the stitch frame (m).
        gravity: (3,) gravitational acceleration, world frame (m/s^2). Turned with a tilted
            tissue (``stitch frame @ (0, 0, -9.81)``) it makes the scene the level one turned,
            which is how ``scripts/expert_in_eval_scenes.py --gravity-with-tissue`` tells the
            tilt's effect through gravity from the rest.
    """

    stitch_pos: tuple[float, float, float] = (0.0, 0.0, 1.0)
    stitch_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    timestep: float = 0.001
    pad_size: tuple[float, float, float] = (0.07, 0.06, 0.005)
    suture: SutureConfig = field(default_factory=SutureConfig)
    grasp: GraspConfig = field(default_factory=GraspConfig)
    right_start: tuple[float, float, float] = (0.03, 0.02, 0.03)
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)

    def __post_init__(self) -> None:
        g = np.asarray(self.gravity, dtype=float)
        if g.shape != (3,) or not np.isfinite(g).all():
            raise SurgsimError(
                f"LightConfig.gravity: expected 3 finite numbers (m/s^2), got {self.gravity!r}"
            )
        if not np.isfinite(self.timestep) or not 0 < self.timestep <= 0.005:
            raise SurgsimError(
                f"LightConfig.timestep: expected 0 < timestep <= 0.005 s, got {self.timestep}"
            )
        if len(self.pad_size) != 3 or min(self.pad_size) <= 0:
            raise SurgsimError(
                f"LightConfig.pad_size: expected 3 positive half sizes, got {self.pad_size}"
            )


def _add_gripper(spec: mujoco.MjSpec, side: str, pos: np.ndarray, quat: np.ndarray) -> None:
    """A gripper named ``<side>/...`` with its tool frame at ``pos``, ``quat``.

    The mocap body ``<side>/target`` is the commanded tool pose; the gripper body follows it
    through a soft weld (about 125 N/m), like an impedance-controlled instrument: an
    inextensible thread pulled taut then lags the gripper instead of meeting a rigid mocap
    body, whose unbounded force makes the thread solve blow up.
    """
    ct, ca = INSTRUMENT_CONTACT
    spec.worldbody.add_body(name=f"{side}/target", mocap=True, pos=pos, quat=quat)
    body = spec.worldbody.add_body(name=f"{side}/gripper", pos=pos, quat=quat, gravcomp=1.0)
    body.add_freejoint(name=f"{side}/gripper")
    body.mass = _GRIPPER_MASS
    body.inertia = [2e-5, 2e-5, 2e-5]
    body.explicitinertial = True
    body.add_site(name=f"{side}/tool_tip", size=[0.0008, 0, 0], rgba=[1, 0.6, 0, 1])
    hinge_z = _JAW_TIP_AHEAD - JAW_LENGTH
    body.add_geom(
        name=f"{side}/shaft",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0, 0, hinge_z - 0.12, 0, 0, hinge_z - 0.002],  # long: a loop rides on it
        size=[0.0025, 0, 0],
        contype=ct,
        conaffinity=ca,
        rgba=[0.55, 0.55, 0.6, 1],
    )
    # Closed, the gap is narrower than the 0.8 mm thread, so a thread wound about closed jaws
    # cannot slip between them; closing on a thread stops them a little open (GraspConfig).
    gap, thick, width = 0.0, 0.0015, 0.0025
    for jaw, sign in (("jaw_left", 1.0), ("jaw_right", -1.0)):
        child = body.add_body(name=f"{side}/{jaw}", pos=[0, 0, hinge_z])
        child.add_joint(
            name=f"{side}/{jaw}",
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=[-sign, 0, 0],
            range=[0, JAW_OPEN],
            damping=0.0005,
            armature=1e-6,
            solref_limit=[0.002, 1.0],
        )
        child.add_geom(
            name=f"{side}/{jaw}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[0, sign * (gap + thick) / 2, JAW_LENGTH / 2],
            size=[width / 2, thick / 2, JAW_LENGTH / 2],
            mass=0.002,
            contype=ct,
            conaffinity=ca,
            rgba=[0.4, 0.4, 0.45, 1],
        )
        child.add_site(
            name=f"{side}/{jaw}",
            pos=[0, sign * gap / 2, JAW_LENGTH - _JAW_TIP_AHEAD],
            size=[0.0003, 0, 0],
        )
    spec.add_equality(
        name=f"{side}/drive",
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        name1=f"{side}/target",
        name2=f"{side}/gripper",
        data=np.array([0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0], dtype=float),
        solref=[_DRIVE_TIMECONST, 1.0],
        solimp=[0.9, 0.95, 0.001, 0.5, 2.0],
    )
    spec.add_equality(
        name=f"{side}/jaw_mirror",
        type=mujoco.mjtEq.mjEQ_JOINT,
        name1=f"{side}/jaw_right",
        name2=f"{side}/jaw_left",
        data=np.concatenate([[0.0, 1.0], np.zeros(10)]),
        solref=[0.002, 1.0],
    )
    spec.add_actuator(
        name=f"{side}/jaw",
        target=f"{side}/jaw_left",
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        gaintype=mujoco.mjtGain.mjGAIN_FIXED,
        biastype=mujoco.mjtBias.mjBIAS_AFFINE,
        gainprm=[0.1] + [0] * 9,
        biasprm=[0, -0.1, 0] + [0] * 7,
        ctrlrange=[JAW_SQUEEZE, JAW_OPEN],
        ctrllimited=1,
    )


def _tool_quat_for_needle(
    handles: SutureHandles, data: mujoco.MjData, model: mujoco.MjModel, stitch: np.ndarray
) -> np.ndarray:
    """Tool orientation holding the needle across the jaws, jaws pointing down and inwards
    (in the stitch frame, whose rotation matrix is ``stitch`` (3, 3))."""
    needle = model.body(handles.needle_body).id
    tangent = data.xmat[needle].reshape(3, 3)[:, 0]
    z = stitch @ np.array([0.6, 0.3, -0.75])
    z -= np.dot(z, tangent) * tangent
    z /= np.linalg.norm(z)
    x = tangent - np.dot(tangent, z) * z
    x /= np.linalg.norm(x)
    mat = np.stack([x, np.cross(z, x), z], axis=1)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.ravel())
    return quat


def build_light_spec(config: LightConfig | None = None) -> tuple[mujoco.MjSpec, SutureHandles]:
    """The light scene as an ``MjSpec`` (grasps declared, inactive) and the suture's handles."""
    cfg = config or LightConfig()
    spec = mujoco.MjSpec()
    spec.modelname = "light"
    spec.compiler.degree = False
    set_solver_options(spec, cfg.timestep)
    spec.option.gravity = [float(v) for v in cfg.gravity]
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.stat.center = np.asarray(cfg.stitch_pos) + np.array([0, 0, 0.03])
    spec.stat.extent = 0.15
    stitch = np.asarray(cfg.stitch_pos, dtype=float)
    quat = np.asarray(cfg.stitch_quat, dtype=float)
    spec.worldbody.add_light(name="top", pos=stitch + np.array([0, -0.3, 0.6]), dir=[0, 0.45, -1])
    spec.worldbody.add_camera(
        name="overview", pos=stitch + np.array([0.0, -0.16, 0.14]), xyaxes=[1, 0, 0, 0, 0.66, 0.75]
    )
    # A stereo endoscope (eyes 5 mm apart, as the full scene's) 8 cm from the stitch, looking
    # down at it at 35 deg from vertical, so videos of both scenes show the same views.
    for eye, dx in (("left", -0.0025), ("right", 0.0025)):
        spec.worldbody.add_camera(
            name=f"endoscope_{eye}",
            pos=stitch + np.array([dx, -0.046, 0.066]),
            xyaxes=[1, 0, 0, 0, 0.819, 0.574],
            fovy=40.0,
        )
    tissue = spec.worldbody.add_body(name="tissue", pos=stitch, quat=quat)
    ct, ca = TISSUE_CONTACT
    tissue.add_geom(
        name="tissue_pad",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[0, 0, -cfg.pad_size[2]],
        size=list(cfg.pad_size),
        contype=ct,
        conaffinity=ca,
        friction=[0.3, 0.005, 0.0001],  # wet tissue is slippery
        rgba=[0.85, 0.55, 0.5, 1],
    )
    tissue.add_site(name="stitch", size=[0.001, 0, 0])
    handles = add_suture(
        spec, stitch_pos=stitch, stitch_quat=quat, tissue_body="tissue", config=cfg.suture
    )
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat / np.linalg.norm(quat))
    right = stitch + rot.reshape(3, 3) @ np.asarray(cfg.right_start)
    _add_gripper(spec, "left", stitch + np.array([0, 0, 0.05]), np.array([1.0, 0, 0, 0]))
    # Jaws pointing down (180 degrees about the stitch frame's x axis).
    down = np.zeros(4)
    mujoco.mju_mulQuat(down, quat / np.linalg.norm(quat), np.array([0.0, 1.0, 0.0, 0.0]))
    _add_gripper(spec, "right", right, down)
    for side in SIDES:
        declare_grasp(
            spec,
            name=side,
            jaw_body=f"{side}/jaw_left",
            thread_body=handles.vertex_bodies[0],
            needle_body=handles.needle_body,
            config=cfg.grasp,
        )
    return spec, handles


#: What of ``data`` a checkpoint keeps: all that the next step depends on (positions,
#: velocities, actuator and mocap commands, active equalities, the solver's warm start), so a
#: restored run continues bit for bit.
_CHECKPOINT_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


@dataclass(frozen=True, eq=False)
class LightCheckpoint:
    """A saved moment of a light scene (:meth:`LightScene.checkpoint`); picklable.

    Attributes:
        state: MuJoCo's integration state (``mj_getState`` with ``mjSTATE_INTEGRATION``).
        grasps: per side, the grasp's state outside ``data``.
        config: the options of the scene it was taken from.
    """

    state: np.ndarray
    grasps: dict[str, GraspState]
    config: LightConfig


class LightScene:
    """The compiled light scene with its grasps.

    Attributes:
        config: the options it was built from.
        model, data: MuJoCo model and data.
        suture: names and start state of the thread and needle.
        grasps: the ``left`` and ``right`` grasps.
    """

    def __init__(self, config: LightConfig | None = None) -> None:
        self.config = config or LightConfig()
        spec, self.suture = build_light_spec(self.config)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.grasps = {
            side: Grasp(
                self.model,
                name=side,
                tip_site=f"{side}/tool_tip",
                jaw_joints=(f"{side}/jaw_left", f"{side}/jaw_right"),
                thread_bodies=self.suture.vertex_bodies,
                needle_site=self.suture.needle_grasp_site,
                jaw_geoms=(f"{side}/jaw_left", f"{side}/jaw_right"),
                config=self.config.grasp,
            )
            for side in SIDES
        }
        self._mocap = {side: int(self.model.body(f"{side}/target").mocapid[0]) for side in SIDES}
        self._jaw = {side: self.model.actuator(f"{side}/jaw").id for side in SIDES}
        self.reset()

    def reset(self) -> None:
        """The paper's start state: thread through the tissue, needle held by the left gripper
        (jaws closed, grasp engaged), right gripper open at ``config.right_start``."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        self.suture.set_start_state(m, d)
        site = m.site(self.suture.needle_grasp_site).id
        d.mocap_pos[self._mocap["left"]] = d.site_xpos[site]
        stitch = d.xmat[m.body("tissue").id].reshape(3, 3)
        d.mocap_quat[self._mocap["left"]] = _tool_quat_for_needle(self.suture, d, m, stitch)
        for side in SIDES:  # the grippers start on their targets
            adr = m.jnt_qposadr[m.joint(f"{side}/gripper").id]
            d.qpos[adr : adr + 3] = d.mocap_pos[self._mocap[side]]
            d.qpos[adr + 3 : adr + 7] = d.mocap_quat[self._mocap[side]]
        d.ctrl[self._jaw["left"]] = JAW_SQUEEZE
        d.ctrl[self._jaw["right"]] = JAW_OPEN
        right = (
            m.jnt_qposadr[m.joint("right/jaw_left").id],
            m.jnt_qposadr[m.joint("right/jaw_right").id],
        )
        d.qpos[list(right)] = JAW_OPEN
        mujoco.mj_forward(m, d)
        held = self.grasps["left"].engage(m, d)
        if held is None or held.kind != "needle":  # pragma: no cover  (geometry guarantees it)
            raise SurgsimError("LightScene.reset: the left gripper did not reach the needle")
        for grasp in self.grasps.values():
            grasp.update(m, d)

    def checkpoint(self) -> LightCheckpoint:
        """Save the scene's moment; :meth:`restore` returns to it, and the run from there is
        the same, step for step, as the run from here (to try variations from one state)."""
        m, d = self.model, self.data
        state = np.empty(mujoco.mj_stateSize(m, _CHECKPOINT_STATE))
        mujoco.mj_getState(m, d, state, _CHECKPOINT_STATE)
        grasps = {side: grasp.state(m) for side, grasp in self.grasps.items()}
        return LightCheckpoint(state, grasps, self.config)

    def restore(self, checkpoint: LightCheckpoint) -> None:
        """Return to a :meth:`checkpoint` of a scene built with the same options.

        Raises:
            SurgsimError: when the checkpoint comes from a scene with other options.
        """
        if checkpoint.config != self.config:
            raise SurgsimError(
                "LightScene.restore: the checkpoint was taken in a scene with other options "
                f"({checkpoint.config!r}, this scene has {self.config!r})"
            )
        m, d = self.model, self.data
        mujoco.mj_setState(m, d, checkpoint.state, _CHECKPOINT_STATE)
        for side, grasp in self.grasps.items():
            grasp.set_state(m, d, checkpoint.grasps[side])
        mujoco.mj_forward(m, d)

    def set_gripper(self, side: str, pos: np.ndarray, quat: np.ndarray, jaw: float) -> None:
        """Command one gripper: tool-tip target position (3,) in m, orientation (4,)
        (w, x, y, z), and jaw opening as a fraction in [0, 1] (0 closed, 1 fully open)."""
        if side not in SIDES:
            raise SurgsimError(f"LightScene.set_gripper: side must be one of {SIDES}, got {side!r}")
        self.data.mocap_pos[self._mocap[side]] = pos
        self.data.mocap_quat[self._mocap[side]] = quat
        frac = float(np.clip(jaw, 0.0, 1.0))
        self.data.ctrl[self._jaw[side]] = JAW_SQUEEZE + frac * (JAW_OPEN - JAW_SQUEEZE)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps, updating the grasps after each."""
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)
            for grasp in self.grasps.values():
                grasp.update(self.model, self.data)

    def thread_points(self) -> np.ndarray:
        """Thread vertex positions, tail end first: (n, 3) in metres."""
        ids = [self.model.body(b).id for b in self.suture.vertex_bodies]
        return self.data.xpos[ids].copy()


#: Rolling friction of the thread on the pad with :func:`resist_rolling_on_pad` (m: resisting
#: torque per newton of normal force; the thread rolls only on slopes above 0.25 with it).
PAD_ROLLING_FRICTION = 1e-4
#: Torsional friction (m) for those contacts: about 0.3 times a 0.1 mm contact patch, instead
#: of MuJoCo's 5 mm default, which would pin the thread against turning on the pad.
PAD_TORSIONAL_FRICTION = 3e-5


def resist_rolling_on_pad(scene: LightScene) -> None:
    """Give the thread's contacts with the pad rolling friction (an experiment's option).

    MuJoCo's rod gives each thread edge a twist hinge, and with the shipped contacts (condim 3)
    only that hinge's inertia and the rod's twist stiffness resist rolling: on the tissue as the
    eval's episode 1 (seed 0) tilts it, 7.3 degrees, the tail rolls down the slope 0.55 mm in
    the first second (``scripts/thread_on_slope.py``). This sets the pad's contacts to condim 6
    (the thread's own stay 3, so its contacts with itself and the jaws are unchanged) with
    :data:`PAD_ROLLING_FRICTION` and :data:`PAD_TORSIONAL_FRICTION`; the thread then stays put.
    The needle's contacts with the pad (the only other geom it meets) get condim 6 too, with
    its coefficients where larger (MuJoCo takes the larger of a pair's). The shipped scene keeps
    condim 3: with this option the expert tied as many of the issue's first 20 scenes as
    without it (docs/knot_notes.md, 2026-12-22, session 17).
    Call it before the scene runs (after construction or :meth:`LightScene.reset`).
    """
    m = scene.model
    pad = m.geom("tissue_pad").id
    m.geom_condim[pad] = 6
    m.geom_friction[pad, 1:] = (PAD_TORSIONAL_FRICTION, PAD_ROLLING_FRICTION)
    # A pair's coefficients are the larger of the two: the thread's torsional default too.
    m.flex_friction[:, 1] = PAD_TORSIONAL_FRICTION
    m.flex_friction[:, 2] = PAD_ROLLING_FRICTION


def write_light_xml(path: Path = LIGHT_XML, config: LightConfig | None = None) -> str:
    """Write the light scene as MJCF with a ``start`` keyframe; returns the XML text.

    The file holds the left gripper's needle grasp active with the start-state anchors, so it
    shows the start state when loaded (``mujoco.MjModel.from_xml_path``) and reset to key 0.
    """
    scene = LightScene(config)
    spec, _ = build_light_spec(scene.config)
    d = scene.data
    spec.add_key(
        name="start",
        qpos=d.qpos.copy(),
        ctrl=d.ctrl.copy(),
        mpos=d.mocap_pos.ravel().copy(),
        mquat=d.mocap_quat.ravel().copy(),
    )
    eq = spec.equality("left/grasp_needle")
    eq.active = True
    eq.data = scene.model.eq_data[scene.model.equality("left/grasp_needle").id].copy()
    text = spec.to_xml()
    Path(path).write_text(text)
    return text
