"""The suture: a knottable thread (MuJoCo 4 1D flexcomp) with a curved needle at its end.

The thread is a discrete elastic rod (bending and twist) with inextensible edges and
self-collision, built as a ``type="direct"`` flexcomp so that its rest shape is straight (along
the bite) while its start state follows the paper: the needle has pierced the tissue and been
pulled out, the thread passes through the tissue at the stitch, the short tail lies on the tissue
and the long end rises to the needle.

Vertex 0 is the free end of the tail; the last vertex is swaged into the needle. The vertices
buried in the bite (entry to exit) are held to the tissue body by ``connect`` equalities; the
needle is held to the last two vertices by two ``connect`` equalities, so it points along the
last edge and may roll about it.

The start shape cannot be the rest shape (a flex's rest shape is its compile-time shape, and a
curved rest shape would give the thread a memory), so it is set on the joints after compiling:
call :meth:`SutureHandles.set_start_state` on a fresh ``MjData``.

Collision bits (``contype``/``conaffinity``) used across surgsim: thread 1/1, tissue 2/3,
needle 2/2, instruments 4/1. A geom collides with the thread iff its ``conaffinity`` has bit 1.

Frames: the stitch frame has its origin on the tissue surface at the stitch, +z out of the tissue
and +x from the long end's exit towards the tail's exit. Units are SI (metres, kilograms).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from surgsim.errors import SurgsimError

__all__ = [
    "IMPRATIO",
    "INSTRUMENT_CONTACT",
    "NEEDLE_CONTACT",
    "SUTURE_XML",
    "THREAD_CONTACT",
    "TISSUE_CONTACT",
    "SutureConfig",
    "SutureHandles",
    "add_suture",
    "set_solver_options",
    "standalone_spec",
    "thread_flexcomp",
    "thread_points",
    "write_suture_xml",
]

# (contype, conaffinity) pairs of the collision convention in the module docstring.
THREAD_CONTACT = (1, 1)
TISSUE_CONTACT = (2, 3)
NEEDLE_CONTACT = (2, 2)
INSTRUMENT_CONTACT = (4, 1)

SUTURE_XML = Path(__file__).resolve().parents[2] / "models" / "suture" / "suture.xml"
_DENSE = 4000  # samples of the dense centre-line before resampling to vertices

#: Ratio of frictional to normal constraint impedance (MuJoCo's ``impratio``). MuJoCo's
#: friction is a soft constraint: at the default 1 a contact loaded below its Coulomb limit
#: still creeps. The thread over a capstan (``tests/test_friction.py``; Coulomb's limit is the
#: tension ratio exp(mu pi) = 2.57 for mu = 0.3), in 1 s: with the default pyramidal cone it
#: creeps 1.8 mm at ratio 2.0 and 13 mm at 2.4; with the elliptic cone and 100, 0.012 mm and
#: 0.18 mm, and above the limit it slides off as Coulomb friction does. A knot holds by
#: friction.
IMPRATIO = 100.0


def set_solver_options(spec: mujoco.MjSpec, timestep: float = 0.001) -> None:
    """The physics options every scene with the thread uses.

    The thread's discrete elastic rod needs the discrete integrator (flex elasticity is not
    integrated implicitly) and Newton's solver; friction uses the elliptic cone with
    :data:`IMPRATIO`, so that thread contacts obey Coulomb's limit instead of creeping.

    Args:
        spec: the spec to set (``spec.option``).
        timestep: physics timestep (s).
    """
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_DISCRETE
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO


@dataclass(frozen=True)
class SutureConfig:
    """Geometry and material of the suture (SI units).

    Attributes:
        length: thread length from tail end to needle swage (m).
        segments: number of thread edges (vertices = segments + 1).
        radius: thread radius used for contacts and drawing (m).
        mass: total thread mass (kg). Far heavier than a real suture (~0.02 g): the inextensible
            edges hold 1 N of tension only on vertices of about 0.25 g (measured; at 2 g in all
            the edge equalities give way near 0.6 N).
        weight_fraction: fraction of the thread's weight that gravity exerts (the rest is
            cancelled by ``gravcomp``), so the heavy thread sags like a light one.
        young: Young's modulus of the elastic rod (Pa).
        poisson: Poisson ratio of the rod (sets the twist stiffness).
        damping: flex damping coefficient of the rod's elasticity (s).
        edge_timeconst: ``solref`` time constant of the inextensible-edge equality (s). The
            steady stretch under 1 N grows with its square (measured at a 1 ms step: 0.24 % at
            1 ms, 0.9 % at 2 ms, 1.8 % at 3 ms), so it defaults to one timestep.
        contact_timeconst: ``solref`` time constant of thread contacts (s).
        contact_solimp: ``solimp`` (dmin, dmax, width) of thread contacts. MuJoCo's default
            (0.9, 0.95, 0.001) lets contacts sink about 1 mm, more than the 0.8 mm thread
            diameter, so a tied trefoil pulled at 1 N passed through itself and came undone
            (measured); with these stiff values it held (``tests/test_scoring_security.py``).
        friction: sliding friction of the thread.
        tail_length: free tail from the tissue to the tail end (m).
        bite_width: distance between the two exit points on the tissue surface (m).
        needle_length: arc length of the 3/8-circle needle (m).
        needle_wire_radius: radius of the needle wire (m).
        needle_density: density of the needle (kg/m^3).
        needle_offset: start position of the needle swage in the stitch frame (m), (3,).
        name: prefix of every element the suture adds (``<name>/...``).
    """

    length: float = 0.15
    segments: int = 80
    radius: float = 0.0004
    mass: float = 0.02
    weight_fraction: float = 0.1
    young: float = 1e6
    poisson: float = 0.3
    damping: float = 0.1
    edge_timeconst: float = 0.001
    contact_timeconst: float = 0.002
    contact_solimp: tuple[float, float, float] = (0.99, 0.999, 0.0001)
    friction: float = 0.3
    tail_length: float = 0.05
    bite_width: float = 0.006
    needle_length: float = 0.020
    needle_wire_radius: float = 0.0004
    needle_density: float = 8000.0
    needle_offset: tuple[float, float, float] = (-0.045, -0.02, 0.035)
    name: str = "suture"

    def __post_init__(self) -> None:
        positive = (
            "length",
            "radius",
            "mass",
            "young",
            "edge_timeconst",
            "contact_timeconst",
            "tail_length",
            "bite_width",
            "needle_length",
            "needle_wire_radius",
            "needle_density",
        )
        for field in positive:
            value = getattr(self, field)
            if not np.isfinite(value) or value <= 0:
                raise SurgsimError(f"SutureConfig.{field}: expected a positive number, got {value}")
        if not isinstance(self.segments, int) or self.segments < 8:
            raise SurgsimError(
                f"SutureConfig.segments: expected an integer >= 8, got {self.segments}"
            )
        if not 0.0 <= self.poisson < 0.5:
            raise SurgsimError(
                f"SutureConfig.poisson: expected 0 <= poisson < 0.5, got {self.poisson}"
            )
        if not 0.0 <= self.weight_fraction <= 1.0:
            raise SurgsimError(
                "SutureConfig.weight_fraction: expected a fraction in [0, 1], "
                f"got {self.weight_fraction}"
            )
        if self.damping < 0:
            raise SurgsimError(f"SutureConfig.damping: expected >= 0, got {self.damping}")
        if self.tail_length + 2 * self.bite_width >= self.length:
            raise SurgsimError(
                "SutureConfig.tail_length: tail and bite must be shorter than the thread "
                f"(tail {self.tail_length} m, bite {self.bite_width} m, length {self.length} m)"
            )
        if len(self.needle_offset) != 3 or not np.all(np.isfinite(self.needle_offset)):
            raise SurgsimError(
                f"SutureConfig.needle_offset: expected 3 finite numbers, got {self.needle_offset}"
            )
        imp = tuple(self.contact_solimp)
        if len(imp) != 3 or not 0 < imp[0] <= imp[1] < 1 or not imp[2] > 0:
            raise SurgsimError(
                "SutureConfig.contact_solimp: expected (dmin, dmax, width) with "
                f"0 < dmin <= dmax < 1 and width > 0, got {self.contact_solimp}"
            )
        if not self.name or "/" in self.name:
            raise SurgsimError(
                f"SutureConfig.name: expected a non-empty name without '/', got {self.name!r}"
            )

    @property
    def edge_length(self) -> float:
        """Rest length of one edge (m)."""
        return self.length / self.segments

    @property
    def needle_radius(self) -> float:
        """Radius of the needle's circle (m): a 3/8 circle of arc length ``needle_length``."""
        return self.needle_length / (0.75 * np.pi)


@dataclass(frozen=True, eq=False)
class SutureHandles:
    """Names and start state of a suture added to a spec.

    Attributes:
        config: the configuration it was built from.
        vertex_bodies: names of the thread's vertex bodies, tail end (index 0) to needle end.
        flex: name of the flex.
        needle_body: name of the needle body (free joint).
        needle_grasp_site: site on the needle where a needle holder grips it.
        needle_tip_site: site at the needle's point.
        held_vertices: indices of the vertices held to the tissue (entry to exit).
        anchor_equalities: names of the connect equalities holding them.
        tissue_body: name of the body they are held to.
        rest_points: (n, 3) vertex positions of the compiled (rest) shape, world frame (m).
        start_points: (n, 3) vertex positions of the start state, world frame (m).
        needle_start_pos: (3,) needle body position in the start state (m).
        needle_start_quat: (4,) needle body orientation (w, x, y, z) in the start state.
    """

    config: SutureConfig
    vertex_bodies: tuple[str, ...]
    flex: str
    needle_body: str
    needle_grasp_site: str
    needle_tip_site: str
    held_vertices: tuple[int, ...]
    anchor_equalities: tuple[str, ...]
    tissue_body: str
    rest_points: np.ndarray
    start_points: np.ndarray
    needle_start_pos: np.ndarray
    needle_start_quat: np.ndarray

    @property
    def tail_vertex(self) -> int:
        """Index of the free tail end."""
        return 0

    @property
    def needle_vertex(self) -> int:
        """Index of the vertex swaged into the needle."""
        return len(self.vertex_bodies) - 1

    def set_start_state(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Put the thread and needle of ``data`` in the start state and zero their velocities.

        Runs ``mj_forward`` afterwards. Other joints are left as they are.
        """
        for name, start, rest in zip(
            self.vertex_bodies, self.start_points, self.rest_points, strict=True
        ):
            body = model.body(name)
            adr = model.jnt_qposadr[body.jntadr[0]]
            dof = model.jnt_dofadr[body.jntadr[0]]
            # Three slide joints along the world axes: qpos is the displacement from rest.
            data.qpos[adr : adr + 3] = start - rest
            data.qvel[dof : dof + 3] = 0.0
        for k in range(model.nbody):
            name = model.body(k).name
            if name.startswith(f"{self.config.name}/thread_twist"):
                adr = model.jnt_qposadr[model.body_jntadr[k]]
                data.qpos[adr] = 0.0
                data.qvel[model.jnt_dofadr[model.body_jntadr[k]]] = 0.0
        needle = model.body(self.needle_body)
        adr = model.jnt_qposadr[needle.jntadr[0]]
        dof = model.jnt_dofadr[needle.jntadr[0]]
        data.qpos[adr : adr + 3] = self.needle_start_pos
        data.qpos[adr + 3 : adr + 7] = self.needle_start_quat
        data.qvel[dof : dof + 6] = 0.0
        mujoco.mj_forward(model, data)


def thread_points(model: mujoco.MjModel, data: mujoco.MjData, handles: SutureHandles) -> np.ndarray:
    """Current thread vertex positions, tail end first: (n, 3) in metres (world frame)."""
    ids = [model.body(name).id for name in handles.vertex_bodies]
    return data.xpos[ids].copy()


def _quat_from_matrix(mat: np.ndarray) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(mat, dtype=float).ravel())
    return quat


def _frame(x_axis: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Rotation matrix (3, 3) with columns x, y, z: x along ``x_axis``, z as close to ``up``."""
    x = x_axis / np.linalg.norm(x_axis)
    z = up - np.dot(up, x) * x
    if np.linalg.norm(z) < 1e-9:
        z = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        z = z - np.dot(z, x) * x
    z /= np.linalg.norm(z)
    return np.stack([x, np.cross(z, x), z], axis=1)


def _resample(dense: np.ndarray, count: int, total: float) -> np.ndarray:
    """Points at equal arc length along a dense polyline: (count, 3)."""
    seg = np.linalg.norm(np.diff(dense, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s *= total / s[-1]
    targets = np.linspace(0.0, total, count)
    return np.stack([np.interp(targets, s, dense[:, k]) for k in range(3)], axis=1)


def _bite(cfg: SutureConfig, n: int) -> np.ndarray:
    """The bite from the tail's exit (+x) to the long end's exit (-x): (n, 3).

    The part of the thread buried in the tissue is drawn on the surface: a tissue geom cannot be
    entered, and these vertices are held to the tissue body by equalities anyway.
    """
    u = np.linspace(0.0, 1.0, n)
    x = cfg.bite_width / 2 * (1 - 2 * u)
    return np.stack([x, np.zeros(n), np.full(n, cfg.radius)], axis=1)


def _smooth(points: np.ndarray, window: int) -> np.ndarray:
    """Moving average along a dense polyline with its end points kept: (n, 3)."""
    padded = np.concatenate(
        [np.repeat(points[:1], window, 0), points, np.repeat(points[-1:], window, 0)]
    )
    kernel = np.ones(2 * window + 1) / (2 * window + 1)
    out = np.stack([np.convolve(padded[:, k], kernel, mode="valid") for k in range(3)], axis=1)
    out[0], out[-1] = points[0], points[-1]
    return out


def _polyline_length(points: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def _long_end(cfg: SutureConfig, start: np.ndarray, length: float) -> np.ndarray:
    """Start shape of the long end in the stitch frame: (_DENSE, 3).

    The slack lies on the tissue in a bulging curve from the exit to the point under the needle,
    then the thread rises to the needle swage at ``cfg.needle_offset``; corners are rounded by a
    moving average, and the bulge is found by bisection so the arc length is ``length``.
    """
    end = np.asarray(cfg.needle_offset, dtype=float)
    ground = np.array([end[0], end[1], cfg.radius])
    flat = ground - start
    flat[2] = 0.0
    if np.linalg.norm(flat) < 4 * cfg.edge_length:
        raise SurgsimError(
            "SutureConfig.needle_offset: the needle must be at least "
            f"{4 * cfg.edge_length:.4f} m from the tissue exit in the tissue plane, got {end}"
        )
    middle = 0.5 * (start + ground)
    side = np.array([-flat[1], flat[0], 0.0]) / np.linalg.norm(flat)
    if np.dot(side, middle) < 0:  # bulge away from the stitch, where the knot is tied
        side = -side
    n_flat, n_rise = (3 * _DENSE) // 4, _DENSE - (3 * _DENSE) // 4
    u = np.linspace(0.0, 1.0, n_flat)[:, None]
    v = np.linspace(0.0, 1.0, n_rise + 1)[1:, None]

    def shape(bulge: float) -> np.ndarray:
        control = middle + bulge * side
        ground_path = (1 - u) ** 2 * start + 2 * (1 - u) * u * control + u**2 * ground
        rise_path = ground + v * (end - ground)
        return _smooth(np.concatenate([ground_path, rise_path]), _DENSE // 20)

    if _polyline_length(shape(0.0)) > length:
        raise SurgsimError(
            f"SutureConfig.needle_offset: the needle at {end} is too far from the tissue exit for "
            f"a long end of {length:.4f} m; move it closer"
        )
    lo, hi = 0.0, length
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if _polyline_length(shape(mid)) < length:
            lo = mid
        else:
            hi = mid
    return shape(0.5 * (lo + hi))


def _needle_arc(cfg: SutureConfig, n: int) -> np.ndarray:
    """Needle centre-line in the needle frame: swage at the origin, +x along the thread's
    direction at the swage, bending towards +y; (n, 3)."""
    phi = np.linspace(0.0, 0.75 * np.pi, n)
    r = cfg.needle_radius
    return np.stack([r * np.sin(phi), r * (1 - np.cos(phi)), np.zeros(n)], axis=1)


def _shapes(cfg: SutureConfig) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """Rest and start vertex positions in the stitch frame, and the held vertex indices."""
    nb = _DENSE // 4
    bite = _bite(cfg, nb)
    bite_len = float(np.sum(np.linalg.norm(np.diff(bite, axis=0), axis=1)))
    long_len = cfg.length - cfg.tail_length - bite_len
    tail = np.zeros((nb, 3))
    tail[:, 0] = np.linspace(cfg.bite_width / 2 + cfg.tail_length, cfg.bite_width / 2, nb)
    tail[:, 2] = cfg.radius
    exit_point = bite[-1]
    rest_long = np.zeros((_DENSE, 3))
    rest_long[:, 0] = np.linspace(exit_point[0], exit_point[0] - long_len, _DENSE)
    rest_long[:, 2] = cfg.radius
    start_long = _long_end(cfg, exit_point, long_len)
    n = cfg.segments + 1
    pieces = []
    for long in (rest_long, start_long):
        lengths = [cfg.tail_length, bite_len, long_len]
        pieces.append(_resample_piecewise([tail, bite, long], lengths, n))
    s = np.linspace(0.0, cfg.length, n)
    eps = 1e-9
    held = tuple(
        int(k)
        for k in np.nonzero((s >= cfg.tail_length - eps) & (s <= cfg.tail_length + bite_len + eps))[
            0
        ]
    )
    if len(held) < 2:
        raise SurgsimError(
            f"SutureConfig.bite_width: the bite must span at least one edge "
            f"({cfg.edge_length:.4f} m), got {cfg.bite_width} m"
        )
    return pieces[0], pieces[1], held


def _resample_piecewise(pieces: list[np.ndarray], lengths: list[float], n: int) -> np.ndarray:
    """Resample consecutive dense polylines to ``n`` points at equal arc length.

    Each piece's own chord lengths are scaled to its true ``lengths`` entry, so two shapes made
    of pieces with equal lengths (rest and start) give each vertex the same arc length s.
    """
    s_parts, p_parts = [], []
    offset = 0.0
    for k, (piece, length) in enumerate(zip(pieces, lengths, strict=True)):
        chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(piece, axis=0), axis=1))])
        s_local = offset + chord * (length / chord[-1])
        first = 0 if k == 0 else 1  # the first point of each later piece repeats the last one
        s_parts.append(s_local[first:])
        p_parts.append(piece[first:])
        offset += length
    s_all = np.concatenate(s_parts)
    dense = np.concatenate(p_parts)
    targets = np.linspace(0.0, offset, n)
    return np.stack([np.interp(targets, s_all, dense[:, k]) for k in range(3)], axis=1)


def _to_world(points: np.ndarray, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
    return points @ rot.T + pos


def thread_flexcomp(config: SutureConfig, points: np.ndarray, selfcollide: str = "auto") -> str:
    """The thread's MJCF ``<flexcomp name="thread">``: a chain of edges through ``points``.

    Args:
        config: the thread's geometry and material (elasticity, inextensible edges, contact).
        points: (n, 3) vertex positions (m); they are the rest shape.
        selfcollide: the flex's ``selfcollide`` (``"none"`` for a thread that cannot meet itself).

    Returns:
        The element as text; its vertex bodies are ``thread_0 .. thread_<n-1>``.
    """
    cfg = config
    pts = np.asarray(points, dtype=float)
    ct, ca = THREAD_CONTACT
    return f"""<flexcomp name="thread" type="direct" dim="1" radius="{cfg.radius}" mass="{cfg.mass}"
            rgba="0.15 0.25 0.75 1"
            point="{" ".join(f"{v:.9g}" for v in pts.ravel())}"
            element="{" ".join(f"{k} {k + 1}" for k in range(len(pts) - 1))}">
    <elasticity young="{cfg.young}" poisson="{cfg.poisson}" damping="{cfg.damping}"/>
    <edge equality="true" solimp="0.999 0.9999 0.0001" solref="{cfg.edge_timeconst} 1"/>
    <contact selfcollide="{selfcollide}" contype="{ct}" conaffinity="{ca}" condim="3"
             friction="{cfg.friction}" solref="{cfg.contact_timeconst} 1"
             solimp="{" ".join(f"{v:g}" for v in cfg.contact_solimp)}"/>
  </flexcomp>"""


def add_suture(
    spec: mujoco.MjSpec,
    *,
    stitch_pos: np.ndarray,
    stitch_quat: np.ndarray,
    tissue_body: str,
    config: SutureConfig | None = None,
) -> SutureHandles:
    """Add the thread and needle to ``spec`` in the paper's start state.

    Args:
        spec: the scene being built; gets a flexcomp thread, a needle body with a free joint,
            and connect equalities (bite to tissue, needle to thread), all named ``<name>/...``.
        stitch_pos: (3,) stitch point on the tissue surface, world frame (m).
        stitch_quat: (4,) stitch frame orientation (w, x, y, z): +z out of the tissue, +x from the
            long end's exit to the tail's exit.
        tissue_body: name of the body in ``spec`` that the bite is held to.
        config: suture geometry and material; defaults to :class:`SutureConfig()`.

    Returns:
        The names of what was added and the start state (apply it with
        :meth:`SutureHandles.set_start_state` after compiling).

    Raises:
        SurgsimError: on a malformed pose, an unknown tissue body or a name clash.
    """
    cfg = config or SutureConfig()
    pos = np.asarray(stitch_pos, dtype=float)
    quat = np.asarray(stitch_quat, dtype=float)
    if pos.shape != (3,) or not np.all(np.isfinite(pos)):
        raise SurgsimError(f"add_suture: stitch_pos must be 3 finite numbers, got {stitch_pos!r}")
    if quat.shape != (4,) or not np.all(np.isfinite(quat)) or np.linalg.norm(quat) < 1e-9:
        raise SurgsimError(
            f"add_suture: stitch_quat must be a nonzero (w, x, y, z), got {stitch_quat!r}"
        )
    quat = quat / np.linalg.norm(quat)
    if spec.body(tissue_body) is None:
        raise SurgsimError(f"add_suture: tissue_body {tissue_body!r} is not a body of the spec")
    if spec.body(f"{cfg.name}/needle") is not None:
        raise SurgsimError(f"add_suture: the spec already has a suture named {cfg.name!r}")
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    rot = rot.reshape(3, 3)

    rest_local, start_local, held = _shapes(cfg)
    rest = _to_world(rest_local, pos, rot)
    start = _to_world(start_local, pos, rot)
    n = cfg.segments + 1

    child = mujoco.MjSpec.from_string(
        f"<mujoco><worldbody>{thread_flexcomp(cfg, rest)}</worldbody></mujoco>"
    )
    prefix = f"{cfg.name}/"
    spec.attach(child, frame=spec.worldbody.add_frame(), prefix=prefix)
    vertex_bodies = tuple(f"{prefix}thread_{k}" for k in range(n))
    for body in vertex_bodies:
        spec.body(body).gravcomp = 1.0 - cfg.weight_fraction

    # Needle: its frame at rest is aligned with the rest shape's last edge so that the connect
    # anchors computed by the compiler (at qpos0 = rest) are exact.
    # Both frames are made in the stitch frame and turned with it, so a tilted or turned tissue
    # starts the needle as the level one does, turned. The start edge is along the tissue's
    # normal, where _frame falls back on a fixed axis; made in the world, that axis (and so the
    # needle's roll on its thread, and where it falls once put down) did not turn with the
    # tissue. The edges are the world points' turned back, so the untilted scene is unchanged.
    up = np.array([0.0, 0.0, 1.0])
    rest_frame = rot @ _frame(rot.T @ (rest[-1] - rest[-2]), up)
    start_frame = rot @ _frame(rot.T @ (start[-1] - start[-2]), up)
    needle = spec.worldbody.add_body(
        name=f"{prefix}needle", pos=rest[-1], quat=_quat_from_matrix(rest_frame)
    )
    needle.add_freejoint(name=f"{prefix}needle")
    arc = _needle_arc(cfg, 7)
    nct, nca = NEEDLE_CONTACT
    for k in range(len(arc) - 1):
        needle.add_geom(
            name=f"{prefix}needle_{k}",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=np.concatenate([arc[k], arc[k + 1]]),
            size=[cfg.needle_wire_radius, 0, 0],
            density=cfg.needle_density,
            contype=nct,
            conaffinity=nca,
            rgba=[0.75, 0.75, 0.8, 1.0],
        )
    grasp_point = _needle_arc(cfg, 11)[4]  # 40 % of the arc from the swage
    needle.add_site(name=f"{prefix}needle_grasp", pos=grasp_point, size=[0.0006, 0, 0])
    needle.add_site(name=f"{prefix}needle_tip", pos=arc[-1], size=[0.0005, 0, 0])

    for k, offset in ((n - 1, 0.0), (n - 2, -cfg.edge_length)):
        spec.add_equality(
            name=f"{prefix}swage_{k}",
            type=mujoco.mjtEq.mjEQ_CONNECT,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=f"{prefix}needle",
            name2=vertex_bodies[k],
            data=np.concatenate([[offset, 0.0, 0.0], np.zeros(9)]),
            solref=[cfg.edge_timeconst, 1.0],
            solimp=[0.999, 0.9999, 0.0001, 0.5, 2.0],
        )
    anchors = []
    for k in held:
        name = f"{prefix}anchor_{k}"
        spec.add_equality(
            name=name,
            type=mujoco.mjtEq.mjEQ_CONNECT,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=vertex_bodies[k],
            name2=tissue_body,
            data=np.zeros(12),
            solref=[cfg.edge_timeconst, 1.0],
            solimp=[0.999, 0.9999, 0.0001, 0.5, 2.0],
        )
        anchors.append(name)
    return SutureHandles(
        config=cfg,
        vertex_bodies=vertex_bodies,
        flex=f"{prefix}thread",
        needle_body=f"{prefix}needle",
        needle_grasp_site=f"{prefix}needle_grasp",
        needle_tip_site=f"{prefix}needle_tip",
        held_vertices=held,
        anchor_equalities=tuple(anchors),
        tissue_body=tissue_body,
        rest_points=rest,
        start_points=start,
        needle_start_pos=start[-1].copy(),
        needle_start_quat=_quat_from_matrix(start_frame),
    )


def standalone_spec(config: SutureConfig | None = None) -> tuple[mujoco.MjSpec, SutureHandles]:
    """The suture alone on a tissue pad (stitch at the world origin, 1 ms discrete steps)."""
    spec = mujoco.MjSpec()
    spec.modelname = "suture"
    spec.compiler.degree = False
    set_solver_options(spec)
    spec.stat.center = [0.0, 0.0, 0.02]
    spec.stat.extent = 0.15
    spec.worldbody.add_light(name="top", pos=[0, -0.3, 0.6], dir=[0, 0.45, -1])
    tissue = spec.worldbody.add_body(name="tissue")
    ct, ca = TISSUE_CONTACT
    tissue.add_geom(
        name="tissue_pad",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[0, 0, -0.005],
        size=[0.06, 0.06, 0.005],
        contype=ct,
        conaffinity=ca,
        rgba=[0.85, 0.55, 0.5, 1],
    )
    handles = add_suture(
        spec,
        stitch_pos=np.zeros(3),
        stitch_quat=np.array([1.0, 0, 0, 0]),
        tissue_body="tissue",
        config=config,
    )
    return spec, handles


def write_suture_xml(path: Path = SUTURE_XML, config: SutureConfig | None = None) -> str:
    """Write :func:`standalone_spec` as MJCF with a ``start`` keyframe; returns the XML text."""
    spec, handles = standalone_spec(config)
    model = spec.compile()
    data = mujoco.MjData(model)
    handles.set_start_state(model, data)
    spec.add_key(name="start", qpos=data.qpos.copy())
    text = spec.to_xml()
    Path(path).write_text(text)
    return text
