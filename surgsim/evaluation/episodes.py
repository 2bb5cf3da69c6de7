"""Randomised episodes, each drawn from its own seed (results do not depend on worker count).

Episode ``i`` of an evaluation seeded ``s`` draws everything from
``numpy.random.default_rng([s, i])``: the tissue pose, the right gripper's start offset and
whether and where an obstacle stands. The obstacles are spread over the episodes exactly: episode
``i`` has one when ``floor((i + 1) f) > floor(i f)`` for the fraction ``f`` (every other
episode at 0.5), so that any run of episodes holds the fraction as closely as it can.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from surgsim.errors import SurgsimError
from surgsim.evaluation.config import EvalConfig
from surgsim.policy.by_fall import world_down

__all__ = ["NOMINAL_STITCH", "EpisodeSpec", "draw_episode"]

#: The nominal stitch of the default scenes (shared geometry), world (m).
NOMINAL_STITCH = (0.0, 0.0, 1.0)


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode's scene.

    Attributes:
        index: the episode's number in its evaluation.
        seed: the evaluation's seed.
        tissue_pos: (3,) stitch point, world (m).
        tissue_quat: (4,) stitch frame (w, x, y, z).
        start_offset: (3,) the right gripper's start offset from its home, world (m).
        obstacle: ``None`` or (centre (3,) world m, radius m) of a ball near the tissue.
    """

    index: int
    seed: int
    tissue_pos: tuple[float, float, float]
    tissue_quat: tuple[float, float, float, float]
    start_offset: tuple[float, float, float]
    obstacle: tuple[tuple[float, float, float], float] | None

    def _down(self) -> np.ndarray:
        """The world's down (-z) in the stitch frame: (3,). The same as the policy's hand
        choice reads (:func:`surgsim.policy.by_fall.world_down`)."""
        return world_down(self.tissue_quat)

    @property
    def slope(self) -> tuple[float, float]:
        """The tissue plane's fall line: the world's down (-z, gravity's direction in every
        scene) in the stitch frame's x and y; its length is the sine of the tissue's tilt.
        (0, 0) for level tissue."""
        down = self._down()
        return float(down[0]), float(down[1])

    @property
    def tilt_deg(self) -> float:
        """Angle of the tissue's normal from the world's up (degrees)."""
        return float(np.degrees(np.arccos(np.clip(-self._down()[2], -1.0, 1.0))))

    def as_dict(self) -> dict[str, object]:
        """JSON-serialisable fields, with the derived ``tilt_deg`` and ``slope``."""
        return {
            "index": self.index,
            "seed": self.seed,
            "tissue_pos": list(self.tissue_pos),
            "tissue_quat": list(self.tissue_quat),
            "tilt_deg": self.tilt_deg,
            "slope": list(self.slope),
            "start_offset": list(self.start_offset),
            "obstacle": None
            if self.obstacle is None
            else {"centre": list(self.obstacle[0]), "radius": self.obstacle[1]},
        }


def _has_obstacle(index: int, fraction: float) -> bool:
    return math.floor((index + 1) * fraction + 1e-9) > math.floor(index * fraction + 1e-9)


def draw_episode(seed: int, index: int, config: EvalConfig | None = None) -> EpisodeSpec:
    """Episode ``index`` of the evaluation seeded ``seed`` (same arguments, same episode)."""
    for name, value in (("seed", seed), ("index", index)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
            raise SurgsimError(f"draw_episode: {name} must be an integer >= 0, got {value!r}")
    cfg = EvalConfig() if config is None else config
    rng = np.random.default_rng([int(seed), int(index)])
    pos = np.asarray(NOMINAL_STITCH) + rng.uniform(-1, 1, 3) * np.asarray(cfg.pos_range)
    turn = Rotation.from_rotvec(rng.uniform(-1, 1, 3) * np.asarray(cfg.rot_range))
    quat = turn.as_quat()[[3, 0, 1, 2]]
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    offset = direction * cfg.start_offset * rng.uniform() ** (1.0 / 3.0)  # uniform in the ball
    obstacle = None
    if _has_obstacle(int(index), cfg.obstacle_fraction):
        hx, hy, z0, z1 = cfg.obstacle_region
        for _ in range(100):
            local = np.array([rng.uniform(-hx, hx), rng.uniform(-hy, hy), rng.uniform(z0, z1)])
            if np.linalg.norm(local) >= cfg.obstacle_clearance:
                break
        else:  # pragma: no cover  (the region is far larger than the clearance)
            raise SurgsimError("draw_episode: no obstacle position clear of the stitch")
        centre = pos + turn.apply(local)
        radius = float(rng.uniform(*cfg.obstacle_radius))
        obstacle = (tuple(float(v) for v in centre), radius)
    return EpisodeSpec(
        index=int(index),
        seed=int(seed),
        tissue_pos=tuple(float(v) for v in pos),
        tissue_quat=tuple(float(v) for v in quat),
        start_offset=tuple(float(v) for v in offset),
        obstacle=obstacle,
    )
