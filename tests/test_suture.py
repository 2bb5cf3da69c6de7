"""The suture model: a knottable 1D flexcomp thread with a swaged 3/8-circle needle."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.sim.suture import (
    SUTURE_XML,
    SutureConfig,
    add_suture,
    standalone_spec,
    thread_points,
    write_suture_xml,
)


@pytest.fixture(scope="module")
def settled() -> dict[str, object]:
    """The standalone suture in its start state, and after 0.5 s of free settling."""
    spec, handles = standalone_spec()
    model = spec.compile()
    data = mujoco.MjData(model)
    handles.set_start_state(model, data)
    start = thread_points(model, data, handles)
    needle = model.body(handles.needle_body).id
    needle_start = data.xpos[needle].copy()
    mujoco.mj_step(model, data, 500)
    return {
        "model": model,
        "data": data,
        "handles": handles,
        "start": start,
        "after": thread_points(model, data, handles),
        "needle_start": needle_start,
    }


def test_thread_is_a_knottable_flex(settled: dict[str, object]) -> None:
    model = settled["model"]
    handles = settled["handles"]
    assert model.nflex == 1
    assert model.flex_dim[0] == 1
    assert len(handles.vertex_bodies) >= 81
    assert model.flex_selfcollide[0] != 0  # selfcollide="auto"
    # Stiff contacts: the default solimp lets a tied knot sink through itself (config docs).
    np.testing.assert_allclose(model.flex_solimp[0, :3], settled["handles"].config.contact_solimp)
    assert model.flex_solimp[0, 2] < 0.0004  # width below the thread radius
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_DISCRETE


def test_start_state_is_the_paper_s(settled: dict[str, object]) -> None:
    handles = settled["handles"]
    start = settled["start"]
    cfg = handles.config
    edges = np.linalg.norm(np.diff(start, axis=0), axis=1)
    # A 15 cm thread; the start shape is resampled at equal arc length on a smooth curve.
    assert np.sum(edges) == pytest.approx(cfg.length, rel=0.005)
    assert np.max(np.abs(edges - cfg.edge_length)) < 0.05 * cfg.edge_length
    # The bite lies on the tissue (z = radius) between the two exit points.
    bite = start[list(handles.held_vertices)]
    assert np.all(np.abs(bite[:, 2] - cfg.radius) < 1e-6)
    assert np.all(np.abs(bite[:, 0]) <= cfg.bite_width / 2 + 1e-9)
    # The swage is where the config puts the needle; the tail end lies on the tissue.
    np.testing.assert_allclose(start[-1], cfg.needle_offset, atol=1e-9)
    assert start[0][2] == pytest.approx(cfg.radius)
    np.testing.assert_allclose(settled["needle_start"], cfg.needle_offset, atol=1e-9)


def test_bite_is_held_to_the_tissue(settled: dict[str, object]) -> None:
    handles = settled["handles"]
    held = list(handles.held_vertices)
    moved = np.linalg.norm(settled["after"][held] - settled["start"][held], axis=1)
    assert len(held) >= 2
    assert np.max(moved) < 2e-4


def test_thread_stays_inextensible_and_finite(settled: dict[str, object]) -> None:
    after = settled["after"]
    cfg = settled["handles"].config
    assert np.all(np.isfinite(after))
    edges = np.linalg.norm(np.diff(after, axis=0), axis=1)
    assert np.max(np.abs(edges / cfg.edge_length - 1)) < 0.005


def test_needle_is_a_swaged_three_eighths_circle(settled: dict[str, object]) -> None:
    model = settled["model"]
    data = settled["data"]
    handles = settled["handles"]
    cfg = handles.config
    # The needle's arc: from the swage (body origin) to the tip site, 135 degrees of a circle.
    tip = model.site(handles.needle_tip_site).pos
    chord = np.linalg.norm(tip)
    assert chord == pytest.approx(2 * cfg.needle_radius * np.sin(0.75 * np.pi / 2), rel=1e-9)
    assert 0.75 * np.pi * cfg.needle_radius == pytest.approx(0.020)
    # Swaged: the needle's origin stays on the last vertex and its x axis along the last edge.
    needle = model.body(handles.needle_body).id
    pts = settled["after"]
    assert np.linalg.norm(data.xpos[needle] - pts[-1]) < 2e-4
    edge = (pts[-1] - pts[-2]) / np.linalg.norm(pts[-1] - pts[-2])
    assert np.dot(data.xmat[needle].reshape(3, 3)[:, 0], edge) > 0.99


def test_committed_xml_is_current_and_loads(tmp_path: object) -> None:
    text = write_suture_xml(tmp_path / "suture.xml")
    assert SUTURE_XML.read_text() == text, "regenerate with surgsim.sim.suture.write_suture_xml()"
    model = mujoco.MjModel.from_xml_path(str(SUTURE_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_step(model, data, 100)
    assert np.all(np.isfinite(data.qpos))
    assert not np.any(data.warning.number)


def test_added_at_a_tilted_stitch_on_a_named_tissue() -> None:
    spec = mujoco.MjSpec()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_DISCRETE
    tissue = spec.worldbody.add_body(name="heart_patch", pos=[0.1, 0.2, 1.0])
    tissue.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.01, 0, 0], contype=0, conaffinity=0)
    quat = np.array([np.cos(0.2), np.sin(0.2), 0.0, 0.0])
    handles = add_suture(
        spec, stitch_pos=np.array([0.1, 0.2, 1.0]), stitch_quat=quat, tissue_body="heart_patch"
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    handles.set_start_state(model, data)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    expected = np.array([0.1, 0.2, 1.0]) + rot.reshape(3, 3) @ np.array(
        handles.config.needle_offset
    )
    np.testing.assert_allclose(thread_points(model, data, handles)[-1], expected, atol=1e-9)
    assert all(model.equality(name).obj2id == tissue.id for name in handles.anchor_equalities)


def _start_in_stitch_frame(
    quat: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The start state of a suture added at ``quat``, in its stitch frame: thread points (n, 3),
    needle position (3,) and rotation (3, 3), and the needle's rest rotation (3, 3)."""
    spec = mujoco.MjSpec()
    pos = np.array([0.02, -0.01, 1.0])
    tissue = spec.worldbody.add_body(name="tissue", pos=pos, quat=quat)
    tissue.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.01, 0, 0], contype=0, conaffinity=0)
    handles = add_suture(spec, stitch_pos=pos, stitch_quat=quat, tissue_body="tissue")
    model = spec.compile()
    data = mujoco.MjData(model)
    handles.set_start_state(model, data)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat / np.linalg.norm(quat))
    rot = rot.reshape(3, 3)
    needle = model.body(handles.needle_body).id
    rest = np.zeros(9)
    mujoco.mju_quat2Mat(rest, model.body_quat[needle])
    return (
        (thread_points(model, data, handles) - pos) @ rot,
        rot.T @ (data.xpos[needle] - pos),
        rot.T @ data.xmat[needle].reshape(3, 3),
        rot.T @ rest.reshape(3, 3),
    )


@pytest.mark.parametrize("rotvec", [(0.1, -0.08, 0.3), (0.0, 0.0, 0.4), (-0.3, 0.2, -1.0)])
def test_start_state_turns_with_the_tissue(rotvec: tuple[float, float, float]) -> None:
    """A tilted or turned tissue starts as the level one, turned: thread and needle alike (the
    needle's start edge is along the tissue's normal, where its roll once came from the
    world's axes, so tilted scenes started with the needle rolled anywhere)."""
    from scipy.spatial.transform import Rotation

    level = _start_in_stitch_frame(np.array([1.0, 0.0, 0.0, 0.0]))
    turned = _start_in_stitch_frame(Rotation.from_rotvec(rotvec).as_quat()[[3, 0, 1, 2]])
    # (The thread's points pass through the MJCF text at 9 digits: nm in a world at 1 m.)
    for a, b in zip(level, turned, strict=True):
        np.testing.assert_allclose(b, a, atol=2e-8)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"segments": 3}, r"SutureConfig\.segments"),
        ({"length": -0.1}, r"SutureConfig\.length"),
        ({"poisson": 0.7}, r"SutureConfig\.poisson"),
        ({"tail_length": 0.2}, r"SutureConfig\.tail_length"),
        ({"weight_fraction": 2.0}, r"SutureConfig\.weight_fraction"),
        ({"name": "a/b"}, r"SutureConfig\.name"),
        ({"contact_solimp": (0.99, 0.9, 0.001)}, r"SutureConfig\.contact_solimp"),
        ({"contact_solimp": (0.9, 0.95)}, r"SutureConfig\.contact_solimp"),
    ],
)
def test_bad_config_is_rejected(changes: dict[str, object], message: str) -> None:
    with pytest.raises(SurgsimError, match=message):
        SutureConfig(**changes)


def test_bad_arguments_are_rejected() -> None:
    spec, _ = standalone_spec()
    with pytest.raises(SurgsimError, match="tissue_body 'liver'"):
        add_suture(
            spec, stitch_pos=np.zeros(3), stitch_quat=np.array([1.0, 0, 0, 0]), tissue_body="liver"
        )
    with pytest.raises(SurgsimError, match="stitch_pos"):
        add_suture(
            spec, stitch_pos=np.zeros(2), stitch_quat=np.array([1.0, 0, 0, 0]), tissue_body="tissue"
        )
    with pytest.raises(SurgsimError, match="already has a suture"):
        add_suture(
            spec, stitch_pos=np.zeros(3), stitch_quat=np.array([1.0, 0, 0, 0]), tissue_body="tissue"
        )
    with pytest.raises(SurgsimError, match=r"needle_offset"):
        SutureConfig(needle_offset=(0.5, 0.0, 0.3))
        add_suture(
            mujoco.MjSpec(),
            stitch_pos=np.zeros(3),
            stitch_quat=np.array([1.0, 0, 0, 0]),
            tissue_body="world",
            config=SutureConfig(needle_offset=(0.5, 0.0, 0.3)),
        )
