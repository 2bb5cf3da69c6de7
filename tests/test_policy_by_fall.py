"""The hand chosen by the tissue's fall (surgsim.policy.HandByFallPolicy, by_fall.json)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from surgsim.errors import SurgsimError
from surgsim.evaluation import load_policy
from surgsim.policy import Fixtures, HandByFallPolicy, SkillPolicy, fall_line

SKILLS = Path(__file__).resolve().parents[1] / "skills"


def _turned(rotvec: list[float]) -> Fixtures:
    q = Rotation.from_rotvec(rotvec).as_quat()[[3, 0, 1, 2]]
    return Fixtures((0.0, 0.0, 1.0), tuple(q.tolist()))


def test_fall_line_of_level_and_tilted_tissue() -> None:
    assert fall_line(Fixtures()) == pytest.approx((0.0, 0.0), abs=1e-15)
    # Turned about the stitch's x by +0.1 rad, the tissue's +y side rises: it falls to -y.
    assert fall_line(_turned([0.1, 0.0, 0.0])) == pytest.approx((0.0, -np.sin(0.1)), abs=1e-12)
    # About its y by +0.1 rad, its +x side sinks: it falls to +x.
    assert fall_line(_turned([0.0, 0.1, 0.0])) == pytest.approx((np.sin(0.1), 0.0), abs=1e-12)
    # A turn about the tissue's normal changes nothing.
    assert fall_line(_turned([0.0, 0.0, 0.5])) == pytest.approx((0.0, 0.0), abs=1e-12)


@pytest.fixture(scope="module")
def two_hands() -> HandByFallPolicy:
    usual = load_policy(SKILLS / "knot_one_shot")
    other = load_policy(SKILLS / "knot" / "mirrored")
    assert isinstance(usual, SkillPolicy) and isinstance(other, SkillPolicy)
    return HandByFallPolicy(usual, other)


def test_the_mirrored_hand_ties_where_the_tissue_falls_towards_minus_y(
    two_hands: HandByFallPolicy,
) -> None:
    assert two_hands.choose(Fixtures()) is two_hands.usual
    assert two_hands.choose(_turned([0.03, 0.0, 0.0])) is two_hands.usual  # within the band
    assert two_hands.choose(_turned([0.05, 0.0, 0.0])) is two_hands.mirrored
    assert two_hands.choose(_turned([-0.05, 0.0, 0.0])) is two_hands.usual  # towards +y
    assert two_hands.choose(_turned([0.05, -0.1, 0.0])) is two_hands.mirrored  # and to -x
    assert two_hands.choose(_turned([0.05, 0.03, 0.0])) is two_hands.mirrored  # a little to +x
    assert two_hands.choose(_turned([0.05, 0.1, 0.0])) is two_hands.usual  # and to +x


def test_hand_by_fall_refuses_bad_input(two_hands: HandByFallPolicy) -> None:
    with pytest.raises(SurgsimError, match="band"):
        HandByFallPolicy(two_hands.usual, two_hands.mirrored, band=0.0)
    with pytest.raises(SurgsimError, match="mirrored must be a SkillPolicy"):
        HandByFallPolicy(two_hands.usual, "skills/knot")  # type: ignore[arg-type]
    with pytest.raises(SurgsimError, match="fixtures"):
        two_hands.choose((0.0, 0.0, 1.0))  # type: ignore[arg-type]


def test_a_skill_folder_names_its_mirrored_hand_in_by_fall_json(tmp_path: Path) -> None:
    folder = tmp_path / "knot"
    shutil.copytree(SKILLS / "knot_one_shot", folder)
    shutil.copytree(SKILLS / "knot" / "mirrored", folder / "other_hand")
    assert isinstance(load_policy(folder), SkillPolicy)  # no by_fall.json: one hand
    (folder / "by_fall.json").write_text(json.dumps({"mirrored": "other_hand", "band": 0.05}))
    pol = load_policy(folder)
    assert isinstance(pol, HandByFallPolicy)
    assert pol.band == 0.05
    mirrored = load_policy(SKILLS / "knot" / "mirrored")
    assert isinstance(mirrored, SkillPolicy)
    assert pol.mirrored.config == mirrored.config  # its own fixtures.json and policy.json
    assert pol.mirrored.config != pol.usual.config
    # The control experiment replays the usual hand's demonstration.
    assert type(load_policy(folder, replay=True)).__name__ == "ReplayPolicy"
    for bad, match in (
        ({"mirrored": "nowhere"}, "no skill folder"),
        ({"mirrored": "other_hand", "band": 2}, "band"),
        ({"mirror": "other_hand"}, "expected"),
    ):
        (folder / "by_fall.json").write_text(json.dumps(bad))
        with pytest.raises(SurgsimError, match=match) as err:
            load_policy(folder)
        assert "by_fall.json" in str(err.value)
    (folder / "by_fall.json").write_text("{not json")
    with pytest.raises(SurgsimError, match=r"by_fall\.json: not a readable JSON"):
        load_policy(folder)
