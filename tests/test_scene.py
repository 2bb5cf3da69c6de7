"""The composed scenes: compile cleanly, stay sane under random control, read plausible sensors."""

from __future__ import annotations

import importlib.util
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path

import mujoco
import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.sim.hold import JointHold
from surgsim.sim.scene import ArmConfig, Obstacle, Scene, SceneConfig, build_scene
from surgsim.sim.suture import thread_points

ROOT = Path(__file__).resolve().parents[1]
LIGHT = SceneConfig(variant="light", arms=())


@contextmanager
def _no_mujoco_warnings() -> Iterator[list[str]]:
    """Collect MuJoCo's C-level warnings and Python warnings; the caller asserts none came."""
    messages: list[str] = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(messages.append)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            yield messages
        messages.extend(str(w.message) for w in caught)
    finally:
        mujoco.set_mju_user_warning(previous)


@cache
def _scene(variant: str) -> Scene:
    return build_scene(SceneConfig() if variant == "full" else LIGHT)


def _segment_distances(points: np.ndarray) -> np.ndarray:
    """Closest distance between every pair of thread segments at least 3 apart, (pairs,)."""
    p0, p1 = points[:-1], points[1:]
    i, j = np.triu_indices(len(p0), k=3)
    a0, a1, b0, b1 = p0[i], p1[i], p0[j], p1[j]
    # Sample each segment at 5 points: exact enough at 0.1 mm against a 0.8 mm thread.
    s = np.linspace(0.0, 1.0, 5)
    pa = a0[:, None, :] + s[None, :, None] * (a1 - a0)[:, None, :]
    pb = b0[:, None, :] + s[None, :, None] * (b1 - b0)[:, None, :]
    d = np.linalg.norm(pa[:, :, None, :] - pb[:, None, :, :], axis=-1)
    return d.reshape(len(i), -1).min(axis=1)


def _inside_tissue(
    scene: Scene, data: mujoco.MjData, points: np.ndarray, depth: float = 0.0004
) -> np.ndarray:
    """Whether each point (n, 3) lies inside the tissue pad by more than ``depth`` (m)."""
    geom = scene.model.geom("tissue_collision")
    centre = data.geom_xpos[geom.id]
    rot = data.geom_xmat[geom.id].reshape(3, 3)
    local = (points - centre) @ rot
    return np.all(np.abs(local) < geom.size - depth, axis=1)


@pytest.mark.parametrize("variant", ["full", "light"])
def test_scene_compiles_without_warnings_and_every_element_is_named(variant: str) -> None:
    with _no_mujoco_warnings() as messages:
        scene = build_scene(SceneConfig() if variant == "full" else LIGHT)
        data = scene.make_data()
        mujoco.mj_step(scene.model, data)
    assert messages == []
    assert all(w.number == 0 for w in data.warning)
    model = scene.model
    kinds = {
        "body": (model.nbody, mujoco.mjtObj.mjOBJ_BODY, 1),
        "joint": (model.njnt, mujoco.mjtObj.mjOBJ_JOINT, 0),
        "site": (model.nsite, mujoco.mjtObj.mjOBJ_SITE, 0),
        "actuator": (model.nu, mujoco.mjtObj.mjOBJ_ACTUATOR, 0),
        "sensor": (model.nsensor, mujoco.mjtObj.mjOBJ_SENSOR, 0),
        "equality": (model.neq, mujoco.mjtObj.mjOBJ_EQUALITY, 0),
    }
    for kind, (count, obj, start) in kinds.items():
        unnamed = [i for i in range(start, count) if not mujoco.mj_id2name(model, obj, i)]
        assert unnamed == [], f"unnamed {kind}s: {unnamed}"


def test_full_scene_has_the_agreed_names() -> None:
    scene = _scene("full")
    model = scene.model
    for k in range(4):
        scene.port_site(k)
        model.geom(f"port_{k}_ring")
        scene.arm_actuators(k)
    for k in range(3):
        for name in ("tool_tip", "shaft_top", "shaft_end", "jaw_left", "jaw_right"):
            scene.site_id(f"arm{k}/{name}")
        for name in ("shaft_force", "shaft_torque", "jaw_force"):
            model.sensor(f"arm{k}/{name}")
    left, right = scene.endoscope_cameras()
    assert model.camera(left).name == "arm3/endoscope_left"
    assert model.camera(right).name == "arm3/endoscope_right"
    assert scene.body_id("tissue") == model.site_bodyid[scene.stitch_site]
    with pytest.raises(SurgsimError, match="no site named 'nope'"):
        scene.site_id("nope")


def test_tools_start_through_their_ports_aimed_at_the_stitch() -> None:
    scene = _scene("full")
    data = scene.make_data()
    stitch = data.site_xpos[scene.stitch_site]
    for k, arm in enumerate(scene.config.arms):
        port = data.site_xpos[scene.port_site(arm.port)]
        tip = data.site_xpos[scene.site_id(f"arm{k}/tool_tip")]
        axis = data.site_xmat[scene.site_id(f"arm{k}/tool_tip")].reshape(3, 3)[:, 2]
        to_stitch = (stitch - port) / np.linalg.norm(stitch - port)
        np.testing.assert_allclose(axis, to_stitch, atol=0.02)
        # The port lies on the tool's axis line (the remote centre), within 1 mm.
        offset = port - tip
        assert np.linalg.norm(offset - (offset @ axis) * axis) < 1e-3
        assert offset @ axis < 0  # the tip is inside, past the port
    # The endoscope is rolled so that its image is level: image x horizontal, image up up.
    left, _ = scene.endoscope_cameras()
    cam = data.cam_xmat[left].reshape(3, 3)
    assert abs(cam[2, 0]) < 0.02 and cam[2, 1] > 0.3


@pytest.mark.slow
@pytest.mark.parametrize(("variant", "seed"), [("full", 0), ("full", 1), ("light", 0)])
def test_one_second_of_random_control_stays_sane(variant: str, seed: int) -> None:
    scene = _scene(variant)
    model, data = scene.model, scene.make_data()
    rng = np.random.default_rng(seed)
    low, high = model.actuator_ctrlrange.T
    points0 = thread_points(model, data, scene.suture)
    bite = list(scene.suture.held_vertices)
    free = np.setdiff1d(np.arange(len(points0)), range(bite[0] - 1, bite[-1] + 2))
    min_gap = np.inf
    steps = round(1.0 / model.opt.timestep)
    for step in range(steps):
        if step % 20 == 0:  # a new random command every 20 ms, across each actuator's range
            data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data)
        if step % 10 == 0:
            points = thread_points(model, data, scene.suture)
            min_gap = min(min_gap, _segment_distances(points).min())
            # An impact may sink the thread into the pad while its soft contact stops it (about
            # speed x its 2 ms time constant: the tail whipped onto the pad at step 170 of
            # (full, 0) sank 0.6 mm under the surface on one machine and 1.0 mm on another,
            # AMD EPYC with AVX2, where the run's chaos starts from other last bits of the
            # arithmetic, and was out 20 ms later); passing through the 8 mm pad would take it
            # far deeper, and it must not stay in.
            assert not np.any(_inside_tissue(scene, data, points[free], depth=0.0015)), step
    points = thread_points(model, data, scene.suture)
    assert not np.any(_inside_tissue(scene, data, points[free]))
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    assert all(w.number == 0 for w in data.warning)
    # Nothing explodes: full-range random torque spins the light joints fastest (instrument
    # wrist yaw and the thread's twist peak at about 60-80 rad/s); a blow-up is far beyond.
    assert np.abs(data.qvel).max() < 200.0
    # The thread never passes through itself: segments stay apart by most of its diameter.
    assert min_gap > 0.5 * 2 * scene.suture.config.radius
    assert data.time == pytest.approx(1.0)


@pytest.mark.parametrize("gravcomp", [False, True])
def test_shaft_sensor_reads_the_instrument_weight_at_rest(gravcomp: bool) -> None:
    # Gravity compensation goes through the joint actuators, so the strain gauges still carry
    # the instrument's weight.
    scene = _scene("full") if not gravcomp else build_scene(SceneConfig(gravcomp=True))
    model, data = scene.model, scene.make_data()
    hold = JointHold.at(model, data.qpos)
    for _ in range(300):
        hold(model, data)
        mujoco.mj_step(model, data)
    g = np.linalg.norm(model.opt.gravity)
    for k in range(3):
        weight = model.body_subtreemass[scene.body_id(f"arm{k}/instrument")] * g
        force = scene.sensor(data, f"arm{k}/shaft_force")
        assert np.linalg.norm(force) == pytest.approx(weight, rel=0.05), k
        # ... and it points along gravity (sensor frame -> world).
        rot = data.site_xmat[scene.site_id(f"arm{k}/shaft_top")].reshape(3, 3)
        world = rot @ force
        assert abs(world[2]) / np.linalg.norm(world) > 0.99
        # The jaws touch nothing 4 cm from the stitch: no contact force.
        assert scene.sensor(data, f"arm{k}/jaw_force") == pytest.approx([0.0])


def test_light_variant_has_no_gantry_or_ribcage_and_obstacles_are_added() -> None:
    obstacles = (
        Obstacle("box", (0.03, 0.0, 1.02), (0.005, 0.005, 0.02)),
        Obstacle("sphere", (-0.03, 0.02, 1.01), (0.008,)),
    )
    scene = build_scene(SceneConfig(variant="light", arms=(), obstacles=obstacles))
    names = {scene.model.body(i).name for i in range(scene.model.nbody)}
    assert "gantry" not in names and "ribcage" not in names and "heart" in names
    box, sphere = scene.model.geom("obstacle_0"), scene.model.geom("obstacle_1")
    assert box.type[0] == mujoco.mjtGeom.mjGEOM_BOX
    assert sphere.size[0] == pytest.approx(0.008)
    # The thread (1/1) collides with obstacles (1/0).
    assert box.contype[0] & 1


def test_tissue_pose_and_ports_follow_the_config() -> None:
    angle = 0.3
    quat = (np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0)
    ports = (
        (-0.02, 0.1, 1.08),
        (-0.025, -0.0975082, 1.07032),
        (0.075, 0.07, 1.1),
        (-0.075, -0.0236591, 1.12678),
    )
    config = SceneConfig(arms=(), tissue_pos=(0.01, 0.02, 1.01), tissue_quat=quat, ports=ports)
    scene = build_scene(config)
    data = scene.make_data()
    np.testing.assert_allclose(data.site_xpos[scene.stitch_site], (0.01, 0.02, 1.01), atol=1e-9)
    z = data.site_xmat[scene.stitch_site].reshape(3, 3)[:, 2]
    np.testing.assert_allclose(z, (0, -np.sin(angle), np.cos(angle)), atol=1e-9)
    np.testing.assert_allclose(data.site_xpos[scene.port_site(0)], ports[0], atol=1e-9)
    # The thread starts through the moved tissue.
    points = thread_points(scene.model, data, scene.suture)
    held = points[list(scene.suture.held_vertices)]
    assert np.all(np.linalg.norm(held - data.site_xpos[scene.stitch_site], axis=1) < 0.01)


def test_mounts_move_the_gantry_carriages() -> None:
    arms = (ArmConfig("instrument", (-0.25, 0.45, 1.75), 0),)
    scene = build_scene(SceneConfig(arms=arms, suture=None))
    data = scene.make_data()
    np.testing.assert_allclose(data.site("mount_0").xpos, (-0.25, 0.45, 1.75), atol=1e-9)
    np.testing.assert_allclose(data.body("arm0/base").xpos, (-0.25, 0.45, 1.75), atol=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"variant": "heavy"}, "SceneConfig.variant"),
        ({"arms": (ArmConfig("instrument", (0, 0, 1.8), 0),) * 5}, "four mounts"),
        ({"arms": (ArmConfig("scalpel", (0, 0, 1.8), 0),)}, r"arms\[0\].tool"),
        ({"arms": (ArmConfig("instrument", (0, 0, 1.0), 0),)}, r"arms\[0\].mount"),
        ({"arms": (ArmConfig("instrument", (1.5, 0, 1.8), 0),)}, "outside the gantry"),
        ({"arms": (ArmConfig("instrument", (0, 0, 1.8), 7),)}, r"arms\[0\].port"),
        ({"ports": ((0, 0, 1.1),)}, "SceneConfig.ports"),
        ({"tissue_pos": (0, 0)}, "SceneConfig.tissue_pos"),
        ({"obstacles": (Obstacle("cone", (0, 0, 1), (0.01,)),)}, r"obstacles\[0\].kind"),
        ({"obstacles": (Obstacle("box", (0, 0, 1), (0.01,)),)}, r"obstacles\[0\].size"),
        ({"timestep": 0.5}, "SceneConfig.timestep"),
    ],
)
def test_bad_config_is_refused_with_a_clear_message(kwargs: dict, message: str) -> None:
    with pytest.raises(SurgsimError, match=message):
        SceneConfig(**kwargs)


def test_unreachable_mount_is_refused() -> None:
    arms = (ArmConfig("instrument", (0.8, 0.8, 1.8), 0),)
    with pytest.raises(SurgsimError, match="cannot reach through port 0"):
        build_scene(SceneConfig(arms=arms, suture=None))


def test_committed_knot_xml_is_up_to_date_and_loads_directly() -> None:
    path = ROOT / "scripts" / "export_scenes.py"
    spec = importlib.util.spec_from_file_location("export_scenes", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    knot = ROOT / "models" / "scenes" / "knot.xml"
    assert knot.read_text() == module.document(), (
        "models/scenes/knot.xml is stale (a part model, the arm, instrument, suture or scene "
        "code changed): run .venv/bin/python scripts/export_scenes.py"
    )
    with _no_mujoco_warnings() as messages:
        model = mujoco.MjModel.from_xml_path(str(knot))
    assert messages == []
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    reference = _scene("full").make_data()
    np.testing.assert_allclose(data.qpos, reference.qpos, atol=1e-5)  # 6 digits in the XML


def test_gravity_compensation_keeps_idle_arms_still() -> None:
    scene = build_scene(SceneConfig(gravcomp=True, suture=None))
    model, data = scene.model, scene.make_data()
    joints = [model.joint(f"arm{k}/joint{j}") for k in range(4) for j in range(1, 7)]
    arm_dofs = [joint.dofadr[0] for joint in joints]
    arm_qpos = [joint.qposadr[0] for joint in joints]
    start = data.qpos.copy()
    for _ in range(300):
        mujoco.mj_step(model, data)  # ctrl stays zero: only gravity compensation acts
    assert np.abs(data.qvel[arm_dofs]).max() < 1e-3
    np.testing.assert_allclose(data.qpos[arm_qpos], start[arm_qpos], atol=1e-4)
    # Without it the same arms sag.
    sagging = build_scene(SceneConfig(suture=None))
    data = sagging.make_data()
    for _ in range(300):
        mujoco.mj_step(sagging.model, data)
    assert np.abs(data.qvel[arm_dofs]).max() > 0.1


@pytest.mark.slow
@pytest.mark.parametrize(
    "path", sorted((ROOT / "models" / "scenes").glob("*.xml")), ids=lambda p: p.name
)
def test_every_static_scene_file_runs_a_second_of_random_control(path: Path) -> None:
    with _no_mujoco_warnings() as messages:
        model = mujoco.MjModel.from_xml_path(str(path))
    assert messages == []
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    rng = np.random.default_rng(1)
    low, high = model.actuator_ctrlrange.T
    for step in range(round(1.0 / model.opt.timestep)):
        if step % 20 == 0:
            data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qpos))
    assert all(w.number == 0 for w in data.warning)
    assert np.abs(data.qvel).max(initial=0.0) < 200.0


def test_light_variant_hangs_arms_from_fixed_mounts() -> None:
    scene = build_scene(SceneConfig(variant="light", suture=None))
    data = scene.make_data()
    for k, arm in enumerate(scene.config.arms):
        np.testing.assert_allclose(data.body(f"arm{k}/base").xpos, arm.mount, atol=1e-9)
        z = data.body(f"arm{k}/base").xmat.reshape(3, 3)[:, 2]
        np.testing.assert_allclose(z, [0, 0, -1], atol=1e-9)  # hanging, z axis down
    assert scene.model.nu == 33  # 4 x 6 arm motors, 3 x (2 wrist motors + jaw servo)


def test_collision_filters_keep_robots_apart_and_the_thread_in_touch() -> None:
    scene = _scene("full")
    model = scene.model
    flex = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, scene.suture.flex)
    thread = (model.flex_contype[flex], model.flex_conaffinity[flex])
    assert model.flex_selfcollide[flex] != 0  # a knot needs self-contact

    def bits(name: str) -> tuple[int, int]:
        g = model.geom(name).id
        return model.geom_contype[g], model.geom_conaffinity[g]

    def collide(a: tuple[int, int], b: tuple[int, int]) -> bool:
        return bool((a[0] & b[1]) or (b[0] & a[1]))

    for name in ("tissue_collision", "ventricles_collision", "rib_3_6_collision", "floor"):
        assert collide(thread, bits(name)), name
    for k in range(3):
        assert collide(thread, bits(f"arm{k}/jaw_left_collision"))
        assert collide(bits(f"arm{k}/jaw_left_collision"), bits("tissue_collision"))
    # No robot-robot contact pairs: arm links and instruments never test each other.
    robot = [g for g in range(model.ngeom) if model.geom(g).name.startswith("arm")]
    robot = [g for g in robot if model.geom_contype[g] or model.geom_conaffinity[g]]
    assert len(robot) > 20
    for i in robot:
        for j in robot:
            a = (model.geom_contype[i], model.geom_conaffinity[i])
            b = (model.geom_contype[j], model.geom_conaffinity[j])
            assert not collide(a, b), (model.geom(i).name, model.geom(j).name)


def test_pad_size_resizes_the_tissue_pad_and_is_checked() -> None:
    scene = build_scene(SceneConfig(variant="light", suture=None, pad_size=(0.07, 0.06)))
    for name in ("tissue_pad", "tissue_collision"):
        assert scene.model.geom(name).size[:2] == pytest.approx((0.07, 0.06))
    with pytest.raises(SurgsimError, match="pad_size"):
        SceneConfig(pad_size=(0.07, -0.01))
