"""Knot scoring: the knot type of the thread, security under pull, tightness, safety.

- :func:`score_knot` reads the knot of an (N, 3) thread polyline (:mod:`.knot`).
- :func:`tightness` / :func:`measure_loop`: the loop around the tissue bite (:mod:`.loop`).
- :func:`measure_security`: pull the ends apart, ramped, and measure the slip (:mod:`.security`).
- :class:`SafetyMonitor`: peak tissue and trocar forces, ribcage contact (:mod:`.safety`).
- :func:`score_suture`: all of it on a suture from :mod:`surgsim.sim.suture` (:mod:`.suture`).
- :func:`gauss_linking` / :func:`closest_approach`: how two strands wind about each other, and
  whether a thread passes through itself, for diagnosing a throw (:mod:`.linking`).
- Test curves of known knot type are in :mod:`.curves`.
"""

from surgsim.scoring.diagram import Crossing, Diagram, diagram_from_pd
from surgsim.scoring.invariants import Invariants, diagram_invariants
from surgsim.scoring.knot import KnotReport, KnotScoreConfig, score_knot
from surgsim.scoring.linking import Approach, closest_approach, gauss_linking
from surgsim.scoring.loop import LoopMeasure, LoopSpec, Tightness, measure_loop, tightness
from surgsim.scoring.safety import ForceProbe, PortProbe, SafetyMonitor, SafetyReport
from surgsim.scoring.security import SecurityConfig, SecurityReport, measure_security
from surgsim.scoring.suture import SutureScore, loop_for_suture, score_suture, tissue_probe
from surgsim.scoring.table import common_name

__all__ = [
    "Approach",
    "Crossing",
    "Diagram",
    "ForceProbe",
    "Invariants",
    "KnotReport",
    "KnotScoreConfig",
    "LoopMeasure",
    "LoopSpec",
    "PortProbe",
    "SafetyMonitor",
    "SafetyReport",
    "SecurityConfig",
    "SecurityReport",
    "SutureScore",
    "Tightness",
    "closest_approach",
    "common_name",
    "diagram_from_pd",
    "diagram_invariants",
    "gauss_linking",
    "loop_for_suture",
    "measure_loop",
    "measure_security",
    "score_knot",
    "score_suture",
    "tightness",
    "tissue_probe",
]
