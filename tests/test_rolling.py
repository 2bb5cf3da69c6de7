"""The thread rolls on a tilted pad (MuJoCo's rod has a twist hinge per edge), and
:func:`surgsim.sim.light.resist_rolling_on_pad` stops it."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.evaluation import EvalConfig, draw_episode
from surgsim.evaluation.backends import light_config
from surgsim.policy.fixtures import quat_wxyz_to_matrix
from surgsim.sim.light import LightScene, resist_rolling_on_pad


def _tail_drift(resist: bool) -> float:
    """Largest in-plane drift (m) of the tail after 0.3 s at rest in the eval's episode 1
    (seed 0: the tissue tilted 0.08 and 0.10 rad, the tail lying across the slope)."""
    spec = draw_episode(0, 1, EvalConfig())
    scene = LightScene(light_config(spec))
    if resist:
        resist_rolling_on_pad(scene)
    frame = quat_wxyz_to_matrix(spec.tissue_quat)
    tail = slice(0, scene.suture.held_vertices[0])
    start = scene.thread_points()
    scene.step(300)
    moved = ((scene.thread_points() - start) @ frame)[tail, :2]
    return float(np.linalg.norm(moved, axis=1).max())


@pytest.mark.parametrize("resist", [False, True])
def test_the_tail_rolls_down_a_tilted_pad_unless_rolling_is_resisted(resist: bool) -> None:
    """As shipped the tail rolls 0.15 mm down the slope in 0.3 s (0.55 mm by 1 s, where its
    twist at the bite stops it); with rolling friction on the pad it moves 2.5 um as it settles."""
    drift = _tail_drift(resist)
    if resist:
        assert drift < 10e-6
    else:
        assert drift > 0.1e-3


def test_resisting_rolling_touches_only_the_pad_and_the_thread() -> None:
    """The option changes the pad's condim and the rolling and torsional coefficients only."""
    scene = LightScene()
    m = scene.model
    before = (m.geom_condim.copy(), m.geom_friction.copy(), m.flex_condim.copy())
    resist_rolling_on_pad(scene)
    pad = m.geom("tissue_pad").id
    changed = np.flatnonzero(m.geom_condim != before[0])
    assert changed.tolist() == [pad] and m.geom_condim[pad] == 6
    assert np.array_equal(m.flex_condim, before[2])  # the thread's own contacts stay condim 3
    assert np.array_equal(m.geom_friction[:, 0], before[1][:, 0])  # sliding unchanged
    assert np.array_equal(np.delete(m.geom_friction, pad, 0), np.delete(before[1], pad, 0))
