"""``scripts/make_knot_skill.py``'s one-shot choice (``--one-shot-seed``): it learns from that
seed's demonstration, which reproduces the shipped one-shot skill, and refuses seeds it cannot
use. Recordings are stood in for by the shipped skills' reference demonstrations (seed 0's is
``skills/knot``'s, seed 1's ``skills/knot_one_shot``'s), reused as an earlier run's."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SKILLS = ROOT / "skills"
_FILES = ("skill.json", "arrays.npz", "reference.npz", "fixtures.json", "policy.json")


@pytest.fixture(scope="module")
def script():
    path = ROOT / "scripts" / "make_knot_skill.py"
    spec = importlib.util.spec_from_file_location("make_knot_skill", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _recorded(work: Path, tied: dict[int, bool]) -> None:
    """An earlier run's ``record.json`` under ``work/demos`` for seeds 0 and 1."""
    folder = work / "demos" / "seeds_0000_0001"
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
    for name in _FILES:
        assert (made / name).read_bytes() == (SKILLS / "knot_one_shot" / name).read_bytes(), name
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
