"""Loop length, tightness, knot security under pull, and safety monitoring.

The physical tests build a small MJCF scene here: a fixed tissue body and a 1D flexcomp
thread (discrete elastic rod, inextensible edges, self-collision; design.md) whose bite
vertices are held to the tissue by connect equalities, tied in a trefoil above it.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from surgsim.errors import SurgsimError
from surgsim.scoring import score_knot
from surgsim.scoring.curves import open_thread, torus_knot
from surgsim.scoring.loop import LoopSpec, measure_loop, tightness
from surgsim.scoring.safety import ForceProbe, PortProbe, SafetyMonitor
from surgsim.scoring.security import SecurityConfig, measure_security, still_tied

RADIUS = 0.0005  # m, thread radius
CONTACT = 2.6 * RADIUS


def equal_chords(dense: np.ndarray, step: float) -> np.ndarray:
    """Vertices along a dense polyline with every chord exactly ``step`` long (bisection),
    so the thread starts with its rest edge lengths."""
    out = [dense[0]]
    cur = dense[0]
    i = 0
    while True:
        while i < len(dense) - 1 and np.linalg.norm(dense[i + 1] - cur) < step:
            i += 1
        if i >= len(dense) - 1:
            return np.array(out)
        a, b = dense[i], dense[i + 1]
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if np.linalg.norm(a + mid * (b - a) - cur) < step else (lo, mid)
        cur = a + hi * (b - a)
        out.append(cur)


def tied_thread(knotted: bool, size: float = 0.004, step: float = 0.002) -> np.ndarray:
    """A thread tied above the tissue (top at z = 0) with its loop dipping into it.

    The knot is a trefoil (or, unknotted, an oval) in the vertical xz plane, 1.5 sizes
    above the tissue; its bottom lobe is pulled down to z = -4 mm to form the loop through
    the bite, and the curve is cut open at the upper-right lobe with 30 mm tails.
    """
    n = 3000
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    if knotted:
        c = torus_knot(2, 3, n=n, radius=size)
    else:
        c = np.column_stack([size * np.cos(t), size * np.sin(t), 0.3 * size * np.sin(2 * t)])
    c = c @ np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # lobe t=0 -> -y
    c = np.column_stack([c[:, 0], c[:, 2], c[:, 1]])  # y -> world z
    c[:, 2] += 1.5 * size + 0.0012
    dip = np.exp(-0.5 * (np.angle(np.exp(1j * t)) / 0.35) ** 2)
    c[:, 2] -= dip * (c[:, 2].min() + 0.004)
    k = int(np.argmin(np.abs(t - 2.0 * np.pi / 3.0)))
    return equal_chords(open_thread(c, cut=k, tail_length=0.03 / size, tail_points=200), step)


def build(
    points: np.ndarray, mass: float = 0.05
) -> tuple[mujoco.MjModel, mujoco.MjData, list[int], tuple[int, int]]:
    """Compile the thread (straight rest shape) and set it to ``points``; returns model,
    data, vertex body ids and the bite (vertices below the tissue surface)."""
    n = len(points)
    step = float(np.linalg.norm(np.diff(points, axis=0), axis=1).mean())
    rest = np.column_stack([np.arange(n) * step, np.zeros(n), np.full(n, 0.2)])
    bite = np.nonzero(points[:, 2] < 0)[0]
    anchors = "".join(
        f'<connect name="anchor_{k}" body1="thread_{k}" body2="tissue" anchor="0 0 0" '
        f'solref="0.001 1" solimp="0.999 0.9999 0.0001"/>'
        for k in bite
    )
    xml = f"""<mujoco>
  <option timestep="0.001" integrator="discrete" solver="Newton" cone="elliptic" gravity="0 0 0"/>
  <worldbody>
    <body name="tissue" pos="0 0 -0.005">
      <geom name="tissue" type="box" size="0.03 0.03 0.005" contype="2" conaffinity="2"/>
    </body>
    <flexcomp name="thread" type="direct" dim="1" radius="{RADIUS}" mass="{mass}"
        point="{" ".join(f"{v:.9g}" for v in rest.ravel())}"
        element="{" ".join(f"{k} {k + 1}" for k in range(n - 1))}">
      <elasticity young="5e7" poisson="0.3" damping="0"/>
      <edge equality="true" solimp="0.999 0.9999 0.0001" solref="0.001 1"/>
      <contact selfcollide="auto" contype="1" conaffinity="1" condim="3" friction="0.3"
          solref="0.002 1" solimp="0.99 0.999 0.0001"/>
    </flexcomp>
  </worldbody>
  <equality>{anchors}</equality>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    tissue = model.body("tissue").id
    for j, k in enumerate(bite):  # hold each bite vertex where the tied shape has it
        model.eq_data[j, 3:6] = points[k] - model.body_pos[tissue]
    data = mujoco.MjData(model)
    bodies = [model.body(f"thread_{k}").id for k in range(n)]
    for k, b in enumerate(bodies):
        adr = model.jnt_qposadr[model.body_jntadr[b]]
        data.qpos[adr : adr + 3] = points[k] - rest[k]
    mujoco.mj_forward(model, data)
    return model, data, bodies, (int(bite[0]), int(bite[-1]))


def legs(
    height: float, half_width: float, offset: float, n: int = 400
) -> tuple[np.ndarray, tuple[int, int]]:
    """Two straight legs, in the parallel planes y = -offset/2 and y = +offset/2, from the
    exits (-half_width, -offset/2, 0) and (half_width, offset/2, 0) up to x = 0 at
    ``height``, where they pass each other at distance ``offset``; joined by a bite 2 mm
    under the surface; tails straight on from the tops. Returns points and the bite."""
    g = offset / 2
    top0, top1 = np.array([0.0, -g, height]), np.array([0.0, g, height])
    a, b = np.array([-half_width, -g, 0.0]), np.array([half_width, g, 0.0])
    s = np.linspace(0.0, 1.0, n, endpoint=False)[:, None]
    tail0 = top0 + (1 - s) * np.array([0.01, 0.0, 0.02])  # comes down to top0
    leg0 = top0 + s * (a - top0)
    down = np.array([0.0, 0.0, -0.002])
    bite = np.array([a, a + down, b + down, b])
    leg1 = b + s[1:] * (top1 - b)
    tail1 = top1 + s * np.array([-0.01, 0.0, 0.02])
    return np.vstack([tail0, leg0, bite, leg1, tail1]), (2 * n, 2 * n + 3)


def test_loop_of_two_straight_legs_matches_the_analytic_length() -> None:
    h, w, gap = 0.01, 0.003, 0.0008
    pts, bite = legs(h, w, gap)
    loop = LoopSpec(bite=bite, contact_distance=CONTACT)
    m = measure_loop(pts, loop)
    assert m.found
    # Seen along y the legs form a V of half-angle theta; a point s below the top of one
    # leg lies sqrt((s sin 2 theta)^2 + gap^2) from the other leg, which equals the
    # contact distance at s* on each leg.
    theta = np.arctan2(w, h)
    s_star = np.sqrt(CONTACT**2 - gap**2) / np.sin(2 * theta)
    leg = np.hypot(w, h)
    exits = np.hypot(2 * w, gap)
    bite_len = 0.002 + exits + 0.002
    expected = 2 * (leg - s_star) + bite_len
    assert m.length == pytest.approx(expected, abs=1e-7)
    t = tightness(pts, loop)
    assert t.minimal_length == pytest.approx(bite_len + exits, abs=1e-12)
    assert t.slack == pytest.approx(expected - bite_len - exits, abs=1e-7)


def test_loop_moves_with_the_knot() -> None:
    loop_of = {}
    for h in (0.006, 0.010):
        pts, bite = legs(h, 0.003, 0.0008)
        loop_of[h] = measure_loop(pts, LoopSpec(bite=bite, contact_distance=CONTACT)).length
    # raising the meeting point by 4 mm lengthens each leg by the hypotenuse difference
    grow = 2 * (np.hypot(0.003, 0.010) - np.hypot(0.003, 0.006))
    # and s* shrinks with the wider V of the lower meeting point
    s_star = [
        np.sqrt(CONTACT**2 - 0.0008**2) / np.sin(2 * np.arctan2(0.003, h)) for h in (0.006, 0.010)
    ]
    assert loop_of[0.010] - loop_of[0.006] == pytest.approx(
        grow - 2 * (s_star[1] - s_star[0]), abs=1e-7
    )


def test_no_knot_no_loop() -> None:
    pts, bite = legs(0.01, 0.003, 0.004)  # the legs never come within contact
    m = measure_loop(pts, LoopSpec(bite=bite, contact_distance=CONTACT))
    assert not m.found and np.isnan(m.length)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"bite": (5, 5), "contact_distance": 0.001}, "LoopSpec.bite"),
        ({"bite": (-1, 5), "contact_distance": 0.001}, "LoopSpec.bite"),
        ({"bite": (1, 5), "contact_distance": 0.0}, "LoopSpec.contact_distance"),
        (
            {"bite": (1, 5), "contact_distance": 0.001, "min_separation": 0.0},
            "LoopSpec.min_separation",
        ),
    ],
)
def test_bad_loop_spec(kwargs: dict, message: str) -> None:
    with pytest.raises(SurgsimError, match=message):
        LoopSpec(**kwargs)


def test_loop_bad_points() -> None:
    loop = LoopSpec(bite=(2, 4), contact_distance=0.001)
    with pytest.raises(SurgsimError, match="expected shape"):
        measure_loop(np.zeros((10, 2)), loop)
    with pytest.raises(SurgsimError, match="NaN or inf"):
        measure_loop(np.full((10, 3), np.nan), loop)
    with pytest.raises(SurgsimError, match="must leave thread beyond it"):
        measure_loop(np.random.default_rng(0).normal(size=(5, 3)), loop)


@pytest.mark.slow
def test_tied_trefoil_holds_a_ramped_1n_pull() -> None:
    pts = tied_thread(knotted=True)
    assert score_knot(pts).knot_type == "3_1*"
    model, data, bodies, bite = build(pts)
    qpos0 = data.qpos.copy()
    report = measure_security(model, data, bodies, LoopSpec(bite=bite, contact_distance=CONTACT))
    assert np.array_equal(data.qpos, qpos0)  # ran on a copy
    assert report.knot_before == report.knot_after == "3_1*"
    assert report.held
    assert not report.diverged
    assert report.duration == pytest.approx(4.0)
    # the loose knot's strands touch only once cinched (no loop before the pull)
    assert np.isnan(report.loop_before) and np.isnan(report.cinch)
    # cinched down to about the bite's minimal loop (nothing in this scene stops the knot
    # sinking into the tissue, so it may end a little shorter), slipping under 1 mm
    minimal = tightness(pts, LoopSpec(bite=bite, contact_distance=CONTACT)).minimal_length
    assert 0.5 * minimal < report.loop_after < 1.5 * minimal
    assert report.slip <= 0.001


@pytest.mark.slow
def test_unknot_comes_undone_and_is_not_held() -> None:
    pts = tied_thread(knotted=False)
    assert score_knot(pts).knot_type == "0_1"
    model, data, bodies, bite = build(pts)
    report = measure_security(model, data, bodies, LoopSpec(bite=bite, contact_distance=CONTACT))
    assert report.knot_after == "0_1"
    assert not report.held


def test_security_bad_input() -> None:
    model, data, bodies, _ = build(tied_thread(knotted=False))
    loop = LoopSpec(bite=(3, 5), contact_distance=CONTACT)
    with pytest.raises(SurgsimError, match="no body named 'nope'"):
        measure_security(model, data, ["nope", 1, 2, 3], loop)
    with pytest.raises(SurgsimError, match="at least 4 vertex bodies"):
        measure_security(model, data, bodies[:3], loop)
    with pytest.raises(SurgsimError, match="direction: expected 3 finite numbers"):
        measure_security(model, data, bodies, loop, direction=np.array([1.0, np.nan, 0.0]))
    for kwargs, message in (
        ({"force": 0.0}, "SecurityConfig.force"),
        ({"ramp_time": 0.0}, "SecurityConfig.ramp_time"),
        ({"hold_time": -1.0}, "SecurityConfig.hold_time"),
        ({"slip_tolerance": -0.001}, "SecurityConfig.slip_tolerance"),
    ):
        with pytest.raises(SurgsimError, match=message):
            SecurityConfig(**kwargs)


def test_safety_monitor_reads_resting_weights_and_contacts() -> None:
    xml = """<mujoco>
  <option timestep="0.001" gravity="0 0 -9.81"/>
  <worldbody>
    <geom name="tissue" type="box" size="0.05 0.05 0.005" pos="0 0 -0.005"/>
    <geom name="port" type="box" size="0.01 0.01 0.005" pos="0.2 0 -0.005"/>
    <geom name="rib" type="box" size="0.01 0.01 0.005" pos="-0.2 0 -0.005"/>
    <body name="weight" pos="0 0 0.02"><freejoint/>
      <geom type="box" size="0.01 0.01 0.01" mass="0.3"/></body>
    <body name="shaft" pos="0.2 0 0.02"><freejoint/>
      <geom type="box" size="0.005 0.005 0.01" mass="0.1"/></body>
    <body name="tool" pos="-0.2 0 0.05"><freejoint/>
      <geom name="jaw" type="box" size="0.005 0.005 0.01" mass="0.05"/></body>
  </worldbody>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    monitor = SafetyMonitor(
        model,
        tissue=ForceProbe("tissue", geoms=("tissue",)),
        trocars=(ForceProbe("port0", geoms=("port",)),),
        instrument_geoms=("jaw",),
        ribcage_geoms=("rib",),
    )
    for _ in range(1500):
        mujoco.mj_step(model, data)
        monitor.update(data)
    # settled: the last step's forces are the weights; peaks include the landing impact
    g = 9.81
    settled = SafetyMonitor(
        model,
        tissue=ForceProbe("tissue", geoms=("tissue",)),
        trocars=(ForceProbe("port0", geoms=("port",)),),
    )
    settled.update(data)
    now = settled.report()
    assert now.peak_tissue_force == pytest.approx(0.3 * g, rel=0.01)
    assert dict(now.peak_trocar_forces)["port0"] == pytest.approx(0.1 * g, rel=0.01)
    rep = monitor.report()
    assert rep.steps == 1500
    assert rep.peak_tissue_force >= 0.3 * g * 0.99
    assert rep.ribcage_contact and rep.ribcage_contact_steps > 0
    assert 0.05 < rep.first_ribcage_contact_time < 0.2  # a 3 cm fall takes 0.08 s
    assert rep.peak_ribcage_force >= 0.05 * g * 0.99
    assert not rep.within(tissue_limit=100.0, trocar_limit=100.0)  # touched the ribcage


def test_safety_tissue_force_from_bite_anchors_equals_one_sided_pull() -> None:
    # a straight thread dipping through the bite; only one end is pulled, along the thread
    x = np.linspace(-0.08, 0.08, 4000)
    dense = np.column_stack([x, np.zeros_like(x), 0.001 - 0.002 * np.exp(-0.5 * (x / 0.002) ** 2)])
    model, data, bodies, bite = build(equal_chords(dense, 0.004))
    anchors = [f"anchor_{k}" for k in range(bite[0], bite[1] + 1)]
    probe = ForceProbe("tissue", geoms=("tissue",), equalities=anchors, body="tissue")
    for k in range(1500):
        data.xfrc_applied[bodies[-1], :3] = [0.5 * min(1.0, k / 500), 0.0, 0.0]
        mujoco.mj_step(model, data)
    monitor = SafetyMonitor(model, tissue=probe)
    monitor.update(data)
    # at rest the anchors carry the whole 0.5 N into the tissue
    assert monitor.report().peak_tissue_force == pytest.approx(0.5, rel=0.01)


def test_safety_bad_names() -> None:
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><geom name="a" size="0.1"/></worldbody></mujoco>'
    )
    with pytest.raises(SurgsimError, match=r"tissue\.geoms: no geom named 'b'"):
        SafetyMonitor(model, tissue=ForceProbe("tissue", geoms=("b",)))
    with pytest.raises(SurgsimError, match="names must be unique"):
        SafetyMonitor(model, tissue=ForceProbe("t"), trocars=(ForceProbe("p"), ForceProbe("p")))
    with pytest.raises(SurgsimError, match=r"ribcage_geoms: expected names or ids in \[0, 1\)"):
        SafetyMonitor(model, tissue=ForceProbe("t"), ribcage_geoms=(5,))


def test_port_probe_offset_and_wall_force() -> None:
    xml = """<mujoco>
  <option gravity="0 0 0"/>
  <worldbody>
    <site name="port" pos="0 0 0"/>
    <body name="shaft" pos="0.002 0 0"><joint name="slide" type="slide" axis="1 0 0"/>
      <geom type="capsule" size="0.004" fromto="0 0 -0.1 0 0 0.2" contype="0" conaffinity="0"/>
      <site name="top" pos="0 0 0.2"/><site name="end" pos="0 0 -0.1"/>
    </body>
  </worldbody>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    monitor = SafetyMonitor(
        model,
        tissue=ForceProbe("tissue"),
        ports=(
            PortProbe("p0", port_site="port", shaft_sites=("top", "end"), stiffness=100.0),
            PortProbe("p1", port_site="port", shaft_sites=("top", "end")),
        ),
    )
    for offset in (0.002, -0.003, 0.001):
        data.qpos[0] = offset - 0.002  # the shaft axis passes |offset| from the port point
        mujoco.mj_forward(model, data)
        monitor.update(data)
    rep = monitor.report()
    assert dict(rep.peak_port_offsets) == pytest.approx({"p0": 0.003, "p1": 0.003}, abs=1e-12)
    assert dict(rep.peak_trocar_forces) == pytest.approx({"p0": 0.3}, abs=1e-9)  # 100 N/m x 3 mm
    with pytest.raises(SurgsimError, match=r"ports\[0\]\.stiffness"):
        SafetyMonitor(
            model, tissue=ForceProbe("t"), ports=(PortProbe("p", "port", ("top", "end"), -1.0),)
        )
    with pytest.raises(SurgsimError, match=r"ports\[0\]\.port_site: no site named 'x'"):
        SafetyMonitor(model, tissue=ForceProbe("t"), ports=(PortProbe("p", "x", ("top", "end")),))


@pytest.mark.parametrize(
    ("before", "after", "tied"),
    [
        ("3_1#3_1*", "3_1#3_1*", True),
        ("3_1#3_1*", "3_1*#3_1", True),  # the order of the summands does not matter
        ("3_1#3_1*", "3_1#3_1*#3_1*", True),  # the pull tied another knot elsewhere
        ("3_1#3_1*", "3_1", False),  # a throw came undone
        ("3_1#3_1*", "3_1#3_1", False),  # the square turned granny: a summand's mirror
        ("3_1#3_1*", "0_1", False),
        ("3_1*", "3_1*", True),
        ("3_1*", "3_1", False),
        ("3_1", "unknown", False),  # what cannot be named is not taken as tied
        ("0_1", "0_1", False),  # no knot to begin with
        (None, "3_1", False),
    ],
)
def test_still_tied_asks_for_every_summand_read_before(
    before: str | None, after: str, tied: bool
) -> None:
    assert still_tied(before, after) is tied


@pytest.mark.slow
@pytest.mark.parametrize("topoly_fails", [False, True])
def test_a_quick_reading_that_cannot_name_the_end_is_read_again_with_topoly(
    monkeypatch: pytest.MonkeyPatch, topoly_fails: bool
) -> None:
    """The built-in reading names knots up to the square and granny: where it reads the end
    ``unknown``, topoly reads both ends of the test again (here a stand-in that sees another
    knot tied beside the trefoil); where topoly fails, the quick readings stand."""
    import dataclasses

    import surgsim.scoring.security as security

    real = security.score_knot

    def reading(points: np.ndarray, config: object = None) -> object:
        report = real(points, config=dataclasses.replace(config, use_topoly=False))
        if not config.use_topoly:
            quick.append(report.knot_type)
            return report if len(quick) == 1 else dataclasses.replace(report, knot_type="unknown")
        if topoly_fails:
            raise RuntimeError("topoly: too many crossings")
        full.append(report.knot_type)
        return report if len(full) == 1 else dataclasses.replace(report, knot_type="3_1*#3_1")

    quick: list[str] = []
    full: list[str] = []
    monkeypatch.setattr(security, "score_knot", reading)
    model, data, bodies, bite = build(tied_thread(knotted=True))
    report = measure_security(model, data, bodies, LoopSpec(bite=bite, contact_distance=CONTACT))
    assert quick == ["3_1*", "3_1*"]  # the quick reading saw the trefoil both times
    if topoly_fails:
        assert (report.knot_before, report.knot_after) == ("3_1*", "unknown")
        assert not report.held
    else:
        assert (report.knot_before, report.knot_after) == ("3_1*", "3_1*#3_1")
        assert report.held
