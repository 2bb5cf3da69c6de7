"""A plan's winds aimed at the strand seen, in the light scene (surgsim.tasks.aiming)."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError
from surgsim.policy.winds import find_winds
from surgsim.sim.light import LightScene
from surgsim.tasks.aiming import execute_aimed, expected_reads, rewind_start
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
    for bad in (-0.001, float("nan")):  # 0 aims nothing
        with pytest.raises(SurgsimError, match="max_shift"):
            execute_aimed(scene, knot.plan, quat, bad)
    for kwargs, match in (
        ({"retries": -1, "target": "square"}, "retries"),
        ({"retries": 1}, "target"),
        ({"back": 0.0}, "back"),
        ({"time_limit": 0.0}, "time_limit"),
        ({"time_limit": float("inf")}, "time_limit"),
    ):
        with pytest.raises(SurgsimError, match=match):
            execute_aimed(scene, knot.plan, quat, 0.004, **kwargs)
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


def test_expected_reads_after_each_throw() -> None:
    assert expected_reads("square", 2) == ["half knot", "square"]
    assert expected_reads("granny", 2) == ["half knot", "granny"]
    assert expected_reads("square", 3) == [None, None, "square"]  # not a two-throw plan
    assert expected_reads("half knot", 1) == ["half knot"]
    assert expected_reads(None, 2) == [None, None]
    assert expected_reads("square", 0) == []


def _track(n: int, grip_change: int | None, rate: float = 150.0) -> ArmTrack:
    grip = np.zeros(n)
    if grip_change is not None:
        grip[grip_change:] = 1.0
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    return ArmTrack(np.arange(n) / rate, np.zeros((n, 3)), quat, grip)


def test_a_throw_is_run_back_no_further_than_its_start_and_no_grasp() -> None:
    from surgsim.policy.winds import Wind

    wind = Wind(3000, 3300, 3400, np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.005, 1.0)
    free = {"left": _track(4000, None), "right": _track(4000, None)}
    assert rewind_start(free, wind, 0, 10.0) == 1500  # 10 s at 150 Hz
    assert rewind_start(free, wind, 2000, 10.0) == 2000  # not into the last throw's pull
    assert rewind_start(free, wind, 0, 100.0) == 0
    grasped = {"left": _track(4000, 100), "right": _track(4000, 2500)}
    assert rewind_start(grasped, wind, 0, 10.0) == 2500  # the right jaws closed at 2499 -> 2500
    late = {"left": _track(4000, None), "right": _track(4000, 3000)}
    assert rewind_start(late, wind, 0, 10.0) == 3000  # never past the wind's own start


@pytest.mark.slow
def test_a_throw_not_caught_is_run_back_and_made_again() -> None:
    """A plan of one half throw checked against the square knot (which one throw cannot
    tie): the check fails, the commands since the throw began run backwards to where it began
    (the tail's grasp) and on along the plan again, the wind aimed anew; the second check is
    the last try."""
    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(throws=("half",), seed=1))
    plan = knot.plan
    dt = scene.model.opt.timestep
    run = execute_aimed(
        scene, plan, np.asarray(scene.config.stitch_quat), 0.012, retries=1, target="square"
    )
    assert not run.result.unstable
    first, second = run.checks
    assert first.retried and not second.retried
    assert first.wanted == second.wanted == "square" and first.read != "square"
    assert len(run.aims) == 2 and run.aims[0].arm == run.aims[1].arm == "right"
    (wind,) = find_winds(plan.arms["right"])
    back_to = rewind_start(plan.arms, wind, 0, 10.0)
    t, pos = run.plan.arms["right"].t, run.plan.arms["right"].position
    c = int(np.searchsorted(t, first.t - 1e-9))
    n = c - back_to
    # Run back sample by sample, then on along the plan as planned up to the wind.
    np.testing.assert_array_equal(pos[c + 1 : c + 1 + n], pos[c - 1 : back_to - 1 : -1])
    ahead = plan.arms["right"].position[back_to + 1 : wind.start]
    np.testing.assert_array_equal(pos[c + 1 + n : c + n + wind.start - back_to], ahead)
    assert len(t) == len(plan.arms["right"].t) + 2 * n
    assert np.all(np.diff(t) > 0)
    assert run.result.steps == round(t[-1] / dt)
    # The second wind was aimed where the strand lay after running back, not as the first.
    assert not np.allclose(run.aims[0].seen, run.aims[1].seen)
