"""``surgsim eval`` and ``surgsim rollout``: JSON figures, exit 2 on bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from surgsim.cli import main
from surgsim.demonstration import save_demonstration
from surgsim.demonstration.synthetic import SyntheticConfig, synthetic_demonstration
from surgsim.learning import learn_skill

SHORT = ["--backend", "light", "--time-limit", "0.2", "--no-pull-test", "--no-topoly"]


@pytest.fixture(scope="module")
def skill_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    cfg = SyntheticConfig(sequences=(("left", ("stitch",)), ("right", ("stitch",))))
    demo = synthetic_demonstration(2, cfg).demonstration
    folder = tmp_path_factory.mktemp("cli") / "skill"
    learn_skill([demo]).save(folder)
    save_demonstration(demo, folder / "reference.npz")
    return folder


@pytest.mark.slow
def test_eval_json_and_out_file(
    skill_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "eval.json"
    argv = ["eval", "--skill", str(skill_dir), "--episodes", "1", "--workers", "1",
            "--json", "--no-progress", "--out", str(out), *SHORT]  # fmt: skip
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    for key in ("success_rate", "knot_types", "slip_mm", "slack_mm", "time_to_tie_s",
                "peak_tissue_force_n", "peak_trocar_force_n", "peak_port_offset_mm", "failures",
                "episodes"):  # fmt: skip
        assert key in summary
    assert summary["episodes"] == 1 and "results" not in summary
    assert summary["versions"]["mujoco"]  # what the figures were measured with
    written = json.loads(out.read_text())
    assert len(written["results"]) == 1
    # Each episode's scene, for breakdowns the summary does not make.
    assert written["results"][0]["scene"]["index"] == 0
    assert sum(b["episodes"] for b in summary["success_by_tilt"]) == 1
    # No silent overwrite.
    assert main(argv) == 2
    assert "--force" in capsys.readouterr().err
    text = [a for a in argv if a not in ("--json", "--out", str(out))]
    assert main(text) == 0
    assert "by tissue tilt: " in capsys.readouterr().out


@pytest.mark.slow
def test_rollout_json(skill_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rollout", str(skill_dir), "--seed", "4", "--obstacle", "--json", *SHORT]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scene"]["obstacle"] is not None
    assert out["result"]["failure"] in (None, "no_knot", "wrong_knot", "not_held", "plan")


def test_bad_input_exits_2(skill_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["eval", "--skill", str(tmp_path / "none"), "--episodes", "1"]) == 2
    assert "is missing" in capsys.readouterr().err
    assert main(["eval", "--skill", str(skill_dir), "--episodes", "0"]) == 2
    assert "episodes must be an integer >= 1" in capsys.readouterr().err
    assert main(["eval", "--skill", str(skill_dir), "--episodes", "1", "--ray", "auto"]) == 2
    assert "pip install surgsim[ray]" in capsys.readouterr().err
    # The light backend films too; an existing video is kept without --force.
    video = ["rollout", str(skill_dir), "--video", str(tmp_path / "v.mp4"), *SHORT]
    assert main(video) == 0
    assert (tmp_path / "v.mp4").stat().st_size > 1000
    capsys.readouterr()
    assert main(video) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["rollout", str(skill_dir), "--video", str(tmp_path / "v.avi")]) == 2
    assert ".mp4" in capsys.readouterr().err


@pytest.mark.slow
def test_rollout_own_scene_replay(skill_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["rollout", str(skill_dir), "--own-scene", "--replay", "--json", *SHORT]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    # No fixtures.json: the demonstrated scene is the nominal stitch, without an obstacle.
    assert out["scene"]["tissue_pos"] == [0.0, 0.0, 1.0] and out["scene"]["obstacle"] is None
    assert out["scene"]["start_offset"] == [0.0, 0.0, 0.0]


def test_scene_family_flags_are_checked(
    skill_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    own = ["rollout", str(skill_dir), "--own-scene", "--obstacle", *SHORT]
    assert main(own) == 2
    assert "the demonstrated scene has no obstacle" in capsys.readouterr().err
    bad = ["eval", "--skill", str(skill_dir), "--episodes", "1", "--rot-range", "0", "0", "-1"]
    assert main(bad) == 2
    assert "EvalConfig.rot_range" in capsys.readouterr().err
    bare = tmp_path / "bare"
    learn_skill([synthetic_demonstration(2).demonstration]).save(bare)
    assert main(["rollout", str(bare), "--replay", *SHORT]) == 2
    assert "needs reference.npz" in capsys.readouterr().err
