"""The scripted tie's hand paths make a half knot, checked without physics.

Lay the tail along the right tip's path of one throw (from the tail's exit up to the long end,
about it and out to the far side) and the long end straight from its exit to the left jaws
that hold it, join the bite below the tissue, and score the curve: a throw of the plan reads
as a trefoil of either handedness (``first_wind``). The physics keeps that topology when
nothing passes through anything; whether the thread follows the hands is the simulation's
part (``tests/test_light_knot.py``, ``python -m surgsim.tasks.mocap``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from surgsim.scoring import score_knot
from surgsim.tasks.scripted import KnotParams, scripted_knot

STITCH = (np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0, 0.0]))
LEFT = (np.array([-0.04, -0.02, 1.035]), np.array([0.0, 1.0, 0.0, 0.0]))
RIGHT = (np.array([0.03, 0.02, 1.03]), np.array([0.0, 1.0, 0.0, 0.0]))
STRAND = (np.array([-0.03, 0.01, 1.0004]), np.array([-1.0, 0.2, 0.0]))
TAIL = (np.array([0.051, 0.0, 1.0004]), np.array([1.0, 0.0, 0.0]))


def _line(a: object, b: object, n: int = 12) -> np.ndarray:
    """(n, 3) points from a towards b, b excluded."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    s = np.linspace(0.0, 1.0, n, endpoint=False)[:, None]
    return a + s * (b - a)


def _throw_curve(first_wind: int) -> np.ndarray:
    knot = scripted_knot(
        dataclasses.replace(KnotParams(), tremor=0.0, first_wind=first_wind, throws=("half",)),
        left_start=LEFT,
        right_start=RIGHT,
        strand_point=STRAND,
        tail_point=TAIL,
    )
    phase = {p.name: p for p in knot.phases}
    right, left = knot.plan.arms["right"], knot.plan.arms["left"]
    sel = (right.t >= phase["throw0/lift"].end) & (right.t <= phase["throw0/pull"].end)
    path = right.position[sel] - STITCH[0]
    hold = left.position[np.searchsorted(left.t, phase["throw0/wind"].start)] - STITCH[0]
    tail_exit, long_exit = np.array([0.003, 0.0, 0.0]), np.array([-0.003, 0.0, 0.0])
    tail = np.vstack(
        [_line(tail_exit, path[0]), path, _line(path[-1], path[-1] + [-0.05, 0.0, 0.0])]
    )
    bite = np.vstack(
        [_line(tail_exit, [0.003, 0, -0.004]), _line([0.003, 0, -0.004], [-0.003, 0, -0.004])]
    )
    long_end = np.vstack([_line(long_exit, hold), _line(hold, hold + 0.5 * (hold - long_exit))])
    return np.vstack([tail[::-1], bite, long_end])


def test_a_throw_of_the_plan_is_a_half_knot_either_handedness() -> None:
    right_handed, left_handed = score_knot(_throw_curve(1)), score_knot(_throw_curve(-1))
    assert {right_handed.knot_type, left_handed.knot_type} == {"3_1", "3_1*"}
    assert right_handed.name == left_handed.name == "half knot"
