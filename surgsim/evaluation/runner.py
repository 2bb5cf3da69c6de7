"""One episode from a skill folder: load (once per process), draw the scene, run, score."""

from __future__ import annotations

import time
from functools import lru_cache
from pathlib import Path

from surgsim.errors import SurgsimError
from surgsim.evaluation.backends import FrameCallback, failed_result, run_light, run_robot
from surgsim.evaluation.config import EvalConfig
from surgsim.evaluation.episodes import EpisodeSpec, draw_episode
from surgsim.evaluation.result import EpisodeResult
from surgsim.policy import HandByFallPolicy, PolicyConfig, ReplayPolicy, SkillPolicy
from surgsim.policy.by_fall import MIRROR_BAND

__all__ = [
    "BY_FALL_NAME",
    "FIXTURES_NAME",
    "POLICY_NAME",
    "REFERENCE_NAME",
    "load_policy",
    "own_scene",
    "run_episode",
]

#: Optional file in a skill folder: the reference demonstration (orientations, chunk grips).
REFERENCE_NAME = "reference.npz"
#: Optional file in a skill folder: PolicyConfig fields the skill is rolled out with, JSON
#: (e.g. ``{"max_deviation": 0.0005}``; not ``flow``). An explicit ``policy`` argument wins.
POLICY_NAME = "policy.json"
#: Optional file in a skill folder: the demonstration's stitch pose, JSON
#: ``{"stitch_pos": [x, y, z], "stitch_quat": [w, x, y, z]}`` (default: the nominal stitch).
FIXTURES_NAME = "fixtures.json"
#: Optional file in a skill folder: a skill of the mirrored hand to tie with where the tissue
#: falls towards the stitch's -y (and not towards its +x), JSON ``{"mirrored": "<folder in
#: the skill folder>", "band": 0.04}`` (:class:`surgsim.policy.HandByFallPolicy`; ``band``
#: optional).
BY_FALL_NAME = "by_fall.json"


def load_policy(
    skill_dir: str | Path, policy: PolicyConfig | None = None, replay: bool = False
) -> SkillPolicy | ReplayPolicy | HandByFallPolicy:
    """The policy of the skill in folder ``skill_dir``; its ``reference.npz`` (a
    demonstration file), ``policy.json`` (PolicyConfig fields, unless ``policy`` is given) and
    ``fixtures.json`` (the demonstrated stitch pose, which replaces
    ``PolicyConfig.source_stitch_*``) are used when present. ``replay``: the reference
    demonstration itself moved rigidly with the stitch (:class:`ReplayPolicy`, the control
    experiment), which needs ``reference.npz``. With ``by_fall.json`` the folder's skill is the
    usual hand's and the folder it names the mirrored hand's (:class:`HandByFallPolicy`;
    ``replay`` replays the usual hand's demonstration)."""
    folder = Path(skill_dir)
    usual = _load_one(folder, policy, replay)
    by_fall = folder / BY_FALL_NAME
    if replay or not by_fall.is_file():
        return usual
    mirrored_dir, band = _by_fall_file(by_fall)
    mirrored = _load_one(mirrored_dir, policy, False)
    assert isinstance(usual, SkillPolicy) and isinstance(mirrored, SkillPolicy)
    return HandByFallPolicy(usual, mirrored, band)


def _read_json(path: Path) -> object:
    """The JSON value in ``path``; a SurgsimError naming it when unreadable."""
    import json

    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise SurgsimError(f"{path}: not a readable JSON file ({exc})") from None


def _by_fall_file(path: Path) -> tuple[Path, float]:
    """The mirrored skill's folder and the band of a skill folder's ``by_fall.json``."""
    values = _read_json(path)
    if (
        not isinstance(values, dict)
        or not isinstance(values.get("mirrored"), str)
        or set(values) - {"mirrored", "band"}
    ):
        raise SurgsimError(
            f'{path}: expected {{"mirrored": "<folder>", "band": 0.04}} ("band" optional), got '
            f"{values!r}"
        )
    folder = path.parent / values["mirrored"]
    if not folder.is_dir():
        raise SurgsimError(f"{path}: mirrored: no skill folder {folder}")
    band = values.get("band", MIRROR_BAND)
    if isinstance(band, bool) or not isinstance(band, int | float) or not 0 < band < 1:
        raise SurgsimError(f"{path}: band {band!r}, expected a number between 0 and 1")
    return folder, float(band)


def _load_one(
    folder: Path, policy: PolicyConfig | None, replay: bool
) -> SkillPolicy | ReplayPolicy:
    """:func:`load_policy` of one skill folder, without ``by_fall.json``."""
    import dataclasses
    import json

    from surgsim.demonstration import load_demonstration
    from surgsim.skill import Skill

    skill = Skill.load(folder)
    ref_path = folder / REFERENCE_NAME
    reference = load_demonstration(ref_path) if ref_path.is_file() else None
    cfg = _policy_file(folder / POLICY_NAME) if policy is None else policy
    fx_path = folder / FIXTURES_NAME
    if fx_path.is_file():
        try:
            fx = json.loads(fx_path.read_text())
            pos, quat = fx["stitch_pos"], fx["stitch_quat"]
        except (OSError, json.JSONDecodeError, KeyError, TypeError) as exc:
            raise SurgsimError(
                f'{fx_path}: expected JSON {{"stitch_pos": [x, y, z], "stitch_quat": '
                f"[w, x, y, z]}} ({type(exc).__name__}: {exc})"
            ) from None
        try:
            cfg = dataclasses.replace(
                cfg, source_stitch_pos=tuple(pos), source_stitch_quat=tuple(quat)
            )
        except (TypeError, ValueError) as exc:
            raise SurgsimError(f"{fx_path}: {exc}") from None
    if replay:
        if reference is None:
            raise SurgsimError(f"{folder}: replaying the demonstration needs {REFERENCE_NAME}")
        return ReplayPolicy(reference, cfg.source_stitch_pos, cfg.source_stitch_quat)
    return SkillPolicy(skill, cfg, reference=reference)


def _policy_file(path: Path) -> PolicyConfig:
    """The PolicyConfig of a skill folder's ``policy.json`` (defaults when there is none)."""
    import dataclasses

    if not path.is_file():
        return PolicyConfig()
    values = _read_json(path)
    names = {f.name for f in dataclasses.fields(PolicyConfig)} - {"flow"}
    if not isinstance(values, dict) or set(values) - names:
        unknown = sorted(set(values) - names) if isinstance(values, dict) else values
        raise SurgsimError(
            f"{path}: expected a JSON object of PolicyConfig fields {sorted(names)}, got "
            f"{unknown!r}"
        )
    try:
        return PolicyConfig(
            **{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}
        )
    except (TypeError, ValueError) as exc:
        raise SurgsimError(f"{path}: {exc}") from None


def own_scene(skill_dir: str | Path) -> EpisodeSpec:
    """The scene the skill's reference demonstration was recorded in (``fixtures.json``'s
    stitch pose; no obstacle, no start offset), as episode 0 of seed 0."""
    pol = load_policy(skill_dir)
    cfg = (pol.usual if isinstance(pol, HandByFallPolicy) else pol).config
    return EpisodeSpec(
        index=0,
        seed=0,
        tissue_pos=tuple(float(v) for v in cfg.source_stitch_pos),
        tissue_quat=tuple(float(v) for v in cfg.source_stitch_quat),
        start_offset=(0.0, 0.0, 0.0),
        obstacle=None,
    )


@lru_cache(maxsize=4)
def _cached_policy(
    skill_dir: str, policy: PolicyConfig | None, replay: bool
) -> SkillPolicy | ReplayPolicy | HandByFallPolicy:
    # One policy per worker process: its flows (one per primitive group) are reused.
    return load_policy(skill_dir, policy, replay)


def run_episode(
    skill_dir: str | Path,
    seed: int,
    index: int,
    config: EvalConfig | None = None,
    policy: PolicyConfig | None = None,
    on_frame: FrameCallback | None = None,
    replay: bool = False,
    spec: EpisodeSpec | None = None,
) -> EpisodeResult:
    """Episode ``index`` of the evaluation seeded ``seed``: the same arguments give the same
    result in any process. Bad input (skill folder, seed) raises SurgsimError; anything that
    goes wrong inside the episode is returned as a failure with its cause. ``on_frame(model,
    data)`` gets frames at 30 Hz simulated. ``replay``: roll out the
    reference demonstration instead of the skill (:func:`load_policy`). ``spec``: this scene
    instead of the drawn one (e.g. :func:`own_scene`)."""
    cfg = EvalConfig() if config is None else config
    spec = draw_episode(seed, index, cfg) if spec is None else spec
    pol = _cached_policy(str(Path(skill_dir).resolve()), policy, replay)
    clock = time.perf_counter()
    runner = run_robot if cfg.backend == "robot" else run_light
    try:
        return runner(pol, spec, cfg, on_frame)
    except Exception as exc:
        # An episode's crash (a scoring that cannot read, a solver that gives up) is a
        # result with its cause, not the end of the evaluation.
        return failed_result(spec, "error", f"{type(exc).__name__}: {exc}", clock)
