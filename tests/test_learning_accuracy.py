"""The accuracy gauge against synthetic ground truth: end sensitivity and the true-cut mode."""

from __future__ import annotations

import numpy as np
import pytest

from surgsim.demonstration.synthetic import synthetic_demonstrations, template
from surgsim.errors import SurgsimError
from surgsim.learning.accuracy import end_sensitivity, learn_true_cuts, similarity_errors


def test_end_sensitivity_of_a_straight_segment_is_exact() -> None:
    """Congruent points of a line cut short map onto the whole line exactly: f = L / (L - d)."""
    line = np.stack([np.linspace(0.0, 0.03, 301), np.zeros(301)], axis=1) @ np.array(
        [[0.6, 0.8], [-0.8, 0.6]]
    )
    scale, angle = end_sensitivity(line, 1e-3)
    assert scale == pytest.approx(0.03 / 0.029 - 1.0, rel=1e-9)
    assert abs(angle) < 1e-12


def test_end_sensitivity_of_an_arc() -> None:
    """A circular arc of radius r cut d short at its start: the congruent points of the cut
    arc rotate onto the whole by half the cut's angle (to first order), d / (2 r)."""
    r = 0.014
    theta = np.linspace(0.0, 1.5 * np.pi, 3001)
    arc = r * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    _, angle = end_sensitivity(arc, 1e-4, n=400)
    assert angle == pytest.approx(-1e-4 / (2 * r), rel=0.02)


def test_the_templates_maps_are_fixed_by_their_ends() -> None:
    """0.1 mm off one end turns the loop by about 0.2 deg and scales the pick-up edge by 0.3 %."""
    _, loop = end_sensitivity(template("loop").points, 1e-4)
    pickup, _ = end_sensitivity(template("pickup").points, 1e-4)
    assert 0.15 < abs(np.degrees(loop)) < 0.25
    assert 0.002 < pickup < 0.004


def test_end_sensitivity_bad_input() -> None:
    with pytest.raises(SurgsimError, match="shift"):
        end_sensitivity(template("loop").points, 1.0)


def test_true_cuts_group_correctly() -> None:
    """Set 0 cut at the true ends: grouping correct, every group 10 members, median scale
    error relative to the first member under 0.5 %."""
    sets = synthetic_demonstrations(5, seed=0)
    skill = learn_true_cuts(sets)
    ok, errors = similarity_errors(sets, skill)
    assert ok and [g.size for g in skill.groups] == [10, 10, 10]
    assert len(errors) == 27
    assert np.median([e.scale for e in errors]) < 0.005


def test_found_ends_are_unbiased_along_the_path() -> None:
    """Set 0 learnt end to end: the primitive ends are found, on average, where the truth has
    them (|mean| < 0.1 mm), with a spread (SD) of 0.22 mm along the path on 16 sets: the
    figure's limit (0.1 mm off one end moves a loop's map by 0.19 deg, a pick-up edge's by
    0.3 %)."""
    from surgsim.learning import learn
    from surgsim.learning.accuracy import end_offsets

    sets = synthetic_demonstrations(5, seed=0)
    result = learn([s.demonstration for s in sets])
    off = end_offsets(sets, result.analyses)
    assert off.shape == (30, 2)
    assert abs(off.mean()) < 0.1e-3
    assert off.std() < 0.4e-3
    assert np.percentile(np.abs(off), 95) < 0.8e-3
