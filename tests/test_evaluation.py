"""Evaluation: seeded episodes, aggregation, failure causes, worker-count independence."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from surgsim.demonstration import save_demonstration
from surgsim.demonstration.synthetic import SyntheticConfig, synthetic_demonstration
from surgsim.errors import SurgsimError
from surgsim.evaluation import (
    EpisodeResult,
    EvalConfig,
    aggregate,
    draw_episode,
    evaluate,
    failure_cause,
    run_episode,
    wilson_interval,
)
from surgsim.evaluation.backends import cut_plan
from surgsim.learning import learn_skill
from surgsim.policy import Fixtures, SkillPolicy

# A short setting for smoke tests: one primitive per arm, 0.3 s of the plan, no pull test.
SHORT = EvalConfig(backend="light", time_limit=0.3, pull_test=False, settle=0.05, use_topoly=False)


@pytest.fixture(scope="module")
def small_skill(tmp_path_factory):
    cfg = SyntheticConfig(sequences=(("left", ("stitch",)), ("right", ("stitch",))))
    demo = synthetic_demonstration(1, cfg).demonstration
    folder = tmp_path_factory.mktemp("skill") / "small"
    skill = learn_skill([demo])
    skill.save(folder)
    save_demonstration(demo, folder / "reference.npz")
    return folder, skill, demo


def test_episodes_are_seeded_and_within_the_family() -> None:
    cfg = EvalConfig()
    a = [draw_episode(7, i, cfg) for i in range(20)]
    assert a == [draw_episode(7, i, cfg) for i in range(20)]
    assert draw_episode(8, 0, cfg) != a[0]
    assert len({s.tissue_pos for s in a}) == 20
    # Exactly every other episode has an obstacle.
    assert [s.obstacle is not None for s in a] == [i % 2 == 1 for i in range(20)]
    for s in a:
        assert np.all(np.abs(np.subtract(s.tissue_pos, (0, 0, 1))) <= cfg.pos_range)
        assert np.linalg.norm(s.start_offset) <= cfg.start_offset + 1e-12
        assert abs(np.linalg.norm(s.tissue_quat) - 1) < 1e-12
        if s.obstacle is not None:
            centre, radius = s.obstacle
            assert cfg.obstacle_radius[0] <= radius <= cfg.obstacle_radius[1]
            assert np.linalg.norm(np.subtract(centre, s.tissue_pos)) >= cfg.obstacle_clearance
    assert all(draw_episode(0, i, EvalConfig(obstacle_fraction=0.0)).obstacle is None
               for i in range(5))  # fmt: skip


def _result(index: int, name: str, held: bool, obstacle: bool = False) -> EpisodeResult:
    cause = failure_cause(name, "square", held)
    return EpisodeResult(
        index=index, success=cause is None, failure=cause, message="", knot_name=name,
        knot_type="3_1#3_1*" if name == "square" else "", held=held, slip=0.0002 * index,
        loop_length=0.02, slack=0.001 * index, time_to_tie=40.0 + index,
        peak_tissue_force=0.5 + index, peak_trocar_force=float("nan"),
        peak_port_offset=0.001 * index, obstacle=obstacle,
        wall_seconds=1.0,
    )  # fmt: skip


def test_failure_causes() -> None:
    assert failure_cause("square", "square", True) is None
    assert failure_cause("square", "square", False) == "not_held"
    assert failure_cause("granny", "square", True) == "wrong_knot"
    assert failure_cause("unknot", "square", True) == "no_knot"
    assert failure_cause("", "square", False) == "no_knot"


def test_report_aggregates() -> None:
    results = [
        _result(3, "square", True, obstacle=True),
        _result(0, "square", True),
        _result(1, "granny", True),
        _result(2, "unknot", False, obstacle=True),
        _result(4, "square", False),
    ]
    rep = aggregate(results, seed=5, workers=2, wall_seconds=10.0, settings={"skill": "x"})
    assert [e.index for e in rep.episodes] == [0, 1, 2, 3, 4]
    d = rep.as_dict()
    assert d["successes"] == 2 and d["success_rate"] == pytest.approx(0.4)
    assert d["success_rate_with_obstacle"] == pytest.approx(0.5)
    assert d["success_rate_without_obstacle"] == pytest.approx(1 / 3)
    assert d["obstacle_in_flow"] == 0 and d["success_rate_obstacle_in_flow"] is None
    shaped = [dataclasses.replace(results[0], obstacle_shaped=2), *results[1:]]
    d2 = aggregate(shaped, seed=5, workers=2, wall_seconds=10.0, settings={}).as_dict()
    assert d2["obstacle_in_flow"] == 1 and d2["success_rate_obstacle_in_flow"] == 1.0
    assert d["knot_types"] == {"square": 3, "granny": 1, "unknot": 1}
    assert d["failures"] == {"no_knot": 1, "wrong_knot": 1, "not_held": 1}
    assert d["slip_mm"]["max"] == pytest.approx(0.8)
    assert d["time_to_tie_s"]["mean"] == pytest.approx(41.5)  # successes only
    assert d["peak_trocar_force_n"]["n"] == 0 and d["peak_trocar_force_n"]["mean"] is None
    assert d["peak_port_offset_mm"]["max"] == pytest.approx(4.0)
    assert d["episodes_per_second"] == pytest.approx(0.5)


def test_wilson_interval_matches_the_textbook() -> None:
    # 8 of 10 at 95 %: (0.490, 0.943) (Wilson 1927; e.g. Newcombe 1998, table I method 3).
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.4902, abs=1e-4) and hi == pytest.approx(0.9433, abs=1e-4)
    assert wilson_interval(0, 0) == (0.0, 1.0)
    assert wilson_interval(10, 10)[1] == 1.0


def test_cut_plan(small_skill) -> None:
    _, skill, demo = small_skill
    plan = SkillPolicy(skill, reference=demo).plan()
    cut = cut_plan(plan, 0.3)
    assert set(cut) == {"left", "right"}
    assert all(tr.t[-1] <= 0.3 + 1e-9 for tr in cut.values())
    assert len(cut_plan(plan, None)["left"]) == len(plan.tracks["left"])


def test_episodes_settle_as_the_expert_s_demonstrations_did() -> None:
    # A skill is scored as the demonstrations it learned from were: with the jaws open for as
    # long as the backend's scripted expert waits before its own score.
    from surgsim.tasks import mocap, robot

    assert EvalConfig(backend="light").settle_seconds() == mocap.SETTLE_S == 1.0
    assert EvalConfig(backend="robot").settle_seconds() == robot.SETTLE_S
    assert robot.RobotKnotConfig().settle == robot.SETTLE_S
    assert EvalConfig(backend="light", settle=0.25).settle_seconds() == 0.25
    with pytest.raises(SurgsimError, match="settle"):
        EvalConfig(settle=0.0)


def test_bad_input(small_skill, tmp_path) -> None:
    folder, _, _ = small_skill
    with pytest.raises(SurgsimError, match="backend"):
        EvalConfig(backend="cluster")
    with pytest.raises(SurgsimError, match="obstacle_fraction"):
        EvalConfig(obstacle_fraction=1.5)
    with pytest.raises(SurgsimError, match="start_offset"):
        EvalConfig(start_offset=-0.001)
    with pytest.raises(SurgsimError, match="seed must be an integer"):
        draw_episode(-1, 0)
    with pytest.raises(SurgsimError, match="episodes must be an integer >= 1"):
        evaluate(folder, 0)
    with pytest.raises(SurgsimError, match="workers must be"):
        evaluate(folder, 1, workers=0)
    with pytest.raises(SurgsimError, match="is missing"):
        evaluate(tmp_path / "nothing", 1)
    with pytest.raises(SurgsimError, match=r"pip install surgsim\[ray\]"):
        evaluate(folder, 1, ray_address="auto", config=SHORT)


@pytest.mark.slow
def test_smoke_two_episodes_two_workers_equal_one_process(small_skill) -> None:
    folder, _, _ = small_skill
    report = evaluate(folder, 2, workers=2, seed=3, config=SHORT, progress=False)
    assert report.n == 2 and report.workers == 2
    d = report.as_dict()
    assert d["episodes"] == 2 and sum(d["knot_types"].values()) == 2
    assert 0.0 <= d["success_rate"] <= 1.0
    assert d["settings"]["settle_seconds"] == SHORT.settle
    # The same episodes in this process give the same results (not the wall time).
    for res in report.episodes:
        again = run_episode(folder, 3, res.index, SHORT)
        a, b = dataclasses.asdict(res), dataclasses.asdict(again)
        a.pop("wall_seconds"), b.pop("wall_seconds")
        assert a.keys() == b.keys()
        for k in a:
            same = a[k] == b[k] or (
                isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k])
            )
            assert same, (k, a[k], b[k])


def test_fixtures_file_sets_the_demonstrated_stitch(small_skill, tmp_path) -> None:
    import json
    import shutil

    from surgsim.evaluation import load_policy

    folder, _, _ = small_skill
    copy = tmp_path / "skill"
    shutil.copytree(folder, copy)
    (copy / "fixtures.json").write_text(
        json.dumps({"stitch_pos": [0.01, 0.0, 1.0], "stitch_quat": [1, 0, 0, 0]})
    )
    policy = load_policy(copy)
    assert policy.config.source_stitch_pos == (0.01, 0.0, 1.0)
    assert policy.reference is not None
    # Planned at the demonstrated stitch, the skill lands where it was demonstrated; at the
    # nominal stitch it is 1 cm off along -x.
    a = policy.plan(Fixtures((0.01, 0.0, 1.0)))
    b = policy.plan(Fixtures())
    shift = b.tracks["left"].position - a.tracks["left"].position
    assert np.allclose(shift, [-0.01, 0.0, 0.0], atol=1e-9)
    (copy / "fixtures.json").write_text(json.dumps({"stitch_pos": [0, 0]}))
    with pytest.raises(SurgsimError, match=r"fixtures\.json"):
        load_policy(copy)


def test_light_start_poses_are_each_grippers_own_target() -> None:
    from surgsim.evaluation.backends import light_start_poses
    from surgsim.sim.light import LightConfig, LightScene

    scene = LightScene(LightConfig(stitch_pos=(0.004, -0.002, 1.0)))
    starts = light_start_poses(scene)
    m, d = scene.model, scene.data
    # The left jaws hold the needle, the right gripper waits at its start in the stitch frame.
    left_tip = d.site_xpos[m.site("left/tool_tip").id]
    assert np.linalg.norm(starts["left"][0] - left_tip) < 1e-3
    want = np.asarray(scene.config.stitch_pos) + np.asarray(scene.config.right_start)
    assert np.allclose(starts["right"][0], want, atol=1e-9)
    assert np.linalg.norm(starts["left"][0] - starts["right"][0]) > 0.02


def test_own_scene_and_replay_from_a_skill_folder(small_skill, tmp_path) -> None:
    import json
    import shutil

    from surgsim.evaluation import load_policy, own_scene
    from surgsim.policy import ReplayPolicy

    folder, _, demo = small_skill
    copy = tmp_path / "skill"
    shutil.copytree(folder, copy)
    pos, quat = [0.004, -0.002, 1.0], [0.9971, 0.0, 0.0, -0.0754]
    (copy / "fixtures.json").write_text(json.dumps({"stitch_pos": pos, "stitch_quat": quat}))
    spec = own_scene(copy)
    assert spec.tissue_pos == tuple(pos) and spec.tissue_quat == tuple(quat)
    assert spec.obstacle is None and spec.start_offset == (0.0, 0.0, 0.0)
    replay = load_policy(copy, replay=True)
    assert isinstance(replay, ReplayPolicy)
    plan = replay.plan(Fixtures(tuple(pos), tuple(quat)))
    assert np.abs(plan.tracks["left"].position - demo.arms["left"].position).max() < 1e-12
    (copy / "reference.npz").unlink()
    with pytest.raises(SurgsimError, match=r"needs reference\.npz"):
        load_policy(copy, replay=True)


def test_policy_file_sets_the_policy_config(small_skill, tmp_path) -> None:
    import json
    import shutil

    from surgsim.evaluation import load_policy
    from surgsim.policy import PolicyConfig

    folder, _, _ = small_skill
    copy = tmp_path / "skill"
    shutil.copytree(folder, copy)
    (copy / "policy.json").write_text(json.dumps({"max_deviation": 0.0005, "lead_in": 0.3}))
    cfg = load_policy(copy).config
    assert cfg.max_deviation == 0.0005 and cfg.lead_in == 0.3
    # An explicit config wins over the file.
    assert load_policy(copy, PolicyConfig(lead_in=0.1)).config.max_deviation == 0.003
    (copy / "policy.json").write_text(json.dumps({"max_deviaton": 0.0005}))
    with pytest.raises(SurgsimError, match=r"policy\.json.*max_deviaton"):
        load_policy(copy)
    (copy / "policy.json").write_text(json.dumps({"lead_in": -1}))
    with pytest.raises(SurgsimError, match=r"PolicyConfig\.lead_in"):
        load_policy(copy)


def test_light_episode_films_at_30_frames_per_simulated_second(small_skill) -> None:
    folder, _, _ = small_skill
    frames: list[float] = []
    res = run_episode(folder, 3, 0, SHORT, on_frame=lambda m, d: frames.append(float(d.time)))
    assert res.failure != "plan"
    # The 0.3 s of plan and the 0.05 s of settling, one frame every 1/30 s from the first step.
    assert len(frames) == pytest.approx((0.3 + 0.05) * 30, abs=2)
    assert np.allclose(np.diff(frames)[: len(frames) // 2], 1 / 30, atol=2e-3)


def test_finish_skill_makes_a_skill_folder_rollout_ready(small_skill, tmp_path) -> None:
    import shutil

    from surgsim.evaluation import load_policy
    from surgsim.pipeline import finish_skill

    folder, _, demo = small_skill
    bare = tmp_path / "bare"
    bare.mkdir()
    for name in ("skill.json", "arrays.npz"):
        shutil.copyfile(folder / name, bare / name)
    ref = tmp_path / "ref.npz"
    save_demonstration(demo, ref)
    finish_skill(bare, ref, (0.01, 0.0, 1.0), (1.0, 0.0, 0.0, 0.0), {"max_deviation": 0.0005})
    policy = load_policy(bare)
    assert policy.config.source_stitch_pos == (0.01, 0.0, 1.0)
    assert policy.config.max_deviation == 0.0005
    assert (bare / "reference.npz").read_bytes() == ref.read_bytes()


def test_the_demo_films_the_endoscope_pair_above_the_overview(small_skill, tmp_path) -> None:
    import imageio_ffmpeg

    from surgsim.evaluation import draw_episode
    from surgsim.pipeline import KnotDemoConfig, _filmed_rollout

    folder, _, _ = small_skill
    cfg = KnotDemoConfig(video_fps=15, eye_size=(160, 120))
    video = tmp_path / "knot.mp4"
    res = _filmed_rollout(folder, draw_episode(3, 0, SHORT), SHORT, cfg, video)
    assert res.failure != "error", res.message
    frames = imageio_ffmpeg.read_frames(str(video))
    meta = next(frames)
    # Every second of the 30 Hz episode frames (0.35 s: 11), eyes 2 x 160 above a 320-wide view.
    assert meta["size"] == (320, 360) and meta["fps"] == 15
    assert sum(1 for _ in frames) == pytest.approx(6, abs=1)
    with pytest.raises(SurgsimError, match="divisor of 30"):
        KnotDemoConfig(video_fps=20)
    with pytest.raises(SurgsimError, match="aim_winds"):
        KnotDemoConfig(aim_winds=-0.001)
    for bad in (-1, 1.5, True):
        with pytest.raises(SurgsimError, match="retry_throws"):
            KnotDemoConfig(retry_throws=bad)  # type: ignore[arg-type]


def test_the_demo_writes_each_hand_where_the_skill_loads_it(tmp_path) -> None:
    from surgsim.pipeline import KnotDemoConfig, output_files

    both = output_files(tmp_path, KnotDemoConfig(demo_seeds=(3,), mirrored_seeds=(4,)))
    assert both["demo_3"] == tmp_path / "demos" / "light_3.npz"
    assert both["demo_mirrored_4"] == tmp_path / "demos" / "light_mirrored_4.npz"
    # The mirrored skill sits inside the usual one, where its by_fall.json names it.
    assert both["mirrored_skill"].parent == both["skill"].parent / "mirrored"
    one = output_files(tmp_path, KnotDemoConfig(mirrored_seeds=()))
    assert "mirrored_skill" not in one and not any(k.startswith("demo_mirrored") for k in one)


def test_light_config_starts_the_right_gripper_offset_in_the_world() -> None:
    from surgsim.evaluation.backends import light_config, light_start_poses
    from surgsim.sim.light import LightConfig, LightScene

    spec = draw_episode(0, 3, EvalConfig(backend="light", start_offset=0.005))
    assert np.linalg.norm(spec.start_offset) > 0.001
    moved = light_start_poses(LightScene(light_config(spec)))["right"][0]
    home = light_start_poses(
        LightScene(LightConfig(stitch_pos=spec.tissue_pos, stitch_quat=spec.tissue_quat))
    )["right"][0]
    np.testing.assert_allclose(moved - home, spec.start_offset, atol=1e-9)


@pytest.mark.slow
def test_own_scene_replay_runs_as_the_expert_ran(small_skill, tmp_path) -> None:
    """The control experiment in its own scene is the expert's run itself: the light backend
    builds the scene, starts the grippers, runs the plan and settles as the scripted expert
    did before its demonstration was scored, step for step (the tie is chaotic: any rounding
    on the way could end it in another knot)."""
    import json
    import shutil

    from surgsim.demonstration import ArmTrack, Demonstration
    from surgsim.evaluation import own_scene
    from surgsim.sim.light import LightScene
    from surgsim.tasks.mocap import (
        SETTLE_S,
        execute_plan,
        light_knot_plan,
        open_jaws,
        rest,
        varied_config,
    )
    from surgsim.tasks.scripted import KnotParams

    scene = LightScene(varied_config(3))
    plan = light_knot_plan(scene, KnotParams(seed=3)).plan
    keep = plan.arms["left"].t <= 2.5  # the needle put down and the long end taken
    cut = Demonstration(
        {a: ArmTrack(tr.t[keep], tr.position[keep], tr.orientation[keep], tr.gripper[keep])
         for a, tr in plan.arms.items()},
        plan.rate_hz,
    )  # fmt: skip
    every = round(1.0 / (30.0 * scene.model.opt.timestep))  # the backend films at 30 Hz
    expert: list[np.ndarray] = []

    def grab(k: int) -> None:
        if k % every == 0:
            expert.append(scene.thread_points().copy())

    execute_plan(scene, cut, progress=False, on_step=grab)
    open_jaws(scene)
    rest(scene, SETTLE_S, on_step=grab)

    folder = tmp_path / "skill"
    shutil.copytree(small_skill[0], folder)
    (folder / "reference.npz").unlink()
    save_demonstration(cut, folder / "reference.npz")
    cfg = scene.config
    fixtures = {"stitch_pos": list(cfg.stitch_pos), "stitch_quat": list(cfg.stitch_quat)}
    (folder / "fixtures.json").write_text(json.dumps(fixtures))
    ids = [scene.model.body(b).id for b in scene.suture.vertex_bodies]
    frames: list[np.ndarray] = []

    def film(model, data) -> None:
        frames.append(data.xpos[ids].copy())

    config = EvalConfig(backend="light", pull_test=False, use_topoly=False)
    run_episode(folder, 0, 0, config, replay=True, spec=own_scene(folder), on_frame=film)
    assert len(frames) == len(expert) > 90
    for k, (got, want) in enumerate(zip(frames, expert, strict=True)):
        assert np.array_equal(got, want), f"frame {k}"


def test_episode_spec_tilt_and_slope() -> None:
    import dataclasses

    from scipy.spatial.transform import Rotation

    spec = draw_episode(0, 0, EvalConfig(rot_range=(0.0, 0.0, 0.3)))
    assert spec.tilt_deg == pytest.approx(0.0, abs=1e-9)
    assert spec.slope == pytest.approx((0.0, 0.0), abs=1e-12)
    # Tilted 0.1 rad about its x axis, then turned 90 deg about the world's z: the tissue's +y
    # edge is raised, so down the slope is -y in the tissue's own frame whatever the turn.
    turn = Rotation.from_rotvec([0, 0, np.pi / 2]) * Rotation.from_rotvec([0.1, 0, 0])
    tilted = dataclasses.replace(spec, tissue_quat=tuple(turn.as_quat()[[3, 0, 1, 2]]))
    assert tilted.tilt_deg == pytest.approx(np.degrees(0.1))
    assert tilted.slope == pytest.approx((0.0, -np.sin(0.1)), abs=1e-12)
    d = tilted.as_dict()
    assert d["tilt_deg"] == pytest.approx(np.degrees(0.1)) and len(d["slope"]) == 2


def test_report_breaks_the_rate_down_by_tilt_and_keeps_the_scenes() -> None:
    cfg = EvalConfig()
    scenes = [draw_episode(0, i, cfg) for i in range(5)]
    results = [_result(i, "square" if i % 2 == 0 else "granny", True) for i in range(5)]
    d = aggregate(results, 0, 1, 1.0, {"skill": "x"}, scenes[::-1]).as_dict()
    assert [r["scene"] for r in d["results"]] == [s.as_dict() for s in scenes]
    bands = d["success_by_tilt"]
    assert sum(b["episodes"] for b in bands) == 5 and sum(b["successes"] for b in bands) == 3
    for b in bands:
        lo, hi = b["tilt_deg"]
        assert hi - lo == 2.0
        inside = [i for i, s in enumerate(scenes) if lo <= s.tilt_deg < hi]
        assert b["episodes"] == len(inside) and b["successes"] == sum(i % 2 == 0 for i in inside)
    assert aggregate(results, 0, 1, 1.0, {}).as_dict()["success_by_tilt"] == []


def test_report_breaks_the_rate_down_by_the_way_the_tissue_falls() -> None:
    """Each scene lands in the class of its fall line's x and y parts (beyond -0.04, within,
    beyond +0.04), with its success and knot counted there."""
    from scipy.spatial.transform import Rotation

    from surgsim.evaluation.report import FALL_BAND, fall_side

    base = draw_episode(0, 0, EvalConfig())
    tilts = [(0.1, 0.0), (0.1, 0.0), (0.0, 0.02), (0.08, -0.06)]  # rad about stitch x, y
    scenes = []
    for i, (ax, ay) in enumerate(tilts):
        quat = Rotation.from_rotvec([ax, ay, 0.0]).as_quat()[[3, 0, 1, 2]]
        scenes.append(dataclasses.replace(base, index=i, tissue_quat=tuple(quat)))
    results = [
        _result(0, "square", True), _result(1, "granny", True),
        _result(2, "square", True), _result(3, "unknot", True),
    ]  # fmt: skip
    classes = {(fall_side(s.slope[0]), fall_side(s.slope[1])) for s in scenes}
    # A turn about the stitch x by +0.1 rad makes the world's down lean to the stitch's -y.
    assert (fall_side(scenes[0].slope[0]), fall_side(scenes[0].slope[1])) == ("0", "-")
    rows = aggregate(results, 0, 1, 1.0, {}, scenes).as_dict()["success_by_fall"]
    assert {(r["fall_x"], r["fall_y"]) for r in rows} == classes and len(rows) == 3
    by = {(r["fall_x"], r["fall_y"]): r for r in rows}
    assert by[("0", "-")] == {
        "fall_x": "0", "fall_y": "-", "successes": 1, "episodes": 2,
        "knots": {"square": 1, "granny": 1},
    }  # fmt: skip
    assert by[("0", "0")]["successes"] == 1 and by[("0", "0")]["episodes"] == 1
    assert sum(r["episodes"] for r in rows) == 4
    assert fall_side(-FALL_BAND - 1e-9) == "-" and fall_side(FALL_BAND) == "0"
    assert aggregate(results, 0, 1, 1.0, {}).as_dict()["success_by_fall"] == []


def test_report_counts_successes_by_hand_and_the_winds_aimed() -> None:
    """A skill of each hand: the report splits its successes by the hand rolled out; a skill
    of one hand reports no split. Winds aimed are summed over the episodes."""
    results = [
        dataclasses.replace(_result(0, "square", True), hand="usual", winds_aimed=2),
        dataclasses.replace(_result(1, "unknot", True), hand="mirrored", winds_aimed=1),
        dataclasses.replace(_result(2, "square", True), hand="mirrored"),
    ]
    out = aggregate(results, 0, 1, 1.0, {}).as_dict()
    assert out["success_by_hand"] == {
        "usual": {"successes": 1, "episodes": 1},
        "mirrored": {"successes": 1, "episodes": 2},
    }
    assert out["winds_aimed"] == 3
    assert out["results"][1]["hand"] == "mirrored" and out["results"][0]["winds_aimed"] == 2
    one = aggregate([_result(0, "square", True)], 0, 1, 1.0, {}).as_dict()
    assert one["success_by_hand"] == {} and one["winds_aimed"] == 0


def test_report_counts_the_throws_made_again() -> None:
    """Throws run back and made again are summed, and the episodes with one counted with how
    many of them tied; the text report gives the line only where there were any."""
    from surgsim.cli.eval import _text

    results = [
        dataclasses.replace(_result(0, "square", True), throws_retried=2),
        dataclasses.replace(_result(1, "half knot", True), throws_retried=1),
        _result(2, "square", True),
    ]
    out = aggregate(results, 0, 1, 1.0, {"skill": "k"}).as_dict()
    assert out["throws_retried"] == 3 and out["episodes_retried"] == 2
    assert out["success_rate_retried"] == 0.5
    assert out["results"][0]["throws_retried"] == 2
    assert "throws made again (not caught once drawn): 3 in 2 episode(s), which tied 1/2" in (
        _text(out)
    )
    none = aggregate([_result(0, "square", True)], 0, 1, 1.0, {"skill": "k"}).as_dict()
    assert none["throws_retried"] == 0 and none["success_rate_retried"] is None
    assert "made again" not in _text(none)


def test_the_robot_backend_refuses_the_closed_loop(small_skill) -> None:
    """Aiming and throws made again run in the light scene only: the robot backend says so
    (a failed episode with the cause, not a crash)."""
    from surgsim.evaluation import run_episode
    from surgsim.policy import PolicyConfig

    folder, _, _ = small_skill
    for cfg in (PolicyConfig(aim_winds=0.01), PolicyConfig(retry_throws=1)):
        r = run_episode(folder, 0, 0, EvalConfig(backend="robot"), policy=cfg)
        assert r.failure == "plan" and "light backend only" in r.message
