"""Knot security: pull the thread's ends apart and measure how far the knot slips.

The two end vertices are pulled apart along a fixed axis by equal and opposite forces
that ramp smoothly (half-cosine) from 0 to ``force`` over ``ramp_time`` and then hold
for ``hold_time``. A force applied as a step whips the thread straight within about
0.15 s so that it passes through itself and the knot is lost (design.md), so the ramp
is never skipped. The ramp cinches a loose knot down (the loop shrinks: ``cinch`` < 0);
the slip is the change of the loop length (:mod:`.loop`) while the full force holds:
positive when thread runs through the knot and the loop opens. The knot held when it is
still there at the end, slipped at most ``slip_tolerance``, and (when topology is
checked) is still tied: the type read at the end is the one read before (not the unknot),
or has every prime summand of it (:func:`still_tied`). A knot the pull adds elsewhere on the
thread does not undo the one tied: pulling the needle's end of a square knot's free long end
sometimes draws it through a fold of that free part, and the thread then reads
``3_1#3_1*#3_1*`` with the square knot at the bite unmoved (0.02 mm of slip, measured).

The test runs on a copy of ``data`` unless ``in_place`` is set.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np
from tqdm import tqdm

from surgsim.errors import SurgsimError
from surgsim.scoring.knot import KnotScoreConfig, score_knot
from surgsim.scoring.loop import LoopSpec, measure_loop

__all__ = [
    "SecurityConfig",
    "SecurityReport",
    "measure_security",
    "resolve_bodies",
    "still_tied",
]


@dataclass(frozen=True)
class SecurityConfig:
    """The pull test.

    Attributes:
        force: pull on each end at full force (N).
        ramp_time: time to ramp the force up from 0 (s); never 0 (see the module doc).
        hold_time: time at full force (s).
        slip_tolerance: largest slip during the hold for the knot to count as held (m).
        check_topology: also read the knot type before and after (score_knot).
        knot: how the knot type is read when ``check_topology`` is set.
    """

    force: float = 1.0
    ramp_time: float = 2.0
    hold_time: float = 2.0
    slip_tolerance: float = 0.001
    check_topology: bool = True
    knot: KnotScoreConfig = field(
        default_factory=lambda: KnotScoreConfig(closures=15, use_topoly=False)
    )

    def __post_init__(self) -> None:
        for name in ("force", "ramp_time", "slip_tolerance"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise SurgsimError(
                    f"SecurityConfig.{name}: expected a positive number, got {value!r}"
                )
        if not np.isfinite(self.hold_time) or self.hold_time < 0:
            raise SurgsimError(f"SecurityConfig.hold_time: expected >= 0 s, got {self.hold_time!r}")


@dataclass(frozen=True)
class SecurityReport:
    """Outcome of the pull test (lengths in m, times in s).

    Attributes:
        held: the knot is still there, slipped at most the tolerance at full force, and
            (if checked) is still tied (:func:`still_tied`).
        slip: loop length at the end of the hold minus at its start (full force); NaN
            when there is no knot at either time.
        cinch: loop length at full force minus before the pull (NaN when the strands did
            not touch before: a loose knot).
        loop_before: loop length before the pull (NaN: no contact yet).
        loop_loaded: loop length when the force reached full.
        loop_after: loop length at the end (NaN: the knot came undone).
        knot_before: knot type before the pull (``None`` when topology is not checked).
        knot_after: knot type at the end. Where the quick readings (``config.knot`` without
            topoly) differ and the knot otherwise held, both are topoly's readings.
        diverged: the simulation produced non-finite positions.
        duration: simulated time of the test.
    """

    held: bool
    slip: float
    cinch: float
    loop_before: float
    loop_loaded: float
    loop_after: float
    knot_before: str | None
    knot_after: str | None
    diverged: bool
    duration: float

    @property
    def slip_mm(self) -> float:
        """The slip in millimetres."""
        return 1e3 * self.slip


def resolve_bodies(model: mujoco.MjModel, bodies: Sequence[int | str], arg: str) -> np.ndarray:
    """Body ids of names or ids, with a clear error for unknown ones."""
    out = []
    for b in bodies:
        if isinstance(b, str):
            try:
                out.append(model.body(b).id)
            except KeyError as exc:
                raise SurgsimError(f"{arg}: no body named {b!r} in the model") from exc
        elif isinstance(b, int | np.integer) and 0 <= int(b) < model.nbody:
            out.append(int(b))
        else:
            raise SurgsimError(
                f"{arg}: expected body names or ids in [0, {model.nbody}), got {b!r}"
            )
    return np.asarray(out, dtype=np.int64)


def still_tied(before: str | None, after: str | None) -> bool:
    """Whether the knot read ``before`` the pull is still tied in the one read ``after`` it
    (Rolfsen types as :func:`surgsim.scoring.score_knot` writes them, composites joined by
    ``#``): ``after`` is a knot (not the unknot, not ``unknown``) with every prime summand of
    ``before``, mirrors told apart, as often. ``3_1#3_1*`` is still tied in
    ``3_1#3_1*#3_1*``, not in ``3_1`` or ``3_1#3_1``."""
    if before is None or after is None or after in ("0_1", "unknown") or before == "0_1":
        return False
    have = Counter(after.split("#"))
    return all(have[k] >= n for k, n in Counter(before.split("#")).items())


def _ramp(t: float, ramp_time: float) -> float:
    """Half-cosine ramp from 0 at t = 0 to 1 at t = ramp_time, then 1."""
    if t >= ramp_time:
        return 1.0
    return 0.5 * (1.0 - np.cos(np.pi * t / ramp_time))


def measure_security(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    thread_bodies: Sequence[int | str],
    loop: LoopSpec,
    config: SecurityConfig | None = None,
    direction: np.ndarray | None = None,
    in_place: bool = False,
    progress: bool = False,
) -> SecurityReport:
    """Pull the thread's two end vertices apart and report the knot's slip.

    Args:
        model: the compiled model.
        data: the state to test from (a tied knot, the ends released by any gripper).
        thread_bodies: the thread's vertex bodies in order along the thread (ids or
            names), tail end first; the first and last are pulled.
        loop: the bite and the contact distance defining the loop.
        config: force, ramp, hold and tolerance (defaults: 1 N, 2 s ramp, 2 s hold, 1 mm).
        direction: (3,) axis pointing from the first end to the last; default the line
            between the two ends at the start.
        in_place: advance ``data`` itself instead of a copy.
        progress: show a tqdm progress bar.

    Returns:
        The report.

    Raises:
        SurgsimError: for unknown bodies, too few, or a zero pull direction.
    """
    cfg = config if config is not None else SecurityConfig()
    ids = resolve_bodies(model, thread_bodies, "thread_bodies")
    if ids.size < 4:
        raise SurgsimError(f"thread_bodies: expected at least 4 vertex bodies, got {ids.size}")
    if in_place:
        d = data
    else:
        d = mujoco.MjData(model)
        mujoco.mj_copyData(d, model, data)
    mujoco.mj_forward(model, d)
    first, last = int(ids[0]), int(ids[-1])
    if direction is None:
        axis = d.xpos[last] - d.xpos[first]
    else:
        axis = np.asarray(direction, dtype=np.float64)
        if axis.shape != (3,) or not np.isfinite(axis).all():
            raise SurgsimError(f"direction: expected 3 finite numbers, got {direction!r}")
    norm = float(np.linalg.norm(axis))
    if norm < 1e-12:
        raise SurgsimError("direction: the pull axis is zero (the two ends coincide)")
    axis = axis / norm

    def points() -> np.ndarray:
        return d.xpos[ids].copy()

    start = points()
    before = measure_loop(start, loop)
    knot_before = score_knot(start, config=cfg.knot).knot_type if cfg.check_topology else None
    dt = float(model.opt.timestep)
    n_ramp = int(np.ceil(cfg.ramp_time / dt))
    n_hold = int(np.ceil(cfg.hold_time / dt))
    saved = d.xfrc_applied[[first, last], :3].copy()
    at_full = before
    diverged = False
    steps = range(n_ramp + n_hold)
    for k in tqdm(steps, disable=not progress, desc="pull test", leave=False):
        f = cfg.force * _ramp(k * dt, cfg.ramp_time)
        d.xfrc_applied[first, :3] = saved[0] - f * axis
        d.xfrc_applied[last, :3] = saved[1] + f * axis
        mujoco.mj_step(model, d)
        if k == n_ramp - 1:
            p = points()
            if not np.isfinite(p).all():
                diverged = True
                break
            at_full = measure_loop(p, loop)
    d.xfrc_applied[[first, last], :3] = saved
    end_pts = points()
    diverged = diverged or not np.isfinite(end_pts).all()
    if diverged:
        return SecurityReport(
            held=False,
            slip=float("nan"),
            cinch=float("nan"),
            loop_before=before.length,
            loop_loaded=float("nan"),
            loop_after=float("nan"),
            knot_before=knot_before,
            knot_after=None,
            diverged=True,
            duration=d.time,
        )
    after = measure_loop(end_pts, loop)
    knot_after = score_knot(end_pts, config=cfg.knot).knot_type if cfg.check_topology else None
    slip = after.length - at_full.length
    held = bool(after.found and at_full.found and slip <= cfg.slip_tolerance)
    if cfg.check_topology:
        same = knot_after == knot_before and knot_after != "0_1"
        if held and not same and not cfg.knot.use_topoly:
            # The built-in invariants name knots up to the square and granny, so a knot the
            # pull added reads ``unknown``: read both again with topoly's HOMFLY-PT.
            full = replace(cfg.knot, use_topoly=True)
            try:
                reread = (
                    score_knot(start, config=full).knot_type,
                    score_knot(end_pts, config=full).knot_type,
                )
            except Exception:  # topoly raises its own errors: the quick readings stand
                reread = (knot_before, knot_after)
            knot_before, knot_after = reread
        held = held and (same or still_tied(knot_before, knot_after))
    return SecurityReport(
        held=held,
        slip=slip,
        cinch=at_full.length - before.length,
        loop_before=before.length,
        loop_loaded=at_full.length,
        loop_after=after.length,
        knot_before=knot_before,
        knot_after=knot_after,
        diverged=False,
        duration=(n_ramp + n_hold) * dt,
    )
