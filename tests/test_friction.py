"""Thread friction against an analytic case: the capstan equation.

A thread over a fixed round post carries weights at its two ends. By the capstan (Euler-
Eytelwein) equation it stays put while the heavier weight is less than exp(mu theta) times the
lighter (theta = pi for a half wrap) and slides off above. A knot holds by this friction, so the
scenes' physics options (:func:`surgsim.sim.suture.set_solver_options`) must give it.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from surgsim.sim.light import LIGHT_XML
from surgsim.sim.suture import (
    IMPRATIO,
    SUTURE_XML,
    SutureConfig,
    set_solver_options,
    thread_flexcomp,
)

KNOT_XML = Path(__file__).resolve().parents[1] / "models" / "scenes" / "knot.xml"

POST_RADIUS = 0.005  # m
LIGHT_WEIGHT = 0.002  # kg
CAPSTAN_LIMIT = float(np.exp(SutureConfig().friction * np.pi))  # 2.57 for mu = 0.3


def _capstan(ratio: float, options: str = "scene") -> mujoco.MjModel:
    """The suture's thread (:func:`thread_flexcomp`) over a horizontal post, weights 1 : ``ratio``.

    ``options``: ``"scene"`` for :func:`set_solver_options`, ``"default"`` for MuJoCo's
    default friction (pyramidal cone, impratio 1) with the same integrator and solver.
    """
    cfg = SutureConfig()
    edge = cfg.edge_length
    r = POST_RADIUS + cfg.radius
    legs = 8
    down = [(-r, 0.0, -edge * k) for k in range(legs, 0, -1)]
    over = [(-r * np.cos(a), 0.0, r * np.sin(a)) for a in np.linspace(0.0, np.pi, 11)]
    up = [(r, 0.0, -edge * k) for k in range(1, legs + 1)]
    points = np.array(down + over + up)
    n = len(points)
    spec = mujoco.MjSpec.from_string(
        f"""<mujoco><worldbody>
  <geom name="post" type="capsule" fromto="0 -0.02 0 0 0.02 0" size="{POST_RADIUS}"
        friction="{cfg.friction}"/>
  {thread_flexcomp(cfg, points, selfcollide="none")}
  <body name="light" pos="{points[0, 0]} 0 {points[0, 2] - 0.002}">
    <freejoint/><geom type="sphere" size="0.001" mass="{LIGHT_WEIGHT}" contype="0" conaffinity="0"/>
  </body>
  <body name="heavy" pos="{points[-1, 0]} 0 {points[-1, 2] - 0.002}">
    <freejoint/>
    <geom type="sphere" size="0.001" mass="{LIGHT_WEIGHT * ratio}" contype="0" conaffinity="0"/>
  </body>
</worldbody><equality>
  <connect body1="light" body2="thread_0" anchor="0 0 0.002" solref="0.001 1"/>
  <connect body1="heavy" body2="thread_{n - 1}" anchor="0 0 0.002" solref="0.001 1"/>
</equality></mujoco>"""
    )
    for k in range(n):  # weightless thread: only the two weights pull
        spec.body(f"thread_{k}").gravcomp = 1.0
    set_solver_options(spec)
    if options == "default":
        spec.option.cone = mujoco.mjtCone.mjCONE_PYRAMIDAL
        spec.option.impratio = 1.0
    return spec.compile()


def _slide(ratio: float, options: str = "scene") -> float:
    """How far the heavy weight sinks (m) in the 1 s after 0.3 s of settling."""
    model = _capstan(ratio, options)
    data = mujoco.MjData(model)
    heavy = model.body("heavy").id
    mujoco.mj_step(model, data, 300)
    z = data.xpos[heavy, 2]
    mujoco.mj_step(model, data, 1000)
    return float(z - data.xpos[heavy, 2])


def test_scenes_use_the_elliptic_cone_with_stiff_friction() -> None:
    spec = mujoco.MjSpec()
    set_solver_options(spec, 0.002)
    assert spec.option.timestep == 0.002
    assert spec.option.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert spec.option.impratio == IMPRATIO
    # ... and every shipped model with the thread was built with them.
    for path in (SUTURE_XML, LIGHT_XML, KNOT_XML):
        model = mujoco.MjModel.from_xml_path(str(path))
        assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC, path.name
        assert model.opt.impratio == IMPRATIO, path.name


@pytest.mark.parametrize("fraction", [0.6, 0.85])
def test_thread_holds_below_the_capstan_limit(fraction: float) -> None:
    assert _slide(fraction * CAPSTAN_LIMIT) < 0.1e-3  # measured 0.008 and 0.013 mm


def test_thread_slides_off_above_the_capstan_limit() -> None:
    assert _slide(1.05 * CAPSTAN_LIMIT) > 0.02


def test_default_soft_friction_lets_the_thread_creep_below_the_limit() -> None:
    # Why the scenes do not use MuJoCo's defaults: there the thread creeps by millimetres a
    # second well below the limit (measured 1.8 mm at 0.78 of it, 13 mm at 0.93), a hundred
    # times as far as with the scenes' options.
    assert _slide(0.78 * CAPSTAN_LIMIT, "default") > 1e-3
    assert _slide(0.93 * CAPSTAN_LIMIT, "default") > 5e-3
