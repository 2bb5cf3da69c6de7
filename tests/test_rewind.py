"""The re-winding expert: a throw that has not caught is run backwards and wound again."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.sim.light import LightScene
from surgsim.tasks import mocap
from surgsim.tasks.mocap import between_jaws, light_knot_plan, tie_scripted
from surgsim.tasks.scripted import KnotParams


def _names(phases: object) -> list[str]:
    return [p.name for p in phases]  # type: ignore[attr-defined]


def test_a_splice_runs_back_to_the_wind_and_continues_with_the_remade_plan() -> None:
    scene = LightScene()
    params = KnotParams(throws=("half", "half"), seed=3)
    knot = light_knot_plan(scene, params)
    shifted = light_knot_plan(scene, params, wrap_shift={1: np.array([0.0, 0.0005, 0.0])})
    plan, rate = knot.plan, knot.plan.rate_hz
    phase = {p.name: p for p in knot.phases}
    wind = mocap._sample_index(plan, phase["throw1/wind"].start)
    check = mocap._sample_index(plan, phase["throw1/pull"].start + 1.25)
    run, phases, offset = mocap._spliced(plan, list(knot.phases), shifted, 1, wind, check)

    right, old = run.arms["right"], plan.arms["right"]
    np.testing.assert_allclose(np.diff(right.t), 1.0 / rate)  # one clock from 0
    np.testing.assert_array_equal(right.position[: check + 1], old.position[: check + 1])
    back = check + (check - wind)  # the sample where the re-made wind takes over
    np.testing.assert_array_equal(right.position[check:back], old.position[check:wind:-1])
    # Continuous: no jump larger than the plan's own fastest move between samples.
    assert np.max(np.linalg.norm(np.diff(right.position, axis=0), axis=1)) <= np.max(
        np.linalg.norm(np.diff(old.position, axis=0), axis=1)
    )
    new = shifted.plan.arms["right"].position[wind:]
    blend = round(mocap._BLEND_S * rate)
    np.testing.assert_array_equal(right.position[back + blend :], new[blend:])
    np.testing.assert_allclose(right.position[back : back + blend], new[:blend], atol=1e-6)
    assert len(right.t) == len(old.t) + 2 * (check - wind)

    names = _names(phases)
    assert names.count("throw1/unwind") == 1
    assert names.count("throw1/wind") == 2  # the first, cut short, and the re-made one
    unwind = phases[names.index("throw1/unwind")]
    assert unwind.start == pytest.approx(check / rate)
    remade = [p for p in phases if p.name == "throw1/wind"][1]
    assert remade.start == pytest.approx(phase["throw1/wind"].start + offset)
    assert remade.start == pytest.approx(unwind.end + 1.0 / rate, abs=1.0 / rate)
    # The phases are in order, none overlapping, the pull cut at the check.
    assert all(a.end <= b.start + 1e-9 for a, b in itertools.pairwise(phases))
    pull = next(p for p in phases if p.name == "throw1/pull")
    assert pull.end == pytest.approx(check / rate)
    assert phases[-1].end == pytest.approx(knot.phases[-1].end + offset)


def test_the_thread_between_the_jaws_in_the_start_state_is_unknotted() -> None:
    from surgsim.scoring import score_knot

    scene = LightScene()
    pts = between_jaws(scene)  # the left jaws hold the needle, the right nothing: all of it
    np.testing.assert_array_equal(pts, scene.thread_points())
    assert score_knot(pts).name == "unknot"


def test_negative_rewinds_are_refused() -> None:
    with pytest.raises(SurgsimError, match="rewinds -1"):
        tie_scripted(LightScene(), KnotParams(), rewinds=-1)


@pytest.mark.slow
def test_a_throw_read_as_not_caught_is_unwound_and_wound_again(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The expert's loop (offsets, pieces) with the reading forced to 'not caught' once."""
    answers = iter([False, True])
    monkeypatch.setattr(mocap, "_reads", lambda scene, name: next(answers))
    scene = LightScene()
    rate_dt = scene.model.opt.timestep
    commanded: list[np.ndarray] = []
    mocap_id = scene.model.body("right/target").mocapid[0]
    knot, result = tie_scripted(
        scene,
        KnotParams(throws=("half",), seed=0),
        rewinds=2,
        progress=False,
        on_step=lambda k: commanded.append(scene.data.mocap_pos[mocap_id].copy()),
    )
    names = _names(knot.phases)
    assert names.count("throw0/unwind") == 1 and names.count("throw0/wind") == 2
    assert next(answers, None) is None  # read twice: before and after the re-wind
    # The whole returned plan was run, once, in time order.
    assert result.steps == len(commanded) == round(knot.duration / rate_dt)
    assert not result.unstable
    unwind = knot.phases[names.index("throw0/unwind")]
    wind = knot.phases[names.index("throw0/wind")]
    # At the unwind's end the right hand is back where the first wind began.
    at = {t: commanded[round(t / rate_dt) - 1] for t in (unwind.end, wind.start)}
    assert np.linalg.norm(at[unwind.end] - at[wind.start]) < 0.001
    assert np.all(np.isfinite(scene.thread_points()))


def test_a_plan_of_another_seed_is_eased_in_where_it_takes_over() -> None:
    """Re-winding with new tremor: the spliced plan's tips start where the old ones were."""
    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(seed=3))
    other = light_knot_plan(scene, KnotParams(seed=4))
    plan = knot.plan
    wind = mocap._sample_index(plan, next(p.start for p in knot.phases if p.name == "throw1/wind"))
    check = wind + 200
    run, _, _ = mocap._spliced(plan, list(knot.phases), other, 1, wind, check)
    back = check + (check - wind)  # the sample where the other plan takes over
    for side in ("left", "right"):
        a, old = run.arms[side].position, plan.arms[side].position
        np.testing.assert_allclose(a[back], old[wind], atol=1e-9)
        # The other seed's tremor differs by about a millimetre; eased in, no sample jumps.
        assert np.max(np.linalg.norm(np.diff(a, axis=0), axis=1)) < 1.5 * np.max(
            np.linalg.norm(np.diff(old, axis=0), axis=1)
        )
