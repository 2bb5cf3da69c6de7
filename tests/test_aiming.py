"""A plan's winds aimed at the strand seen, in the light scene (surgsim.tasks.aiming)."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.demonstration import Demonstration
from surgsim.errors import SurgsimError
from surgsim.policy.winds import find_winds
from surgsim.sim.light import LightScene
from surgsim.tasks.aiming import execute_aimed
from surgsim.tasks.mocap import light_knot_plan
from surgsim.tasks.scripted import KnotParams


def test_the_winds_read_from_the_scripted_plan_are_its_winds() -> None:
    """Checked against the plan's own phases: one wind per throw, in the right hand, starting
    in the dwell before the wind phase or early in it and turning once about the long end's
    circle (4 mm, then 5 mm)."""
    from surgsim.tasks.scripted import wrap_circle

    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(seed=3))
    assert find_winds(knot.plan.arms["left"]) == []
    winds = find_winds(knot.plan.arms["right"])
    assert len(winds) == 2
    t = knot.plan.arms["right"].t
    for k, w in enumerate(winds):
        phase = next(p for p in knot.phases if p.name == f"throw{k}/wind")
        dwell = next(p for p in knot.phases if p.name == f"throw{k}/dwell_present")
        # Read once the angle has turned 0.1 rad (0.4 s into a minimum-jerk wind of 3.4 s).
        assert dwell.start - 1e-9 <= t[w.start] <= phase.start + 0.6
        # It ends with the wind (read within 0.1 rad of its end, as it slows).
        assert phase.end - 0.6 <= t[w.end] <= t[w.leave]
        assert t[w.leave] >= phase.end  # the dwell after the wind is on the circle
        assert abs(abs(w.turns) - 1.0) < 0.15
        centre, axis, radius = wrap_circle(knot.params, k)
        assert w.radius == pytest.approx(radius, abs=0.0005)
        assert abs(abs(w.axis @ axis) - 1.0) < 0.02
        # The fitted centre lies on the planned circle's axis (the circle advances along it).
        off = w.centre - centre
        assert np.linalg.norm(off - (off @ axis) * axis) < 0.0007


def test_execute_aimed_refuses_bad_input() -> None:
    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(throws=("half",)))
    quat = np.asarray(scene.config.stitch_quat)
    for bad in (0.0, -0.001, float("nan")):
        with pytest.raises(SurgsimError, match="max_shift"):
            execute_aimed(scene, knot.plan, quat, bad)
    one_arm = Demonstration({"left": knot.plan.arms["left"]}, knot.plan.rate_hz)
    with pytest.raises(SurgsimError, match="right"):
        execute_aimed(scene, one_arm, quat, 0.004)


@pytest.mark.slow
def test_a_half_throw_aimed_at_the_long_end_seen() -> None:
    """The right hand's wind is looked at as it begins: the long end crosses its plane a few
    mm off the centre, the wind is moved there (not down), and nothing before it changes."""
    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(throws=("half",), seed=1))
    run = execute_aimed(scene, knot.plan, np.asarray(scene.config.stitch_quat), 0.012)
    assert not run.result.unstable
    (aim,) = run.aims
    assert aim.arm == "right" and aim.moved
    assert 0.0 < np.linalg.norm(aim.seen) < 0.012
    right, planned = run.plan.arms["right"].position, knot.plan.arms["right"].position
    before = knot.plan.arms["right"].t <= aim.t
    np.testing.assert_array_equal(right[before], planned[before])
    moved = np.linalg.norm(right - planned, axis=1)
    up = aim.seen.copy()
    up[2] = max(up[2], 0.0)
    assert moved.max() == pytest.approx(np.linalg.norm(up), rel=1e-9)
    np.testing.assert_array_equal(run.plan.arms["left"].position, knot.plan.arms["left"].position)
    assert run.result.steps == round(knot.plan.arms["left"].t[-1] / scene.model.opt.timestep)
