"""The scripted knot on the robots: start state, a plan segment through the controllers,
recording, the episode variation, and a single throw scored on the thread."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from surgsim.demonstration import ArmTrack, Demonstration, Recorder
from surgsim.errors import SurgsimError
from surgsim.sim.scene import SceneConfig
from surgsim.tasks.robot import (
    RobotKnotConfig,
    TissueVariation,
    episode_config,
    execute_plan,
    knot_inputs,
    plan_feasibility,
    scripted_plan,
    start_robots,
)
from surgsim.tasks.scripted import Phase, ScriptedKnot


def _until(plan: Demonstration, end: float) -> Demonstration:
    """The plan's samples up to time ``end`` (s)."""
    arms = {}
    for side, track in plan.arms.items():
        keep = track.t <= end + 1e-9
        arms[side] = ArmTrack(
            track.t[keep], track.position[keep], track.orientation[keep], track.gripper[keep]
        )
    return Demonstration(arms, plan.rate_hz)


def test_start_state_holds_the_needle_in_the_left_jaws() -> None:
    config = RobotKnotConfig()
    start = start_robots(config)
    model, data = start.scene.model, start.data
    held = start.grasps["left"].held(model, data)
    assert held is not None and held.kind == "needle"
    assert start.grasps["right"].held(model, data) is None
    needle = data.site_xpos[model.site(start.scene.suture.needle_grasp_site).id]
    tip, _ = start.controllers[0].tip_pose(data)
    assert np.linalg.norm(tip - needle) < 1e-4
    for ctl in start.controllers:
        assert np.linalg.norm(ctl.trocar.error(model, data)) < 1e-4
    inputs = knot_inputs(start, config)
    assert set(inputs) == {"left_start", "right_start", "strand_point", "tail_point"}


@pytest.mark.slow
def test_plan_segment_through_the_controllers_grasps_the_strand() -> None:
    """Put the needle down and take the long end: through the controllers, trocars kept."""
    config = RobotKnotConfig()
    start = start_robots(config)
    model, data = start.scene.model, start.data
    knot, plan = scripted_plan(start, config)
    end = next(p.end for p in knot.phases if p.name == "strand/dwell_close")
    recorder = Recorder(rate_hz=150.0)
    run = execute_plan(start, _until(plan, end), recorder=recorder)
    # The needle was let go, then the thread grasped near the strand point.
    assert [(side, what) for _, side, what in run.grasp_log] == [
        ("left", ""),
        ("left", "thread"),
    ]
    held = start.grasps["left"].held(model, data)
    exit_vertex = start.scene.suture.held_vertices[-1]
    assert abs(held.vertex - (exit_vertex + config.strand_offset)) <= 1
    for side in ("left", "right"):
        assert run.execution.trocar_error_max[side] < 1e-3
        assert run.execution.trocar_error_rms[side] < 5e-4
    # The recording is the executed tip path: 1 mm filter, gripper closing at the grasp.
    demo = recorder.demonstration()
    left = demo.arms["left"]
    steps = np.linalg.norm(np.diff(left.position, axis=0), axis=1)
    changed = np.diff(left.gripper >= 0.5)
    assert np.all((steps >= 1e-3) | changed)
    assert left.gripper[0] == 1.0 and left.gripper[-1] > 0.5 and left.gripper.min() == 0.0
    planned = plan.arms["left"]
    k = int(np.searchsorted(planned.t, left.t[-1]))
    assert np.linalg.norm(left.position[-1] - planned.position[min(k, len(planned) - 1)]) < 2e-3


def test_episode_config_is_seeded_and_within_the_ranges() -> None:
    variation = TissueVariation()
    first, again, other = episode_config(3), episode_config(3), episode_config(4)
    assert first == again
    assert first.scene.tissue_pos != other.scene.tissue_pos
    assert first.knot.seed == 3 and other.knot.seed == 4
    for seed in range(10):
        scene = episode_config(seed).scene
        offset = np.abs(np.subtract(scene.tissue_pos, SceneConfig().tissue_pos))
        assert np.all(offset <= np.asarray(variation.pos_range) + 1e-12)
        assert abs(np.linalg.norm(scene.tissue_quat) - 1) < 1e-12


def test_bad_configurations_raise() -> None:
    with pytest.raises(SurgsimError, match="full scene"):
        RobotKnotConfig(scene=SceneConfig(variant="light"))
    with pytest.raises(SurgsimError, match="arm 1"):
        RobotKnotConfig(scene=dataclasses.replace(SceneConfig(), arms=SceneConfig().arms[:1]))
    with pytest.raises(SurgsimError, match="settle"):
        RobotKnotConfig(settle=0.0)
    with pytest.raises(SurgsimError, match="tail_vertex"):
        RobotKnotConfig(tail_vertex=500)
    with pytest.raises(SurgsimError, match="seed"):
        episode_config(-1)
    with pytest.raises(SurgsimError, match="pos_range"):
        TissueVariation(pos_range=(0.01, -0.01, 0.0))


def test_plan_feasibility_flags_jaws_pointing_back_along_the_shaft() -> None:
    config = RobotKnotConfig()
    start = start_robots(config)
    inputs = knot_inputs(start, config)
    t = np.arange(0.0, 1.0, 1 / 150)
    tracks = {}
    for side in ("left", "right"):
        pos, quat = inputs[f"{side}_start"]
        tracks[side] = ArmTrack(
            t, np.repeat(pos[None], len(t), 0), np.repeat(quat[None], len(t), 0), np.zeros(len(t))
        )
    hold = Demonstration(tracks)
    phases = (Phase("hold", 0.0, 0.5), Phase("turn", 0.5, 1.0))
    assert plan_feasibility(start, ScriptedKnot(hold, phases, config.knot)) == ()
    # Turn the right jaws half a turn about the tool's x axis in the second half: they
    # would point back towards the port, far beyond the wrist's cone.
    right = tracks["right"]
    flipped = right.orientation.copy()
    w, x, y, z = flipped[len(t) // 2 :].T
    flipped[len(t) // 2 :] = np.stack([-x, w, -z, y], axis=1)  # q * (0, 1, 0, 0)
    turned = Demonstration({**tracks, "right": ArmTrack(t, right.position, flipped, right.gripper)})
    report = plan_feasibility(start, ScriptedKnot(turned, phases, config.knot))
    assert [(r.phase, r.side) for r in report] == [("turn", "right")]
    assert report[0].fraction == 1.0 and report[0].wrist_angle > np.radians(150)


@pytest.mark.xfail(
    strict=True,
    reason="open (issue 5): the tie that forms a knot holds the long end taut and low across "
    "the bite with both instruments' jaws pointing along it, nearly level; from the ribcage "
    "ports the instruments come in 30-60 degrees from vertical and the wrists bend at most 75 "
    "degrees, so those targets are clamped and the robots cannot tie it yet; nor could other "
    "wrists, as the right jaws' wind about the long end needs both instruments through one port "
    "(docs/knot_notes.md, 'A tie through two ports')",
)
def test_the_scripted_plan_is_within_the_instruments_reach() -> None:
    """In the robots' knot scene every target of the scripted square knot lies inside both
    instruments' feasible sets (insertion, port cone, wrist cone)."""
    config = RobotKnotConfig()
    start = start_robots(config)
    knot, plan = scripted_plan(start, config)
    assert plan_feasibility(start, knot) == ()
    assert plan_feasibility(start, ScriptedKnot(plan, knot.phases, knot.params)) == ()
