"""Grasp engage and release on the light scene's thread and needle (issue 4, "Grasping")."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.sim.grasp import Grasp, GraspConfig, Held
from surgsim.sim.light import LightConfig, LightScene

DOWN = np.array([0.0, 1.0, 0.0, 0.0])  # tool +z pointing down (180 degrees about x)


def _move(scene: LightScene, side: str, target: np.ndarray, jaw: float, seconds: float) -> None:
    """Move a gripper's tip in a straight line to ``target`` at constant speed."""
    mocap = scene.model.body(f"{side}/target").mocapid[0]
    start = scene.data.mocap_pos[mocap].copy()
    quat = scene.data.mocap_quat[mocap].copy()
    steps = round(seconds / scene.model.opt.timestep)
    for k in range(1, steps + 1):
        scene.set_gripper(side, start + (target - start) * k / steps, quat, jaw)
        scene.step()


def _take_tail(scene: LightScene) -> Held | None:
    """The right jaws, pointing down and open, go to 1 cm above tail vertex 8, descend onto it
    and close; returns what they hold."""
    tail = scene.thread_points()[8]
    scene.set_gripper("right", tail + np.array([0, 0, 0.01]), DOWN, 1.0)
    scene.step(50)
    _move(scene, "right", tail + np.array([0, 0, 0.0005]), 1.0, 0.3)
    _move(scene, "right", tail + np.array([0, 0, 0.0005]), 0.0, 0.15)
    return scene.grasps["right"].held(scene.model, scene.data)


def _lift(
    scene: LightScene,
    body: int,
    height: float,
    steps: int,
    on_step: Callable[[], None] | None = None,
) -> tuple[float, np.ndarray]:
    """Raise the right jaws (pointing down, closed) by ``height`` m over ``steps`` physics steps.

    Returns the largest slip of vertex ``body`` from where the jaws held it (m) and that
    offset from the tip site (3,) at the start; ``on_step`` runs after each step."""
    m, d = scene.model, scene.data
    tip = m.site("right/tool_tip").id
    offset = d.xpos[body] - d.site_xpos[tip]
    start = d.mocap_pos[m.body("right/target").mocapid[0]].copy()
    slip = 0.0
    for k in range(1, steps + 1):
        scene.set_gripper("right", start + np.array([0, 0, height * k / steps]), DOWN, 0.0)
        scene.step()
        if on_step is not None:
            on_step()
        slip = max(slip, float(np.linalg.norm(d.xpos[body] - d.site_xpos[tip] - offset)))
    return slip, offset


@pytest.fixture(scope="module")
def grasped() -> tuple[LightScene, int, dict[str, float]]:
    """Right gripper grasps the tail, lifts it 2 cm, then holds it under a 1 N pull."""
    scene = LightScene()
    m, d = scene.model, scene.data
    held = _take_tail(scene)
    vertex = held.vertex if held is not None else -1
    figures: dict[str, float] = {"held_kind": held.kind if held else ""}
    body = m.body(scene.suture.vertex_bodies[max(vertex, 0)]).id
    tip = m.site("right/tool_tip").id
    figures["lift_slip"], offset = _lift(scene, body, 0.02, 1000)  # 2 cm in 1 s
    # 1 N on the tail end, horizontally away from the bite, ramped over 0.5 s (a step would
    # whip the thread, design.md), then held for 0.5 s.
    end = m.body(scene.suture.vertex_bodies[0]).id
    direction = np.array([1.0, 0.0, 0.0])
    pull_err = 0.0
    stretch = []
    for k in range(1000):
        d.xfrc_applied[end, :3] = direction * min(1.0, k / 500)
        scene.step()
        pull_err = max(pull_err, float(np.linalg.norm(d.xpos[body] - d.site_xpos[tip] - offset)))
        if k > 500:
            seg = scene.thread_points()[: vertex + 1]
            stretch.append(float(np.sum(np.linalg.norm(np.diff(seg, axis=0), axis=1))))
    figures["pull_slip"] = pull_err
    figures["pulled_length"] = float(np.mean(stretch))
    figures["rest_length"] = vertex * scene.suture.config.edge_length
    d.xfrc_applied[end] = 0.0
    return scene, vertex, figures


def test_closing_on_the_thread_grasps_it(grasped: tuple[LightScene, int, dict[str, float]]) -> None:
    _, vertex, figures = grasped
    assert figures["held_kind"] == "thread"
    assert 5 <= vertex <= 11  # the vertex under the jaws, not the tail end or the bite


def test_lifted_and_pulled_thread_moves_with_the_jaw(
    grasped: tuple[LightScene, int, dict[str, float]],
) -> None:
    _, _, figures = grasped
    assert figures["lift_slip"] < 0.001
    assert figures["pull_slip"] < 0.001
    # Nearly inextensible under 1 N: the bare rod pulled from the bite stretches 0.2-0.4 %
    # (SutureConfig.edge_timeconst); held in the jaws and pulled by its end it stretches about
    # 4 % (measured, not yet understood), so this bound is loose.
    assert figures["pulled_length"] == pytest.approx(figures["rest_length"], rel=0.05)


def test_opening_releases(grasped: tuple[LightScene, int, dict[str, float]]) -> None:
    scene, vertex, _ = grasped
    m, d = scene.model, scene.data
    scene.step(1)
    assert scene.grasps["right"].held(m, d) is not None
    mocap = m.body("right/target").mocapid[0]
    pos = d.mocap_pos[mocap].copy()
    scene.set_gripper("right", pos, DOWN, 1.0)
    scene.step(100)
    assert scene.grasps["right"].held(m, d) is None
    body = m.body(scene.suture.vertex_bodies[vertex]).id
    before = d.xpos[body].copy()
    _move(scene, "right", pos + np.array([0.0, 0.0, 0.01]), 1.0, 0.3)  # jaws up 1 cm, open
    assert scene.grasps["right"].held(m, d) is None
    # The jaw went up 1 cm without the thread (held, it would be within 1 mm of the tip).
    tip = d.site_xpos[m.site("right/tool_tip").id]
    assert np.linalg.norm(d.xpos[body] - tip) > 0.005
    assert d.xpos[body][2] < before[2] + 0.006


def test_closing_on_nothing_grasps_nothing() -> None:
    scene = LightScene()
    m, d = scene.model, scene.data
    scene.set_gripper("right", np.array([0.0, 0.03, 1.03]), DOWN, 1.0)
    scene.step(50)
    scene.set_gripper("right", np.array([0.0, 0.03, 1.03]), DOWN, 0.0)
    scene.step(200)
    assert scene.grasps["right"].is_closed(d)
    assert scene.grasps["right"].held(m, d) is None


def test_needle_held_at_start_follows_the_jaw() -> None:
    scene = LightScene()
    m, d = scene.model, scene.data
    assert scene.grasps["left"].held(m, d) == ("needle", -1)
    site = m.site(scene.suture.needle_grasp_site).id
    tip = m.site("left/tool_tip").id
    offset = d.site_xpos[site] - d.site_xpos[tip]
    _move(scene, "left", d.mocap_pos[0] + [0.01, 0.01, 0.015], 0.0, 0.5)
    assert np.linalg.norm(d.site_xpos[site] - d.site_xpos[tip] - offset) < 0.001
    assert scene.grasps["left"].anchor_error(m, d) < 0.001


def test_bad_names_and_config_are_rejected() -> None:
    scene = LightScene()
    with pytest.raises(SurgsimError, match="tip_site 'nope'"):
        Grasp(
            scene.model,
            name="right",
            tip_site="nope",
            jaw_joints=("right/jaw_left",),
            thread_bodies=scene.suture.vertex_bodies,
            needle_site=scene.suture.needle_grasp_site,
        )
    with pytest.raises(SurgsimError, match="name 'middle/grasp_thread'"):
        Grasp(
            scene.model,
            name="middle",
            tip_site="right/tool_tip",
            jaw_joints=("right/jaw_left",),
            thread_bodies=scene.suture.vertex_bodies,
            needle_site=scene.suture.needle_grasp_site,
        )
    with pytest.raises(SurgsimError, match=r"GraspConfig\.tolerance"):
        GraspConfig(tolerance=-1.0)
    with pytest.raises(SurgsimError, match=r"GraspConfig\.keep_jaw_contacts"):
        GraspConfig(keep_jaw_contacts=1)  # type: ignore[arg-type]
    assert isinstance(scene.model, mujoco.MjModel)


def _jaw_contacts(scene: LightScene, side: str) -> int:
    """Contacts of ``side``'s jaw geoms (with anything) in the current step."""
    m, d = scene.model, scene.data
    jaws = {m.geom(f"{side}/jaw_left").id, m.geom(f"{side}/jaw_right").id}
    pairs = d.contact.geom[: d.ncon]
    return int(sum(int(a in jaws or b in jaws) for a, b in pairs))


@pytest.mark.parametrize("keep", [False, True])
def test_jaws_touch_the_thread_while_holding_only_when_kept(keep: bool) -> None:
    """The right jaws take the tail and lift it 1 cm. By default their contacts are off while
    they hold (no contact at all); with ``keep_jaw_contacts`` the thread beside the held vertex
    touches them, and the grasp holds as firmly (slip under 1 mm, the state finite)."""
    scene = LightScene(LightConfig(grasp=GraspConfig(keep_jaw_contacts=keep)))
    m = scene.model
    bits = m.geom_contype[m.geom("right/jaw_left").id]
    held = _take_tail(scene)
    assert held is not None and held.kind == "thread"
    body = m.body(scene.suture.vertex_bodies[held.vertex]).id
    touching = []
    slip, _ = _lift(scene, body, 0.01, 500, lambda: touching.append(_jaw_contacts(scene, "right")))
    assert np.all(np.isfinite(scene.thread_points()))
    assert slip < 0.001
    if keep:
        assert m.geom_contype[m.geom("right/jaw_left").id] == bits
        assert sum(touching) > 0
    else:
        assert m.geom_contype[m.geom("right/jaw_left").id] == 0
        assert sum(touching) == 0
