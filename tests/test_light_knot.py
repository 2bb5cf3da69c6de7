"""The light scene (tissue pad, suture, two mocap grippers) and knots tied in it."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.sim.light import LIGHT_XML, LightConfig, LightScene, write_light_xml
from surgsim.tasks.mocap import crossings, execute_plan, light_knot_plan, rest, tie_scripted
from surgsim.tasks.scripted import KnotParams


def test_committed_light_xml_is_current_and_loads(tmp_path: object) -> None:
    text = write_light_xml(tmp_path / "light.xml")
    assert LIGHT_XML.read_text() == text, "regenerate with surgsim.sim.light.write_light_xml()"
    model = mujoco.MjModel.from_xml_path(str(LIGHT_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_step(model, data, 200)
    assert np.all(np.isfinite(data.qpos))
    assert not np.any(data.warning.number)
    # The keyframe is the start state: the needle hangs in the left jaws.
    needle = model.site("suture/needle_grasp").id
    tip = model.site("left/tool_tip").id
    assert np.linalg.norm(data.site_xpos[needle] - data.site_xpos[tip]) < 0.001


def test_gravity_is_an_option_and_is_checked() -> None:
    assert np.array_equal(LightScene().model.opt.gravity, [0.0, 0.0, -9.81])
    turned = LightScene(LightConfig(gravity=(0.5, -0.2, -9.79)))
    assert np.array_equal(turned.model.opt.gravity, [0.5, -0.2, -9.79])
    for bad in ((0.0, -9.81), (0.0, 0.0, float("nan"))):
        with pytest.raises(SurgsimError, match=r"LightConfig\.gravity"):
            LightConfig(gravity=bad)


def test_light_scene_rests_quietly() -> None:
    scene = LightScene()
    start = scene.thread_points()
    scene.step(500)
    after = scene.thread_points()
    scene.step(10)
    speed = np.linalg.norm(scene.thread_points() - after, axis=1) / (10 * scene.model.opt.timestep)
    assert np.all(np.isfinite(after))
    edges = np.linalg.norm(np.diff(after, axis=0), axis=1)
    assert np.max(edges) < 1.005 * scene.suture.config.edge_length
    assert np.max(speed) < 0.05  # m/s: settling, no jitter
    assert np.linalg.norm(after[-1] - start[-1]) < 0.002  # the needle end stays in the jaws


def test_crossings_of_a_twisted_pair_and_of_strands_apart() -> None:
    t = np.linspace(0.0, 2 * np.pi, 100)
    a = np.stack([np.cos(t), np.sin(t), t], axis=1)
    b = np.stack([-np.cos(t), -np.sin(t), t], axis=1)  # one full turn about each other
    for normal in ([1.0, 0, 0], [0, 1.0, 0], [1.0, 1.0, 0.2]):
        assert crossings(a, b, np.array(normal)) == (2, 2)
    assert crossings(a, a + np.array([5.0, 0, 0]), np.array([0, 0, 1.0])) == (0, 0)
    mirror = b * [1, -1, 1]
    assert crossings(a * [1, -1, 1], mirror, np.array([1.0, 0, 0])) == (2, -2)


@pytest.mark.slow
def test_scripted_half_throw_ties_a_half_knot_that_stays_after_rest() -> None:
    """Issue 5: one throw of the scripted tie with mocap grippers is a half knot (3_1).

    A regression check on one seed that ties (the plan's tremor and timing are drawn from the
    seed); how often it ties over seeds is ``python -m surgsim.tasks.mocap``'s figure."""
    from surgsim.scoring import score_knot

    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(throws=("half",), seed=0))
    result = execute_plan(scene, knot.plan, progress=False)
    m, d = scene.model, scene.data
    held = {side: scene.grasps[side].held(m, d) for side in ("left", "right")}
    assert held["left"] is not None and held["left"].kind == "thread"
    assert held["right"] is not None and held["right"].kind == "thread"
    assert held["right"].vertex < scene.suture.held_vertices[0]  # the tail's end
    assert result.max_grasp_slip < 0.001
    assert not result.unstable
    rest(scene, 1.0)
    points = scene.thread_points()
    assert np.all(np.isfinite(points))
    report = score_knot(points)
    assert report.knot_type == "3_1"
    assert report.name == "half knot"


def test_executor_and_plan_reject_bad_input() -> None:
    from surgsim.demonstration import Demonstration
    from surgsim.errors import SurgsimError

    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(throws=("half",)))
    only_left = Demonstration({"left": knot.plan.arms["left"]})
    with pytest.raises(SurgsimError, match="no arm 'right'"):
        execute_plan(scene, only_left)
    with pytest.raises(SurgsimError, match="strand_offset"):
        light_knot_plan(scene, strand_offset=1.0)
    for bad in (0.0, -0.004, float("nan")):
        with pytest.raises(SurgsimError, match="tie_scripted: max_wrap_shift"):
            tie_scripted(scene, closed_loop=True, max_wrap_shift=bad)


def test_plan_starts_where_the_grippers_are_and_first_grasp_takes_the_long_end() -> None:
    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(throws=("half",), tremor=0.0, seed=5))
    m, d = scene.model, scene.data
    left = knot.plan.arms["left"]
    np.testing.assert_allclose(
        left.position[0], d.mocap_pos[m.body("left/target").mocapid[0]], atol=1e-9
    )
    # Execute only up to the end of the strand grasp: the left hand holds the long end.
    close = next(p for p in knot.phases if p.name == "strand/dwell_close")
    result = execute_plan(scene, knot.plan, until=close.end, progress=False)
    held = scene.grasps["left"].held(m, d)
    assert held is not None and held.kind == "thread"
    assert held.vertex > scene.suture.held_vertices[-1]  # on the long end
    assert "needle" not in [k for _, side, k in result.grasp_log if side == "left"][-1:]
    assert not result.unstable


def test_light_scene_endoscope_sees_the_stitch_in_both_eyes() -> None:
    from surgsim.render import FrameRenderer

    scene = LightScene()
    with FrameRenderer(scene.model, "stereo", width=160, height=120, shadows=False) as r:
        pair = r.render(scene.data)
    assert pair.shape == (120, 320, 3)
    left, right = pair[:, :160].astype(float), pair[:, 160:].astype(float)
    # The blue thread crosses the middle of each eye (the stitch is in view), and the two eyes,
    # 5 mm apart, do not see the same image.
    for eye in (left, right):
        blue = (eye[..., 2] > eye[..., 0] + 40) & (eye[..., 2] > 80)
        assert blue[40:80, 40:120].sum() > 20
    assert np.abs(left - right).mean() > 0.5


def test_a_plan_run_in_pieces_is_the_plan_run_whole() -> None:
    """The closed-loop expert runs its plan in pieces, looking at the thread in between."""
    knot = light_knot_plan(LightScene(), KnotParams(throws=("half",), seed=1))
    whole, pieces = LightScene(), LightScene()
    run = execute_plan(whole, knot.plan, until=1.2, progress=False)
    first = execute_plan(pieces, knot.plan, until=0.5, progress=False)
    second = execute_plan(pieces, knot.plan, since=0.5, until=1.2, progress=False)
    assert first.steps + second.steps == run.steps == round(1.2 / whole.model.opt.timestep)
    np.testing.assert_array_equal(whole.data.qpos, pieces.data.qpos)
    np.testing.assert_array_equal(whole.data.qvel, pieces.data.qvel)
    assert run.grasp_log == first.grasp_log + second.grasp_log
    assert run.grasp_log[0][1:] == ("left", "")  # the needle put down, at its plan time
    from surgsim.errors import SurgsimError

    with pytest.raises(SurgsimError, match=r"since 2\.0 s"):
        execute_plan(pieces, knot.plan, since=2.0, until=1.2)


def test_the_long_end_is_found_where_it_crosses_the_wind_circles_plane() -> None:
    import dataclasses

    from surgsim.control.so3 import quat_to_mat
    from surgsim.tasks.mocap import long_end_offset
    from surgsim.tasks.scripted import wrap_circle

    scene = LightScene()
    cfg = scene.config
    params = dataclasses.replace(
        KnotParams(), stitch_pos=cfg.stitch_pos, stitch_quat=cfg.stitch_quat
    )
    # In the start state the long end lies on the pad towards -x, through the second throw's
    # circle (the first throw's lies on the +x side).
    assert long_end_offset(scene, params, 0) is None
    seen = long_end_offset(scene, params, 1)
    assert seen is not None
    centre, axis, _ = wrap_circle(params, 1)
    point = centre + quat_to_mat(np.asarray(cfg.stitch_quat)) @ seen
    assert abs(np.dot(point - centre, axis)) < 1e-9  # on the circle's plane
    pts = scene.thread_points()[scene.suture.held_vertices[-1] :]
    seg = np.diff(pts, axis=0)
    s = np.clip(
        np.einsum("ij,ij->i", point - pts[:-1], seg) / np.einsum("ij,ij->i", seg, seg), 0, 1
    )
    gap = np.min(np.linalg.norm(pts[:-1] + s[:, None] * seg - point, axis=1))
    assert gap < 1e-9  # and on the long end
    assert seen[2] < 0  # the pad is below the planned circle's centre


@pytest.mark.slow
def test_a_needle_laid_down_does_not_drag_the_long_end_down_a_slope() -> None:
    """On tissue that falls towards the stitch's -y (tilted 0.1 rad about its x axis), the
    needle dropped from the start height drags the long end down the slope before the left
    jaws take it, so they close on a vertex nearer the bite; lowered to 12 mm before it is let
    go (``KnotParams.needle_lay``) it leaves the long end where it lay (docs/knot_notes.md,
    session 20: 3.5 mm against 0.7 mm)."""
    import dataclasses

    from surgsim.tasks.mocap import STRAND_OFFSET, TAIL_OFFSET, grasp_vertices, held_thread_vertex

    tilt = 0.1
    quat = (float(np.cos(tilt / 2)), float(np.sin(tilt / 2)), 0.0, 0.0)
    config = dataclasses.replace(LightConfig(), stitch_quat=quat)
    moved, held = {}, {}
    for lay in (None, 0.012):
        scene = LightScene(config)
        vertex, _ = grasp_vertices(scene, STRAND_OFFSET, TAIL_OFFSET)
        before = scene.thread_points()[vertex]
        knot = light_knot_plan(scene, KnotParams(tremor=0.0, needle_lay=lay))
        close = next(p for p in knot.phases if p.name == "strand/close")
        execute_plan(scene, knot.plan, until=close.start, progress=False)
        moved[lay] = float(np.linalg.norm(scene.thread_points()[vertex] - before))
        execute_plan(scene, knot.plan, since=close.start, until=close.end + 0.3, progress=False)
        held[lay] = (vertex, held_thread_vertex(scene, "left"))
    assert moved[None] > 2e-3 and moved[0.012] < 1e-3, moved
    assert held[None][1] != held[None][0] and held[0.012][1] == held[0.012][0], held


def test_the_mocap_command_refuses_a_needle_lay_outside_the_start_height(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from surgsim.tasks.mocap import main

    with pytest.raises(SystemExit) as exc:
        main(["--needle-lay", "40"])
    assert exc.value.code == 2
    assert "--needle-lay: 40.0, expected a height 0 < h < 35 mm" in capsys.readouterr().err
