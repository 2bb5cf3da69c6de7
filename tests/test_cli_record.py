"""``surgsim record``: demonstrations of the scripted knot on the robots, and its input checks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from surgsim.cli import main
from surgsim.demonstration import load_demonstration


@pytest.mark.slow
def test_record_one_throw_writes_a_demonstration_and_a_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "rec"
    args = ["record", "--episodes", "1", "--seed", "2", "--out", str(out), "--throws", "half"]
    assert main([*args, "--speed", "4", "--no-pull-test", "--no-progress", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["episodes"] == 1
    episode = summary["per_episode"][0]
    assert episode["seed"] == 2 and episode["target"] == "half knot"
    assert summary["successes"] == 0  # no pull test run: nothing counts as held
    assert episode["slip_mm"] is None
    assert isinstance(episode["infeasible_phases"], list)
    demo = load_demonstration(out / "episode_0002.npz")
    assert set(demo.arms) == {"left", "right"}
    for track in demo.arms.values():
        assert 0.0 <= track.t[0] and track.t[-1] <= episode["sim_seconds"] + 1e-6
    assert json.loads((out / "record.json").read_text())["per_episode"][0]["seed"] == 2
    # The same run again refuses to overwrite.
    assert main([*args, "--no-pull-test", "--no-progress"]) == 2
    assert "--force" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--episodes", "0"], "--episodes"),
        (["--seed", "-3"], "--seed"),
        (["--throws", "half,reef"], "--throws"),
        (["--speed", "0"], "--speed"),
        (["--tries", "0"], "--tries"),
        (["--tries", "2"], "--scene light"),
        (["--lift-swing", "20", "--scene", "light"], "--lift-swing"),
        (["--lift-swing", "nan", "--scene", "light"], "--lift-swing"),
        (["--lift-swing", "5"], "--scene light"),
        (["--lift-swing", "1", "2", "3", "--scene", "light"], "one per throw"),
        (["--needle-lay", "0", "--scene", "light"], "--needle-lay: 0.0, expected"),
        (["--needle-lay", "40", "--scene", "light"], "--needle-lay: 40.0, expected"),
        (["--needle-lay", "12"], "--scene light"),
    ],
)
def test_record_bad_arguments_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    assert main(["record", "--out", str(tmp_path / "r"), *extra]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_record_refuses_a_file_as_out_without_traceback(tmp_path: Path) -> None:
    target = tmp_path / "file.txt"
    target.write_text("x")
    proc = subprocess.run(
        [sys.executable, "-m", "surgsim", "record", "--out", str(target)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "not a folder" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.slow
def test_record_in_the_light_scene_writes_the_plan_and_a_scored_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "light"
    args = ["record", "--scene", "light", "--episodes", "1", "--out", str(out)]
    extra = ["--throws", "half", "--speed", "2", "--no-pull-test", "--no-progress", "--json",
             "--first-wind", "-1", "--lift-swing", "3", "--needle-lay", "12"]  # fmt: skip
    assert main([*args, *extra]) == 0
    summary = json.loads(capsys.readouterr().out)
    episode = summary["per_episode"][0]
    assert episode["scene"] == "light" and episode["target"] == "half knot"
    assert episode["held"] is None and summary["successes"] == 0  # no pull test, no success
    assert episode["knot_type"] != "unstable"
    assert summary["options"] == {
        "scene": "light",
        "seed": 0,
        "episodes": 1,
        "throws": ["half"],
        "speed": 2.0,
        "first_wind": -1,
        "lift_swing_mm": [3.0],
        "needle_lay_mm": 12.0,
        "tries": 1,
        "pull_test": False,
    }
    demo = load_demonstration(out / "episode_0000.npz")
    assert set(demo.arms) == {"left", "right"}
    assert demo.arms["left"].t[-1] == pytest.approx(episode["sim_seconds"])
