"""``scripts/expert_in_eval_scenes.py``: the parts of the suture its ``--slope-on`` acts on,
and its refusal of options that would be ignored."""

from __future__ import annotations

import pytest

from surgsim.sim.light import LightScene


@pytest.fixture(scope="module")
def script(load_script):
    return load_script("expert_in_eval_scenes")


def test_the_parts_split_the_suture_outside_the_bite(script) -> None:
    scene = LightScene()
    m, suture = scene.model, scene.suture
    parts = {p: script._part_bodies(scene, p) for p in script.PARTS}
    vertices = [m.body(name).id for name in suture.vertex_bodies]
    bite = {vertices[i] for i in suture.held_vertices}
    needle = m.body("suture/needle").id
    everything = [b for p in script.PARTS for b in parts[p]]
    assert len(everything) == len(set(everything))  # no body in two parts
    assert set(everything) | bite == set(vertices) | {needle}
    assert parts["tail"] == vertices[: suture.held_vertices[0]]
    assert needle in parts["free"] and vertices[-1] in parts["free"]


def test_slope_on_needs_gravity_with_tissue(script, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        script.main(["--only", "0", "--slope-on", "tail"])
    assert exc.value.code == 2
    assert "--gravity-with-tissue" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("option", "mm"),
    [("--tremor", "-0.1"), ("--tremor", "2"), ("--needle-lay", "0"), ("--needle-lay", "35"),
     ("--needle-lay", "nan"), ("--closed-loop", "0"), ("--closed-loop", "-3"),
     ("--closed-loop", "nan")],
)  # fmt: skip
def test_millimetres_outside_the_experts_bounds_are_refused(
    script, option: str, mm: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        script.main(["--only", "0", option, mm])
    assert exc.value.code == 2
    assert option in capsys.readouterr().err


def test_the_hand_is_mirrored_only_where_the_tissue_falls_towards_minus_y(script) -> None:
    swings = (-0.005, 0.005)
    assert script.hand_for_fall(-0.05, 1, swings) == (-1, (0.005, -0.005))
    assert script.hand_for_fall(-0.03, 1, swings) == (1, swings)  # within the band
    assert script.hand_for_fall(0.09, 1, swings) == (1, swings)
    assert script.hand_for_fall(-0.09, -1, ()) == (1, ())
