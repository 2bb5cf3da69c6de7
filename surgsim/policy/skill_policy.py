"""The learned-skill policy: a skill instantiated through the flow at a scene's fixtures.

``SkillPolicy(skill).plan(fixtures, start)`` replays the skill's reference sequence (eq. 3):
per arm, the chunk sections are replaced by direct connections and every primitive instance is
instantiated by its group's fluid simulation (:func:`surgsim.flow.instantiate_group`) with the
scene's obstacles cut by the primitive's plane, a particle thrown in at its start, lifted to 3D
by its re-anchored transform.

Anchoring (well defined, two fixture points as in the paper's III):

1. The stitch: every ``T_i`` is re-anchored rigidly from the demonstration's stitch frame
   (``PolicyConfig.source_stitch_*``) to the scene's (``Fixtures.stitch_*``):
   ``T_i' = S_new S_demo^-1 T_i``. Chunk ends move with it.
2. The gripper wound about: a primitive of arm A performed while another arm B held still
   (within ``still_tolerance``) near it (within ``fixture_radius``) in the demonstration is
   anchored to B: after step 1 it is translated by the difference between B's planned tip and
   B's re-anchored demonstrated tip over the primitive's time, so the winding follows the
   gripper it is wound about wherever B's own plan puts it (e.g. around an obstacle).

Timing: the plan's clock is the demonstration's, shifted by ``lead_in``; each particle
trajectory is retimed by its instance's own recording (``keep_timing``): the flow's phase, as a
fraction of the path, is mapped onto the recording at the same fraction, which keeps the arms
synchronised as demonstrated. Grip commands come from the primitive's own
recorded gripper states at the flow's phase (the particle's clock), and, in chunks, from the
reference demonstration when given, else they hold the neighbouring primitive's state.
Orientations: the skill format stores none; with a reference demonstration the policy takes its
orientation at the same demonstrated time, rotated with the stitch, else it holds the start
orientation (or jaws pointing into the tissue).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation, Slerp

from surgsim.demonstration import ArmTrack, Demonstration
from surgsim.errors import SurgsimError
from surgsim.flow import Instantiation, instantiate, instantiate_group, rasterize
from surgsim.policy.config import PolicyConfig
from surgsim.policy.fixtures import Fixtures, pose_matrix, reanchor
from surgsim.policy.history import demonstrated_path
from surgsim.policy.retime import (
    densify,
    farthest,
    interp_monotone,
    limit_speed,
    min_jerk,
    moving_average,
    odd_samples,
    path_progress,
    path_progress_fit,
)
from surgsim.skill import ChunkSection, GroupMember, PrimitiveInstance, Skill

__all__ = ["PlannedSegment", "PolicyPlan", "SkillPolicy", "StartPose"]

#: A tip pose: position (3,) m and orientation (4,) (w, x, y, z).
StartPose = tuple[Sequence[float], Sequence[float]]


class PlannedSegment(NamedTuple):
    """One piece of an arm's plan.

    ``arm``; ``kind`` ``"chunk"`` (direct connection) or ``"primitive"``; ``index`` (chunk j or
    primitive i of eq. 3); ``group`` id (-1 for chunks); ``start``, ``end`` plan times (s);
    ``anchor``: ``"stitch"`` or ``"gripper:<arm>"``; ``obstacle_cells``: obstacle cells in the
    primitive's raster (0 for chunks); ``source``: what the targets follow, ``"particle"``
    (the flow's particle), ``"path"`` (the flow's preset path, where the particle strayed more
    than ``PolicyConfig.max_deviation`` from it) or ``"line"`` (a chunk); ``deviation``: the
    particle's largest distance from that path or of the path from the particle (m; 0 for
    chunks).
    """

    arm: str
    kind: str
    index: int
    group: int
    start: float
    end: float
    anchor: str
    obstacle_cells: int
    source: str
    deviation: float


@dataclass(frozen=True, eq=False)
class PolicyPlan:
    """Timed tip targets per arm, executable by :func:`surgsim.control.execute_tracks`.

    Attributes:
        tracks: arm -> :class:`ArmTrack` (``t`` from 0 at ``rate_hz``, the same for all arms;
            ``position`` (N, 3) m world; ``orientation`` (N, 4) w x y z; ``gripper`` (N,)
            0 open .. 1 closed).
        demo_time: arm -> (N,) the demonstration time (s) each target replays.
        segments: the chunks and primitives in plan order per arm.
        rate_hz: the targets' rate.
        flow_seconds: wall-clock seconds spent in the flow (instantiations and particles).
    """

    tracks: dict[str, ArmTrack]
    demo_time: dict[str, NDArray[np.float64]]
    segments: tuple[PlannedSegment, ...]
    rate_hz: float
    flow_seconds: float

    @property
    def duration(self) -> float:
        """Seconds from the first to the last target."""
        return float(next(iter(self.tracks.values())).t[-1])

    def as_demonstration(self) -> Demonstration:
        """The plan as a :class:`Demonstration` (e.g. to save it or to learn from it)."""
        return Demonstration(dict(self.tracks), self.rate_hz)


class _Piece(NamedTuple):
    tau: NDArray[np.float64]  # plan time (s)
    pos: NDArray[np.float64]  # (K, 3) m
    grip: NDArray[np.float64]  # (K,)
    td: NDArray[np.float64]  # demonstration time (s)


#: Chunks with a chord shorter than this (m) are eased along by time, not by their recording.
_MIN_CHORD = 0.003


def _translation(delta: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.eye(4)
    out[:3, 3] = delta
    return out


class SkillPolicy:
    """Plans a learned skill in a scene (see the module docstring).

    Args:
        skill: the learned skill; its reference demonstration's sequence is replayed.
        config: parameters (defaults: :class:`PolicyConfig`).
        reference: the demonstration the skill's ``reference_demo`` index refers to, for
            orientations and grip commands in chunks; optional.
    """

    def __init__(
        self,
        skill: Skill,
        config: PolicyConfig | None = None,
        reference: Demonstration | None = None,
    ) -> None:
        if not isinstance(skill, Skill):
            raise SurgsimError(f"SkillPolicy: skill must be a Skill, got {type(skill).__name__}")
        self.config = PolicyConfig() if config is None else config
        if not isinstance(self.config, PolicyConfig):
            raise SurgsimError(
                f"SkillPolicy: config must be a PolicyConfig, got {type(self.config).__name__}"
            )
        if reference is not None:
            if not isinstance(reference, Demonstration):
                raise SurgsimError("SkillPolicy: reference must be a Demonstration")
            missing = [a for a in skill.arms if a not in reference.arms]
            if missing:
                raise SurgsimError(
                    f"SkillPolicy: reference demonstration lacks arms {missing} of the skill"
                )
        self.skill = skill
        self.reference = reference
        self._flows: dict[object, Instantiation] = {}
        self._smoothed: dict[str, NDArray[np.float64]] = {}
        self._history = {arm: demonstrated_path(skill, arm) for arm in skill.arms}
        self._fixture_arm = {
            (p.arm, p.index): self._find_fixture(p) for arm in skill.arms
            for p in skill.sequence(arm)
        }  # fmt: skip
        firsts = [self._arm_span(arm)[0] for arm in skill.arms]
        self._t0 = float(min(firsts))

    # ------------------------------------------------------------------ public
    def plan(
        self,
        fixtures: Fixtures | None = None,
        start: Mapping[str, StartPose] | None = None,
        progress: bool | None = None,
    ) -> PolicyPlan:
        """Plan every arm of the skill in a scene.

        Args:
            fixtures: the scene's stitch pose and obstacles (default: the nominal stitch, no
                obstacles).
            start: arm -> (position (3,) m, quaternion (4,)) of the tip now; arms left out
                start where their demonstration started (re-anchored).
            progress: tqdm bars of the flow (default: only on a terminal).

        Returns:
            The timed targets (:class:`PolicyPlan`).
        """
        fx = Fixtures() if fixtures is None else fixtures
        if not isinstance(fx, Fixtures):
            raise SurgsimError(f"plan: fixtures must be Fixtures, got {type(fx).__name__}")
        starts = self._check_start(start)
        clock = time.perf_counter()
        move = reanchor(
            pose_matrix(self.config.source_stitch_pos, self.config.source_stitch_quat),
            fx.stitch_pose,
        )
        transforms = {
            (p.arm, p.index): move @ p.transform
            for arm in self.skill.arms
            for p in self.skill.sequence(arm)
        }
        built = {
            arm: self._arm(arm, transforms, move, starts, fx, progress) for arm in self.skill.arms
        }
        grid = self._grid(built)
        sampled = {arm: self._resample(built[arm][0], grid) for arm in self.skill.arms}
        # Second fixture: a primitive wound about a still gripper follows that gripper's plan.
        changed = set()
        for (arm, index), other in self._fixture_arm.items():
            if other is None or not self.config.gripper_fixture:
                continue
            p = self.skill.sequence(arm)[index]
            # Both over the primitive's demonstrated time: the other arm's targets that replay
            # it (plan time is demonstration time + lead-in, and more where a piece was
            # delayed), against its recorded tip then.
            td_other = sampled[other][2]
            window = (td_other >= p.start_time) & (td_other <= p.end_time)
            if not window.any():
                continue
            demo = self._recorded(other, td_other[window])
            lifted = demo @ move[:3, :3].T + move[:3, 3]
            delta = (sampled[other][0][window] - lifted).mean(axis=0)
            if np.linalg.norm(delta) > 1e-9:
                transforms[(arm, index)] = _translation(delta) @ transforms[(arm, index)]
                changed.add(arm)
        for arm in changed:
            built[arm] = self._arm(arm, transforms, move, starts, fx, progress)
            sampled[arm] = self._resample(built[arm][0], grid)
        tracks, demo_time = {}, {}
        for arm in self.skill.arms:
            pos, grip, td = sampled[arm]
            quat = self._orientation(arm, td, move, starts)
            tracks[arm] = ArmTrack(grid.copy(), pos, quat, np.clip(grip, 0.0, 1.0))
            demo_time[arm] = td
        segments = tuple(s for arm in self.skill.arms for s in built[arm][1])
        return PolicyPlan(
            tracks, demo_time, segments, self.config.rate_hz, time.perf_counter() - clock
        )

    def fixture_of(self, arm: str, index: int) -> str | None:
        """The arm a primitive (``arm``'s ``index``-th) is anchored to, or None (stitch)."""
        if (arm, index) not in self._fixture_arm:
            raise SurgsimError(f"fixture_of: the skill has no primitive {index} of arm {arm!r}")
        return self._fixture_arm[(arm, index)]

    # ------------------------------------------------------------------ pieces
    def _check_start(self, start: Mapping[str, StartPose] | None) -> dict[str, tuple]:
        out: dict[str, tuple] = {}
        for arm, pose in (start or {}).items():
            if arm not in self.skill.arms:
                raise SurgsimError(
                    f"plan: start names arm {arm!r}; the skill has {self.skill.arms}"
                )
            try:
                pos, quat = pose
            except (TypeError, ValueError):
                raise SurgsimError(f"plan: start[{arm!r}] must be (position, quaternion)") from None
            pose_matrix(pos, quat)  # validates
            q = np.asarray(quat, dtype=float)
            out[arm] = (np.asarray(pos, dtype=float), q / np.linalg.norm(q))
        return out

    def _arm_span(self, arm: str) -> tuple[float, float]:
        """First and last demonstrated time of ``arm`` (s)."""
        seq, chunks = self.skill.sequence(arm), self.skill.chunk_sections(arm)
        times = [c.t for c in chunks if len(c.t)]
        lo = [float(t[0]) for t in times] + [p.start_time for p in seq]
        hi = [float(t[-1]) for t in times] + [p.end_time for p in seq]
        if not lo:
            raise SurgsimError(f"skill: arm {arm!r} has neither primitives nor chunk samples")
        return min(lo), max(hi)

    def _tau(self, t_demo: float | NDArray) -> float | NDArray:
        return t_demo - self._t0 + self.config.lead_in

    def _find_fixture(self, p: PrimitiveInstance) -> str | None:
        """The other arm that held still near primitive ``p`` in the demonstration, if any."""
        path = p.to_world(p.path)
        best, best_d = None, np.inf
        for other in self.skill.arms:
            if other == p.arm:
                continue
            pts = self._history[other].window(p.start_time, p.end_time)
            centre = pts.mean(axis=0)
            spread = float(np.linalg.norm(pts - centre, axis=1).max())
            dist = float(np.linalg.norm(path - centre, axis=1).min())
            if spread <= self.config.still_tolerance and dist <= self.config.fixture_radius:
                if dist < best_d:
                    best, best_d = other, dist
        return best

    def _flow(self, p: PrimitiveInstance, progress: bool | None) -> Instantiation:
        """The obstacle-free flow of ``p`` (cached): its group's merged path and members
        (``shape="group"``), or its own smoothed path and recording (``shape="instance"``)."""
        key = p.group if self.config.shape == "group" else (p.arm, p.index)
        if key not in self._flows:
            group = self.skill.groups[p.group]
            if self.config.shape == "group":
                flow = instantiate_group(group, None, self.config.flow, progress=progress)
            else:
                member = group.members[p.member]
                flow = instantiate(
                    p.path, [(member.t - member.t[0], member.xy)], self.config.flow,
                    progress=progress,
                )  # fmt: skip
            self._flows[key] = flow
        return self._flows[key]

    def _primitive(
        self, p: PrimitiveInstance, transform: NDArray, fx: Fixtures, progress: bool | None
    ) -> tuple[_Piece, int, str, float]:
        scaled = transform @ np.diag([p.scale, p.scale, p.scale, 1.0])
        inst = replace(self._flow(p, progress), transform=scaled)
        cells = 0
        if fx.obstacles:
            cells = int(rasterize(inst.grid, fx.obstacles, scaled).sum())
            if cells:
                inst = inst.with_obstacles(fx.obstacles, progress=progress)
        traj = inst.trajectory(rate_hz=2.0 * self.config.rate_hz)
        world = inst.to_world(traj.xy)
        stirrer = inst.to_world(densify(inst.samples.xy, 4))
        deviation = max(farthest(world, stirrer), farthest(stirrer, world))
        source = "particle"
        clock = traj.clock
        if deviation > self.config.max_deviation:
            # The particle lost the preset (it cut a reversal or stalled short of the end):
            # replay the stirrer's path instead, the samples the flow was preset along (they
            # are deformed around the obstacles), at the same phase.
            source = "path"
            world = inst.to_world(densify(inst.samples.xy, 8))
            clock = densify(np.column_stack([inst.samples.t, inst.samples.t]), 8)[:, 0]
        member = self.skill.groups[p.group].members[p.member]
        if self.config.keep_timing:
            # The flow's phase (its clock, at most ``lead`` cells ahead of the particle) as a
            # fraction of the path: where the flow was when it produced each target.
            phase = np.interp(clock, inst.samples.t, inst.samples.s)
            phase = np.maximum.accumulate(
                np.clip(phase / max(float(inst.samples.s[-1]), 1e-12), 0.0, 1.0)
            )
            t_rec, progress_rec, height = self._recording_progress(p, member, inst.path)
            world, td = self._replay_timing(world, phase, t_rec, progress_rec)
            if height is not None and self.config.plane_offset:
                # The planar model drops the recording's distance from its plane (up to the
                # plane tolerance): put it back, moved with the primitive's frame.
                world = world + np.interp(td, t_rec, height)[:, None] * transform[:3, 2]
            tau = self._tau(td)
            grip = self._primitive_grip(p.arm, td, member)
        else:
            phase = np.clip(clock / max(inst.duration, 1e-12), 0.0, 1.0)
            t_member = member.t[0] + phase * (member.t[-1] - member.t[0])
            td = p.start_time + phase * (p.end_time - p.start_time)
            local = traj.t if source == "particle" else clock
            tau = self._tau(p.start_time) + local
            grip = np.interp(t_member, member.t, member.gripper)
        tau = limit_speed(tau, world, self.config.max_speed)
        return _Piece(tau, world, grip, td), cells, source, deviation

    def _recording_progress(
        self, p: PrimitiveInstance, member: GroupMember, path: NDArray
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None]:
        """When the instance's recording went how far along ``path`` (M, 2), canonical
        frame: times (K,) s, fractions (K,) 0 .. 1, non-decreasing, and its distance from
        the primitive's plane (K,) m along the plane's normal (None when unknown).

        With the reference demonstration (whose sequence the plan replays), its samples at
        full rate over the member's time, mapped into the canonical frame and fitted by
        :func:`path_progress_fit`: a dwell's place is its mean, and its last approach is not
        cut short by the member's 1 mm sample spacing (the left hand's hold of the long end
        sat 0.8 mm short of the demonstrated one, measured on the scripted knot); the
        distance from the plane is smoothed over one tremor period. Without it, the member's
        samples (:func:`path_progress`), which lie in the plane."""
        if self.reference is not None and member.demo == self.skill.reference_demo:
            tr = self.reference.arms[p.arm]
            keep = (tr.t >= member.t[0] - 1e-9) & (tr.t <= member.t[-1] + 1e-9)
            if keep.sum() >= 2:
                local = (
                    np.linalg.inv(p.transform)
                    @ np.column_stack([tr.position[keep], np.ones(int(keep.sum()))]).T
                )
                xy = local[:2].T / p.scale
                t = np.asarray(tr.t[keep], dtype=float)
                # Smooth over one tremor period (8-12 Hz in the scripted and human hands).
                window = max(1, round(0.1 / max(float(np.median(np.diff(t))), 1e-6))) | 1
                height = np.convolve(
                    np.pad(local[2], window // 2, mode="edge"),
                    np.full(window, 1.0 / window),
                    mode="valid",
                )
                # Centred on the members' progress (>= 1 mm apart, a running maximum), which
                # steps over a spur of the smoothed path at a corner that the tip never took.
                guide = np.interp(t, member.t, path_progress(member.xy, path))
                progress = path_progress_fit(xy, path, window=window, guide=guide)
                return t, progress, height
        return np.asarray(member.t, dtype=float), path_progress(member.xy, path), None

    @staticmethod
    def _replay_timing(
        world: NDArray, phase: NDArray, t_rec: NDArray, progress_rec: NDArray
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The flow's targets ``world`` (K, 3) m, produced at flow phases ``phase`` (K,)
        (fraction of the path, non-decreasing), retimed by the instance's recording: at times
        ``t_rec`` (R,) s it was ``progress_rec`` (R,) along the path (non-decreasing).

        The recording's progress is matched to the first target of that phase; between them
        the targets are followed by their arc length (so where the particle moves while the
        phase stands still, catching up or passing an obstacle, its path is kept). The times
        are the recording's own and the first time each target is reached, so the plan keeps
        the demonstrated speed profile and every dwell in place: a grip that closes while the
        tip holds still closes there, at the demonstrated time, not spread over the dwell or
        cut off at the primitive's end.

        Returns:
            Positions (L, 3) m and their demonstration times (L,) s, strictly increasing.
        """
        steps = np.linalg.norm(np.diff(world, axis=0), axis=1)
        keep = np.concatenate([[True], steps > 1e-9])
        pts, phase = world[keep], phase[keep]
        arc = np.concatenate([[0.0], np.cumsum(steps[steps > 1e-9])])  # (L,) strictly rising
        if len(arc) < 2:
            return np.repeat(pts[:1], len(t_rec), axis=0), np.asarray(t_rec, dtype=float)
        # Where the recording was along the targets: its progress along the path, matched to
        # the first target the flow produced at that phase.
        rec_arc = interp_monotone(progress_rec, phase, arc)
        # Every target at the first time the recording got that far; the recording's own
        # times in between (its dwells).
        t_targets = interp_monotone(arc, rec_arc, t_rec)
        t_all = np.union1d(np.asarray(t_rec, dtype=float), t_targets)
        t_all = t_all[np.concatenate([[True], np.diff(t_all) > 1e-6])]
        where = np.interp(t_all, t_rec, rec_arc)
        pos = np.column_stack([np.interp(where, arc, pts[:, k]) for k in range(3)])
        return pos, t_all

    def _primitive_grip(self, arm: str, td: NDArray, member: GroupMember) -> NDArray:
        """Grip commands at demonstration times ``td``: the reference demonstration's, sampled
        at its full rate, when the policy has it (the primitives replayed are the reference
        demonstration's own), else the member's recorded states (sparser: >= 1 mm apart)."""
        if self.reference is not None:
            return self._reference_grip(arm, td, 0.0)
        return np.interp(td, member.t, member.gripper)

    def _reference_grip(self, arm: str, td: NDArray, default: float) -> NDArray:
        if self.reference is None:
            return np.full(td.shape, default)
        tr = self.reference.arms[arm]
        return np.interp(td, tr.t, tr.gripper)

    def _chunk(
        self, arm: str, a: NDArray, b: NDArray, tau: tuple[float, float],
        td: tuple[float, float], grip: float, move: NDArray,
    ) -> _Piece:  # fmt: skip
        """Connection from ``a`` to ``b`` (3,) m over plan times ``tau``, replaying
        demonstration times ``td``; ``move`` (4, 4): the demonstration's world to the scene's.

        * No recording of the chunk there (or a chord under ``_MIN_CHORD``): the direct
          connection of eq. 3, eased by minimum jerk over the whole span.
        * A recording that stays within ``PolicyConfig.chunk_tolerance`` of its chord: the
          direct connection, advancing along the line as the recorded tip advanced along its
          chord (projected on it, so tremor adds nothing): it waits where the demonstration
          waited and moves when it moved.
        * A recording that strays farther (a motion learning left out of the primitives, such
          as part of a winding): the recording itself, moved with the stitch, its ends blended
          onto ``a`` and ``b`` by minimum jerk.
        """
        span = tau[1] - tau[0]
        n = max(2, int(np.ceil(span * self.config.rate_hz)) + 1)
        s = np.linspace(0.0, 1.0, n)
        t_demo = td[0] + s * (td[1] - td[0])
        ease = min_jerk(s)
        pos = a + ease[:, None] * (b - a)
        if self.reference is not None:
            # The reference demonstration at full rate (smoothed over a tremor period).
            rec = self._recorded(arm, t_demo) @ move[:3, :3].T + move[:3, 3]
            line = rec[-1] - rec[0]
            along = (rec - rec[0]) @ line / max(float(line @ line), 1e-18)
            off = rec - rec[0] - np.clip(along, 0.0, 1.0)[:, None] * line
            if float(np.linalg.norm(off, axis=1).max()) > self.config.chunk_tolerance:
                pos = rec + (1.0 - ease)[:, None] * (a - rec[0]) + ease[:, None] * (b - rec[-1])
            elif float(np.linalg.norm(line)) >= _MIN_CHORD:
                f = np.maximum.accumulate(np.clip(along, 0.0, 1.0))
                f = (f - f[0]) / max(float(f[-1] - f[0]), 1e-12)
                pos = a + f[:, None] * (b - a)
            return _Piece(tau[0] + s * span, pos, self._reference_grip(arm, t_demo, grip), t_demo)
        c = self._chunk_section(arm, float(t_demo[0]), float(t_demo[-1]))
        if c is not None:
            start, end = np.asarray(c.start, dtype=float), np.asarray(c.end, dtype=float)
            rec_t = np.asarray(c.t, dtype=float)
            pts = np.asarray(c.position, dtype=float).reshape(-1, 3)
            chord = end - start
            length = float(np.linalg.norm(chord))
            along = (pts - start) @ chord / max(length, 1e-12) ** 2
            off = pts - start - np.clip(along, 0.0, 1.0)[:, None] * chord
            if float(np.linalg.norm(off, axis=1).max()) > self.config.chunk_tolerance:
                rec = self._recorded(arm, t_demo) @ move[:3, :3].T + move[:3, 3]
                da, db = a - rec[0], b - rec[-1]
                pos = rec + (1.0 - ease)[:, None] * da + ease[:, None] * db
            elif length >= _MIN_CHORD:
                # The recorded fractions of the line between where the demonstration was at
                # the connection's first and last moment (the neighbouring primitives' ends
                # as replayed, which need not be the chunk's own ends).
                hist = self._history[arm]
                ends = np.array(
                    [[np.interp(t, hist.t, hist.position[:, k]) for k in range(3)]
                     for t in (t_demo[0], t_demo[-1])]
                )  # fmt: skip
                line = ends[1] - ends[0]
                along = (pts - ends[0]) @ line / max(float(line @ line), 1e-18)
                along = np.maximum.accumulate(np.clip(along, 0.0, 1.0))
                inner = (rec_t > t_demo[0]) & (rec_t < t_demo[-1])
                if along[-1] - along[0] >= 0.5 and inner.any():
                    t = np.concatenate([[t_demo[0]], rec_t[inner], [t_demo[-1]]])
                    f = np.concatenate([[0.0], along[inner], [1.0]])
                    pos = a + np.interp(t_demo, t, f)[:, None] * (b - a)
        return _Piece(tau[0] + s * span, pos, self._reference_grip(arm, t_demo, grip), t_demo)

    def _recorded(self, arm: str, t: NDArray) -> NDArray[np.float64]:
        """Where ``arm``'s tip was at demonstration times ``t`` (K,) s: (K, 3) m, world of the
        demonstration. From the reference demonstration at full rate, smoothed over one
        tremor period, when the policy has it; else from the skill's recorded samples
        (>= 1 mm apart; inside primitives projected on their planes)."""
        if self.reference is None:
            hist = self._history[arm]
            return np.column_stack([np.interp(t, hist.t, hist.position[:, k]) for k in range(3)])
        if arm not in self._smoothed:
            tr = self.reference.arms[arm]
            window = odd_samples(0.1 / max(float(np.median(np.diff(tr.t))), 1e-6))
            self._smoothed[arm] = np.column_stack(
                [moving_average(tr.position[:, k], window) for k in range(3)]
            )
        tr, pos = self.reference.arms[arm], self._smoothed[arm]
        return np.column_stack([np.interp(t, tr.t, pos[:, k]) for k in range(3)])

    def _chunk_section(self, arm: str, lo: float, hi: float) -> ChunkSection | None:
        """The recorded chunk section of ``arm`` overlapping demonstration times ``[lo, hi]``
        (s) with at least two samples, if any."""
        for c in self.skill.chunk_sections(arm):
            if len(c.t) >= 2 and c.t[-1] >= lo and c.t[0] <= hi:
                return c
        return None

    def _arm(
        self,
        arm: str,
        transforms: Mapping[tuple[str, int], NDArray],
        move: NDArray,
        starts: Mapping[str, tuple],
        fx: Fixtures,
        progress: bool | None,
    ) -> tuple[_Piece, list[PlannedSegment]]:
        seq, chunks = self.skill.sequence(arm), self.skill.chunk_sections(arm)
        first, last = self._arm_span(arm)

        def lift(x: NDArray) -> NDArray:
            return move[:3, :3] @ np.asarray(x, dtype=float) + move[:3, 3]

        here = starts[arm][0] if arm in starts else lift(chunks[0].start)
        tau_here, td_here = 0.0, first
        pieces: list[_Piece] = []
        segments: list[PlannedSegment] = []
        grip_here = None
        for i, p in enumerate(seq):
            prim, cells, source, deviation = self._primitive(
                p, transforms[(arm, p.index)], fx, progress
            )
            if pieces and prim.tau[0] <= tau_here:
                # The previous primitive ended after this one's demonstrated start (its speed
                # was limited): start this one a target later, never interleaved.
                prim = prim._replace(
                    tau=prim.tau + (tau_here + 1.0 / self.config.rate_hz - prim.tau[0])
                )
            g0 = float(prim.grip[0]) if grip_here is None else grip_here
            tau_next = float(prim.tau[0])
            if tau_next > tau_here:
                pieces.append(
                    self._chunk(arm, here, prim.pos[0], (tau_here, tau_next),
                                (td_here, float(prim.td[0])), g0, move)
                )  # fmt: skip
                segments.append(
                    PlannedSegment(
                        arm, "chunk", i, -1, tau_here, tau_next, "stitch", 0, "line", 0.0
                    )
                )
            other = self._fixture_arm[(arm, p.index)]
            anchor = "stitch" if other is None else f"gripper:{other}"
            pieces.append(prim)
            segments.append(
                PlannedSegment(
                    arm,
                    "primitive",
                    i,
                    p.group,
                    tau_next,
                    float(prim.tau[-1]),
                    anchor,
                    cells,
                    source,
                    deviation,
                )
            )
            here, tau_here, td_here = prim.pos[-1], float(prim.tau[-1]), float(prim.td[-1])
            grip_here = float(prim.grip[-1])
        end_tau = float(self._tau(last))
        end_pos = lift(chunks[-1].end)
        if end_tau > tau_here:
            g = 0.0 if grip_here is None else grip_here
            pieces.append(
                self._chunk(arm, here, end_pos, (tau_here, end_tau), (td_here, last), g, move)
            )
            segments.append(
                PlannedSegment(
                    arm, "chunk", len(seq), -1, tau_here, end_tau, "stitch", 0, "line", 0.0
                )
            )
        if not pieces:
            pieces.append(_Piece(np.zeros(1), here.reshape(1, 3), np.zeros(1), np.full(1, first)))
        return _Piece(*(np.concatenate(parts) for parts in zip(*pieces, strict=True))), segments

    def _grid(self, built: Mapping[str, tuple[_Piece, list]]) -> NDArray[np.float64]:
        end = max(float(piece.tau.max()) for piece, _ in built.values())
        n = int(np.floor(end * self.config.rate_hz + 1e-9)) + 1
        grid = np.arange(n) / self.config.rate_hz
        if grid[-1] < end - 1e-9:
            grid = np.append(grid, end)
        return grid

    @staticmethod
    def _resample(piece: _Piece, grid: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """Positions (N, 3), grips (N,), demo times (N,) at ``grid``; ends held."""
        # Pieces meet at shared times; keep the first of equal times so np.interp sees a
        # non-decreasing axis (later sample of a join wins nothing: both are the same point).
        order = np.argsort(piece.tau, kind="stable")
        tau = piece.tau[order]
        keep = np.concatenate([[True], np.diff(tau) > 1e-12])
        tau = tau[keep]
        pos = piece.pos[order][keep]
        out = np.column_stack([np.interp(grid, tau, pos[:, k]) for k in range(3)])
        grip = np.interp(grid, tau, piece.grip[order][keep])
        td = np.interp(grid, tau, piece.td[order][keep])
        return out, grip, td

    def _orientation(
        self, arm: str, td: NDArray, move: NDArray, starts: Mapping[str, tuple]
    ) -> NDArray[np.float64]:
        rot = Rotation.from_matrix(move[:3, :3])
        if self.reference is not None:
            tr = self.reference.arms[arm]
            if len(tr.t) >= 2:
                quats = Rotation.from_quat(tr.orientation[:, [1, 2, 3, 0]])
                slerp = Slerp(tr.t, quats)
                q = (rot * slerp(np.clip(td, tr.t[0], tr.t[-1]))).as_quat()
            else:
                q = (rot * Rotation.from_quat(tr.orientation[0, [1, 2, 3, 0]])).as_quat()
                q = np.tile(q, (len(td), 1))
        elif arm in starts:
            q = np.tile(starts[arm][1][[1, 2, 3, 0]], (len(td), 1))
        else:
            # Jaws pointing into the tissue: the stitch frame turned half about its x axis.
            down = (
                rot
                * Rotation.from_matrix(
                    pose_matrix(self.config.source_stitch_pos, self.config.source_stitch_quat)[
                        :3, :3
                    ]
                )
                * Rotation.from_rotvec([np.pi, 0.0, 0.0])
            )
            q = np.tile(down.as_quat(), (len(td), 1))
        q = q[:, [3, 0, 1, 2]]
        # One hemisphere throughout, so that linear blending between targets stays short.
        flip = np.concatenate([[1.0], np.sign(np.sum(q[1:] * q[:-1], axis=1))])
        return q * np.cumprod(np.where(flip == 0, 1.0, flip))[:, None]
