"""A plan run in the light scene with its winds aimed at the strand seen (closed loop).

:func:`execute_aimed` runs a plan (a learned skill's, or any other) up to the start of each
wind it makes (:func:`surgsim.policy.winds.find_winds`), looks where the strand the other
gripper holds crosses the wind circle's plane (:func:`surgsim.tasks.mocap.strand_crossing`),
and, when that is at most ``max_shift`` off the circle's centre, moves the wind there
(:func:`surgsim.policy.winds.aimed`) before running on: the closed loop of the scripted
expert (:func:`surgsim.tasks.mocap.tie_scripted`), for plans that know nothing of the thread.
As the expert does, the circle is never moved lower, towards the tissue, than planned.

With ``retries``, it also looks whether each throw caught: :data:`CHECK_INTO_PULL` seconds
into the pull after a wind (once its tip has left the circle) it reads the knot the thread
between the jaws makes (:func:`surgsim.tasks.mocap.knot_between_jaws`). Where that is not the knot
wanted by then (:func:`expected_reads`: a half knot after a square or granny knot's first
throw, the target after the last), it runs the commands since the throw began backwards, the
grippers carrying the strands back the way they came (:func:`rewind_start`), and makes the
throw again from there, aimed anew, up to ``retries`` times a throw. Nothing is restored
from a saved state: the thread is where running backwards left it, so each try is another
draw of the throw's chaotic outcome, as a surgeon takes a throw back and lays it again.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from surgsim.control.so3 import quat_to_mat
from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError
from surgsim.policy.winds import Wind, aimed, find_winds
from surgsim.sim.light import SIDES, LightScene
from surgsim.tasks.mocap import (
    CHECK_INTO_PULL,
    ExecutionResult,
    execute_plan,
    joined_results,
    knot_between_jaws,
    strand_crossing,
)

__all__ = [
    "RETRY_BACK",
    "Aim",
    "AimedRun",
    "Check",
    "execute_aimed",
    "expected_reads",
    "rewind_start",
]

#: How far before a wind's start a throw made again is run back to (s): the scripted throw's
#: lay, carry, lift and presentation (3 + 3 + 3 + 1 s), so the strands are laid again too.
#: Running back only to the wind's start (the re-winding expert of
#: :func:`surgsim.tasks.mocap.tie_scripted`) leaves them where they failed.
RETRY_BACK = 10.0


class Aim(NamedTuple):
    """One wind looked at: the ``arm`` winding, plan time ``t`` (s) of the wind's start,
    ``seen`` (3,) the strand's crossing from the circle's centre in the stitch frame (m; NaN
    where the strand did not cross the plane), and whether the wind was moved there."""

    arm: str
    t: float
    seen: np.ndarray
    moved: bool


class Check(NamedTuple):
    """One throw looked at once drawn: run time ``t`` (s), the knot ``wanted`` and the one
    ``read`` between the jaws ('' where no projection read it), and whether it was made again."""

    t: float
    wanted: str
    read: str
    retried: bool


class AimedRun(NamedTuple):
    """The commands as run (``plan``: the aimed winds, and any throw run back and made again,
    in time order), what happened (``result``), each wind's :class:`Aim` (one per try) and
    each throw's :class:`Check` (with ``retries``)."""

    plan: Demonstration
    result: ExecutionResult
    aims: tuple[Aim, ...]
    checks: tuple[Check, ...] = ()


def expected_reads(target: str | None, winds: int) -> list[str | None]:
    """The knot the thread between the jaws should read after each of ``winds`` throws of a
    plan tying ``target`` (a :func:`surgsim.scoring.score_knot` name), ``None`` where it is
    not checked: the last throw reads the target; a square or granny knot's first of two, a
    half knot. ``target`` None checks nothing."""
    if target is None or winds == 0:
        return [None] * winds
    reads: list[str | None] = [None] * (winds - 1) + [target]
    if target in ("square", "granny") and winds == 2:
        reads[0] = "half knot"
    return reads


def rewind_start(tracks: dict[str, ArmTrack], wind: Wind, since: int, back: float) -> int:
    """The sample a throw made again is run back to: ``back`` seconds before ``wind``'s start,
    but not before ``since`` (where the run's last throw was drawn) nor before the last
    change of either gripper's closure (a grasp is not undone by running backwards)."""
    t = tracks["left"].t
    b = max(int(np.searchsorted(t, t[wind.start] - back)), since)
    for side in SIDES:
        grip = np.asarray(tracks[side].gripper[: wind.start + 1], dtype=float)
        changed = np.nonzero(np.abs(np.diff(grip)) > 1e-9)[0]
        if len(changed):
            b = max(b, int(changed[-1]) + 1)
    return min(b, wind.start)


def _joined(
    run: Demonstration, keep: np.ndarray, base: dict[str, ArmTrack], start: int
) -> Demonstration:
    """``run``'s samples ``keep`` (in that order), then ``base``'s from ``start`` on. Where
    ``keep`` is ``run``'s first samples and ``start`` follows them, every sample keeps the
    plan's own time (a plan's clock is not exactly k / rate, and the run must command what the
    plan does to the bit); after a stretch run backwards, the clock goes on at the rate."""
    rate = run.rate_hz
    n = len(keep)
    turn = np.nonzero(np.diff(keep) != 1)[0]  # where ``keep`` stops running forward
    spliced = len(turn) > 0 or (n > 0 and keep[0] != 0) or start != n
    cut = n if len(turn) == 0 else int(turn[0]) + 1
    out = {}
    for side in SIDES:
        a, b = run.arms[side], base[side]
        if spliced:
            t = np.empty(n + len(b.t) - start)
            t[:cut] = a.t[keep[:cut]]
            t[cut:] = t[cut - 1] + np.arange(1, len(t) - cut + 1) / rate
        else:
            t = np.asarray(b.t, dtype=float).copy()
        out[side] = ArmTrack(
            t,
            np.concatenate([a.position[keep], b.position[start:]]),
            np.concatenate([a.orientation[keep], b.orientation[start:]]),
            np.concatenate([a.gripper[keep], b.gripper[start:]]),
        )
    return Demonstration(out, rate)


def execute_aimed(
    scene: LightScene,
    plan: Demonstration,
    stitch_quat: np.ndarray,
    max_shift: float,
    *,
    retries: int = 0,
    target: str | None = None,
    back: float = RETRY_BACK,
    time_limit: float | None = None,
    on_step: Callable[[int], None] | None = None,
    progress: bool | None = False,
) -> AimedRun:
    """Run ``plan`` (arms ``left`` and ``right``) in ``scene`` from its start, aiming winds.

    Args:
        scene: the light scene in the plan's start state.
        plan: the targets; not changed (the commands run are returned).
        stitch_quat: (4,) the scene's stitch frame (w, x, y, z): its z is "up from the tissue".
        max_shift: the largest move of a wind (m); a strand seen farther off is taken as a
            misreading and the wind run as planned. 0 aims nothing.
        retries: most times each checked throw is run back and made again (0: none).
        target: the knot the plan ties (:func:`expected_reads`); needed with ``retries``.
        back: how far before a wind's start a throw made again is run back to (s; see
            :func:`rewind_start`).
        time_limit: run time (s) at which the run stops, throws made again included (None:
            the plan's end, however long the tries make it).
        on_step, progress: as :func:`surgsim.tasks.mocap.execute_plan`.

    Raises:
        SurgsimError: for ``max_shift`` < 0 or not finite, ``retries`` < 0, ``retries``
            without ``target``, ``back`` or ``time_limit`` <= 0, or a plan without both arms.
    """
    if not (np.isfinite(max_shift) and max_shift >= 0):
        raise SurgsimError(f"execute_aimed: max_shift {max_shift!r}, expected >= 0 m")
    if retries < 0:
        raise SurgsimError(f"execute_aimed: retries {retries!r}, expected >= 0")
    if retries and target is None:
        raise SurgsimError("execute_aimed: retries need the target knot (target=...)")
    if not (np.isfinite(back) and back > 0):
        raise SurgsimError(f"execute_aimed: back {back!r}, expected > 0 s")
    if time_limit is not None and not (np.isfinite(time_limit) and time_limit > 0):
        raise SurgsimError(f"execute_aimed: time_limit {time_limit!r}, expected None or > 0 s")
    missing = [s for s in SIDES if s not in plan.arms]
    if missing:
        raise SurgsimError(f"execute_aimed: plan has no arm(s) {missing}")
    rot = quat_to_mat(np.asarray(stitch_quat, dtype=float))
    rate = plan.rate_hz
    # ``base``: the plan with the winds so far aimed, on the plan's own samples; ``run``: the
    # commands in time order, where ``base``'s sample i is run sample i + ``offset`` from the
    # last stretch run backwards on.
    base = dict(plan.arms)
    winds = sorted(
        ((float(base[arm].t[w.start]), arm, w) for arm in SIDES for w in find_winds(base[arm])),
        key=lambda item: item[0],
    )
    reads = expected_reads(target, len(winds)) if retries else [None] * len(winds)
    run = Demonstration(dict(base), rate)
    offset, since, drawn = 0, 0.0, 0
    parts: list[ExecutionResult] = []
    aims: list[Aim] = []
    checks: list[Check] = []

    def upto(sample: int) -> bool:
        """Run on to the run's ``sample``; False where the run must stop there (unstable, or
        the time limit reached)."""
        nonlocal since
        t = float(run.arms["left"].t[sample])
        cut = time_limit is not None and t > time_limit
        t = min(t, time_limit) if time_limit is not None else t
        parts.append(execute_plan(scene, run, since=since, until=t, on_step=on_step,
                                  progress=progress))  # fmt: skip
        since = t
        return not (parts[-1].unstable or cut)

    def done() -> AimedRun:
        return AimedRun(run, joined_results(parts), tuple(aims), tuple(checks))

    for (_, arm, wind), wanted in zip(winds, reads, strict=True):
        tries = retries if wanted is not None else 0
        for attempt in range(tries + 1):
            start = wind.start + offset
            if not upto(start):
                return done()
            other = next(s for s in SIDES if s != arm)
            crossing = strand_crossing(scene, wind.centre, wind.axis, other)
            t_start = float(run.arms["left"].t[start])
            ahead = dict(base)
            if crossing is None:
                aims.append(Aim(arm, t_start, np.full(3, np.nan), False))
            else:
                seen = rot.T @ (crossing - wind.centre)
                moved = bool(max_shift > 0 and np.linalg.norm(seen) <= max_shift)
                aims.append(Aim(arm, t_start, seen, moved))
                if moved:
                    up = seen.copy()
                    up[2] = max(up[2], 0.0)  # never down towards the tissue
                    ahead[arm] = aimed(base[arm], wind, rot @ up)
            run = _joined(run, np.arange(start), ahead, wind.start)
            if wanted is None:
                break
            check = min(wind.leave + round(CHECK_INTO_PULL * rate), len(base["left"].t) - 1)
            if not upto(check + offset):
                return done()
            read = knot_between_jaws(scene)
            again = read != wanted and attempt < tries
            checks.append(Check(float(run.arms["left"].t[check + offset]), wanted, read, again))
            if not again:
                break
            # Run back from here to where this throw began, then on along the plan (its wind
            # aimed anew when it comes round).
            back_to = rewind_start(base, wind, drawn, back)
            keep = np.concatenate(
                [
                    np.arange(check + offset + 1),
                    np.arange(check + offset - 1, back_to + offset - 1, -1),
                ]
            )
            run = _joined(run, keep, base, back_to + 1)
            offset = len(keep) - (back_to + 1)
        base = ahead
        # A later throw is not run back into this one's pull.
        drawn = min(wind.leave + round(CHECK_INTO_PULL * rate), len(base["left"].t) - 1)
    upto(len(run.arms["left"].t) - 1)
    return done()
