"""What an evaluation draws and runs, in one frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from surgsim.errors import SurgsimError

__all__ = ["BACKENDS", "EvalConfig"]

#: Where episodes run: ``"robot"``, the full scene through the trocar-constrained controllers
#: (:mod:`surgsim.tasks.robot`); ``"light"``, the light scene's mocap grippers
#: (:mod:`surgsim.tasks.mocap`; no robots, ribcage or physical obstacles: the policy still plans
#: around the drawn obstacle).
BACKENDS = ("robot", "light")


@dataclass(frozen=True)
class EvalConfig:
    """The randomised scene family and how episodes are run.

    Attributes:
        backend: one of :data:`BACKENDS`.
        target: the knot name that counts as success (``surgsim.scoring`` names).
        pos_range: the stitch moves uniformly within +-this per world axis of the nominal
            stitch (m): across the grippers' workspace.
        rot_range: the tissue turns about its x, y, z axes by uniform angles within +-this
            (rad): x and y tilt its surface, z turns the bite.
        start_offset: the right gripper starts up to this far (m, uniform in a ball) from its
            home pose; the left one holds the needle where the start state puts it.
        obstacle_fraction: fraction of episodes with an obstacle (a ball near the tissue).
        obstacle_radius: (min, max) ball radius (m).
        obstacle_region: half sizes (x, y) and the (min, max) height above the tissue of the
            box, in the stitch frame, in which the ball's centre is drawn (m).
        obstacle_clearance: the centre stays at least this far from the stitch (m).
        time_limit: simulated seconds after which the plan is cut (None: the whole plan); a
            short limit makes a smoke test, not an evaluation.
        pull_test: run the security pull test after the tie (``held`` needs it).
        settle: seconds with the jaws open after the plan, before scoring; ``None`` (the
            default) settles as long as the backend's scripted expert does before its
            demonstrations are scored (:meth:`settle_seconds`), so that a skill and the
            demonstrations it learned from are scored alike.
        use_topoly: read the knot with topoly's HOMFLY-PT as well as the built-in invariants
            (importing topoly costs a few seconds per worker; the built-in table alone names
            the knots up to the square and granny).
    """

    backend: str = "robot"
    target: str = "square"
    pos_range: tuple[float, float, float] = (0.01, 0.01, 0.005)
    rot_range: tuple[float, float, float] = (0.1, 0.1, 0.3)
    start_offset: float = 0.005
    obstacle_fraction: float = 0.5
    obstacle_radius: tuple[float, float] = (0.003, 0.005)
    obstacle_region: tuple[float, float, float, float] = (0.03, 0.03, 0.015, 0.04)
    obstacle_clearance: float = 0.015
    time_limit: float | None = None
    pull_test: bool = True
    settle: float | None = None
    use_topoly: bool = True

    def settle_seconds(self) -> float:
        """Seconds the thread settles with the jaws open before scoring (s): ``settle``, or
        where it is ``None`` the backend's scripted expert's (light:
        :data:`surgsim.tasks.mocap.SETTLE_S`, robot: :data:`surgsim.tasks.robot.SETTLE_S`)."""
        if self.settle is not None:
            return float(self.settle)
        if self.backend == "light":
            from surgsim.tasks.mocap import SETTLE_S
        else:
            from surgsim.tasks.robot import SETTLE_S
        return float(SETTLE_S)

    def __post_init__(self) -> None:
        if self.backend not in BACKENDS:
            raise SurgsimError(
                f"EvalConfig.backend: expected one of {BACKENDS}, got {self.backend!r}"
            )
        for name, n in (("pos_range", 3), ("rot_range", 3), ("obstacle_radius", 2),
                        ("obstacle_region", 4)):  # fmt: skip
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != (n,) or not np.isfinite(v).all() or np.any(v < 0):
                raise SurgsimError(
                    f"EvalConfig.{name}: expected {n} non-negative numbers, got "
                    f"{getattr(self, name)!r}"
                )
        lo, hi = self.obstacle_radius
        if not 0 < lo <= hi:
            raise SurgsimError(
                f"EvalConfig.obstacle_radius: expected 0 < min <= max, got {self.obstacle_radius}"
            )
        if not self.obstacle_region[2] <= self.obstacle_region[3]:
            raise SurgsimError("EvalConfig.obstacle_region: expected height min <= max")
        if not 0.0 <= self.obstacle_fraction <= 1.0:
            raise SurgsimError(
                f"EvalConfig.obstacle_fraction: expected 0 .. 1, got {self.obstacle_fraction}"
            )
        if not (np.isfinite(self.start_offset) and 0.0 <= self.start_offset <= 0.02):
            raise SurgsimError(
                f"EvalConfig.start_offset: expected 0 .. 0.02 m, got {self.start_offset}"
            )
        if self.time_limit is not None and not (
            np.isfinite(self.time_limit) and self.time_limit > 0
        ):
            raise SurgsimError(
                f"EvalConfig.time_limit: expected None or > 0 s, got {self.time_limit}"
            )
        if self.settle is not None and not (np.isfinite(self.settle) and self.settle > 0):
            raise SurgsimError(f"EvalConfig.settle: expected > 0 s, got {self.settle}")
        if self.obstacle_clearance < 0:
            raise SurgsimError("EvalConfig.obstacle_clearance: expected >= 0 m")
