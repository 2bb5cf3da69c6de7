"""One episode's outcome, as a frozen dataclass of plain values (picklable, JSON-ready)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

__all__ = ["FAILURE_CAUSES", "EpisodeResult", "failure_cause"]

#: Why an episode failed, in the order they are checked.
FAILURE_CAUSES = (
    "start",  # the scene could not be put in its start state (e.g. the needle out of reach)
    "plan",  # the policy could not plan (e.g. an obstacle on a primitive's start or end)
    "unstable",  # the simulation produced non-finite values
    "no_knot",  # the thread reads as the unknot
    "wrong_knot",  # a knot, but not the target
    "not_held",  # the target knot, but it slipped or came undone under the pull test
    "error",  # anything else (the message is kept)
)


@dataclass(frozen=True)
class EpisodeResult:
    """What one episode did (SI units; NaN where a figure does not apply).

    Attributes:
        index: the episode's number.
        success: the knot is the target and held the pull test.
        failure: ``None`` on success, else one of :data:`FAILURE_CAUSES`.
        message: detail of the failure ("" if none).
        knot_name: the knot read from the thread (``square``, ``unknot``, ...; "" if none).
        knot_type: its Rolfsen notation ("" if none).
        held: the pull test held.
        slip: slip under the pull test (m).
        loop_length: the loop's length around the bite before the pull (m).
        slack: the loop's slack (m): tightness, 0 when cinched onto the tissue.
        time_to_tie: simulated time from the start of the plan to its end, where the knot is
            scored (s).
        peak_tissue_force: largest net force on the tissue (N).
        peak_trocar_force: largest net force at any trocar (N; NaN where the ports have no
            force probe, as in the default scene: see ``peak_port_offset``).
        peak_port_offset: largest distance of an instrument shaft from its port point (m),
            what the trocar's tissue would be stretched by.
        obstacle: the episode had an obstacle.
        wall_seconds: wall-clock time of the episode.
        hand: with a skill of each hand (``by_fall.json``), the one rolled out, ``"usual"`` or
            ``"mirrored"``; "" for a skill of one.
        winds_aimed: winds moved onto the strand seen (``PolicyConfig.aim_winds``); 0 open loop.
        throws_retried: throws that had not caught once drawn and were run back and made
            again (``PolicyConfig.retry_throws``).
        obstacle_shaped: primitives of the plan whose flow the obstacle shaped (it cut the
            primitive's raster, so the flow was solved around it); 0 where the obstacle was
            nowhere near the plan, or with no obstacle or a replayed demonstration.
    """

    index: int
    success: bool
    failure: str | None
    message: str
    knot_name: str
    knot_type: str
    held: bool
    slip: float
    loop_length: float
    slack: float
    time_to_tie: float
    peak_tissue_force: float
    peak_trocar_force: float
    peak_port_offset: float
    obstacle: bool
    wall_seconds: float
    hand: str = ""
    winds_aimed: int = 0
    obstacle_shaped: int = 0
    throws_retried: int = 0

    def as_dict(self) -> dict[str, object]:
        """JSON-serialisable fields (NaN as ``None``)."""
        out = asdict(self)
        for k, v in out.items():
            if isinstance(v, float) and not math.isfinite(v):
                out[k] = None
        return out


def failure_cause(knot_name: str, target: str, held: bool) -> str | None:
    """The failure cause of a scored episode, ``None`` for a success."""
    if knot_name in ("", "unknot"):
        return "no_knot"
    if knot_name != target:
        return "wrong_knot"
    if not held:
        return "not_held"
    return None
