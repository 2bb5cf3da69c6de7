"""The thread rolls on a tilted pad (MuJoCo's rod has a twist hinge per edge), and
:func:`surgsim.sim.light.resist_rolling_on_pad` stops it; measured with
``scripts/thread_on_slope.py``'s :func:`scene_drift`, as the notes quote it."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.sim.light import LightScene, resist_rolling_on_pad


@pytest.fixture(scope="module")
def script(load_script):
    return load_script("thread_on_slope")


@pytest.mark.parametrize("pad_condim", [3, 6])
def test_the_tail_rolls_down_a_tilted_pad_unless_rolling_is_resisted(
    script, pad_condim: int
) -> None:
    """In the eval's episode 1 (seed 0: tilted 7.3 deg, the tail lying across the slope) the
    tail rolls 0.15 mm down the slope in 0.3 s as shipped (0.55 mm by 1 s, where its twist at
    the bite stops it); with rolling friction on the pad it moves 2.5 um as it settles."""
    rows = script.scene_drift(1, 0.3, pad_condim, gravity_with_tissue=False)
    assert [t for t, _, _ in rows] == [0.1, 0.2, 0.3]
    most = rows[-1][2]  # mm
    if pad_condim == 6:
        assert most < 0.010
    else:
        assert most > 0.1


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
