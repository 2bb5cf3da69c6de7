"""A plan run in the light scene with its winds aimed at the strand seen (closed loop).

:func:`execute_aimed` runs a plan (a learned skill's, or any other) up to the start of each
wind it makes (:func:`surgsim.policy.winds.find_winds`), looks where the strand the other
gripper holds crosses the wind circle's plane (:func:`surgsim.tasks.mocap.strand_crossing`),
and, when that is at most ``max_shift`` off the circle's centre, moves the wind there
(:func:`surgsim.policy.winds.aimed`) before running on: the closed loop of the scripted
expert (:func:`surgsim.tasks.mocap.tie_scripted`), for plans that know nothing of the thread.
As the expert does, the circle is never moved lower, towards the tissue, than planned.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from surgsim.control.so3 import quat_to_mat
from surgsim.demonstration import Demonstration
from surgsim.errors import SurgsimError
from surgsim.policy.winds import aimed, find_winds
from surgsim.sim.light import SIDES, LightScene
from surgsim.tasks.mocap import ExecutionResult, execute_plan, joined_results, strand_crossing

__all__ = ["Aim", "AimedRun", "execute_aimed"]


class Aim(NamedTuple):
    """One wind looked at: the ``arm`` winding, plan time ``t`` (s) of the wind's start,
    ``seen`` (3,) the strand's crossing from the circle's centre in the stitch frame (m; NaN
    where the strand did not cross the plane), and whether the wind was moved there."""

    arm: str
    t: float
    seen: np.ndarray
    moved: bool


class AimedRun(NamedTuple):
    """The plan as run (``plan``, with the aimed winds), what happened (``result``) and each
    wind's :class:`Aim`."""

    plan: Demonstration
    result: ExecutionResult
    aims: tuple[Aim, ...]


def execute_aimed(
    scene: LightScene,
    plan: Demonstration,
    stitch_quat: np.ndarray,
    max_shift: float,
    *,
    on_step: Callable[[int], None] | None = None,
    progress: bool | None = False,
) -> AimedRun:
    """Run ``plan`` (arms ``left`` and ``right``) in ``scene`` from its start, aiming winds.

    Args:
        scene: the light scene in the plan's start state.
        plan: the targets; not changed (the aimed plan is returned).
        stitch_quat: (4,) the scene's stitch frame (w, x, y, z): its z is "up from the tissue".
        max_shift: the largest move of a wind (m); a strand seen farther off is taken as a
            misreading and the wind run as planned.
        on_step, progress: as :func:`surgsim.tasks.mocap.execute_plan`.

    Raises:
        SurgsimError: for ``max_shift`` <= 0 or not finite, or a plan without both arms.
    """
    if not (np.isfinite(max_shift) and max_shift > 0):
        raise SurgsimError(f"execute_aimed: max_shift {max_shift!r}, expected > 0 m")
    missing = [s for s in SIDES if s not in plan.arms]
    if missing:
        raise SurgsimError(f"execute_aimed: plan has no arm(s) {missing}")
    rot = quat_to_mat(np.asarray(stitch_quat, dtype=float))
    tracks = dict(plan.arms)
    winds = sorted(
        ((float(tracks[arm].t[w.start]), arm, w) for arm in SIDES for w in find_winds(tracks[arm])),
        key=lambda item: item[0],
    )
    parts: list[ExecutionResult] = []
    aims: list[Aim] = []
    since = 0.0
    for t, arm, wind in winds:
        run = Demonstration(tracks, plan.rate_hz)
        parts.append(execute_plan(scene, run, since=since, until=t, on_step=on_step,
                                  progress=progress))  # fmt: skip
        since = t
        if parts[-1].unstable:
            return AimedRun(run, joined_results(parts), tuple(aims))
        other = next(s for s in SIDES if s != arm)
        crossing = strand_crossing(scene, wind.centre, wind.axis, other)
        if crossing is None:
            aims.append(Aim(arm, t, np.full(3, np.nan), False))
            continue
        seen = rot.T @ (crossing - wind.centre)
        moved = bool(np.linalg.norm(seen) <= max_shift)
        aims.append(Aim(arm, t, seen, moved))
        if moved:
            up = seen.copy()
            up[2] = max(up[2], 0.0)  # never down towards the tissue
            tracks[arm] = aimed(tracks[arm], wind, rot @ up)
    run = Demonstration(tracks, plan.rate_hz)
    parts.append(execute_plan(scene, run, since=since, on_step=on_step, progress=progress))
    return AimedRun(run, joined_results(parts), tuple(aims))
