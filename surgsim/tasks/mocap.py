"""Execute a scripted plan in the light scene by driving its mocap grippers.

The plan's samples (see :mod:`surgsim.tasks.scripted`) are interpolated linearly to every physics
step (positions and closures; orientations by normalised linear blend, fine at 150 Hz); each
gripper's mocap body is set to the target tool pose and its jaw actuator to the opening
``1 - gripper``; the grasps engage and release as the jaws close and open.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np
from tqdm import tqdm

from surgsim.control.so3 import quat_to_mat
from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError
from surgsim.sim.light import SIDES, LightConfig, LightScene
from surgsim.tasks.scripted import (
    KnotParams,
    Phase,
    ScriptedKnot,
    add_lift_swing_argument,
    add_needle_lay_argument,
    lift_swing_from_mm,
    min_jerk,
    needle_lay_from_mm,
    scripted_knot,
    target_name,
)

__all__ = [
    "Crossings",
    "ExecutionResult",
    "LightKnotResult",
    "crossings",
    "execute_plan",
    "grasp_vertices",
    "held_thread_vertex",
    "joined_results",
    "knot_between_jaws",
    "light_knot_plan",
    "long_end_offset",
    "open_jaws",
    "rest",
    "settle_and_score",
    "strand_crossing",
    "tie_light_knot",
    "tie_scripted",
    "varied_config",
]


@dataclass(frozen=True, eq=False)
class ExecutionResult:
    """What happened while executing a plan.

    Attributes:
        steps: physics steps taken.
        wall_s: wall-clock seconds spent stepping.
        grasp_log: (plan time s, side, held kind or "" for released) at every change.
        max_grasp_slip: largest grasp anchor error seen (m).
        max_stretch: largest relative edge stretch of the thread seen (1 = 100 %).
        unstable: the physics produced a non-finite state (MuJoCo's bad-QACC warning); the
            run stopped there.
    """

    steps: int
    wall_s: float
    grasp_log: tuple[tuple[float, str, str], ...]
    max_grasp_slip: float
    max_stretch: float
    unstable: bool = False

    @property
    def steps_per_second(self) -> float:
        """Physics steps per wall-clock second."""
        return self.steps / self.wall_s if self.wall_s > 0 else float("nan")


def joined_results(parts: list[ExecutionResult]) -> ExecutionResult:
    """One result for a plan run in consecutive pieces."""
    return ExecutionResult(
        steps=sum(p.steps for p in parts),
        wall_s=sum(p.wall_s for p in parts),
        grasp_log=tuple(e for p in parts for e in p.grasp_log),
        max_grasp_slip=max(p.max_grasp_slip for p in parts),
        max_stretch=max(p.max_stretch for p in parts),
        unstable=any(p.unstable for p in parts),
    )


def _targets(plan: Demonstration, t: float) -> dict[str, tuple[np.ndarray, np.ndarray, float]]:
    out = {}
    for side in SIDES:
        track = plan.arms[side]
        k = int(np.clip(np.searchsorted(track.t, t, side="right") - 1, 0, len(track.t) - 2))
        span = track.t[k + 1] - track.t[k]
        a = float(np.clip((t - track.t[k]) / span, 0.0, 1.0))
        pos = (1 - a) * track.position[k] + a * track.position[k + 1]
        q0, q1 = track.orientation[k], track.orientation[k + 1]
        if np.dot(q0, q1) < 0:
            q1 = -q1
        quat = (1 - a) * q0 + a * q1
        quat /= np.linalg.norm(quat)
        closure = (1 - a) * track.gripper[k] + a * track.gripper[k + 1]
        out[side] = (pos, quat, float(closure))
    return out


def execute_plan(
    scene: LightScene,
    plan: Demonstration,
    *,
    since: float = 0.0,
    until: float | None = None,
    progress: bool | None = None,
    check_every: int = 10,
    on_step: Callable[[int], None] | None = None,
) -> ExecutionResult:
    """Run ``plan`` in ``scene`` from its current state, which is the plan's time ``since``,
    until its time ``until`` (its last sample when ``None``).

    Args:
        scene: the light scene (usually just reset to its start state).
        plan: a plan with arms ``left`` and ``right``.
        since, until: the stretch of the plan to run (s, rounded to physics steps); running
            a plan in pieces, each from where the last stopped, is the same as running it whole.
        progress: show a tqdm bar; ``None`` shows it only on a terminal.
        check_every: steps between slip and stretch measurements.
        on_step: called with the step's index in the plan (from 0 at the plan's start) after
            each physics step (e.g. to render).

    Returns:
        Counts, timing, the grasp log and the worst slip and stretch seen.

    Raises:
        SurgsimError: when the plan lacks an arm.
    """
    import time

    for side in SIDES:
        if side not in plan.arms:
            raise SurgsimError(f"execute_plan: plan has no arm {side!r} (has {plan.arm_names})")
    m, d = scene.model, scene.data
    dt = m.opt.timestep
    plan_end = float(plan.arms["left"].t[-1])
    end = plan_end if until is None else min(float(until), plan_end)
    first, last = round(since / dt), round(end / dt)
    if not 0 <= first <= last:
        raise SurgsimError(f"execute_plan: since {since} s is outside 0..{end} s")
    held = {side: scene.grasps[side].held(m, d) for side in SIDES}
    log: list[tuple[float, str, str]] = []
    slip = 0.0
    stretch = 0.0
    edge = scene.suture.config.edge_length
    clock = time.perf_counter()
    bar = tqdm(
        total=last - first,
        disable=None if progress is None else not progress,
        desc="plan",
        leave=False,
    )
    bad = int(d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)
    unstable = False
    steps = 0
    for k in range(first, last):
        for side, (pos, quat, closure) in _targets(plan, (k + 1) * dt).items():
            scene.set_gripper(side, pos, quat, 1.0 - closure)
        scene.step()
        steps += 1
        if on_step is not None:
            on_step(k)
        if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > bad:
            unstable = True  # MuJoCo reset the state; the rest of the plan would be meaningless
            break
        for side in SIDES:
            now = scene.grasps[side].held(m, d)
            if now != held[side]:
                log.append(((k + 1) * dt, side, now.kind if now else ""))
                held[side] = now
        if (k - first) % check_every == 0:
            slip = max(slip, *(scene.grasps[s].anchor_error(m, d) for s in SIDES))
            pts = scene.thread_points()
            stretch = max(
                stretch, float(np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1))) / edge - 1
            )
        bar.update()
    bar.close()
    wall = time.perf_counter() - clock
    return ExecutionResult(steps, wall, tuple(log), slip, stretch, unstable)


def open_jaws(scene: LightScene) -> None:
    """Open both grippers' jaws fully where they are (releasing what they hold)."""
    m, d = scene.model, scene.data
    for side in SIDES:
        mocap = m.body(f"{side}/target").mocapid[0]
        scene.set_gripper(side, d.mocap_pos[mocap].copy(), d.mocap_quat[mocap].copy(), 1.0)


def rest(scene: LightScene, seconds: float, on_step: Callable[[int], None] | None = None) -> None:
    """Hold both grippers where they are for ``seconds`` of simulated time; ``on_step`` is
    called with the step's index (from 0) after each physics step (e.g. to render)."""
    n = round(seconds / scene.model.opt.timestep)
    if on_step is None:
        scene.step(n)
        return
    for k in range(n):
        scene.step()
        on_step(k)


#: How long the thread settles with the jaws open after the plan, before it is read (s).
SETTLE_S = 1.0

#: Where the left hand takes the long end (thread length from the tissue exit) and the right
#: hand the tail (thread length from its end), m.
STRAND_OFFSET, TAIL_OFFSET = 0.050, 0.0015


def grasp_vertices(scene: LightScene, strand_offset: float, tail_offset: float) -> tuple[int, int]:
    """The thread vertices the scripted hands take: the long end's, ``strand_offset`` (m) of
    thread from the tissue exit, and the tail's, ``tail_offset`` from its end (unchecked)."""
    edge = scene.suture.config.edge_length
    exit_vertex = scene.suture.held_vertices[-1]
    return exit_vertex + round(strand_offset / edge), max(1, round(tail_offset / edge))


def _plan_inputs(
    scene: LightScene, strand_offset: float, tail_offset: float
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The start poses and grasp points :func:`scripted_knot` needs, read from the scene in its
    start state."""
    m, d = scene.model, scene.data
    pts = scene.suture.start_points
    exit_vertex = scene.suture.held_vertices[-1]
    k, j = grasp_vertices(scene, strand_offset, tail_offset)
    if not exit_vertex < k < len(pts) - 1 or not 0 < j < scene.suture.held_vertices[0]:
        raise SurgsimError(
            f"light_knot_plan: strand_offset {strand_offset} m or tail_offset {tail_offset} m "
            "falls outside the long end or the tail"
        )
    pose = {}
    for side in SIDES:
        mocap = m.body(f"{side}/target").mocapid[0]
        pose[side] = (d.mocap_pos[mocap].copy(), d.mocap_quat[mocap].copy())
    return {
        "left_start": pose["left"],
        "right_start": pose["right"],
        "strand_point": (pts[k], pts[k + 1] - pts[k - 1]),
        "tail_point": (pts[j], pts[j + 1] - pts[j - 1]),
    }


def _scene_params(scene: LightScene, params: KnotParams | None) -> KnotParams:
    cfg = scene.config
    base = params or KnotParams()
    return dataclasses.replace(base, stitch_pos=cfg.stitch_pos, stitch_quat=cfg.stitch_quat)


def light_knot_plan(
    scene: LightScene,
    params: KnotParams | None = None,
    *,
    strand_offset: float = STRAND_OFFSET,
    tail_offset: float = TAIL_OFFSET,
    wrap_shift: dict[int, np.ndarray] | None = None,
) -> ScriptedKnot:
    """The scripted knot for ``scene`` from its start state (call right after ``reset``), open
    loop (:func:`tie_scripted` closes the loop).

    Args:
        scene: the light scene in its start state; the plan's stitch pose is the scene's.
        params: knot parameters (their stitch pose is replaced by the scene's).
        strand_offset: where the left hand takes the long end, as thread length from the
            tissue exit (m).
        tail_offset: where the right hand takes the tail, as thread length from its end (m).
        wrap_shift: per throw, a shift of its wind circle (stitch frame, m), see
            :func:`surgsim.tasks.scripted.scripted_knot`.

    Returns:
        The plan, starting from the grippers' current poses.
    """
    inputs = _plan_inputs(scene, strand_offset, tail_offset)
    return scripted_knot(_scene_params(scene, params), **inputs, wrap_shift=wrap_shift)


def held_thread_vertex(scene: LightScene, side: str) -> int | None:
    """Index of the thread vertex the ``side`` gripper's jaws hold, ``None`` when they hold
    no thread (open, or holding the needle)."""
    held = scene.grasps[side].held(scene.model, scene.data)
    return held.vertex if held is not None and held.kind == "thread" else None


#: Largest correction of a wind circle the closed-loop expert makes (m); a long end seen
#: farther off is taken as a misreading, and the circle is left where it was planned.
MAX_WRAP_SHIFT = 0.004


def long_end_offset(scene: LightScene, params: KnotParams, k: int) -> np.ndarray | None:
    """Where the long end crosses the plane of throw ``k``'s planned wind circle, from the
    circle's centre, in the stitch frame (m); ``None`` when it does not cross the plane.

    The long end is the thread from the tissue exit to the vertex the left jaws hold (to the
    needle when they hold none); ``params`` carries the scene's stitch pose.
    """
    from surgsim.tasks.scripted import wrap_circle

    centre, axis, _ = wrap_circle(params, k)
    best = strand_crossing(scene, centre, axis, "left")
    if best is None:
        return None
    rot = quat_to_mat(np.asarray(params.stitch_quat, dtype=float))
    return rot.T @ (best - centre)


def strand_crossing(
    scene: LightScene, centre: np.ndarray, axis: np.ndarray, holder: str
) -> np.ndarray | None:
    """Where the strand ``holder``'s jaws hold crosses the plane through ``centre`` (3,) m
    with normal ``axis`` (3,): the crossing nearest ``centre``, world (3,) m, or ``None`` when
    the strand does not cross it. The strand is the thread from the tissue exit to the vertex
    those jaws hold (to the thread's end where they hold none): the long end, for the left."""
    pts = scene.thread_points()
    held = held_thread_vertex(scene, holder)
    end = len(pts) - 1 if held is None else held
    strand = pts[scene.suture.held_vertices[-1] : end + 1]
    h = (strand - centre) @ axis
    best = None
    for i in np.nonzero(h[:-1] * h[1:] <= 0)[0]:
        if h[i] == h[i + 1]:
            continue
        point = strand[i] + h[i] / (h[i] - h[i + 1]) * (strand[i + 1] - strand[i])
        if best is None or np.linalg.norm(point - centre) < np.linalg.norm(best - centre):
            best = point
    return best


#: Plan time into a throw's pull at which the re-winding expert reads the knot between the
#: jaws (s). On the 20 seeds of ``python -m surgsim.tasks.mocap`` (MuJoCo 4.0.1 and 4.1.0) every
#: second throw that ties reads square between the jaws by then and none that fails does.
CHECK_INTO_PULL = 1.25
#: How far each re-wind moves the wind circle from where the last wind went (m), in a seeded
#: random direction.
REWIND_SHIFT = 0.0005


def between_jaws(scene: LightScene) -> np.ndarray:
    """The thread from the vertex the right jaws hold to the one the left jaws hold (from the
    tail's end, resp. to the long end's, where they hold none): (n, 3) m. Closed far outside,
    it is what the hands' strands have tied, without the free long end beyond the left jaws."""
    pts = scene.thread_points()
    right = held_thread_vertex(scene, "right")
    left = held_thread_vertex(scene, "left")
    return pts[(0 if right is None else right) : (len(pts) if left is None else left + 1)]


def _checked_name(params: KnotParams, k: int) -> str | None:
    """The knot the thread between the jaws reads once throw ``k`` is drawn tight, where that
    reading has been checked against outcomes (a first half throw, a square knot's second);
    ``None`` for the others, which are not re-wound."""
    done = params.throws[: k + 1]
    if done in (("half",), ("half", "half")):
        return target_name(dataclasses.replace(params, throws=done))
    return None


def knot_between_jaws(scene: LightScene) -> str:
    """The knot the thread between the jaws reads (:func:`between_jaws`, a
    :func:`surgsim.scoring.score_knot` name), "" where no projection reads it."""
    from surgsim.scoring import score_knot

    try:
        return score_knot(between_jaws(scene)).name
    except SurgsimError:  # no projection reads it: not any knot wanted
        return ""


def _reads(scene: LightScene, name: str) -> bool:
    """Whether the thread between the jaws reads as the knot ``name``."""
    return knot_between_jaws(scene) == name


def _sample_index(plan: Demonstration, t: float) -> int:
    """Index of the first sample of ``plan`` at or after time ``t``."""
    return int(np.searchsorted(plan.arms["left"].t, t - 1e-9))


#: Time over which a spliced-in plan's tool tips ease from the old plan's onto their own (s).
_BLEND_S = 0.3


def _phase_start(knot: ScriptedKnot, name: str) -> float:
    """Start (s) of the first phase of ``knot`` called ``name``."""
    return next(p.start for p in knot.phases if p.name == name)


def _spliced(
    run: Demonstration,
    phases: list[Phase],
    fresh: ScriptedKnot,
    k: int,
    at: int,
    back_from: int | None = None,
    phase: str = "wind",
) -> tuple[Demonstration, list[Phase], float]:
    """``run`` up to its sample ``at`` (throw ``k``'s wind's start), then ``fresh`` from its
    own wind of throw ``k`` on, on one clock (``fresh``'s samples follow ``run``'s kept ones
    at ``run.rate_hz``); with phases to match. ``phase`` names another phase of throw ``k``
    to splice at instead of its wind.

    With ``back_from``, ``run`` goes on to that sample and then back to ``at`` (the wind and
    pull so far, backwards; a phase ``throw{k}/unwind`` marks that stretch) before ``fresh``
    takes over. Where the tool tips of ``fresh`` and of ``run``'s sample ``at`` differ
    (another seed's tremor), the difference is eased out over :data:`_BLEND_S`, so the splice
    is continuous. Both sample at ``run.rate_hz``. Returns the plan, its phases and the offset
    of ``fresh``'s times in it (s).
    """
    rate = run.rate_hz
    if back_from is None:
        keep = np.arange(at)
    else:
        keep = np.concatenate([np.arange(back_from + 1), np.arange(back_from - 1, at, -1)])
    fresh_wind = _phase_start(fresh, f"throw{k}/{phase}")
    first = _sample_index(fresh.plan, fresh_wind)
    tracks = {}
    for side in SIDES:
        a, b = run.arms[side], fresh.plan.arms[side]
        later = b.position[first:].copy()
        n = min(len(later), round(_BLEND_S * rate))
        ease = 1.0 - min_jerk(np.linspace(0.0, 1.0, n))
        later[:n] += ease[:, None] * (a.position[at] - b.position[first])
        t = np.arange(len(keep) + len(later)) / rate
        if back_from is None:
            # The kept samples keep their own times (a plan's clock is not exactly k / rate),
            # so the spliced plan commands, bit for bit, what ran before the splice.
            t[:at] = a.t[:at]
        tracks[side] = ArmTrack(
            t,
            np.concatenate([a.position[keep], later]),
            np.concatenate([a.orientation[keep], b.orientation[first:]]),
            np.concatenate([a.gripper[keep], b.gripper[first:]]),
        )
    offset = (len(keep) - first) / rate
    if back_from is None:
        # ``run``'s own phase of that name and those after it are replaced, even the sliver
        # of it that may start just before sample ``at``.
        name = f"throw{k}/{phase}"
        mine = [i for i, p in enumerate(phases) if p.name == name]
        phases = phases[: mine[-1]] if mine else phases
    # Where run's phases stop: the turn of an unwind, or the re-made wind's start.
    t_turn = min((at if back_from is None else back_from) / rate, fresh_wind + offset)
    out = [Phase(p.name, p.start, min(p.end, t_turn)) for p in phases if p.start < t_turn - 1e-9]
    if back_from is not None:
        out.append(Phase(f"throw{k}/unwind", t_turn, (len(keep) - 1) / rate))
    out += [Phase(p.name, p.start + offset, p.end + offset) for p in fresh.phases
            if p.start >= fresh_wind - 1e-9]  # fmt: skip
    return Demonstration(tracks, rate), out, offset


def tie_scripted(
    scene: LightScene,
    params: KnotParams | None = None,
    *,
    closed_loop: bool = False,
    rewinds: int = 0,
    reseed: bool = False,
    progress: bool | None = None,
    on_step: Callable[[int], None] | None = None,
    max_wrap_shift: float = MAX_WRAP_SHIFT,
) -> tuple[ScriptedKnot, ExecutionResult]:
    """Run the scripted knot in ``scene`` from its start state (call right after ``reset``).

    Open loop (the default) this is :func:`light_knot_plan` run by :func:`execute_plan`.

    Closed loop, the expert looks at the thread as each throw's wind begins and moves the wind
    circle onto the long end (:func:`long_end_offset`, at most ``max_wrap_shift``, by default
    :data:`MAX_WRAP_SHIFT`; never lower, towards the pad, which the held tail cannot enter), as
    a surgeon aims the wrap at the strand they see. The plan is re-made with the shifts seen so
    far (:func:`surgsim.tasks.scripted.scripted_knot`'s ``wrap_shift``); its moves before the
    shifted wind are the ones already run.

    With ``rewinds`` > 0 the expert also looks at each half throw :data:`CHECK_INTO_PULL`
    into its pull: where the thread between the jaws (:func:`between_jaws`) does not read as
    the knot it should by then (a half knot after the first throw, square after the second),
    it runs the wind and the pull so far backwards to the wind's start and winds again, with
    the circle moved :data:`REWIND_SHIFT` in a direction drawn from the plan's seed and the
    attempt (never down into the pad), up to ``rewinds`` times per throw, as a surgeon
    unwinds a throw that did not catch. Surgeon's throws are not checked.

    Neither ties more knots (20 seeds of ``python -m surgsim.tasks.mocap``). Closed loop, 9
    square, 10 without (MuJoCo 4.0.1): the long end lies 1-3 mm off the planned circle's
    centre, well inside the circle, and the second throw's fate is decided by small
    differences elsewhere. Re-winding up to 3 times, 11, as without (MuJoCo 4.1.0): none of
    the 9 failing seeds was rescued (README, "Suture, grasping and the scripted knot").

    Args:
        scene: the light scene in its start state.
        params: knot parameters (their stitch pose is replaced by the scene's).
        closed_loop: aim each wind at the long end seen as it begins.
        rewinds: most re-winds per throw (0: none).
        reseed: each re-wind also draws the plan's tremor and timing anew from the wind on
            (a seed derived from the plan's, the throw and the attempt).
        progress: show a tqdm bar per piece of the plan run.
        on_step: called with the plan's step index after each physics step.
        max_wrap_shift: with ``closed_loop``, the largest shift of a wind circle (m); a long
            end seen farther off is taken as a misreading and the circle left as planned.

    Returns:
        The plan the grippers were commanded from start to end (with any unwinds and re-winds
        in it, in time order: a demonstration) and what happened running it.

    Raises:
        SurgsimError: for ``rewinds`` < 0 or ``max_wrap_shift`` <= 0.
    """
    if rewinds < 0:
        raise SurgsimError(f"tie_scripted: rewinds {rewinds}, expected >= 0")
    if not (np.isfinite(max_wrap_shift) and max_wrap_shift > 0):
        raise SurgsimError(f"tie_scripted: max_wrap_shift {max_wrap_shift!r}, expected > 0 m")
    base = params = _scene_params(scene, params)  # ``params`` changes its seed to reseed
    inputs = _plan_inputs(scene, STRAND_OFFSET, TAIL_OFFSET)
    knot = scripted_knot(params, **inputs)
    # What has been and will be commanded, in time order; ``offset`` maps the current knot
    # plan's times to it (they differ by the unwinds and re-winds spliced in).
    run, phases, offset = knot.plan, list(knot.phases), 0.0
    shifts: dict[int, np.ndarray] = {}
    parts: list[ExecutionResult] = []
    since = 0.0

    def upto(t: float) -> bool:
        nonlocal since
        parts.append(
            execute_plan(scene, run, since=since, until=t, progress=progress, on_step=on_step)
        )
        since = t
        return not parts[-1].unstable

    for k in range(len(params.throws)):
        wind_t = _phase_start(knot, f"throw{k}/wind")
        if closed_loop:
            if not upto(wind_t + offset):
                return ScriptedKnot(run, tuple(phases), base), joined_results(parts)
            seen = long_end_offset(scene, params, k)
            if seen is not None and np.linalg.norm(seen) <= max_wrap_shift:
                seen[2] = max(seen[2], 0.0)
                shifts[k] = seen
                knot = scripted_knot(params, **inputs, wrap_shift=dict(shifts))
                at = _sample_index(run, wind_t + offset)
                run, phases, offset = _spliced(run, phases, knot, k, at)
        name = _checked_name(params, k) if rewinds else None
        if name is None:
            continue
        rng = np.random.default_rng([params.seed, k])
        for attempt in range(rewinds + 1):
            pull = _phase_start(knot, f"throw{k}/pull") + offset
            check = _sample_index(run, pull + CHECK_INTO_PULL)
            if not upto(check / run.rate_hz):
                return ScriptedKnot(run, tuple(phases), base), joined_results(parts)
            if attempt == rewinds or _reads(scene, name):
                break
            step = rng.normal(size=3)
            step[2] = abs(step[2])  # not into the pad
            shifts[k] = shifts.get(k, np.zeros(3)) + REWIND_SHIFT * step / np.linalg.norm(step)
            if reseed:
                # Another draw of the tremor and timing from the wind on.
                seed = int(np.random.SeedSequence([params.seed, k, attempt]).generate_state(1)[0])
                params = dataclasses.replace(params, seed=seed)
            knot = scripted_knot(params, **inputs, wrap_shift=dict(shifts))
            wind = _sample_index(run, wind_t + offset)
            run, phases, offset = _spliced(run, phases, knot, k, wind, back_from=check)
            wind_t = _phase_start(knot, f"throw{k}/wind")
    upto(float(run.arms["left"].t[-1]))
    return ScriptedKnot(run, tuple(phases), base), joined_results(parts)


class Crossings(NamedTuple):
    """Crossings of two strands in a projection: ``count`` and ``signed`` sum (+1 right-handed)."""

    count: int
    signed: int


def crossings(a: np.ndarray, b: np.ndarray, normal: np.ndarray) -> Crossings:
    """Crossings between polylines ``a`` (n, 3) and ``b`` (m, 3) seen along ``normal`` (3,).

    Each crossing's sign is the right-hand rule on (over strand direction, under strand
    direction) about ``normal``. Two strands twisted once about each other (a throw) cross twice
    with the same sign in a generic projection; strands lying apart do not cross.
    """
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a2, b2 = np.stack([pa @ e1, pa @ e2], 1), np.stack([pb @ e1, pb @ e2], 1)
    ha, hb = pa @ n, pb @ n
    r = np.diff(a2, axis=0)[:, None, :]  # (n-1, 1, 2)
    s = np.diff(b2, axis=0)[None, :, :]  # (1, m-1, 2)
    q = b2[None, :-1, :] - a2[:-1, None, :]  # (n-1, m-1, 2)
    den = r[..., 0] * s[..., 1] - r[..., 1] * s[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (q[..., 0] * s[..., 1] - q[..., 1] * s[..., 0]) / den
        u = (q[..., 0] * r[..., 1] - q[..., 1] * r[..., 0]) / den
    hit = (np.abs(den) > 1e-18) & (t >= 0) & (t < 1) & (u >= 0) & (u < 1)
    i, j = np.nonzero(hit)
    if len(i) == 0:
        return Crossings(0, 0)
    za = ha[i] + t[i, j] * (ha[i + 1] - ha[i])
    zb = hb[j] + u[i, j] * (hb[j + 1] - hb[j])
    sign = np.sign(den[i, j]) * np.where(za > zb, 1, -1)
    return Crossings(len(i), int(np.sum(sign)))


def varied_config(seed: int, vary: bool = True) -> LightConfig:
    """Light scene whose stitch pose is varied by ``seed``: yaw +-25 deg, position +-5 mm."""
    if not vary:
        return LightConfig()
    rng = np.random.default_rng(seed)
    yaw = np.radians(rng.uniform(-25.0, 25.0))
    shift = rng.uniform(-0.005, 0.005, size=2)
    return LightConfig(
        stitch_pos=(float(shift[0]), float(shift[1]), 1.0),
        stitch_quat=(float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2))),
    )


@dataclass(frozen=True, eq=False)
class LightKnotResult:
    """One scripted tie in the light scene, scored.

    Attributes:
        demonstration: the plan the grippers followed (commanded tool-tip targets at 150 Hz;
            the mocap-driven grippers follow them within a few millimetres).
        execution: counts, timing, grasp log and the worst slip and stretch.
        knot_type, knot_name: the knot read after the jaws opened and the thread settled.
        target: the name of the knot the throws make.
        held: the pull test's verdict (``None`` when it was not run).
        slip_mm: the knot's slip in the pull test (mm), ``None`` when not run or no knot.
        stitch_pos, stitch_quat: the episode's tissue pose.
        rewinds: per throw, how often the expert unwound and wound it again
            (:func:`tie_scripted`'s ``rewinds``).
        tries: per throw, the tries the looking-ahead expert made
            (:func:`surgsim.tasks.lookahead.tie_with_lookahead`); empty for the others.
    """

    demonstration: Demonstration
    execution: ExecutionResult
    knot_type: str
    knot_name: str
    target: str
    held: bool | None
    slip_mm: float | None
    stitch_pos: tuple[float, float, float]
    stitch_quat: tuple[float, float, float, float]
    rewinds: tuple[int, ...] = ()
    tries: tuple[int, ...] = ()

    @property
    def success(self) -> bool:
        """The knot is the target and held the pull."""
        return self.knot_name == self.target and bool(self.held)

    def summary(self) -> dict[str, object]:
        """JSON-serialisable figures of the run."""
        ex = self.execution
        return {
            "knot_type": self.knot_type,
            "knot_name": self.knot_name,
            "target": self.target,
            "held": self.held,
            "success": self.success,
            "slip_mm": self.slip_mm,
            "rewinds": list(self.rewinds),
            "tries": list(self.tries),
            "unstable": ex.unstable,
            "max_stretch": ex.max_stretch,
            "sim_seconds": float(self.demonstration.arms["left"].t[-1]),
            "wall_seconds": ex.wall_s,
            "steps_per_second": ex.steps_per_second,
        }


def settle_and_score(
    scene: LightScene, pull_test: bool
) -> tuple[str, str, bool | None, float | None]:
    """Open the jaws where they are (no grasp takes the pull), let the thread settle for
    :data:`SETTLE_S` and score the knot: its Rolfsen type and name (both ``"unstable"`` when
    the thread's positions are not finite), whether it held the 1 N pull test (``None``
    without ``pull_test``) and its slip there (mm; ``None`` when not run or no knot)."""
    from surgsim.scoring import SecurityConfig, score_suture

    open_jaws(scene)
    rest(scene, SETTLE_S)
    if not np.all(np.isfinite(scene.thread_points())):
        return "unstable", "unstable", False if pull_test else None, None
    m, d = scene.model, scene.data
    score = score_suture(m, d, scene.suture, security=SecurityConfig() if pull_test else None)
    sec = score.security
    held = None if sec is None else bool(sec.held)
    slip = None if sec is None or not np.isfinite(sec.slip) else 1e3 * float(sec.slip)
    return score.knot.knot_type, score.knot.name, held, slip


def tie_light_knot(
    seed: int,
    params: KnotParams | None = None,
    *,
    vary: bool = True,
    pull_test: bool = True,
    closed_loop: bool = False,
    rewinds: int = 0,
    reseed: bool = False,
    tries: int = 1,
    progress: bool | None = None,
    config: LightConfig | None = None,
    scene: LightScene | None = None,
    max_wrap_shift: float = MAX_WRAP_SHIFT,
) -> LightKnotResult:
    """Tie the scripted knot in the light scene of episode ``seed`` and score it.

    The tissue pose is drawn from ``seed`` (yaw +-25 deg, position +-5 mm) unless ``vary`` is
    false, and so is the plan's variation. After the plan the jaws open, the thread settles
    for :data:`SETTLE_S` (1 s), the knot is read (:func:`surgsim.scoring.score_knot`) and,
    with ``pull_test``, its ends are pulled apart at 1 N
    (:func:`surgsim.scoring.score_suture`). ``closed_loop`` aims each wind at the long end
    seen as it begins (moving it at most ``max_wrap_shift``, m), and ``rewinds`` > 0 lets the
    expert unwind and wind again a throw that has not caught (:func:`tie_scripted`).
    ``tries`` > 1 lets the expert look ahead in the simulator and try each throw again until
    it reads as it should (:func:`surgsim.tasks.lookahead.tie_with_lookahead`). ``config``
    gives the scene instead (e.g. an eval episode's,
    :func:`surgsim.evaluation.backends.light_config`); ``seed`` still seeds the plan.
    ``scene``: tie in this scene, in its start state, instead of building one (e.g. with forces
    applied to its bodies); not with ``config``.
    """
    if not isinstance(tries, int) or tries < 1:
        raise SurgsimError(f"tie_light_knot: tries {tries!r}, expected an integer >= 1")
    if tries != 1 and (closed_loop or rewinds or reseed):
        raise SurgsimError(
            f"tie_light_knot: tries {tries} looks ahead; it does not combine with closed_loop, "
            "rewinds or reseed"
        )
    if scene is not None and config is not None:
        raise SurgsimError("tie_light_knot: give the scene or its config, not both")
    base = dataclasses.replace(params or KnotParams(), seed=seed)
    if scene is None:
        scene = LightScene(varied_config(seed, vary) if config is None else config)
    used: tuple[int, ...] = ()
    reading = None  # the looking-ahead expert's own score of its last try, where it made one
    if tries != 1:
        from surgsim.tasks.lookahead import tie_with_lookahead

        knot, result, used, reading = tie_with_lookahead(
            scene, base, tries=tries, pull_test=pull_test, progress=progress
        )
    else:
        knot, result = tie_scripted(
            scene,
            base,
            closed_loop=closed_loop,
            rewinds=rewinds,
            reseed=reseed,
            progress=progress,
            max_wrap_shift=max_wrap_shift,
        )
    if result.unstable:
        knot_type, name, held, slip = "unstable", "unstable", False if pull_test else None, None
    elif reading is not None:
        # Scored from this very state already (the scene was returned to it): the same again.
        knot_type, name, held, slip = reading
    else:
        knot_type, name, held, slip = settle_and_score(scene, pull_test)
    cfg = scene.config
    return LightKnotResult(
        demonstration=knot.plan,
        execution=result,
        knot_type=knot_type,
        knot_name=name,
        target=target_name(base),
        held=held,
        slip_mm=slip,
        stitch_pos=tuple(float(v) for v in cfg.stitch_pos),
        stitch_quat=tuple(float(v) for v in cfg.stitch_quat),
        rewinds=tuple(
            sum(p.name == f"throw{k}/unwind" for p in knot.phases) for k in range(len(base.throws))
        ),
        tries=used,
    )


def main(argv: list[str] | None = None) -> int:
    """``python -m surgsim.tasks.mocap --throws half,half --seeds 20``: tie the scripted knot
    in the light scene of each seed, print one JSON line per episode and the totals."""
    import argparse
    import functools
    import json
    from concurrent.futures import ProcessPoolExecutor
    from contextlib import nullcontext

    from surgsim.provenance import software_versions

    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("--throws", default="half,half", help="comma-separated throw kinds")
    parser.add_argument("--seeds", type=int, default=5, help="how many episodes")
    parser.add_argument("--first", type=int, default=0, help="first seed")
    parser.add_argument("--fixed", action="store_true", help="do not vary the stitch pose")
    parser.add_argument("--no-pull-test", action="store_true", help="skip the 1 N pull test")
    parser.add_argument(
        "--closed-loop", action="store_true", help="aim each wind at the long end seen"
    )
    parser.add_argument(
        "--rewinds",
        type=int,
        default=0,
        help="most times the expert unwinds and winds again a throw that has not caught",
    )
    parser.add_argument(
        "--reseed", action="store_true", help="each re-wind draws new tremor and timing"
    )
    parser.add_argument(
        "--tries",
        type=int,
        default=1,
        help="look ahead: most tries per throw, each from the moment before it (1: open loop)",
    )
    add_lift_swing_argument(parser)
    add_needle_lay_argument(parser)
    parser.add_argument("--workers", type=int, default=1, help="episodes run in parallel")
    args = parser.parse_args(argv)
    if args.tries > 1 and (args.closed_loop or args.rewinds or args.reseed):
        parser.error("--tries: does not combine with --closed-loop, --rewinds or --reseed")
    for name, least in (("rewinds", 0), ("workers", 1), ("tries", 1)):
        if getattr(args, name) < least:
            parser.error(f"--{name}: expected >= {least}, got {getattr(args, name)}")
    throws = tuple(t for t in args.throws.split(",") if t)
    try:
        lift_swing = lift_swing_from_mm(args.lift_swing, len(throws))
        needle_lay = needle_lay_from_mm(args.needle_lay)
    except SurgsimError as exc:
        parser.error(str(exc))
    try:
        params = KnotParams(throws=throws, lift_swing=lift_swing, needle_lay=needle_lay)
    except SurgsimError as exc:
        parser.error(f"--throws: {exc}")
    tie = functools.partial(
        tie_light_knot,
        params=params,
        vary=not args.fixed,
        pull_test=not args.no_pull_test,
        closed_loop=args.closed_loop,
        rewinds=args.rewinds,
        reseed=args.reseed,
        tries=args.tries,
        progress=False,
    )
    seeds = range(args.first, args.first + args.seeds)
    results = []
    # Each episode is its own scene and seed: the same lines in the same order for any workers.
    with ProcessPoolExecutor(args.workers) if args.workers > 1 else nullcontext() as pool:
        runs = map(tie, seeds) if pool is None else pool.map(tie, seeds)
        for seed, r in zip(seeds, runs, strict=True):
            results.append(r)
            print(json.dumps({"seed": seed, **r.summary()}), flush=True)
    names: dict[str, int] = {}
    for r in results:
        names[r.knot_type] = names.get(r.knot_type, 0) + 1
    total = {
        "episodes": len(results),
        "target": results[0].target,
        "target_tied": sum(r.knot_name == r.target for r in results),
        "tied_and_held": sum(r.success for r in results),
        "knot_types": names,
        "versions": software_versions(),
    }
    print(json.dumps(total))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
