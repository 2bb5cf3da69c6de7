"""The skill policy's parameters in one frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from surgsim.errors import SurgsimError
from surgsim.flow import FlowConfig

__all__ = ["PolicyConfig"]


@dataclass(frozen=True)
class PolicyConfig:
    """How :class:`surgsim.policy.SkillPolicy` turns a skill into timed tip targets.

    Attributes:
        flow: parameters of the fluid instantiation of every primitive (paper II-C 4).
        rate_hz: rate of the planned targets (the robots' 150 Hz, paper III).
        lead_in: seconds added before the demonstrated schedule, so that the first direct
            connection (from wherever the tip starts, up to a few mm off) is not rushed.
        source_stitch_pos: (3,) the stitch point of the scene the skill was demonstrated in,
            world frame (m). Demonstrations do not carry it yet; the default is the nominal
            stitch of every scene built with default options (shared geometry).
        source_stitch_quat: (4,) that scene's stitch frame (w, x, y, z).
        still_tolerance: the other gripper counts as a fixture for a primitive (the gripper
            wound about, paper III) when its demonstrated tip stays within this distance of its
            mean over the primitive's time (m).
        fixture_radius: ... and its mean lies within this distance of the primitive's path (m).
        gripper_fixture: anchor primitives performed about a still gripper to that gripper's
            plan (the second fixture point); False anchors everything at the stitch.
        shape: what each primitive's flow follows: ``"instance"`` (default), the reference
            instance's own smoothed path with its own recording's speeds, so one demonstration
            is reproduced as performed; ``"group"``, the group's merged path and all its
            members' speeds (eq. 15), the paper's generalisation over demonstrations (on one
            scripted knot the merged curve of four dissimilar members lies up to 12 mm from
            some of them, measured).
        max_deviation: when a primitive's particle strays farther than this from the flow's
            preset path (or leaves part of it unvisited), the targets follow the preset path
            instead (m); the plan's segments say which (``PlannedSegment.source``).
        max_speed: no primitive's targets move faster than this (m/s); where the replayed
            timing would (a stretch the recording's progress skips), it is slowed down. The
            scripted expert moves at up to 0.1 m/s.
        plane_offset: with the reference demonstration, add back to each primitive its
            recording's distance from the primitive's plane (smoothed over one tremor period),
            which the planar model drops: up to the plane tolerance (1 mm), and the scripted
            knot presents the tail 0.6-0.95 mm off its primitives' planes (measured).
        keep_timing: retime each particle trajectory by its instance's own recording (the
            flow's phase mapped onto the recording at the same fraction of the path), so the
            plan keeps the demonstrated schedule, dwells included, and the arms stay
            synchronised as demonstrated; False keeps the flow's own clock (arms drift apart
            by the groups' mean speeds and the phase stop).
        chunk_tolerance: a chunk's recording straying farther than this from its chord (m)
            is replayed rather than replaced by the direct connection.
        aim_winds: roll the plan out closed loop: as each wind the plan makes begins, move it
            onto the strand the other gripper holds where that is seen at most this far (m)
            off the wind circle's centre (:func:`surgsim.tasks.aiming.execute_aimed`, the
            light scene); 0 (default) runs the plan as made, open loop.
        retry_throws: also look whether each throw caught, once drawn (the thread between
            the jaws read as the knot it should be by then), and where it did not, run the
            throw back and make it again, up to this many times a throw (the light scene,
            :func:`surgsim.tasks.aiming.execute_aimed`); 0 (default) makes each throw once.
    """

    flow: FlowConfig = field(default_factory=FlowConfig)
    rate_hz: float = 150.0
    lead_in: float = 0.5
    source_stitch_pos: tuple[float, float, float] = (0.0, 0.0, 1.0)
    source_stitch_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    still_tolerance: float = 0.003
    fixture_radius: float = 0.03
    gripper_fixture: bool = True
    shape: str = "instance"
    max_deviation: float = 0.003
    max_speed: float = 0.12
    keep_timing: bool = True
    plane_offset: bool = True
    chunk_tolerance: float = 0.0005
    aim_winds: float = 0.0
    retry_throws: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.flow, FlowConfig):
            raise SurgsimError(
                f"PolicyConfig.flow: expected a FlowConfig, got {type(self.flow).__name__}"
            )
        checks = (
            ("rate_hz", np.isfinite(self.rate_hz) and self.rate_hz > 0, "> 0"),
            ("lead_in", np.isfinite(self.lead_in) and self.lead_in >= 0, ">= 0"),
            ("still_tolerance", self.still_tolerance > 0, "> 0"),
            ("fixture_radius", self.fixture_radius > 0, "> 0"),
            ("shape", self.shape in ("instance", "group"), "'instance' or 'group'"),
            ("max_deviation", self.max_deviation > 0, "> 0"),
            ("max_speed", self.max_speed > 0, "> 0"),
            ("chunk_tolerance", self.chunk_tolerance > 0, "> 0"),
            ("aim_winds", bool(np.isfinite(self.aim_winds) and self.aim_winds >= 0), ">= 0 m"),
            (
                "retry_throws",
                isinstance(self.retry_throws, int)
                and not isinstance(self.retry_throws, bool)
                and self.retry_throws >= 0,
                "a whole number >= 0",
            ),
        )
        for name, ok, expected in checks:
            if not ok:
                raise SurgsimError(
                    f"PolicyConfig.{name}: expected {expected}, got {getattr(self, name)!r}"
                )
        pos = np.asarray(self.source_stitch_pos, dtype=float)
        quat = np.asarray(self.source_stitch_quat, dtype=float)
        if pos.shape != (3,) or not np.isfinite(pos).all():
            raise SurgsimError(
                f"PolicyConfig.source_stitch_pos: expected 3 finite numbers, got "
                f"{self.source_stitch_pos!r}"
            )
        if quat.shape != (4,) or not np.isfinite(quat).all() or np.linalg.norm(quat) < 1e-9:
            raise SurgsimError(
                f"PolicyConfig.source_stitch_quat: expected a nonzero quaternion (w, x, y, z), "
                f"got {self.source_stitch_quat!r}"
            )
