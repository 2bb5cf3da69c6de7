"""A scripted expert that looks ahead in the simulator: each throw is tried, and tried again
with other human-like variation until it reads as it should.

The open-loop expert (:func:`surgsim.tasks.mocap.tie_scripted`) ties the square knot on most
seeds, and which throws fail is decided by details at the scale of its tremor (README,
"Suture, grasping and the scripted knot"). So, as demonstrations are often made by keeping
the successful ones, this expert keeps the successful throws: it saves the scene's moment
before each throw (:meth:`surgsim.sim.light.LightScene.checkpoint`), runs the throw, reads
it, and where it has not caught returns to that moment and runs the throw again with the
plan's tremor and timing drawn anew. The plan it returns is what the kept tries commanded,
one after the other, so that plan run open loop from the start state ties the same knot
step for step (``tests/test_lookahead.py``). It uses the simulator as its model, which a
learned policy does not: its figures are an expert's, not a policy's.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from surgsim.errors import SurgsimError
from surgsim.sim.light import LightScene
from surgsim.tasks.mocap import (
    STRAND_OFFSET,
    TAIL_OFFSET,
    ExecutionResult,
    _checked_name,
    _phase_start,
    _plan_inputs,
    _reads,
    _sample_index,
    _scene_params,
    _spliced,
    execute_plan,
    joined_results,
    settle_and_score,
)
from surgsim.tasks.scripted import KnotParams, ScriptedKnot, scripted_knot, target_name

__all__ = ["LookaheadRun", "Reading", "final_score", "tie_with_lookahead"]


def _first_phase(knot: ScriptedKnot, k: int) -> str:
    """Name (after ``throw{k}/``) of throw ``k``'s first phase."""
    name = next(p.name for p in knot.phases if p.name.startswith(f"throw{k}/"))
    return name.split("/", 1)[1]


#: What :func:`surgsim.tasks.mocap.settle_and_score` returns: the knot's Rolfsen type and
#: name, whether it held the pull test (``None`` without one) and its slip (mm).
Reading = tuple[str, str, bool | None, float | None]


class LookaheadRun(NamedTuple):
    """What :func:`tie_with_lookahead` did.

    Attributes:
        knot: the plan of the kept tries (a demonstration: run open loop from the start state
            it ties the same knot) with its phases.
        execution: what running it did (steps, wall time, grasp log, slip and stretch of the
            kept tries only).
        tries: the tries each throw took.
        reading: the last throw's kept try as :func:`final_score` read it, where it was read
            (``None`` where the last try was kept unread or the physics blew up); the scene
            stands where that reading started, so scoring it again gives the same.
    """

    knot: ScriptedKnot
    execution: ExecutionResult
    tries: tuple[int, ...]
    reading: Reading | None


def final_score(scene: LightScene, pull_test: bool) -> Reading | None:
    """The knot scored as :func:`surgsim.tasks.mocap.tie_light_knot` scores it
    (:func:`surgsim.tasks.mocap.settle_and_score`), ``None`` where no projection reads it.
    The scene is returned to its moment before."""
    saved = scene.checkpoint()
    try:
        return settle_and_score(scene, pull_test)
    except SurgsimError:  # no projection reads it
        return None
    finally:
        scene.restore(saved)


def tie_with_lookahead(
    scene: LightScene,
    params: KnotParams | None = None,
    *,
    tries: int = 4,
    pull_test: bool = True,
    progress: bool | None = None,
) -> LookaheadRun:
    """Run the scripted knot in ``scene`` from its start state, each throw tried up to
    ``tries`` times.

    A throw is tried from the moment before its first phase to its end. A half throw that is
    not the last is kept where the thread between the jaws reads as it should by then
    (:func:`surgsim.tasks.mocap.between_jaws`: a half knot after the first); the last throw
    is kept where the whole knot reads as the target after the jaws open and the thread
    settles (:func:`final_score`, with the pull test when ``pull_test``). Throws whose
    reading between the jaws has not been checked against outcomes (any but a first half
    throw and a square knot's second, :func:`surgsim.tasks.mocap._checked_name`) are kept as
    they come. Each new try draws the plan's tremor and timing anew from the throw's first
    phase on (a seed from the plan's seed, the throw and the try) and eases from the kept plan
    onto it over :data:`surgsim.tasks.mocap._BLEND_S`. A try whose physics blows up is tried
    again too. The last try is kept whatever it reads, and the expert goes on: it does not go
    back to an earlier throw.

    Args:
        scene: the light scene in its start state.
        params: knot parameters (their stitch pose is replaced by the scene's).
        tries: most tries per throw (1: the open-loop expert).
        pull_test: make the pull test part of the last throw's check.
        progress: show a tqdm bar per piece of the plan run.

    Returns:
        A :class:`LookaheadRun`: the plan of the kept tries, what running it did, the tries
        each throw took and the last throw's reading (which the caller need not make again).

    Raises:
        SurgsimError: for ``tries`` < 1, or a timestep of two plan samples or more.
    """
    if not isinstance(tries, int) or tries < 1:
        raise SurgsimError(f"tie_with_lookahead: tries {tries!r}, expected an integer >= 1")
    base = _scene_params(scene, params)
    if scene.model.opt.timestep >= 2.0 / base.rate_hz:
        # The cut two samples before a throw is only shared by every try when a physics
        # step rounds to less than a sample's length.
        raise SurgsimError(
            f"tie_with_lookahead: timestep {scene.model.opt.timestep} s needs a plan rate below "
            f"{2.0 / scene.model.opt.timestep:g} Hz, got rate_hz {base.rate_hz}"
        )
    inputs = _plan_inputs(scene, STRAND_OFFSET, TAIL_OFFSET)
    knot = scripted_knot(base, **inputs)
    run, phases, offset = knot.plan, list(knot.phases), 0.0
    parts: list[ExecutionResult] = []
    since = 0.0
    used: list[int] = []

    def upto(t: float) -> bool:
        nonlocal since
        parts.append(execute_plan(scene, run, since=since, until=t, progress=progress))
        since = t
        return not parts[-1].unstable

    def cut_before(k: int) -> tuple[str, int, float]:
        """Throw ``k``'s first phase, its first sample in ``run`` and the plan time two
        samples before: every physics step up to there (rounded to the timestep) follows
        samples that every try shares, so the kept plan replays to the very state there."""
        first = _first_phase(knot, k)
        at = _sample_index(run, _phase_start(knot, f"throw{k}/{first}") + offset)
        return first, at, (at - 2) / run.rate_hz

    def finish(tries_used: list[int], reading: Reading | None = None) -> LookaheadRun:
        return LookaheadRun(
            ScriptedKnot(run, tuple(phases), base),
            joined_results(parts),
            tuple(tries_used),
            reading,
        )

    reading: Reading | None = None
    n = len(base.throws)
    for k in range(n):
        first, at, cut = cut_before(k)
        if since < cut and not upto(cut):  # after throw k - 1 the run stands at ``cut``
            return finish(used)
        saved, kept_parts = scene.checkpoint(), len(parts)
        name = target_name(base) if k == n - 1 else _checked_name(base, k)
        for attempt in range(tries):
            if attempt:
                del parts[kept_parts:]
                scene.restore(saved)
                since = cut
                seed = int(np.random.SeedSequence([base.seed, k, attempt]).generate_state(1)[0])
                knot = scripted_knot(dataclasses.replace(base, seed=seed), **inputs)
                run, phases, offset = _spliced(run, phases, knot, k, at, phase=first)
            end = cut_before(k + 1)[2] if k + 1 < n else float(run.arms["left"].t[-1])
            stable = upto(end)
            last = attempt == tries - 1
            if not stable and last:
                return finish([*used, attempt + 1])
            if not stable:
                continue  # the physics blew up: the saved moment undoes it too
            reading = None
            if last or name is None:
                ok = True  # kept whatever it reads
            elif k == n - 1:
                reading = final_score(scene, pull_test)
                ok = reading is not None and reading[1] == name and reading[2] is not False
            else:
                ok = _reads(scene, name)
            if ok:
                used.append(attempt + 1)
                break
    return finish(used, reading)  # the last throw's kept try's reading, where it was read
