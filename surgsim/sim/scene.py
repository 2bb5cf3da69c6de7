"""The operating scene, composed from the part models under ``models/`` with ``mujoco.MjSpec``.

The full scene is the room (floor, lights, overview camera), the operating table, the ceiling
gantry with four mount carriages, the ribcage mockup with four trocar ports, the artificial heart
with its tissue pad, up to four ceiling arms with an instrument or the stereo endoscope each, the
suture through the tissue at the stitch, and optional obstacles near the tissue. The ``light``
variant leaves out the gantry and the ribcage (arms, if any, then hang from fixed frames at their
mount poses).

World frame: z up, metres, floor at z = 0, table top at z = 0.80, nominal stitch at
(0, 0, 1.00), ribcage top at about 1.13, gantry beams at 2.2. Names: ports ``port_<k>`` (site) and
``port_<k>_ring`` (geom), tissue body ``tissue`` with site ``stitch``; arm ``k`` elements are
prefixed ``arm<k>/``; the suture's are prefixed ``suture/``.

Collision convention (contype/conaffinity, shared with :mod:`surgsim.sim.suture`): thread 1/1,
tissue 2/3, needle 2/2, instruments 4/3 (the endoscope tip 4/1), arm links 4/1, the rest of
the patient side 1/0. Arms and instruments do not collide with each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import mujoco
import numpy as np

from surgsim.errors import SurgsimError
from surgsim.sim.grasp import Grasp, GraspConfig, declare_grasp
from surgsim.sim.robot import ArmMount, attach_arm
from surgsim.sim.suture import SutureConfig, SutureHandles, add_suture, set_solver_options

__all__ = [
    "DEFAULT_ARMS",
    "DEFAULT_PORTS",
    "MODELS_DIR",
    "ArmConfig",
    "Obstacle",
    "Scene",
    "SceneConfig",
    "build_scene",
    "build_spec",
]

MODELS_DIR = Path(__file__).resolve().parents[2] / "models"

_GANTRY_BEAM_Z = 2.2  # beam axis height of models/gantry/gantry.xml (m)
_RIBCAGE_ON_TABLE = 0.80  # the ribcage frame sits on the table top (m)

# Defaults of the ribcage model (scripts/make_ribcage.py), in world coordinates (m): the sites
# lie on the chest surface between ribs, 12-15 cm from the stitch, 32-55 deg from vertical.
DEFAULT_PORTS: tuple[tuple[float, float, float], ...] = (
    (-0.025, 0.0975082, 1.07032),  # 0: left instrument
    (-0.025, -0.0975082, 1.07032),  # 1: right instrument
    (0.075, 0.0718451, 1.09909),  # 2: assist instrument
    (-0.075, -0.0236591, 1.12678),  # 3: endoscope
)

Tool = Literal["instrument", "endoscope"]


@dataclass(frozen=True)
class ArmConfig:
    """One ceiling arm.

    Attributes:
        tool: what the flange carries: ``"instrument"`` (gripper) or ``"endoscope"``.
        mount: (x, y, z) world position of the robot base frame (m); its z axis points down.
            On the gantry, x moves the bridge along the side beams, y the carriage along the
            bridge and z sets the drop post (0.10 .. 0.90 m under the beams).
        port: index of the trocar port the tool goes through.
    """

    tool: Tool
    mount: tuple[float, float, float]
    port: int


# Default roles: arm0 left, arm1 right, arm2 assist, arm3 endoscope. The mounts were
# chosen (by sweeping mount positions) so that each tool reaches through its port to the stitch
# well inside the arm's joint ranges; the long endoscope needs its base higher, at 1.95 m.
DEFAULT_ARMS: tuple[ArmConfig, ...] = (
    ArmConfig("instrument", (-0.30, 0.49, 1.80), 0),
    ArmConfig("instrument", (-0.30, -0.49, 1.80), 1),
    ArmConfig("instrument", (0.25, 0.45, 1.80), 2),
    ArmConfig("endoscope", (-0.45, -0.05, 1.95), 3),
)


@dataclass(frozen=True)
class Obstacle:
    """A fixed obstacle near the tissue (patient-side contact 1/0).

    Attributes:
        kind: ``"box"`` or ``"sphere"``.
        pos: (x, y, z) world centre (m).
        size: box half-sizes (3 values) or the sphere radius (1 value) (m).
    """

    kind: Literal["box", "sphere"]
    pos: tuple[float, float, float]
    size: tuple[float, ...]


@dataclass(frozen=True)
class SceneConfig:
    """What the scene contains and where.

    Attributes:
        variant: ``"full"`` (room, table, gantry, ribcage, heart) or ``"light"`` (no gantry, no
            ribcage).
        arms: up to four arms; arm ``k`` is prefixed ``arm<k>/``.
        ports: four trocar port positions, world frame (m); each port's z axis points from the
            stitch to the port.
        tissue_pos: stitch point on the tissue surface, world frame (m).
        tissue_quat: stitch frame orientation (w, x, y, z); +z out of the tissue.
        suture: the thread and needle (length, segment count, material), or ``None``.
        obstacles: fixed boxes and spheres near the tissue.
        timestep: physics step (s).
        gravcomp: MuJoCo gravity compensation on every arm and tool body, applied through the
            joint actuators (see :func:`surgsim.sim.robot.arm_spec`).
        pad_size: half sizes (x, y) of the tissue pad in the stitch frame (m), applied to its
            visual and collision geoms, or ``None`` for the heart model's own pad.
    """

    variant: Literal["full", "light"] = "full"
    arms: tuple[ArmConfig, ...] = DEFAULT_ARMS
    ports: tuple[tuple[float, float, float], ...] = DEFAULT_PORTS
    tissue_pos: tuple[float, float, float] = (0.0, 0.0, 1.0)
    tissue_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    suture: SutureConfig | None = field(default_factory=SutureConfig)
    obstacles: tuple[Obstacle, ...] = ()
    timestep: float = 0.001
    gravcomp: bool = False
    pad_size: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if self.variant not in ("full", "light"):
            raise SurgsimError(
                f"SceneConfig.variant: expected 'full' or 'light', got {self.variant!r}"
            )
        if len(self.arms) > 4:
            raise SurgsimError(
                f"SceneConfig.arms: the gantry has four mounts, got {len(self.arms)} arms"
            )
        if len(self.ports) != 4:
            raise SurgsimError(f"SceneConfig.ports: expected 4 positions, got {len(self.ports)}")
        for k, port in enumerate(self.ports):
            _check_vector(f"SceneConfig.ports[{k}]", port, 3)
        _check_vector("SceneConfig.tissue_pos", self.tissue_pos, 3)
        _check_vector("SceneConfig.tissue_quat", self.tissue_quat, 4)
        if np.linalg.norm(self.tissue_quat) < 1e-9:
            raise SurgsimError("SceneConfig.tissue_quat: expected a nonzero quaternion")
        for k, arm in enumerate(self.arms):
            where = f"SceneConfig.arms[{k}]"
            if arm.tool not in ("instrument", "endoscope"):
                raise SurgsimError(
                    f"{where}.tool: expected 'instrument' or 'endoscope', got {arm.tool!r}"
                )
            _check_vector(f"{where}.mount", arm.mount, 3)
            drop = _GANTRY_BEAM_Z - arm.mount[2]
            if self.variant == "full" and not 0.10 <= drop <= 0.90:
                raise SurgsimError(
                    f"{where}.mount: z = {arm.mount[2]} m is {drop:.2f} m under the gantry "
                    "beams; expected 0.10 .. 0.90 m (z from 1.30 to 2.10)"
                )
            if self.variant == "full" and not (
                abs(arm.mount[0]) <= 0.9 and abs(arm.mount[1]) <= 0.9
            ):
                raise SurgsimError(
                    f"{where}.mount: (x, y) = {arm.mount[:2]} is outside the gantry's beams "
                    "(|x|, |y| <= 0.9 m)"
                )
            if arm.port not in range(4):
                raise SurgsimError(f"{where}.port: expected 0 .. 3, got {arm.port!r}")
        for k, obstacle in enumerate(self.obstacles):
            where = f"SceneConfig.obstacles[{k}]"
            _check_vector(f"{where}.pos", obstacle.pos, 3)
            expected = {"box": 3, "sphere": 1}.get(obstacle.kind)
            if expected is None:
                raise SurgsimError(
                    f"{where}.kind: expected 'box' or 'sphere', got {obstacle.kind!r}"
                )
            _check_vector(f"{where}.size", obstacle.size, expected)
            if min(obstacle.size) <= 0:
                raise SurgsimError(f"{where}.size: expected positive sizes, got {obstacle.size}")
        if not (np.isfinite(self.timestep) and 1e-5 <= self.timestep <= 0.01):
            raise SurgsimError(
                f"SceneConfig.timestep: expected 1e-5 .. 0.01 s, got {self.timestep}"
            )
        if self.pad_size is not None:
            _check_vector("SceneConfig.pad_size", self.pad_size, 2)
            if min(self.pad_size) <= 0:
                raise SurgsimError(
                    f"SceneConfig.pad_size: expected two positive half sizes (m), got "
                    f"{self.pad_size!r}"
                )


def _check_vector(where: str, value: object, n: int) -> None:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SurgsimError(f"{where}: expected {n} numbers, got {value!r}") from None
    if array.shape != (n,) or not np.all(np.isfinite(array)):
        raise SurgsimError(f"{where}: expected {n} finite numbers, got {value!r}")


def _quat_z_to(direction: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) that turns +z onto ``direction`` (3,) by the shortest arc."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    axis = np.cross([0.0, 0.0, 1.0], d)
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        return np.array([1.0, 0.0, 0.0, 0.0]) if d[2] > 0 else np.array([0.0, 1.0, 0.0, 0.0])
    angle = np.arctan2(s, d[2])
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis / s])


def _parts(variant: str) -> list[Path]:
    names = ["scenes/room.xml", "table/table.xml", "heart/heart.xml"]
    if variant == "full":
        names += ["gantry/gantry.xml", "ribcage/ribcage.xml"]
    return [MODELS_DIR / name for name in names]


def _place_ports(spec: mujoco.MjSpec, config: SceneConfig) -> None:
    """Move each port site and ring to the configured position, z axis away from the stitch."""
    origin = np.array([0.0, 0.0, _RIBCAGE_ON_TABLE])
    for k, port in enumerate(config.ports):
        local = np.asarray(port, dtype=float) - origin
        direction = np.asarray(port, dtype=float) - np.asarray(config.tissue_pos, dtype=float)
        if np.linalg.norm(direction) < 0.02:
            raise SurgsimError(
                f"SceneConfig.ports[{k}]: the port is {np.linalg.norm(direction):.3f} m from the "
                "stitch; expected at least 0.02 m"
            )
        quat = _quat_z_to(direction)
        for element in (spec.site(f"port_{k}"), spec.geom(f"port_{k}_ring")):
            element.pos = local
            element.quat = quat


def _place_mounts(spec: mujoco.MjSpec, config: SceneConfig) -> list[mujoco.MjsSite]:
    """Mount sites for the arms: gantry carriages (full) or fixed world sites (light)."""
    sites = []
    for k, arm in enumerate(config.arms):
        x, y, z = arm.mount
        if config.variant == "full":
            drop = _GANTRY_BEAM_Z - z
            spec.body(f"bridge_{k}").pos = [x, 0.0, _GANTRY_BEAM_Z]
            spec.body(f"carriage_{k}").pos = [0.0, y, 0.0]
            # Drop post from 0.06 m under the beam axis down to the flange plate.
            post = spec.geom(f"carriage_{k}_post")
            post.size = [0.03, 0.03, (drop - 0.06) / 2]
            post.pos = [0.0, 0.0, -(drop + 0.06) / 2]
            spec.geom(f"carriage_{k}_flange").pos = [0.0, 0.0, -drop + 0.005]
            site = spec.site(f"mount_{k}")
            site.pos = [0.0, 0.0, -drop]
        else:
            site = spec.worldbody.add_site(
                name=f"mount_{k}", pos=[x, y, z], quat=[0.0, 1.0, 0.0, 0.0], group=5
            )
        sites.append(site)
    return sites


def _add_obstacles(spec: mujoco.MjSpec, config: SceneConfig) -> None:
    for k, obstacle in enumerate(config.obstacles):
        kind = mujoco.mjtGeom.mjGEOM_BOX if obstacle.kind == "box" else mujoco.mjtGeom.mjGEOM_SPHERE
        size = list(obstacle.size) + [0.0] * (3 - len(obstacle.size))
        spec.worldbody.add_geom(
            name=f"obstacle_{k}",
            type=kind,
            pos=list(obstacle.pos),
            size=size,
            contype=1,
            conaffinity=0,
            rgba=[0.95, 0.75, 0.2, 0.6],
            group=1,
        )


def build_spec(config: SceneConfig | None = None) -> tuple[mujoco.MjSpec, SutureHandles | None]:
    """Compose the scene as an editable ``MjSpec`` (not yet compiled).

    Returns:
        The spec, and the suture's handles (``None`` when ``config.suture`` is ``None``).
    """
    config = config or SceneConfig()
    includes = "".join(f'<include file="{path}"/>' for path in _parts(config.variant))
    spec = mujoco.MjSpec.from_string(
        f'<mujoco model="surgsim_{config.variant}">{includes}</mujoco>'
    )
    spec.modelname = f"surgsim_{config.variant}"
    set_solver_options(spec, config.timestep)  # the thread's needs (suture.py, design.md)
    heart = spec.body("heart")
    heart.pos = list(config.tissue_pos)
    heart.quat = list(np.asarray(config.tissue_quat) / np.linalg.norm(config.tissue_quat))
    if config.variant == "full":
        spec.body("ribcage").pos = [0.0, 0.0, _RIBCAGE_ON_TABLE]
        _place_ports(spec, config)
    mounts = _place_mounts(spec, config)
    _attach_arms(spec, config, mounts)
    _add_obstacles(spec, config)
    handles = None
    if config.suture is not None:
        handles = add_suture(
            spec,
            stitch_pos=np.asarray(config.tissue_pos, dtype=float),
            stitch_quat=np.asarray(config.tissue_quat, dtype=float),
            tissue_body="tissue",
            config=config.suture,
        )
        _name_thread_joints(spec, handles)
        for k, arm in enumerate(config.arms):
            if arm.tool == "instrument":
                prefix = Scene.arm_prefix(k)
                declare_grasp(
                    spec,
                    name=prefix[:-1],
                    jaw_body=f"{prefix}jaw_left",
                    thread_body=handles.vertex_bodies[0],
                    needle_body=handles.needle_body,
                )
    _add_home_key(spec, config, handles)
    if config.pad_size is not None:
        for name in ("tissue_pad", "tissue_collision"):
            geom = spec.geom(name)
            geom.size = [config.pad_size[0], config.pad_size[1], geom.size[2]]
    return spec, handles


def _name_thread_joints(spec: mujoco.MjSpec, handles: SutureHandles) -> None:
    """Name the flexcomp's generated vertex joints ``<vertex body>/joint<i>`` and its edge
    equality ``<flex>_edges`` (every element of a scene is named)."""
    for name in handles.vertex_bodies:
        for i, joint in enumerate(spec.body(name).joints):
            if not joint.name:
                joint.name = f"{name}/joint{i}"
    for equality in spec.equalities:
        # The flexcomp's inextensible-edge constraint comes unnamed.
        if not equality.name and equality.type == mujoco.mjtEq.mjEQ_FLEX:
            equality.name = f"{handles.flex}_edges"


def _add_home_key(spec: mujoco.MjSpec, config: SceneConfig, handles: SutureHandles | None) -> None:
    """Replace the arms' keyframes by one scene keyframe ``home``: every tool inserted through
    its port towards the stitch, the suture in its start state through the tissue (so the
    static XML opens there too)."""
    keys = list(spec.keys)
    model = spec.compile()
    data = mujoco.MjData(model)
    for k in range(model.nkey):
        # Each arm's key holds that arm's home joints; the other entries are qpos0.
        key_qpos = model.key_qpos[k]
        changed = key_qpos != model.qpos0
        data.qpos[changed] = key_qpos[changed]
        data.ctrl[:] += model.key_ctrl[k]
    if handles is not None:
        handles.set_start_state(model, data)
    for k, arm in enumerate(config.arms):
        _insert_through_port(model, data, config, k, arm)
    for key in keys:
        spec.delete(key)
    spec.add_key(name="home", qpos=data.qpos.tolist(), ctrl=data.ctrl.tolist())


# Start depth of each tool: its tip this far from the stitch along the port axis (m).
_TIP_STANDOFF = {"instrument": 0.04, "endoscope": 0.07}


def _insert_through_port(
    model: mujoco.MjModel, data: mujoco.MjData, config: SceneConfig, k: int, arm: ArmConfig
) -> None:
    """Solve arm ``k``'s joints (damped least squares) so that its tool axis runs through its
    port to the stitch with the tip ``_TIP_STANDOFF`` from the stitch (the endoscope also
    rolled so that its image is level); writes ``data.qpos``.

    Raises SurgsimError when the mount cannot reach that pose (within 1 mm and 1 degree).
    """
    prefix = Scene.arm_prefix(k)
    stitch = np.asarray(config.tissue_pos, dtype=float)
    port = np.asarray(config.ports[arm.port], dtype=float)
    axis = (stitch - port) / np.linalg.norm(stitch - port)  # tool +z, into the patient
    target = stitch - _TIP_STANDOFF[arm.tool] * axis
    roll_y = None
    if arm.tool == "endoscope":
        # Image up is the endoscope's -y axis: turn it to world up seen along the view axis,
        # so the endoscope image is level.
        up = np.array([0.0, 0.0, 1.0]) - axis[2] * axis
        roll_y = -up / np.linalg.norm(up)
    site = model.site(f"{prefix}tool_tip").id
    joints = [model.joint(f"{prefix}joint{j}").id for j in range(1, 7)]
    qadr = model.jnt_qposadr[joints]
    dofs = model.jnt_dofadr[joints]
    low, high = model.jnt_range[joints, 0], model.jnt_range[joints, 1]
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    error = np.inf
    for _ in range(300):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        frame = data.site_xmat[site].reshape(3, 3)
        rotation_error = np.cross(frame[:, 2], axis)
        if roll_y is not None:
            rotation_error += np.cross(frame[:, 1], roll_y)
        e = np.concatenate([target - data.site_xpos[site], 0.3 * rotation_error])
        error = float(np.linalg.norm(e))
        if error < 1e-6:
            break
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        jac = np.vstack([jacp[:, dofs], 0.3 * jacr[:, dofs]])
        step = jac.T @ np.linalg.solve(jac @ jac.T + 1e-4 * np.eye(6), e)
        data.qpos[qadr] = np.clip(data.qpos[qadr] + np.clip(step, -0.2, 0.2), low, high)
    mujoco.mj_kinematics(model, data)
    position_error = np.linalg.norm(target - data.site_xpos[site])
    angle = np.arccos(np.clip(data.site_xmat[site].reshape(3, 3)[:, 2] @ axis, -1.0, 1.0))
    if position_error > 1e-3 or angle > np.radians(1.0):
        raise SurgsimError(
            f"SceneConfig.arms[{k}]: from mount {arm.mount} the {arm.tool} cannot reach "
            f"through port {arm.port} (left {position_error * 1000:.1f} mm and "
            f"{np.degrees(angle):.1f} deg off); move the mount closer"
        )


def _attach_arms(
    spec: mujoco.MjSpec, config: SceneConfig, mounts: list[mujoco.MjsSite]
) -> list[ArmMount]:
    """Hang each configured arm, tool on its flange, at its mount site (z axis down)."""
    attached = []
    for k, (arm, site) in enumerate(zip(config.arms, mounts, strict=True)):
        parent = spec.body(f"carriage_{k}") if config.variant == "full" else spec.worldbody
        attached.append(
            attach_arm(
                spec,
                prefix=Scene.arm_prefix(k),
                pos=list(site.pos),
                quat=list(site.quat),
                tool=arm.tool,
                gravcomp=config.gravcomp,
                parent=parent,
            )
        )
    return attached


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled scene with named accessors.

    Attributes:
        model: the compiled model.
        config: what it was built from.
        suture: names and start state of the thread (``None`` without a suture).
    """

    model: mujoco.MjModel
    config: SceneConfig
    suture: SutureHandles | None

    def make_data(self) -> mujoco.MjData:
        """A fresh ``MjData`` in the start state (keyframe ``home`` if present, the suture
        through the tissue), after ``mj_forward``."""
        data = mujoco.MjData(self.model)
        home = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, "home")
        if home >= 0:
            mujoco.mj_resetDataKeyframe(self.model, data, home)
        if self.suture is not None:
            self.suture.set_start_state(self.model, data)
        mujoco.mj_forward(self.model, data)
        return data

    def _id(self, kind: mujoco.mjtObj, name: str, what: str) -> int:
        index = mujoco.mj_name2id(self.model, kind, name)
        if index < 0:
            raise SurgsimError(f"scene: no {what} named {name!r}")
        return index

    def site_id(self, name: str) -> int:
        """Index of the site called ``name`` (SurgsimError if there is none)."""
        return self._id(mujoco.mjtObj.mjOBJ_SITE, name, "site")

    def body_id(self, name: str) -> int:
        """Index of the body called ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_BODY, name, "body")

    def camera_id(self, name: str) -> int:
        """Index of the camera called ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_CAMERA, name, "camera")

    def sensor(self, data: mujoco.MjData, name: str) -> np.ndarray:
        """Reading of sensor ``name`` in ``data`` (copy, shape (dim,), SI units)."""
        index = self._id(mujoco.mjtObj.mjOBJ_SENSOR, name, "sensor")
        adr, dim = self.model.sensor_adr[index], self.model.sensor_dim[index]
        return data.sensordata[adr : adr + dim].copy()

    @staticmethod
    def arm_prefix(k: int) -> str:
        """Name prefix of arm ``k``'s elements, ``arm<k>/``."""
        return f"arm{k}/"

    def port_site(self, k: int) -> int:
        """Site index of trocar port ``k``."""
        return self.site_id(f"port_{k}")

    @property
    def stitch_site(self) -> int:
        """Site index of the stitch on the tissue."""
        return self.site_id("stitch")

    def arm_actuators(self, k: int) -> np.ndarray:
        """Indices of arm ``k``'s actuators (arm joints, then its tool's), shape (n,)."""
        prefix = self.arm_prefix(k)
        ids = [i for i in range(self.model.nu) if self.model.actuator(i).name.startswith(prefix)]
        if not ids:
            raise SurgsimError(f"scene: arm {k} has no actuators (arms: {len(self.config.arms)})")
        return np.asarray(ids, dtype=int)

    def grasp(self, k: int, config: GraspConfig | None = None) -> Grasp:
        """The grasp of instrument arm ``k`` on the suture (equalities ``arm<k>/grasp_*``)."""
        if self.suture is None:
            raise SurgsimError("scene: there is no suture to grasp (SceneConfig.suture is None)")
        if not 0 <= k < len(self.config.arms) or self.config.arms[k].tool != "instrument":
            raise SurgsimError(f"scene: arm {k} does not carry an instrument")
        prefix = self.arm_prefix(k)
        return Grasp(
            self.model,
            name=prefix[:-1],
            tip_site=f"{prefix}tool_tip",
            jaw_joints=(f"{prefix}jaw_left_hinge", f"{prefix}jaw_right_hinge"),
            thread_bodies=self.suture.vertex_bodies,
            needle_site=self.suture.needle_grasp_site,
            config=config,
        )

    def endoscope_cameras(self) -> tuple[int, int]:
        """Camera indices (left, right) of the endoscope."""
        for k, arm in enumerate(self.config.arms):
            if arm.tool == "endoscope":
                prefix = self.arm_prefix(k)
                return (
                    self.camera_id(f"{prefix}endoscope_left"),
                    self.camera_id(f"{prefix}endoscope_right"),
                )
        raise SurgsimError("scene: no arm carries the endoscope")


def build_scene(config: SceneConfig | None = None) -> Scene:
    """Compose and compile the scene described by ``config`` (default: the knot scene)."""
    config = config or SceneConfig()
    spec, handles = build_spec(config)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise SurgsimError(f"scene: the composed model does not compile: {exc}") from None
    return Scene(model=model, config=config, suture=handles)
