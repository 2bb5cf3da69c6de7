"""scripts/skill_near_tilt.py's scenes: near the demonstrated tissue's slope, seeded."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.evaluation import EvalConfig, draw_episode


@pytest.fixture(scope="module")
def script(load_script):
    return load_script("skill_near_tilt")


def test_turning_about_the_vertical_keeps_the_slope(script) -> None:
    """With no extra tilt every scene has the demonstrated tissue's slope, turned or not."""
    base = np.asarray(draw_episode(0, 3, EvalConfig()).slope)
    scenes = script.near_scenes(3, 6, 0.0, seed=7)
    yaws = {round(s.tissue_quat[3], 6) for s in scenes}
    assert len(yaws) == 6  # they are turned differently
    for s in scenes:
        assert np.allclose(s.slope, base, atol=1e-12)


def test_the_extra_tilt_stays_within_its_radius_and_is_seeded(script) -> None:
    base = np.asarray(draw_episode(0, 0, EvalConfig()).slope)
    scenes = script.near_scenes(0, 20, 0.01, seed=100)
    moved = [float(np.linalg.norm(np.asarray(s.slope) - base)) for s in scenes]
    assert max(moved) <= 0.0101 and max(moved) > 0.005
    again = script.near_scenes(0, 20, 0.01, seed=100)
    assert [s.tissue_quat for s in again] == [s.tissue_quat for s in scenes]
    assert all(np.linalg.norm(s.start_offset) <= EvalConfig().start_offset for s in scenes)
