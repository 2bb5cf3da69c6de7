"""``surgsim learn`` and ``surgsim demo``: files, JSON, no silent overwrite, exit 2 on bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from surgsim.cli import main
from surgsim.demonstration import save_demonstration
from surgsim.demonstration.synthetic import synthetic_demonstration
from surgsim.skill import Skill


@pytest.fixture
def demo_files(tmp_path: Path) -> list[Path]:
    return [
        save_demonstration(synthetic_demonstration(k).demonstration, tmp_path / f"d{k}.npz")
        for k in (0, 1)
    ]


@pytest.mark.slow
def test_learn_json_skill_and_plot(
    demo_files: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, plot = tmp_path / "skill", tmp_path / "fig5.png"
    code = main(
        [
            "learn",
            *map(str, demo_files),
            "--out",
            str(out),
            "--json",
            "--plot",
            str(plot),
            "--no-progress",
        ]
    )
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["versions"]["numpy"]  # what the figures were made with
    assert {p["demo"] for p in report["primitives"]} == {0, 1}
    for p in report["primitives"]:
        assert set(p) >= {"demo", "arm", "start_time", "end_time", "group"}
        assert p["end_time"] > p["start_time"]
    sizes = {g["id"]: g["size"] for g in report["groups"]}
    assert sum(sizes.values()) == len(report["primitives"])
    skill = Skill.load(out)
    assert len(skill.groups) == len(report["groups"])
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # A second run refuses to overwrite, and names the flag.
    code = main(["learn", str(demo_files[0]), "--out", str(out), "--no-progress"])
    assert code == 2
    assert "--force" in capsys.readouterr().err


def test_learn_table_output(
    demo_files: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["learn", str(demo_files[0]), "--out", str(tmp_path / "s"), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "group" in text and "primitives in" in text and "skill written" in text


def test_learn_bad_file_exits_2_without_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.npz"
    np.savez(
        bad,
        format=np.array("surgsim-demonstration/1"),
        rate_hz=np.array(150.0),
        **{"left/t": np.zeros(3)},
    )
    proc = subprocess.run(
        [sys.executable, "-m", "surgsim", "learn", str(bad), "--out", str(tmp_path / "s")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "bad.npz" in proc.stderr and "position: missing" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.slow
def test_synthetic_demo_writes_everything_and_refuses_to_overwrite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["demo", "--synthetic", "--out", str(out), "--demos", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert Path(report["plot"]).is_file()
    assert len(report["demonstration_files"]) == 2
    assert (out / "demo.json").is_file() and (out / "skill" / "skill.json").is_file()
    # The winding loop replayed through the flow stays on its merged primitive.
    assert (out / "flow.png").is_file()
    assert report["flow"]["path_deviation_mean_mm"] < 1.0
    assert main(["demo", "--synthetic", "--out", str(out), "--demos", "2"]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["demo", "--synthetic", "--out", str(out), "--demos", "2", "--force"]) == 0


def test_learn_config_file(
    demo_files: list[Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps({"min_primitive_length": 0.06}))
    out = tmp_path / "s"
    assert (
        main(
            ["learn", str(demo_files[0]), "--out", str(out), "--config", str(cfg), "--no-progress"]
        )
        == 0
    )
    assert Skill.load(out).config["min_primitive_length"] == 0.06
    cfg.write_text(json.dumps({"plane_tolerence": 0.001}))
    assert (
        main(
            [
                "learn",
                str(demo_files[0]),
                "--out",
                str(tmp_path / "t"),
                "--config",
                str(cfg),
                "--no-progress",
            ]
        )
        == 2
    )
    assert "plane_tolerence" in capsys.readouterr().err


def test_demo_scripted_bad_video_arguments_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["demo", "--out", str(tmp_path), "--video", str(tmp_path / "v.mp4")]) == 2
    assert "--scripted" in capsys.readouterr().err
    bad = ["demo", "--scripted", "--video", str(tmp_path / "v.avi")]
    assert main(bad) == 2
    assert ".mp4" in capsys.readouterr().err
    (tmp_path / "v.mp4").write_bytes(b"")
    assert main(["demo", "--scripted", "--video", str(tmp_path / "v.mp4")]) == 2
    assert "--force" in capsys.readouterr().err


def test_knot_demo_bad_arguments_exit_2_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["demo", "--out", str(out), "--demo-seeds", "8,x"]) == 2
    assert "--demo-seeds" in capsys.readouterr().err
    assert main(["demo", "--out", str(out), "--mirrored-seeds", "0;1"]) == 2
    assert "--mirrored-seeds" in capsys.readouterr().err
    assert main(["demo", "--out", str(out), "--mirrored-seeds", "-1"]) == 2
    assert "mirrored_seeds" in capsys.readouterr().err
    assert main(["demo", "--scripted", "--mirrored-seeds", "1"]) == 2
    assert "--mirrored-seeds" in capsys.readouterr().err
    assert main(["demo", "--out", str(out), "--workers", "0"]) == 2
    assert "workers" in capsys.readouterr().err
    assert main(["demo", "--synthetic", "--scripted"]) == 2
    assert "choose one" in capsys.readouterr().err
    # One mode's options in another are refused, not ignored.
    assert main(["demo", "--out", str(out), "--seed", "3"]) == 2
    assert "--demo-seeds" in capsys.readouterr().err
    assert main(["demo", "--synthetic", "--out", str(out), "--scene-seed", "2"]) == 2
    assert "--scene-seed" in capsys.readouterr().err
    assert main(["demo", "--scripted", "--demos", "2"]) == 2
    assert "--demos" in capsys.readouterr().err
    # Earlier output is never overwritten without --force, and nothing runs.
    (out / "demos").mkdir(parents=True)
    (out / "demo.json").write_text("{}")
    assert main(["demo", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert (out / "demo.json").read_text() == "{}"
    # So is a skill folder's by_fall.json, which would roll out an old mirrored skill.
    other = tmp_path / "other"
    (other / "skill").mkdir(parents=True)
    (other / "skill" / "by_fall.json").write_text('{"mirrored": "mine"}')
    assert main(["demo", "--out", str(other)]) == 2
    assert "by_fall.json" in capsys.readouterr().err
    assert (other / "skill" / "by_fall.json").read_text() == '{"mirrored": "mine"}'
