"""The scripted knot's plan: format, determinism, human-like variation, validation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.tasks.scripted import KnotParams, scripted_knot

LEFT = (np.array([-0.04, -0.02, 1.035]), np.array([0.0, 1.0, 0.0, 0.0]))
RIGHT = (np.array([0.03, 0.02, 1.03]), np.array([0.0, 1.0, 0.0, 0.0]))
STRAND = (np.array([-0.02, 0.01, 1.0004]), np.array([-1.0, 0.2, 0.0]))
TAIL = (np.array([0.033, 0.0, 1.0004]), np.array([1.0, 0.0, 0.0]))


def _plan(**changes: object):
    return scripted_knot(
        dataclasses.replace(KnotParams(), **changes),
        left_start=LEFT,
        right_start=RIGHT,
        strand_point=STRAND,
        tail_point=TAIL,
    )


def test_plan_is_plain_arrays_at_the_robot_rate() -> None:
    knot = _plan()
    assert set(knot.plan.arms) == {"left", "right"}
    left, right = knot.plan.arms["left"], knot.plan.arms["right"]
    np.testing.assert_array_equal(left.t, right.t)
    np.testing.assert_allclose(np.diff(left.t), 1 / 150.0, rtol=1e-9)
    for track in (left, right):
        assert track.position.shape == (len(track.t), 3)
        np.testing.assert_allclose(np.linalg.norm(track.orientation, axis=1), 1.0, atol=1e-9)
        assert np.all((track.gripper >= 0) & (track.gripper <= 1))
    # Starts where the grippers are: the left holds the needle (closed), the right is open.
    np.testing.assert_allclose(left.position[0], LEFT[0], atol=0.001)  # tremor only
    assert left.gripper[0] == 1.0
    assert right.gripper[0] == 0.0
    names = [p.name for p in knot.phases]
    for phase in ("tail/close", "throw0/wind", "throw0/pull", "throw1/lay", "throw1/tighten"):
        assert phase in names
    assert knot.duration == pytest.approx(knot.phases[-1].end, abs=1 / 150.0)


def test_same_seed_same_plan_other_seed_other_plan() -> None:
    a, b, c = _plan(seed=3), _plan(seed=3), _plan(seed=4)
    np.testing.assert_array_equal(a.plan.arms["left"].position, b.plan.arms["left"].position)
    assert len(a.plan.arms["left"].t) != len(c.plan.arms["left"].t) or not np.allclose(
        a.plan.arms["left"].position, c.plan.arms["left"].position
    )


def test_tremor_is_a_tenth_of_a_millimetre_scale_oscillation_at_8_to_12_hz() -> None:
    still = _plan(tremor=0.0, seed=1)
    shaky = _plan(tremor=0.0003, seed=1)
    noise = shaky.plan.arms["right"].position - still.plan.arms["right"].position
    rms = np.sqrt(np.mean(noise**2, axis=0))
    np.testing.assert_allclose(rms, 0.0003, rtol=0.2)
    spectrum = np.abs(np.fft.rfft(noise[:, 0]))
    freqs = np.fft.rfftfreq(len(noise), 1 / 150.0)
    assert 8.0 <= freqs[np.argmax(spectrum)] <= 12.0


def test_dwells_at_precise_points_and_speed_scales_time() -> None:
    knot = _plan(seed=2)
    dwells = [p for p in knot.phases if "dwell" in p.name]
    assert len(dwells) >= 6
    for p in dwells:
        # At least 0.25 s: learning takes a stay of over 0.2 s as a significant point.
        assert 0.25 * 0.85 - 1e-9 <= p.end - p.start <= 0.35 + 1e-9
    slow, fast = _plan(speed=1.0, dwell=(0.0, 0.0)), _plan(speed=2.0, dwell=(0.0, 0.0))
    assert fast.duration == pytest.approx(slow.duration / 2, rel=0.05)


def test_the_right_hand_winds_the_tail_about_the_long_end_and_the_throws_mirror() -> None:
    knot = _plan(tremor=0.0)
    right, left = knot.plan.arms["right"], knot.plan.arms["left"]
    turns = []
    for k in (0, 1):
        phase = next(p for p in knot.phases if p.name == f"throw{k}/wind")
        sel = (right.t >= phase.start) & (right.t <= phase.end)
        # The long end is held still and taut while the right tip circles it: its axis runs
        # from the stitch to the left tip; the turns are counted about that axis.
        hold = left.position[sel]
        assert np.ptp(hold, axis=0).max() < 1e-9
        u = (hold[0] - np.array([0.0, 0.0, 1.0])) / np.linalg.norm(hold[0] - [0.0, 0.0, 1.0])
        e1 = np.cross(u, [0.0, 0.0, 1.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        rel = right.position[sel] - right.position[sel].mean(axis=0)
        angle = np.unwrap(np.arctan2(rel @ e2, rel @ e1))
        turns.append((angle[-1] - angle[0]) / (2 * np.pi))
        # The tip stays within a few millimetres of the held long end while it circles it.
        assert np.linalg.norm(rel, axis=1).max() < 0.008
    assert abs(turns[0]) == pytest.approx(1.0, abs=0.1)
    assert abs(turns[1]) == pytest.approx(1.0, abs=0.1)
    # The second throw is the first's mirror image: the long end is held on the other side
    # and the turn about the (mirrored) axis has the other sense in the world.
    holds = [
        left.position[(left.t >= p.start) & (left.t <= p.end)][0]
        for p in knot.phases
        if p.name.endswith("/wind")
    ]
    assert holds[0][0] > 1e-3 and holds[1][0] < -1e-3
    assert turns[0] * turns[1] < 0


def test_a_surgeons_throw_winds_twice() -> None:
    knot = _plan(tremor=0.0, throws=("surgeon", "half"))
    one, two = (
        next(p for p in k.phases if p.name == "throw0/wind") for k in (_plan(tremor=0.0), knot)
    )
    assert two.end - two.start == pytest.approx(2 * (one.end - one.start), rel=0.35)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"throws": ("reef",)}, r"KnotParams\.throws"),
        ({"throws": ()}, r"KnotParams\.throws"),
        ({"first_wind": 0}, r"KnotParams\.first_wind"),
        ({"speed": 0.0}, r"KnotParams\.speed"),
        ({"tremor": 0.01}, r"KnotParams\.tremor"),
        ({"dwell": (0.5, 0.1)}, r"KnotParams\.dwell"),
        ({"lift_swing": (0.02,)}, r"KnotParams\.lift_swing"),
        ({"lift_swing": (0.0, float("nan"))}, r"KnotParams\.lift_swing"),
        ({"lift_swing": 0.005}, r"KnotParams\.lift_swing"),  # one per throw, not a number
    ],
)
def test_bad_params_are_rejected(changes: dict[str, object], message: str) -> None:
    with pytest.raises(SurgsimError, match=message):
        KnotParams(**changes)


def test_wrap_shift_moves_only_that_throws_wind_and_what_follows() -> None:
    """A closed-loop expert re-makes the plan with a wind circle moved onto the long end it saw
    as the wind began: the plan before that wind must be the one already run."""
    from surgsim.tasks.scripted import _quat2mat, wrap_circle

    params = dataclasses.replace(
        KnotParams(), stitch_quat=(0.9659, 0.0, 0.0, 0.2588), tremor=0.0, seed=2
    )
    kw = {"left_start": LEFT, "right_start": RIGHT, "strand_point": STRAND, "tail_point": TAIL}
    plain = scripted_knot(params, **kw)
    shift = np.array([0.0, 0.002, 0.001])
    moved = scripted_knot(params, **kw, wrap_shift={1: shift})
    wind = next(p for p in plain.phases if p.name == "throw1/wind")
    a, b = plain.plan.arms["right"], moved.plan.arms["right"]
    np.testing.assert_array_equal(a.t, b.t)  # the same timing and variation
    before = a.t < wind.start
    np.testing.assert_array_equal(a.position[before], b.position[before])
    np.testing.assert_array_equal(
        plain.plan.arms["left"].position, moved.plan.arms["left"].position
    )
    # Past the first quarter turn (half the wind's time: it starts slowly) the tip runs on the
    # planned circle moved by the shift, in the world.
    rot = _quat2mat(np.asarray(params.stitch_quat))
    wound = (a.t >= wind.start) & (a.t <= wind.end)
    late = (a.t > wind.start + 0.5 * (wind.end - wind.start)) & (a.t <= wind.end)
    back = b.position[late] - rot @ shift
    gap = np.linalg.norm(back[:, None, :] - a.position[wound][None], axis=2).min(axis=1)
    assert gap.max() < 1e-4
    assert np.linalg.norm(b.position[late] - a.position[late], axis=1).max() > 0.001
    # The planned circle: its centre is where the right tip's wind path is centred.
    centre, axis, radius = wrap_circle(params, 1)
    path = a.position[(a.t >= wind.start) & (a.t <= wind.end)]
    off = path - centre
    radial = off - np.outer(off @ axis, axis)
    assert np.median(np.linalg.norm(radial, axis=1)) == pytest.approx(radius, abs=0.0006)
    with pytest.raises(SurgsimError, match="wrap_circle: throw 2"):
        wrap_circle(params, 2)


def test_lift_swing_bows_only_the_right_hands_lifts_to_the_stitch_y() -> None:
    """The swings (docs/knot_notes.md, the tail's buckle): per throw, the right jaws bow to
    the first throw's stitch y by that throw's swing during its lift and nowhere else; the
    second throw, mirrored in x, keeps y."""
    from surgsim.tasks.scripted import _quat2mat

    quat = (0.9659, 0.0, 0.0, 0.2588)  # turned 30 deg: the bow is in the stitch frame
    common = {"stitch_quat": quat, "seed": 5, "tremor": 0.0}
    swings = (-0.005, 0.004)
    plain, swung = _plan(**common), _plan(**common, lift_swing=swings)
    assert list(plain.phases) == list(swung.phases)  # the same timing
    a, b = plain.plan.arms["right"], swung.plan.arms["right"]
    lifts = [p for p in plain.phases if p.name.endswith("/lift")]
    assert [p.name for p in lifts] == ["throw0/lift", "throw1/lift"]
    during = [(a.t > p.start) & (a.t < p.end) for p in lifts]
    outside = ~(during[0] | during[1])
    np.testing.assert_array_equal(a.position[outside], b.position[outside])
    np.testing.assert_array_equal(
        plain.plan.arms["left"].position, swung.plan.arms["left"].position
    )
    rot = _quat2mat(np.asarray(quat))
    for sel, swing in zip(during, swings, strict=True):
        # Each swung point is the straight lift's chord plus a bow along the stitch frame's y.
        start, end = a.position[sel][0], a.position[sel][-1]
        basis = np.stack([end - start, rot[:, 1]], axis=1)  # (3, 2): along the chord, stitch y
        coef, *_ = np.linalg.lstsq(basis, (b.position[sel] - start).T, rcond=None)
        np.testing.assert_allclose(basis @ coef, (b.position[sel] - start).T, atol=2e-4)
        bow = coef[1] * np.sign(swing)
        assert bow.max() == pytest.approx(abs(swing), rel=0.05)
        assert bow.min() > -2e-4  # to its own side only
    # One swing given: the second lift is the plain one.
    first_only = _plan(**common, lift_swing=(0.005,)).plan.arms["right"]
    np.testing.assert_array_equal(first_only.position[during[1]], a.position[during[1]])


def test_lift_swing_option_refuses_bad_millimetres() -> None:
    from surgsim.tasks.scripted import lift_swing_from_mm

    assert lift_swing_from_mm([-5.0, 5.0], 2) == (-0.005, 0.005)
    assert lift_swing_from_mm([]) == ()
    with pytest.raises(SurgsimError, match=r"--lift-swing: 3 values, expected at most one per"):
        lift_swing_from_mm([1.0, 2.0, 3.0], 2)
    with pytest.raises(SurgsimError, match=r"--lift-swing: 16.0, expected -15 \.\. 15 mm"):
        lift_swing_from_mm([0.0, 16.0])


def test_needle_lay_lowers_the_needle_before_the_jaws_open_on_it() -> None:
    """``needle_lay``: the left tip goes down to that height (stitch frame) with its jaws still
    closed, then opens them there; the right hand's plan is the default's, delayed by the
    lowering."""
    from surgsim.tasks.scripted import _quat2mat

    quat = (0.9659, 0.0, 0.0, 0.2588)
    # No draws that the extra move would shift: tremor, jitter and dwells fixed.
    common = {"stitch_quat": quat, "tremor": 0.0, "speed_jitter": 0.0, "dwell": (0.3, 0.3)}
    plain, laid = _plan(**common), _plan(**common, needle_lay=0.012)
    names = [p.name for p in laid.phases]
    assert names[1:3] == ["needle/lower", "needle/release"]
    assert [p.name for p in plain.phases][1] == "needle/release"
    phase = {p.name: p for p in laid.phases}
    left = laid.plan.arms["left"]
    rot, origin = _quat2mat(np.asarray(quat)), np.asarray(KnotParams().stitch_pos)
    local = (left.position - origin) @ rot
    during = (left.t >= phase["needle/release"].start) & (left.t < phase["needle/release"].end)
    np.testing.assert_allclose(local[during, 2], 0.012, atol=1e-9)  # opened at the height
    lowering = (left.t >= phase["needle/lower"].start) & (left.t < phase["needle/lower"].end)
    assert np.all(left.gripper[lowering] == 1.0)  # still holding the needle on the way down
    assert left.gripper[during][-1] < 0.01
    start = (LEFT[0] - origin) @ rot
    where = np.repeat(start[None, :2], during.sum(), axis=0)  # straight down from the start
    np.testing.assert_allclose(local[during][:, :2], where, atol=1e-9)
    # After the lowering the plan is the default's (the tail's grasp, the throws), later.
    delay = phase["needle/lower"].end - phase["needle/lower"].start
    a, b = plain.plan.arms["right"], laid.plan.arms["right"]
    later = {p.name: p.start for p in laid.phases}
    for p in plain.phases[2:]:
        assert later[p.name] == pytest.approx(p.start + delay, abs=1e-9)
    half = len(a.t) // 2
    np.testing.assert_allclose(b.position[-half:], a.position[-half:], atol=1e-12)


@pytest.mark.parametrize("bad", [0.0, -0.01, 0.035, 0.05, True, float("nan"), "0.01"])
def test_needle_lay_is_refused_outside_the_start_height(bad: object) -> None:
    with pytest.raises(SurgsimError, match=r"KnotParams\.needle_lay"):
        KnotParams(needle_lay=bad)  # type: ignore[arg-type]


def test_needle_lay_option_in_millimetres() -> None:
    from surgsim.tasks.scripted import needle_lay_from_mm

    assert needle_lay_from_mm(None) is None
    assert needle_lay_from_mm(12.0) == pytest.approx(0.012)
    for bad in (0.0, 35.0, float("nan")):
        with pytest.raises(SurgsimError, match=r"--needle-lay: .*expected a height 0 < h < 35 mm"):
            needle_lay_from_mm(bad)
