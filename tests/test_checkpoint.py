"""LightScene.checkpoint / restore: a restored run continues bit for bit, grasps included."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.sim.light import LightConfig, LightScene
from surgsim.tasks.mocap import execute_plan, light_knot_plan
from surgsim.tasks.scripted import KnotParams


def _thread_and_grippers(scene: LightScene) -> np.ndarray:
    return np.concatenate([scene.thread_points().ravel(), scene.data.qpos.copy()])


def test_restored_run_is_the_same_across_a_grasp_release() -> None:
    # The left jaws hold the needle at 0.2 s and open on it by 0.9 s (needle/release): the
    # restored run must bring the weld back, switch the jaws' contacts off again, and then
    # release at the same step as the first run.
    scene = LightScene()
    knot = light_knot_plan(scene, KnotParams(seed=3))
    execute_plan(scene, knot.plan, until=0.2, progress=False)
    cp = scene.checkpoint()
    left = scene.grasps["left"]
    assert left.held(scene.model, scene.data).kind == "needle"
    bits_held = scene.model.geom_contype.copy()
    first = execute_plan(scene, knot.plan, since=0.2, until=1.0, progress=False)
    after_first = _thread_and_grippers(scene)
    assert left.held(scene.model, scene.data) is None  # the needle was put down
    assert not np.array_equal(scene.model.geom_contype, bits_held)  # jaw contacts back on

    scene.restore(pickle.loads(pickle.dumps(cp)))
    assert left.held(scene.model, scene.data).kind == "needle"
    np.testing.assert_array_equal(scene.model.geom_contype, bits_held)
    second = execute_plan(scene, knot.plan, since=0.2, until=1.0, progress=False)
    np.testing.assert_array_equal(_thread_and_grippers(scene), after_first)
    assert second.grasp_log == first.grasp_log


def test_restore_into_a_scene_with_other_options_is_refused() -> None:
    cp = LightScene().checkpoint()
    other = LightScene(LightConfig(stitch_pos=(0.002, 0.0, 1.0)))
    with pytest.raises(SurgsimError, match=r"LightScene\.restore: the checkpoint was taken"):
        other.restore(cp)
