"""The looking-ahead expert: a rejected try is undone, and the plan it keeps replays to the
very state it reached."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

import surgsim.tasks.lookahead as lookahead
from surgsim.errors import SurgsimError
from surgsim.sim.light import LightScene
from surgsim.tasks.mocap import execute_plan, light_knot_plan, tie_light_knot, varied_config
from surgsim.tasks.scripted import KnotParams

# A fast square knot: what is checked here is the bookkeeping, not the knot.
_PARAMS = KnotParams(speed=3.0, seed=5)


def _state(scene: LightScene) -> np.ndarray:
    """The scene's whole integration state (positions, velocities, warm start, mocap, ...)."""
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    out = np.empty(mujoco.mj_stateSize(scene.model, kind))
    mujoco.mj_getState(scene.model, scene.data, out, kind)
    return out


@pytest.mark.slow
def test_a_rejected_try_is_undone_and_the_kept_plan_replays_exactly(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list[str] = []

    def reject_first(scene: LightScene, name: str, *args: object) -> bool:
        calls.append(name)
        return calls.count(name) > 1  # each throw's first try "fails", its second is kept

    def square_second(scene: LightScene, pull_test: bool) -> tuple:
        calls.append("square")
        if calls.count("square") > 1:
            return ("3_1#3_1*", "square", True, 0.01)
        return ("3_1", "half knot", True, 0.0)

    monkeypatch.setattr(lookahead, "_reads", reject_first)
    monkeypatch.setattr(lookahead, "final_score", square_second)
    scene = LightScene(varied_config(2))
    knot, result, used, reading = lookahead.tie_with_lookahead(
        scene, _PARAMS, tries=3, progress=False
    )
    assert used == (2, 2) and calls == ["half knot"] * 2 + ["square"] * 2
    assert reading == ("3_1#3_1*", "square", True, 0.01)  # the kept try's, passed on
    assert not result.unstable
    end = _state(scene)

    # The kept plan differs from the open-loop one from the first throw on (new tremor and
    # timing), and is the same before it.
    scene.reset()
    open_loop = light_knot_plan(scene, _PARAMS).plan.arms["right"]
    kept = knot.plan.arms["right"]
    lift = next(p.start for p in knot.phases if p.name == "throw0/lift")
    before = int(np.searchsorted(kept.t, lift)) - 2
    assert np.array_equal(kept.t[:before], open_loop.t[:before])
    assert np.array_equal(kept.position[:before], open_loop.position[:before])
    n = min(len(open_loop.t), len(kept.t))
    assert np.abs(open_loop.position[:n] - kept.position[:n]).max() > 1e-4

    # Run open loop from the start state, the kept plan reaches the same state.
    scene.reset()
    replay = execute_plan(scene, knot.plan, progress=False)
    assert replay.steps == result.steps
    assert replay.grasp_log == result.grasp_log
    np.testing.assert_array_equal(_state(scene), end)  # bit for bit


def test_bad_tries_raise() -> None:
    scene = LightScene(varied_config(0))
    with pytest.raises(SurgsimError, match="tries 0"):
        lookahead.tie_with_lookahead(scene, _PARAMS, tries=0)
    with pytest.raises(SurgsimError, match="does not combine"):
        tie_light_knot(0, _PARAMS, tries=2, rewinds=1)
    with pytest.raises(SurgsimError, match="tries 0"):
        tie_light_knot(0, _PARAMS, tries=0, rewinds=1)
    with pytest.raises(SurgsimError, match="not both"):
        tie_light_knot(0, _PARAMS, scene=scene, config=scene.config)
    slow = LightScene(dataclasses.replace(varied_config(0), timestep=0.005))
    with pytest.raises(SurgsimError, match="plan rate below"):
        lookahead.tie_with_lookahead(slow, dataclasses.replace(_PARAMS, rate_hz=400.0), tries=2)


@pytest.mark.slow
def test_final_score_leaves_the_scene_where_scoring_again_reads_the_same() -> None:
    # tie_light_knot takes the looking-ahead expert's own score of its kept last try instead of
    # scoring again: that is only the same score if final_score leaves the scene as it was.
    from surgsim.tasks.mocap import settle_and_score

    scene = LightScene(varied_config(2))
    execute_plan(scene, light_knot_plan(scene, _PARAMS).plan, until=1.0, progress=False)
    before = _state(scene)
    reading = lookahead.final_score(scene, True)
    np.testing.assert_array_equal(_state(scene), before)
    assert reading is not None and reading == settle_and_score(scene, True)
