"""``scripts/make_knot_skill.py``'s one-shot choice (``--one-shot-seed``): it learns from that
seed's demonstration, which reproduces the shipped one-shot skill (to rounding), and refuses
seeds it cannot use. Recordings are stood in for by the shipped skills' reference
demonstrations (seed 0's is ``skills/knot``'s, seed 1's ``skills/knot_one_shot``'s), reused as
an earlier run's."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
SKILLS = ROOT / "skills"


def _assert_same_numbers(a: object, b: object, where: str) -> None:
    """``a`` and ``b`` (parsed JSON) have the same structure, strings and integers, and floats
    equal to 1e-9 relative."""
    assert type(a) is type(b), where
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for key in a:
            _assert_same_numbers(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_same_numbers(x, y, f"{where}[{k}]")
    elif isinstance(a, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12), where
    else:
        assert a == b, where


@pytest.fixture(scope="module")
def script():
    path = ROOT / "scripts" / "make_knot_skill.py"
    spec = importlib.util.spec_from_file_location("make_knot_skill", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _recorded(work: Path, tied: dict[int, bool], name: str = "seeds_0000_0001") -> None:
    """An earlier run's ``record.json`` under ``work/demos/name`` for seeds 0 and 1."""
    folder = work / "demos" / name
    folder.mkdir(parents=True)
    episodes = []
    for seed, skill in ((0, "knot"), (1, "knot_one_shot")):
        fixtures = json.loads((SKILLS / skill / "fixtures.json").read_text())
        episodes.append(
            {
                "seed": seed,
                "file": str(SKILLS / skill / "reference.npz"),
                "tissue_pos": fixtures["stitch_pos"],
                "tissue_quat": fixtures["stitch_quat"],
                "knot_name": "square" if tied[seed] else "half knot",
                "success": tied[seed],
            }
        )
    (folder / "record.json").write_text(json.dumps({"per_episode": episodes}))


def _args(tmp_path: Path, seed: int) -> list[str]:
    folders = ["--out", str(tmp_path / "out"), "--work", str(tmp_path / "work")]
    chosen = ["--one-shot-seed", str(seed)]
    return ["--first", "0", "--episodes", "2", *folders, "--reuse", "--no-checks", *chosen]


def test_the_one_shot_seed_is_learned_from_and_reproduces_the_shipped_skill(
    script, tmp_path: Path
) -> None:
    _recorded(tmp_path / "work", {0: True, 1: True})
    assert script.main(_args(tmp_path, 1)) == 0
    made = tmp_path / "work" / "one_shot"
    shipped = SKILLS / "knot_one_shot"
    # The inputs are copied as they are; what learning computes agrees to rounding: the last
    # bits of its linear algebra differ between CPUs (OpenBLAS picks its kernels by the CPU),
    # 1.5e-11 relative between the machine the skill was made on and an AMD EPYC with AVX2.
    for name in ("reference.npz", "fixtures.json", "policy.json"):
        assert (made / name).read_bytes() == (shipped / name).read_bytes(), name
    _assert_same_numbers(
        json.loads((made / "skill.json").read_text()),
        json.loads((shipped / "skill.json").read_text()),
        "skill.json",
    )
    with np.load(made / "arrays.npz") as a, np.load(shipped / "arrays.npz") as b:
        assert sorted(a.files) == sorted(b.files)
        for key in a.files:
            assert a[key].dtype == b[key].dtype and a[key].shape == b[key].shape, key
            np.testing.assert_allclose(a[key], b[key], rtol=1e-9, atol=1e-12, err_msg=key)
    report = json.loads((tmp_path / "work" / "make_knot_skill.json").read_text())
    assert report["one_shot_seed"] == 1 and report["reference_seed"] == 0


def test_a_one_shot_seed_that_did_not_tie_is_refused(script, tmp_path: Path) -> None:
    _recorded(tmp_path / "work", {0: True, 1: False})
    with pytest.raises(SystemExit, match=r"--one-shot-seed 1: expected one of .*\[0\]"):
        script.main(_args(tmp_path, 1))
    assert not (tmp_path / "work" / "one_shot").exists()


def test_a_one_shot_seed_outside_the_recorded_seeds_is_refused(
    script, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        script.main(_args(tmp_path, 2))
    assert exc.value.code == 2
    assert "--one-shot-seed: expected a recorded seed, 0..1" in capsys.readouterr().err
    assert not (tmp_path / "work").exists()


def test_the_closed_loop_fields_go_into_both_skills_policy_json(script, tmp_path: Path) -> None:
    """``--aim-winds 12 --retry-throws 3`` writes what ``skills/knot``'s ``policy.json`` holds
    (read back by load_policy); without them the file is KNOT_POLICY alone (test above)."""
    from surgsim.evaluation import load_policy

    _recorded(tmp_path / "work", {0: True, 1: True})
    argv = [*_args(tmp_path, 1), "--aim-winds", "12", "--retry-throws", "3"]
    assert script.main(argv) == 0
    for folder in (tmp_path / "out", tmp_path / "work" / "one_shot"):
        written = json.loads((folder / "policy.json").read_text())
        assert written == {"max_deviation": 0.0005, "aim_winds": 0.012, "retry_throws": 3}
        cfg = load_policy(folder).config
        assert cfg.aim_winds == 0.012 and cfg.retry_throws == 3
    shipped = json.loads((SKILLS / "knot" / "policy.json").read_text())
    assert shipped == written


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [("--aim-winds", "-1", "--aim-winds: expected a distance >= 0"),
     ("--retry-throws", "-1", "--retry-throws: expected >= 0")],
)  # fmt: skip
def test_bad_closed_loop_options_are_refused(
    script, tmp_path: Path, capsys: pytest.CaptureFixture[str], flag: str, value: str, message: str
) -> None:
    with pytest.raises(SystemExit) as exc:
        script.main([*_args(tmp_path, 1), flag, value])
    assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "work").exists()


def _stop_at_recording(script, monkeypatch: pytest.MonkeyPatch) -> list[list[str]]:
    """Make the script's ``surgsim`` calls raise ``RuntimeError("would record")``; returns the
    list their arguments are appended to."""
    calls: list[list[str]] = []

    def recording(args: list[str], log: list[str], capture: bool = True) -> str:
        calls.append(args)
        raise RuntimeError("would record")

    monkeypatch.setattr(script, "_surgsim", recording)
    return calls


def test_recordings_of_another_expert_are_not_reused(
    script, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Recordings made with the lifts' swings are reused only by a run with the same swings;
    any other run records its own (here stopped at its first ``surgsim record``)."""
    _recorded(tmp_path / "work", {0: True, 1: True}, name="seeds_0000_0001_swing-5_5")
    calls = _stop_at_recording(script, monkeypatch)
    with pytest.raises(RuntimeError, match="would record"):
        script.main(_args(tmp_path, 1))
    assert calls[0][:3] == ["record", "--scene", "light"] and "--lift-swing" not in calls[0]
    calls.clear()
    with pytest.raises(RuntimeError, match="would record"):
        script.main([*_args(tmp_path, 1), "--lift-swing", "5", "-5"])  # other swings
    swing = calls[0].index("--lift-swing")
    assert calls[0][swing + 1 : swing + 3] == ["5", "-5"]
    monkeypatch.undo()
    assert script.main([*_args(tmp_path, 1), "--lift-swing", "-5", "5"]) == 0  # reused
    report = json.loads((tmp_path / "work" / "make_knot_skill.json").read_text())
    assert report["one_shot_seed"] == 1


def test_recordings_with_the_needle_laid_are_reused_only_with_it(
    script, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--needle-lay MM`` records to its own folders (``_lay12``) and passes the option on;
    a run without it does not reuse them, and a bad height is refused before any recording."""
    _recorded(tmp_path / "work", {0: True, 1: True}, name="seeds_0000_0001_swing-5_5_lay12")
    calls = _stop_at_recording(script, monkeypatch)
    with pytest.raises(RuntimeError, match="would record"):
        script.main([*_args(tmp_path, 1), "--lift-swing", "-5", "5"])  # no lay: not reused
    assert "--needle-lay" not in calls[0]
    calls.clear()
    with pytest.raises(RuntimeError, match="would record"):
        script.main([*_args(tmp_path, 1), "--lift-swing", "-5", "5", "--needle-lay", "10"])
    lay = calls[0].index("--needle-lay")
    assert calls[0][lay + 1] == "10" and calls[0][calls[0].index("--out") + 1].endswith("_lay10")
    with pytest.raises(SystemExit) as exc:
        script.main([*_args(tmp_path, 1), "--needle-lay", "0"])
    assert exc.value.code == 2
    monkeypatch.undo()
    args = [*_args(tmp_path, 1), "--lift-swing", "-5", "5", "--needle-lay", "12"]
    assert script.main(args) == 0  # reused


def test_recordings_of_the_mirrored_hand_are_reused_only_with_it(
    script, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--first-wind -1`` records to its own folders (``_wind-1``, before the swings) and
    passes the option on; a run of the usual hand does not reuse them."""
    _recorded(tmp_path / "work", {0: True, 1: True}, name="seeds_0000_0001_wind-1_swing5_-5")
    calls = _stop_at_recording(script, monkeypatch)
    with pytest.raises(RuntimeError, match="would record"):
        script.main([*_args(tmp_path, 1), "--lift-swing", "5", "-5"])  # the usual hand
    assert "--first-wind" not in calls[0]
    calls.clear()
    with pytest.raises(RuntimeError, match="would record"):
        script.main([*_args(tmp_path, 1), "--first-wind", "-1"])  # no swings: not reused
    wind = calls[0].index("--first-wind")
    assert calls[0][wind + 1] == "-1" and calls[0][calls[0].index("--out") + 1].endswith("_wind-1")
    monkeypatch.undo()
    args = [*_args(tmp_path, 1), "--first-wind", "-1", "--lift-swing", "5", "-5"]
    assert script.main(args) == 0  # reused
