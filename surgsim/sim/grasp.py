"""Grasping the thread and the needle with a gripper's jaws.

Friction alone does not hold a 0.4 mm thread between two box jaws in MuJoCo (design.md), so a
grasp is a constraint, as in common surgical simulators. Each gripper declares two inactive
equalities in the spec (:func:`declare_grasp`):

- ``<name>/grasp_thread``: a ``connect`` from the jaw body to a thread vertex body (the thread's
  vertices have no rotational freedom, so only position is held);
- ``<name>/grasp_needle``: a ``weld`` from the jaw body to the needle body.

At run time :class:`Grasp` engages one of them when the jaws close on the thread or the needle
within a tolerance: it re-targets the connect to the nearest vertex body (``model.eq_obj2id``),
writes the anchors so that the grasped point is held where it is (no jump), and sets
``data.eq_active``. Opening the jaws releases it. The grasp's state lives in ``data.eq_active``
and the model's equality data, so it survives ``mj_resetData`` / keyframes consistently (both
are inactive after a reset).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

from surgsim.errors import SurgsimError

__all__ = ["Grasp", "GraspConfig", "GraspState", "Held", "declare_grasp"]


@dataclass(frozen=True)
class GraspConfig:
    """When and how firmly a gripper grasps.

    Attributes:
        tolerance: largest distance from the gripper's tip site to a thread vertex or to the
            needle's grasp site at which closing the jaws grasps it (m).
        closed_below: mean jaw opening (rad, over the jaw joints) below which the jaws count as
            closed (jaws closed on a thread or needle stop a little open).
        timeconst: ``solref`` time constant of the grasp equalities (s).
        keep_jaw_contacts: keep the jaws' contacts while they hold something. By default they
            stop colliding while they hold (a held thread pressed by the jaws fights the
            constraint that holds it); but then every other part of the thread that lies on
            the jaws falls through them as they close, such as a loop wound about the jaws
            before they take the tail (the instrument tie; docs/knot_notes.md, "A tie through
            two ports").
    """

    tolerance: float = 0.003
    closed_below: float = 0.1
    timeconst: float = 0.001
    keep_jaw_contacts: bool = False

    def __post_init__(self) -> None:
        for field in ("tolerance", "closed_below", "timeconst"):
            value = getattr(self, field)
            if not np.isfinite(value) or value <= 0:
                raise SurgsimError(f"GraspConfig.{field}: expected a positive number, got {value}")
        if not isinstance(self.keep_jaw_contacts, bool):
            raise SurgsimError(
                "GraspConfig.keep_jaw_contacts: expected True or False, got "
                f"{self.keep_jaw_contacts!r}"
            )


class Held(NamedTuple):
    """What a gripper holds: ``kind`` is ``"thread"`` (with the vertex index) or ``"needle"``
    (``vertex`` is -1)."""

    kind: str
    vertex: int


def declare_grasp(
    spec: mujoco.MjSpec,
    *,
    name: str,
    jaw_body: str,
    thread_body: str,
    needle_body: str,
    config: GraspConfig | None = None,
) -> None:
    """Add a gripper's two inactive grasp equalities to ``spec``.

    Args:
        spec: the scene being built.
        name: the gripper's name; the equalities are ``<name>/grasp_thread`` and
            ``<name>/grasp_needle``.
        jaw_body: the jaw body that holds what is grasped.
        thread_body: any thread vertex body (re-targeted when the grasp engages).
        needle_body: the needle body.
        config: solver settings; defaults to :class:`GraspConfig()`.

    Raises:
        SurgsimError: when a named body is not in ``spec``.
    """
    cfg = config or GraspConfig()
    for arg, body in (
        ("jaw_body", jaw_body),
        ("thread_body", thread_body),
        ("needle_body", needle_body),
    ):
        if spec.body(body) is None:
            raise SurgsimError(f"declare_grasp: {arg} {body!r} is not a body of the spec")
    solimp = [0.999, 0.9999, 0.0001, 0.5, 2.0]
    for suffix, kind, other in (
        ("grasp_thread", mujoco.mjtEq.mjEQ_CONNECT, thread_body),
        ("grasp_needle", mujoco.mjtEq.mjEQ_WELD, needle_body),
    ):
        spec.add_equality(
            name=f"{name}/{suffix}",
            type=kind,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=jaw_body,
            name2=other,
            active=False,
            solref=[cfg.timeconst, 1.0],
            solimp=solimp,
        )


class GraspState(NamedTuple):
    """What of a grasp lives outside ``data`` (see :meth:`Grasp.state`).

    Attributes:
        thread_vertex_body: the body the thread connect targets (``model.eq_obj2id``).
        thread_data: the connect's row of ``model.eq_data`` (its anchors, m).
        needle_data: the needle weld's row of ``model.eq_data`` (anchor, relative pose).
        was_closed: whether the jaws were closed at the last update (``None`` before any).
    """

    thread_vertex_body: int
    thread_data: np.ndarray
    needle_data: np.ndarray
    was_closed: bool | None


class Grasp:
    """The grasp of one gripper on the suture.

    Call :meth:`update` once per control step with the current model and data: it engages the
    grasp when the jaws go from open to closed with the thread or needle within
    ``config.tolerance`` of the tip site, and releases it when they open. :meth:`engage` and
    :meth:`release` do the same on demand.

    Args:
        model: the compiled scene (its equality targets are changed when engaging).
        name: the gripper's name, as given to :func:`declare_grasp`.
        tip_site: site at the centre of the jaws' grasp region, its y axis along the jaws'
            closing direction (a grasped thread is held on the plane midway between the jaws).
        jaw_joints: the jaw joints, each opening with positive angle from 0 (closed); their
            mean angle is the jaw opening (rad).
        thread_bodies: thread vertex bodies, in order along the thread.
        needle_site: the needle's grasp site (the needle is grasped when it is the nearer).
        jaw_geoms: geoms whose contacts are switched off while something is held (the
            constraint holds it; jaws pressing on a held thread fight the constraint and make
            the thread's solve ill-conditioned), unless ``config.keep_jaw_contacts``. Their
            collision bits are restored on release.
        config: tolerances; defaults to :class:`GraspConfig()`.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        name: str,
        tip_site: str,
        jaw_joints: tuple[str, ...],
        thread_bodies: tuple[str, ...],
        needle_site: str,
        jaw_geoms: tuple[str, ...] = (),
        config: GraspConfig | None = None,
    ) -> None:
        self.config = config or GraspConfig()
        self.name = name
        self._thread_eq = _id(model, mujoco.mjtObj.mjOBJ_EQUALITY, f"{name}/grasp_thread", "name")
        self._needle_eq = _id(model, mujoco.mjtObj.mjOBJ_EQUALITY, f"{name}/grasp_needle", "name")
        self._tip = _id(model, mujoco.mjtObj.mjOBJ_SITE, tip_site, "tip_site")
        if not jaw_joints:
            raise SurgsimError("Grasp: jaw_joints must name at least one joint")
        joints = [_id(model, mujoco.mjtObj.mjOBJ_JOINT, j, "jaw_joints") for j in jaw_joints]
        self._jaw_qpos = np.array([model.jnt_qposadr[j] for j in joints])
        self._bodies = np.array(
            [_id(model, mujoco.mjtObj.mjOBJ_BODY, b, "thread_bodies") for b in thread_bodies]
        )
        self._needle_site = _id(model, mujoco.mjtObj.mjOBJ_SITE, needle_site, "needle_site")
        self._jaw = int(model.eq_obj1id[self._thread_eq])
        self._needle = int(model.eq_obj2id[self._needle_eq])
        self._was_closed: bool | None = None
        self._geoms = np.array(
            [_id(model, mujoco.mjtObj.mjOBJ_GEOM, g, "jaw_geoms") for g in jaw_geoms], dtype=int
        )
        self._bits = (
            model.geom_contype[self._geoms].copy(),
            model.geom_conaffinity[self._geoms].copy(),
        )

    def opening(self, data: mujoco.MjData) -> float:
        """Mean jaw angle (rad), at least 0 (a jaw pressed past its closed limit counts as 0)."""
        return max(0.0, float(np.mean(data.qpos[self._jaw_qpos])))

    def is_closed(self, data: mujoco.MjData) -> bool:
        """Whether the jaws are closed (opening below ``config.closed_below``)."""
        return self.opening(data) < self.config.closed_below

    def held(self, model: mujoco.MjModel, data: mujoco.MjData) -> Held | None:
        """What the gripper holds now, read from ``data.eq_active``."""
        if data.eq_active[self._needle_eq]:
            return Held("needle", -1)
        if data.eq_active[self._thread_eq]:
            body = int(model.eq_obj2id[self._thread_eq])
            return Held("thread", int(np.nonzero(self._bodies == body)[0][0]))
        return None

    def update(self, model: mujoco.MjModel, data: mujoco.MjData) -> Held | None:
        """Engage on closing, release on opening; returns what is held afterwards."""
        closed = self.is_closed(data)
        if not closed:
            self.release(data, model)
        elif self._was_closed is False and self.held(model, data) is None:
            self.engage(model, data)
        self._was_closed = closed
        return self.held(model, data)

    def engage(self, model: mujoco.MjModel, data: mujoco.MjData) -> Held | None:
        """Grasp the needle or the nearest thread vertex within tolerance, holding it where it
        is relative to the jaw (a thread vertex is first moved onto the jaws' mid-plane).

        Returns what was grasped, or ``None`` if nothing was in reach. Needs ``data``
        kinematics to be current (after ``mj_forward`` or ``mj_step``)."""
        tip = data.site_xpos[self._tip]
        needle_dist = np.linalg.norm(data.site_xpos[self._needle_site] - tip)
        dists = np.linalg.norm(data.xpos[self._bodies] - tip, axis=1)
        nearest = int(np.argmin(dists))
        jaw_pos, jaw_mat = data.xpos[self._jaw], data.xmat[self._jaw].reshape(3, 3)
        if needle_dist <= self.config.tolerance and needle_dist <= dists[nearest]:
            needle_pos = data.xpos[self._needle]
            needle_mat = data.xmat[self._needle].reshape(3, 3)
            # Weld data: anchor on body2 (0), body2's pose in body1's frame, torque scale.
            relquat = np.zeros(4)
            mujoco.mju_mat2Quat(relquat, (jaw_mat.T @ needle_mat).ravel())
            model.eq_data[self._needle_eq, 0:3] = 0.0
            model.eq_data[self._needle_eq, 3:6] = jaw_mat.T @ (needle_pos - jaw_pos)
            model.eq_data[self._needle_eq, 6:10] = relquat
            model.eq_data[self._needle_eq, 10] = 1.0
            data.eq_active[self._needle_eq] = 1
            self._collide(model, False)
            return Held("needle", -1)
        if dists[nearest] <= self.config.tolerance:
            body = int(self._bodies[nearest])
            # Hold the thread midway between the jaw faces (the tip site's y axis is the closing
            # direction): a thread held against one face would be squeezed by its contact.
            closing = data.site_xmat[self._tip].reshape(3, 3)[:, 1]
            point = data.xpos[body] - np.dot(data.xpos[body] - tip, closing) * closing
            # Connect data: anchor in body1 (jaw) frame, anchor in body2 (vertex) frame.
            model.eq_obj2id[self._thread_eq] = body
            model.eq_data[self._thread_eq, 0:3] = jaw_mat.T @ (point - jaw_pos)
            model.eq_data[self._thread_eq, 3:6] = 0.0
            data.eq_active[self._thread_eq] = 1
            self._collide(model, False)
            return Held("thread", nearest)
        return None

    def release(self, data: mujoco.MjData, model: mujoco.MjModel | None = None) -> None:
        """Let go of whatever is held (and restore the jaws' contacts when ``model`` is given)."""
        data.eq_active[self._thread_eq] = 0
        data.eq_active[self._needle_eq] = 0
        if model is not None:
            self._collide(model, True)

    def _collide(self, model: mujoco.MjModel, on: bool) -> None:
        if on or self.config.keep_jaw_contacts:
            model.geom_contype[self._geoms] = self._bits[0]
            model.geom_conaffinity[self._geoms] = self._bits[1]
        else:
            model.geom_contype[self._geoms] = 0
            model.geom_conaffinity[self._geoms] = 0

    def state(self, model: mujoco.MjModel) -> GraspState:
        """The grasp's state kept in the model and in this object; with ``data``'s own state
        (``mujoco.mj_getState``, which holds ``eq_active``) it is all a checkpoint needs."""
        return GraspState(
            int(model.eq_obj2id[self._thread_eq]),
            model.eq_data[self._thread_eq].copy(),
            model.eq_data[self._needle_eq].copy(),
            self._was_closed,
        )

    def set_state(self, model: mujoco.MjModel, data: mujoco.MjData, state: GraspState) -> None:
        """Restore :meth:`state` after ``data``'s own state was restored: the equalities'
        targets and anchors, the jaws' collisions (off while something is held, as
        :meth:`engage` leaves them) and the open/closed memory that decides engaging."""
        model.eq_obj2id[self._thread_eq] = state.thread_vertex_body
        model.eq_data[self._thread_eq] = state.thread_data
        model.eq_data[self._needle_eq] = state.needle_data
        self._collide(model, self.held(model, data) is None)
        self._was_closed = state.was_closed

    def anchor_error(self, model: mujoco.MjModel, data: mujoco.MjData) -> float:
        """Distance between the grasped point and where the jaw holds it (m); 0 if nothing is
        held. This is the grasp's slip."""
        held = self.held(model, data)
        if held is None:
            return 0.0
        jaw_pos, jaw_mat = data.xpos[self._jaw], data.xmat[self._jaw].reshape(3, 3)
        if held.kind == "needle":
            target = jaw_pos + jaw_mat @ model.eq_data[self._needle_eq, 3:6]
            return float(np.linalg.norm(data.xpos[self._needle] - target))
        target = jaw_pos + jaw_mat @ model.eq_data[self._thread_eq, 0:3]
        return float(np.linalg.norm(data.xpos[self._bodies[held.vertex]] - target))


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str, arg: str) -> int:
    index = mujoco.mj_name2id(model, kind, name)
    if index < 0:
        raise SurgsimError(f"Grasp: {arg} {name!r} is not a {kind.name[6:].lower()} of the model")
    return index
