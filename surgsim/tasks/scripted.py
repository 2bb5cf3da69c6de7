"""A scripted expert: a two-handed surgical tie as timed per-gripper tip targets.

The plan is a :class:`surgsim.demonstration.Demonstration` with arms ``left`` and ``right``,
each an ``ArmTrack`` sampled at ``rate_hz`` (150 Hz by default, the robots' rate):

- ``t`` (N,) s, from 0, the same for both arms;
- ``position`` (N, 3) m, the tool tip (the ``tool_tip`` site) in the world frame;
- ``orientation`` (N, 4) unit quaternions (w, x, y, z) of the tool frame in the world: +z out of
  the jaws, +y the jaws' closing direction;
- ``gripper`` (N,) jaw closure, 0 open .. 1 closed.

Execute it by commanding each gripper's tip to these targets at each sample time (interpolating
linearly between samples when the physics runs faster) and its jaws to the closure; grasps
engage when the jaws close on the thread (:mod:`surgsim.sim.grasp`). :mod:`surgsim.tasks.mocap`
does this for the light scene.

The choreography, from the start state with the needle in the left gripper: the left gripper
lets the needle go (dropped from where it is held, or first lowered to ``needle_lay`` above the
tissue) and takes the long end 5 cm from the tissue; the right gripper takes the
tail's end and keeps it to the end. In each throw the left hand holds the long end taut and low
across the bite (over the tail's exit), with its jaws pointing along the long end; the right
hand, its jaws pointing the same way so that neither shaft crosses the long end, winds the tail
once about the long end (twice for a surgeon's throw), advancing towards the left jaws, and
then draws the tail out to the far side while the left hand lays the long end to the near side,
at a limited speed (a step in tension whips the thread through itself, design.md). The second
throw is the mirror image of the first across the bite's normal plane, so it winds the other
way: a square knot.

Why this and not the instrument tie of paper II-B (the long end wound about the right jaws,
which then reach through the loop for the tail): wound on ideal curves and closed as
:func:`surgsim.scoring.score_knot` closes them, only one of the variants of each tie reads as
a trefoil; for the wrap about a held strand it is the one whose first pass goes over the held
strand and advances towards its holder, with the held strand lying across the bite (held
steeply up from its exit, every variant reads as the unknot: the two strands are then only
twisted about each other). In the simulation the loop of the instrument tie slid off the jaws
or the released tail sprang out of reach; the wrap about a held, taut strand keeps the topology
the hands' paths give it.

Human-like variation (seeded): tremor (sum of sinusoids at 8-12 Hz, about 0.3 mm RMS per
axis), speed changes (each move's duration scaled randomly), and dwells at precise points
(before and after each grasp and release).

All positions in the choreography are given in the stitch frame (origin on the tissue at the
stitch, +z out of the tissue, +x from the long end's exit to the tail's exit) and mapped to the
world by the stitch pose.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError

__all__ = [
    "LIFT_SWING_HELP",
    "MAX_LIFT_SWING",
    "THROWS",
    "KnotParams",
    "Phase",
    "ScriptedKnot",
    "add_lift_swing_argument",
    "lift_swing_from_mm",
    "min_jerk",
    "quat_from_axes",
    "scripted_knot",
    "target_name",
    "wrap_circle",
]

#: Largest |swing| of :attr:`KnotParams.lift_swing` (m): beyond it the swing is no longer a
#: nudge to the lift.
MAX_LIFT_SWING = 0.015
#: Help of every ``--lift-swing MM [MM ...]`` option (``surgsim record``,
#: ``surgsim.tasks.mocap``, the scripts), which :func:`lift_swing_from_mm` reads.
LIFT_SWING_HELP = (
    "per throw, the right jaws' swing to the stitch's +y in that throw's lift, mm (e.g. -5 5; "
    "throws not given: none; KnotParams.lift_swing)"
)


def add_lift_swing_argument(
    parser: argparse.ArgumentParser, help_text: str = LIFT_SWING_HELP
) -> None:
    """Add the ``--lift-swing MM [MM ...]`` option (a list of floats, empty by default) to
    ``parser``; :func:`lift_swing_from_mm` reads it."""
    parser.add_argument(
        "--lift-swing", type=float, nargs="+", default=[], metavar="MM", help=help_text
    )


def lift_swing_from_mm(mm: Sequence[float], throws: int | None = None) -> tuple[float, ...]:
    """A ``--lift-swing`` option's millimetres, one per throw, as :attr:`KnotParams.lift_swing`'s
    metres.

    Raises SurgsimError naming the option, in its unit, when a value is not finite or beyond
    :data:`MAX_LIFT_SWING`, or when there are more values than ``throws`` (if given)."""
    if throws is not None and len(mm) > throws:
        raise SurgsimError(
            f"--lift-swing: {len(mm)} values, expected at most one per throw ({throws})"
        )
    limit = 1000.0 * MAX_LIFT_SWING
    for v in mm:
        if not (np.isfinite(v) and abs(v) <= limit):
            raise SurgsimError(f"--lift-swing: {v}, expected -{limit:g} .. {limit:g} mm")
    return tuple(float(v) / 1000.0 for v in mm)


#: Highest ``KnotParams.needle_lay`` (m): the left tip starts about 35 mm above the tissue.
MAX_NEEDLE_LAY = 0.035


NEEDLE_LAY_HELP = (
    "lower the needle to this height (mm) above the tissue before letting it go, instead of "
    "dropping it from the start (KnotParams.needle_lay; light scene)"
)


def add_needle_lay_argument(
    parser: argparse.ArgumentParser, help_text: str = NEEDLE_LAY_HELP
) -> None:
    """Add the ``--needle-lay MM`` option (a float, ``None`` by default) to ``parser``;
    :func:`needle_lay_from_mm` reads it."""
    parser.add_argument("--needle-lay", type=float, default=None, metavar="MM", help=help_text)


def needle_lay_from_mm(mm: float | None) -> float | None:
    """A ``--needle-lay MM`` option as :attr:`KnotParams.needle_lay`'s metres (``None`` stays
    ``None``). Raises SurgsimError naming the option, in its unit, where KnotParams' own check
    refuses the height (outside (0, 35) mm)."""
    if mm is None:
        return None
    metres = float(mm) / 1000.0
    try:
        KnotParams(needle_lay=metres)
    except SurgsimError:
        raise SurgsimError(
            f"--needle-lay: {mm}, expected a height 0 < h < {1000.0 * MAX_NEEDLE_LAY:g} mm"
        ) from None
    return metres


#: Throw kinds: number of wraps of the long end about the right jaws.
THROWS = {"half": 1, "surgeon": 2}
SIDES = ("left", "right")


@dataclass(frozen=True)
class KnotParams:
    """Parameters of the scripted knot.

    Attributes:
        stitch_pos: (3,) stitch point, world frame (m).
        stitch_quat: (4,) stitch frame (w, x, y, z), see the module docstring.
        throws: kinds of the throws in order (``"half"`` or ``"surgeon"``); the winding
            direction alternates from throw to throw, so ``("half", "half")`` is a square knot.
        first_wind: winding direction of the first throw, +1 or -1.
        speed: scale of all motion speeds (1 = the nominal choreography).
        rate_hz: sample rate of the plan (Hz).
        tremor: RMS tremor amplitude per axis (m); 0 disables it.
        tremor_band: tremor frequency band (Hz).
        speed_jitter: relative spread of each move's duration (0 = exact).
        dwell: (min, max) extra hold at precise points (s).
        start_left: (3,) start tip position of the left gripper (world, m) or ``None`` for the
            scene's start; ``start_right`` likewise.
        lift_swing: per throw, the sideways swing of the right jaws during that throw's lift,
            to the first throw's stitch frame +y (m; the later throws are its mirror image in
            x, which keeps y): a half sine in time over the lift's first 60 %; throws beyond
            the tuple's length (all by default) swing 0, and swings beyond the throws are
            unused (a knot's first throws, ``throws[:k]``, keep the knot's swings). Each
            lift pushes the tail together along its length and it buckles; which side is
            decided at the rounding's scale, or by the slope on tilted tissue, unless something
            larger breaks the symmetry. The swing does so in a plan without tremor; with the
            tremor, the held tail's whip decides instead. -5 mm then +5 mm is what
            ``skills/knot``'s demonstrations were recorded with (docs/knot_notes.md, sessions
            15, 16 and 18); off by default.
        needle_lay: height (m, stitch frame z) to which the left hand lowers its tip before it
            opens its jaws on the needle, or ``None`` to open them 6 mm above the start (the
            needle then falls about 35 mm and drags the long end with it). Where the tissue
            falls towards the stitch's -y the fall drags the long end several millimetres down
            the slope before the left jaws take it; laid at 12 mm it stays within 1 mm, but a
            skill learned from demonstrations so made tied no more (docs/knot_notes.md,
            session 20). Off by default.
        seed: seed of the variation.
    """

    stitch_pos: tuple[float, float, float] = (0.0, 0.0, 1.0)
    stitch_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    throws: tuple[str, ...] = ("half", "half")
    first_wind: int = 1
    speed: float = 1.0
    rate_hz: float = 150.0
    tremor: float = 0.0003
    tremor_band: tuple[float, float] = (8.0, 12.0)
    speed_jitter: float = 0.15
    dwell: tuple[float, float] = (0.25, 0.35)
    lift_swing: tuple[float, ...] = ()
    needle_lay: float | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        if not self.throws or any(t not in THROWS for t in self.throws):
            raise SurgsimError(
                f"KnotParams.throws: expected a non-empty sequence of {sorted(THROWS)}, "
                f"got {self.throws!r}"
            )
        if self.first_wind not in (1, -1):
            raise SurgsimError(f"KnotParams.first_wind: expected +1 or -1, got {self.first_wind!r}")
        for name in ("speed", "rate_hz"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise SurgsimError(f"KnotParams.{name}: expected a positive number, got {value!r}")
        if not 0 <= self.tremor < 0.002:
            raise SurgsimError(
                f"KnotParams.tremor: expected 0 <= tremor < 0.002 m, got {self.tremor!r}"
            )
        lo, hi = self.tremor_band
        if not 0 < lo <= hi:
            raise SurgsimError(
                f"KnotParams.tremor_band: expected 0 < low <= high Hz, got {self.tremor_band!r}"
            )
        if not 0 <= self.speed_jitter < 0.5:
            raise SurgsimError(
                f"KnotParams.speed_jitter: expected 0 <= jitter < 0.5, got {self.speed_jitter!r}"
            )
        if not 0 <= self.dwell[0] <= self.dwell[1]:
            raise SurgsimError(f"KnotParams.dwell: expected 0 <= min <= max s, got {self.dwell!r}")
        swings = self.lift_swing
        if (
            not isinstance(swings, tuple)
            or not all(isinstance(v, (int, float)) for v in swings)
            or not all(np.isfinite(v) and abs(v) <= MAX_LIFT_SWING for v in swings)
        ):
            raise SurgsimError(
                "KnotParams.lift_swing: expected a tuple of swings, one per throw, each "
                f"|swing| <= {MAX_LIFT_SWING} m, got {swings!r}"
            )
        lay = self.needle_lay
        if lay is not None and (
            isinstance(lay, bool)
            or not isinstance(lay, (int, float))
            or not 0 < lay < MAX_NEEDLE_LAY
        ):
            raise SurgsimError(
                "KnotParams.needle_lay: expected None or a height 0 < h < "
                f"{MAX_NEEDLE_LAY} m above the tissue, got {lay!r}"
            )
        if len(self.stitch_pos) != 3 or len(self.stitch_quat) != 4:
            raise SurgsimError("KnotParams.stitch_pos / stitch_quat: expected 3 and 4 numbers")


class Phase(NamedTuple):
    """A named stretch of the plan: ``name``, ``start`` and ``end`` times (s)."""

    name: str
    start: float
    end: float


@dataclass(frozen=True, eq=False)
class ScriptedKnot:
    """A scripted knot: the plan and what it is made of.

    Attributes:
        plan: arms ``left`` and ``right`` (see the module docstring for the fields).
        phases: the named moves in order.
        params: the parameters it was made from.
    """

    plan: Demonstration
    phases: tuple[Phase, ...]
    params: KnotParams

    @property
    def duration(self) -> float:
        """Length of the plan (s)."""
        return float(self.plan.arms["left"].t[-1])


def target_name(params: KnotParams) -> str:
    """The common name (``surgsim.scoring`` names) of the knot that ``params.throws`` tie."""
    if len(params.throws) == 1:
        return "half knot" if params.throws[0] == "half" else "surgeon's"
    if len(params.throws) == 2 and params.throws[1] == "half":
        return "square" if params.throws[0] == "half" else "surgeon's"
    return "other"


def quat_from_axes(z: np.ndarray, y_hint: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a frame with +z along ``z`` and +y nearest ``y_hint``."""
    zz = np.asarray(z, dtype=float)
    zz = zz / np.linalg.norm(zz)
    yy = np.asarray(y_hint, dtype=float) - np.dot(y_hint, zz) * zz
    if np.linalg.norm(yy) < 1e-9:
        raise SurgsimError("quat_from_axes: y_hint is parallel to z")
    yy /= np.linalg.norm(yy)
    xx = np.cross(yy, zz)
    return _mat2quat(np.stack([xx, yy, zz], axis=1))


def _mat2quat(m: np.ndarray) -> np.ndarray:
    # Shepperd's method; returns w >= 0.
    tr = np.trace(m)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = np.array(
            [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
        )
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = np.zeros(4)
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (m[j, i] + m[i, j]) / s
        q[1 + k] = (m[k, i] + m[i, k]) / s
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def _quat2mat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _slerp(q0: np.ndarray, q1: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Spherical interpolation for parameters ``s`` (n,): (n, 4)."""
    dot = float(np.dot(q0, q1))
    if dot < 0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        out = q0[None] + s[:, None] * (q1 - q0)[None]
    else:
        theta = np.arccos(dot)
        out = (np.sin((1 - s) * theta)[:, None] * q0 + np.sin(s * theta)[:, None] * q1) / np.sin(
            theta
        )
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def _along(points: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points at arc-length fractions ``s`` (n,) of a polyline (k, 3): (n, 3)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)]) / max(np.sum(seg), 1e-12)
    return np.stack([np.interp(s, cum, points[:, k]) for k in range(3)], axis=1)


def min_jerk(s: np.ndarray) -> np.ndarray:
    """The minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 of progress ``s`` (n,) in [0, 1]."""
    return 10 * s**3 - 15 * s**4 + 6 * s**5


@dataclass
class _Pose:
    """A gripper's target in the stitch frame."""

    pos: np.ndarray
    quat: np.ndarray
    closure: float


class _Move(NamedTuple):
    """One move of a script: its ``name``, ``duration`` (s), the grippers' target ``poses`` and
    per gripper its ``via`` points (k, 3) and ``bow`` (excursion (3,) m, fraction of the time)
    (see :meth:`_Script.move`)."""

    name: str
    duration: float
    poses: dict[str, _Pose]
    via: dict[str, np.ndarray]
    bow: dict[str, tuple[np.ndarray, float]]


@dataclass
class _Script:
    """Builds the plan move by move (stitch frame), sampled later."""

    poses: dict[str, _Pose]
    rng: np.random.Generator
    params: KnotParams
    moves: list[_Move] = field(default_factory=list)

    def move(
        self,
        name: str,
        duration: float,
        via: dict[str, np.ndarray] | None = None,
        bow: dict[str, tuple[np.ndarray, float]] | None = None,
        **targets: tuple,
    ) -> None:
        """Move the named grippers to (pos, z_axis, y_hint, closure) targets over ``duration``
        nominal seconds (scaled by speed and jitter); unnamed grippers hold. ``via`` gives a
        gripper's intermediate positions (k, 3): it then follows that polyline. ``bow`` gives
        a gripper's sideways excursion (3,) (m) and the fraction of the move's time it spans
        from the move's start: added as a half sine in time, so that it is well under way
        while the path's own progress (minimum jerk) is still slow."""
        for side in targets:
            if side not in SIDES:
                raise SurgsimError(f"scripted move {name!r}: unknown gripper {side!r}")
        jitter = 1.0 + self.params.speed_jitter * self.rng.uniform(-1.0, 1.0)
        new = dict(self.poses)
        for side, (pos, z, y_hint, closure) in targets.items():
            z = new[side].quat if z is None else z
            quat = z if y_hint is None else quat_from_axes(z, y_hint)
            new[side] = _Pose(np.asarray(pos, float), quat, float(closure))
        duration = duration * jitter / self.params.speed
        self.moves.append(_Move(name, duration, new, dict(via or {}), dict(bow or {})))
        self.poses = new

    def dwell(self, name: str) -> None:
        """Hold still for a random dwell (precise point)."""
        lo, hi = self.params.dwell
        if hi > 0:
            held = float(self.rng.uniform(lo, hi))
            self.moves.append(_Move(name, held, dict(self.poses), {}, {}))


def _sample(
    script: _Script, start: dict[str, _Pose], rot: np.ndarray, origin: np.ndarray
) -> tuple[dict[str, ArmTrack], tuple[Phase, ...]]:
    rate = script.params.rate_hz
    total = sum(move.duration for move in script.moves)
    t = np.arange(0.0, total + 0.5 / rate, 1.0 / rate)
    pos = {s: np.zeros((len(t), 3)) for s in SIDES}
    quat = {s: np.zeros((len(t), 4)) for s in SIDES}
    closure = {s: np.zeros(len(t)) for s in SIDES}
    phases = []
    t0 = 0.0
    prev = start
    for name, duration, poses, via, bow in script.moves:
        t1 = t0 + duration
        sel = (t >= t0 - 1e-12) & (t < t1 - 1e-12) if t1 < total else t >= t0 - 1e-12
        u = np.clip((t[sel] - t0) / duration, 0.0, 1.0)
        s = min_jerk(u)
        for side in SIDES:
            a, b = prev[side], poses[side]
            if side in via:
                pos[side][sel] = _along(np.vstack([a.pos, via[side], b.pos]), s)
            else:
                pos[side][sel] = a.pos + s[:, None] * (b.pos - a.pos)
            if side in bow:
                excursion, span = bow[side]
                pos[side][sel] += np.sin(np.pi * np.minimum(u / span, 1.0))[:, None] * excursion
            quat[side][sel] = _slerp(a.quat, b.quat, s)
            closure[side][sel] = a.closure + s * (b.closure - a.closure)
        phases.append(Phase(name, t0, t1))
        t0, prev = t1, poses
    tracks = {}
    lo, hi = script.params.tremor_band
    for side in SIDES:
        tremor = np.zeros((len(t), 3))
        if script.params.tremor > 0:
            # Three sinusoids per axis in the band; each contributes 1/3 of the variance.
            freqs = script.rng.uniform(lo, hi, size=(3, 3))
            phase = script.rng.uniform(0, 2 * np.pi, size=(3, 3))
            amp = script.params.tremor * np.sqrt(2.0 / 3.0)
            for k in range(3):
                tremor += amp * np.sin(2 * np.pi * freqs[k] * t[:, None] + phase[k])
        world_pos = origin + (pos[side] + tremor) @ rot.T
        world_quat = np.array([_mat2quat(rot @ _quat2mat(q)) for q in quat[side]])
        tracks[side] = ArmTrack(t, world_pos, world_quat, closure[side])
    return tracks, tuple(phases)


_DOWN = np.array([0.0, 0.0, -1.0])
_Y = np.array([0.0, 1.0, 0.0])
_HOVER = 0.012  # height above a grasp point from which the jaws descend (m)

# Geometry of a throw, in the stitch frame of the first throw (m); the second throw is its
# mirror image in x. The long end's exit lies at -x, the tail's at +x (suture module).
_LONG_EXIT = np.array([-0.003, 0.0, 0.0])
# The first throw's long end is held 14 mm up and wound on a 4 mm circle, so the right jaws'
# circle clears the pad (held 8 mm up on a 5 mm circle, they dipped 2.6 mm into the pad, which
# the jaws pass through but the thread they hold cannot; 20 seeds: the first throw took 17
# times instead of 13). Later throws keep the low hold: raised, none of 10 took.
_LONG_HOLD = np.array([0.045, 0.0, 0.014])  # the left jaws hold the long end taut here
_LONG_HOLD_AGAIN = np.array([0.035, 0.0, 0.008])  # the same for later throws (less thread)
_WRAP_AT = (0.015, 0.012)  # distance along the long end from its exit to the wrap (first, later)
_WRAP_RADIUS = (0.004, 0.005)  # radius of the right tip's circle about the long end (first, later)
_WRAP_ADVANCE = 0.0015  # the circle advances this far towards the left jaws, each side
_TAIL_OUT = np.array([-0.030, 0.0, 0.008])  # the tail is drawn out to the far side
_LONG_OUT = np.array([0.030, 0.0, 0.008])  # and the long end to the near side
_TAIL_LAY = np.array([0.045, 0.0, 0.003])  # later throws: the tail laid back on the tissue
# A lift's swing (KnotParams.lift_swing) spans this fraction of the lift from its
# start: the swing that fixed a learned plan (docs/knot_notes.md) spanned the first 2 s of its
# 3.3 s lift, and in seed 0's plan the tail's buckle grows from under 1 mm to 9 mm in the
# lift's first 1.6 s.
_LIFT_SWING_SPAN = 0.6


def _unit(v: np.ndarray) -> np.ndarray:
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def _grasp_from_above(
    script: _Script, side: str, name: str, point: np.ndarray, along: np.ndarray
) -> None:
    """Open the jaws above ``point``, descend, close on the thread there (jaws pointing down,
    closing across the thread's direction ``along``), and dwell."""
    closing = np.cross(_DOWN, along)
    # A thread rising steeply has no horizontal direction to close across: close along y.
    closing = _unit(closing) if np.linalg.norm(closing) > 0.2 * np.linalg.norm(along) else _Y
    above = point + np.array([0.0, 0.0, _HOVER])
    script.move(f"{name}/approach", 1.5, **{side: (above, _DOWN, closing, 0.0)})
    script.move(f"{name}/descend", 0.8, **{side: (point, _DOWN, closing, 0.0)})
    script.dwell(f"{name}/dwell_descend")
    script.move(f"{name}/close", 0.4, **{side: (point, _DOWN, closing, 1.0)})
    script.dwell(f"{name}/dwell_close")


def _circle(k: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Centre (3,), unit axis (3,) (the held long end, from the left jaws towards its exit)
    and radius of throw ``k``'s wind circle, in the first throw's stitch frame (m)."""
    hold = _LONG_HOLD if k == 0 else _LONG_HOLD_AGAIN
    axis = _unit(_LONG_EXIT - hold)
    return _LONG_EXIT - axis * _WRAP_AT[min(k, 1)], axis, float(_WRAP_RADIUS[min(k, 1)])


def _wrap_circle(k: int, wind: int, wraps: int) -> tuple[np.ndarray, np.ndarray]:
    """The right tip's path about the long end for throw ``k`` (first-throw frame).

    Returns:
        (n, 3) points of the path and the unit direction (3,) of the held long end, from the
        left jaws towards the exit (the jaws of both hands point along it, so that neither
        shaft crosses the long end while the right hand circles it).
    """
    centre, axis, radius = _circle(k)
    e1 = _unit(np.cross(axis, [0.0, 0.0, 1.0]))
    e2 = np.cross(axis, e1)
    n = 16 * wraps + 1
    # Start on the side that makes the first pass go over the long end, and advance towards
    # the left jaws: only that wrap, drawn across to the far side, closes to a trefoil
    # (checked on ideal curves with score_knot; the other variants read as the unknot).
    phi = np.linspace(0.0, wind * 2.0 * np.pi * wraps, n) + (np.pi if wind > 0 else 0.0)
    advance = np.linspace(_WRAP_ADVANCE, -_WRAP_ADVANCE * (2 * wraps - 1), n)
    path = (
        centre
        + radius * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)
        + axis * advance[:, None]
    )
    return path, axis


def wrap_circle(params: KnotParams, k: int) -> tuple[np.ndarray, np.ndarray, float]:
    """The planned wind circle of throw ``k`` in the world (before any ``wrap_shift``).

    Returns:
        centre (3,) m, unit axis (3,) (the held long end's direction, from the left jaws towards
        its exit) and radius (m) of the right tip's circle; tremor and the advance along the
        axis are left out.
    """
    if not 0 <= k < len(params.throws):
        raise SurgsimError(f"wrap_circle: throw {k} outside 0..{len(params.throws) - 1}")
    mirror = np.diag([1.0 if k % 2 == 0 else -1.0, 1.0, 1.0])
    centre, axis, radius = _circle(k)
    rot = _quat2mat(np.asarray(params.stitch_quat, dtype=float)) @ mirror
    return np.asarray(params.stitch_pos, dtype=float) + rot @ centre, rot @ axis, radius


def _throw(
    script: _Script,
    k: int,
    wind: int,
    wraps: int,
    shift: np.ndarray | None = None,
    swing: float = 0.0,
) -> None:
    """One throw (stitch frame), the right hand holding the tail's end throughout.

    The left hand holds the long end taut and low across the bite, over the tail's exit; the
    right hand winds the tail ``wraps`` times about it (``wind`` +1 / -1 sets the handedness),
    advancing towards the left jaws, then draws the tail out to the far side while the left
    hand lays the long end to the near side, at a limited speed. Throw ``k`` >= 1 is the mirror
    image of the first in x (the tail lies on the -x side after the first), so it winds the
    other way in the world: two half throws make a square knot.

    ``shift`` (3,) moves the circle (stitch frame, m) during the wind, eased in over its first
    quarter turn, where the long end was seen to lie off the planned circle's centre; the moves
    before the wind are unchanged, so a plan re-made with the shift after seeing the thread at
    the wind's start continues the one being executed. ``swing`` (m) bows the right hand's lift
    to the first throw's +y (:attr:`KnotParams.lift_swing`).
    """
    mirror = np.diag([1.0 if k % 2 == 0 else -1.0, 1.0, 1.0])
    path, axis = _wrap_circle(k, wind, wraps)
    path, axis = path @ mirror.T, mirror @ axis
    lift = path[0] + 0.006 * axis
    if shift is not None:
        # Eased in over the first quarter turn, so the wind starts where it was presented.
        ramp = min_jerk(np.clip(np.linspace(0.0, 4.0 * wraps, len(path)), 0.0, 1.0))
        path = path + ramp[:, None] * np.asarray(shift, dtype=float)
    hold = mirror @ (_LONG_HOLD if k == 0 else _LONG_HOLD_AGAIN)
    if k > 0:
        # Lay the tail back on the tissue beyond the knot, its shaft leaning outwards, then
        # carry the long end over to that side above it.
        lean = mirror @ _unit(np.array([-0.5, 0.0, -0.866]))
        script.move(f"throw{k}/lay", 3.0, right=(mirror @ _TAIL_LAY, lean, _Y, 1.0))
        above = hold + np.array([0.0, 0.0, 0.015])
        script.move(f"throw{k}/carry", 3.0, left=(above, axis, _Y, 1.0))
    script.move(
        f"throw{k}/lift",
        3.0,
        bow={"right": (swing * _Y, _LIFT_SWING_SPAN)} if swing else None,
        left=(hold, axis, _Y, 1.0),
        right=(lift, axis, _Y, 1.0),
    )
    script.move(f"throw{k}/present", 1.0, right=(path[0], axis, _Y, 1.0))
    script.dwell(f"throw{k}/dwell_present")
    script.move(
        f"throw{k}/wind", 3.0 * wraps, via={"right": path[1:-1]}, right=(path[-1], None, None, 1.0)
    )
    script.dwell(f"throw{k}/dwell_wound")
    script.move(f"throw{k}/pull", 4.0, right=(mirror @ _TAIL_OUT, None, None, 1.0))
    script.move(
        f"throw{k}/tighten",
        4.0,
        left=(mirror @ _LONG_OUT, _DOWN, _Y, 1.0),
        right=(mirror @ _TAIL_OUT, _DOWN, _Y, 1.0),
    )
    script.dwell(f"throw{k}/dwell_tight")


def scripted_knot(
    params: KnotParams,
    *,
    left_start: tuple[np.ndarray, np.ndarray],
    right_start: tuple[np.ndarray, np.ndarray],
    strand_point: tuple[np.ndarray, np.ndarray],
    tail_point: tuple[np.ndarray, np.ndarray],
    wrap_shift: dict[int, np.ndarray] | None = None,
) -> ScriptedKnot:
    """The scripted instrument tie as a plan.

    Args:
        params: throws, speed, variation, stitch pose and seed.
        left_start: (pos (3,), quat (4,)) of the left tool tip at the start, world frame: it
            holds the needle.
        right_start: the same for the right gripper (jaws open).
        strand_point: (position (3,), direction (3,)) in the world of the point of the long end
            the left hand takes after putting the needle down (about 5 cm from the tissue), as
            it lies in the start state.
        tail_point: the same for the tail, near its end.
        wrap_shift: per throw index, a (3,) shift (stitch frame, m) of its wind circle from
            the presentation on (see :func:`wrap_circle`); a closed-loop expert passes where it
            saw the long end. The plan before each shifted presentation is unchanged.

    Returns:
        The plan and its phases.
    """
    rng = np.random.default_rng(params.seed)
    origin = np.asarray(params.stitch_pos, dtype=float)
    rot = _quat2mat(np.asarray(params.stitch_quat, dtype=float))

    def local(p: np.ndarray) -> np.ndarray:
        return rot.T @ (np.asarray(p, dtype=float) - origin)

    start = {}
    for side, (pos, quat), closure in (("left", left_start, 1.0), ("right", right_start, 0.0)):
        local_quat = _mat2quat(rot.T @ _quat2mat(np.asarray(quat, dtype=float)))
        start[side] = _Pose(local(pos), local_quat, closure)
    script = _Script(dict(start), rng, params)
    script.dwell("start")
    # Put the needle down and take the long end about 4 cm from the tissue.
    if params.needle_lay is None:
        lift = start["left"].pos + np.array([0.0, 0.0, 0.006])
        script.move("needle/release", 0.6, left=(lift, None, None, 0.0))
    else:
        low = np.array([*start["left"].pos[:2], params.needle_lay])
        script.move("needle/lower", 1.0, left=(low, None, None, 1.0))
        script.move("needle/release", 0.6, left=(low, None, None, 0.0))
    strand = local(strand_point[0])
    _grasp_from_above(script, "left", "strand", strand, rot.T @ np.asarray(strand_point[1]))
    # The right hand takes the tail's end and keeps it to the end.
    tail = local(tail_point[0]) + np.array([0.0, 0.0, 0.001])
    _grasp_from_above(script, "right", "tail", tail, rot.T @ np.asarray(tail_point[1]))
    for k, kind in enumerate(params.throws):
        shift = None if wrap_shift is None else wrap_shift.get(k)
        swing = params.lift_swing[k] if k < len(params.lift_swing) else 0.0
        _throw(script, k, params.first_wind, THROWS[kind], shift, swing)
    tracks, phases = _sample(script, start, rot, origin)
    return ScriptedKnot(Demonstration(tracks, params.rate_hz), phases, params)
