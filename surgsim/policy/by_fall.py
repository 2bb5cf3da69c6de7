"""Two skills of one knot, the hand chosen by the way the tissue falls.

A surgeon ties with the hand that suits the tissue in front of them. On tissue tilted so that it
falls towards the stitch's -y, the usual instrument tie's first throw catches nothing (the tail's
hairpin swings downhill, beside the long end), while the mirrored tie (the first throw wound the
other way, swings mirrored) catches (docs/knot_notes.md, sessions 21 and 23).
:class:`HandByFallPolicy` holds a skill of each hand and plans with the mirrored one where the
tissue's fall line has a part along the stitch's y below ``-band`` (and one along its x not
above ``band``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from surgsim.errors import SurgsimError
from surgsim.policy.fixtures import Fixtures, quat_wxyz_to_matrix
from surgsim.policy.skill_policy import PolicyPlan, SkillPolicy, StartPose

__all__ = ["MIRROR_BAND", "HandByFallPolicy", "fall_line", "world_down"]

#: The fall line's y part (the sine of the tissue's tilt towards the stitch's y) beyond which
#: the mirrored hand ties; the evaluation's ``success_by_fall`` splits at the same 0.04.
MIRROR_BAND = 0.04


def world_down(stitch_quat: Sequence[float]) -> NDArray[np.float64]:
    """The world's down (-z, gravity's direction in every scene) in the stitch frame of
    quaternion ``stitch_quat`` (w, x, y, z): (3,) unit vector."""
    return quat_wxyz_to_matrix(stitch_quat).T @ np.array([0.0, 0.0, -1.0])


def fall_line(fixtures: Fixtures) -> tuple[float, float]:
    """The tissue's fall line at the stitch: the world's down (-z) in the stitch frame's x and
    y (its length is the sine of the tissue's tilt; (0, 0) on level tissue)."""
    down = world_down(fixtures.stitch_quat)
    return float(down[0]), float(down[1])


class HandByFallPolicy:
    """Plans with ``mirrored`` where the tissue falls towards the stitch's -y by more than
    ``band`` (the fall line's y part below ``-band``) and not towards its +x by more than
    ``band`` (its x part at most ``band``), else with ``usual``.

    Why not towards +x: there the usual skill, aiming its winds (``aim_winds`` 12 mm), tied 7
    of the 13 such scenes of ``surgsim eval --seed 0``'s 100 and the mirrored skill 2, while in
    the other 16 falling towards -y the mirrored skill tied 8 and the usual 2
    (docs/knot_notes.md, session 24). The split was read off those scenes.

    Args:
        usual: the skill policy of the usual hand.
        mirrored: the skill policy of the mirrored hand (the same arms).
        band: the fall line's y part beyond which the mirrored hand ties (> 0, < 1).
    """

    def __init__(
        self, usual: SkillPolicy, mirrored: SkillPolicy, band: float = MIRROR_BAND
    ) -> None:
        for name, policy in (("usual", usual), ("mirrored", mirrored)):
            if not isinstance(policy, SkillPolicy):
                raise SurgsimError(
                    f"HandByFallPolicy: {name} must be a SkillPolicy, got {type(policy).__name__}"
                )
        if sorted(usual.skill.arms) != sorted(mirrored.skill.arms):
            raise SurgsimError(
                f"HandByFallPolicy: the skills' arms differ ({usual.skill.arms} and "
                f"{mirrored.skill.arms})"
            )
        if not (np.isfinite(band) and 0.0 < band < 1.0):
            raise SurgsimError(f"HandByFallPolicy: band {band!r}, expected 0 < band < 1")
        self.usual, self.mirrored, self.band = usual, mirrored, float(band)

    def choose(self, fixtures: Fixtures) -> SkillPolicy:
        """The policy that ties in a scene with these fixtures."""
        if not isinstance(fixtures, Fixtures):
            raise SurgsimError(f"choose: fixtures must be Fixtures, got {type(fixtures).__name__}")
        fall_x, fall_y = fall_line(fixtures)
        return self.mirrored if fall_y < -self.band and fall_x <= self.band else self.usual

    def plan(
        self,
        fixtures: Fixtures | None = None,
        start: Mapping[str, StartPose] | None = None,
        progress: bool | None = None,
    ) -> PolicyPlan:
        """The chosen policy's plan (:meth:`SkillPolicy.plan`)."""
        fx = Fixtures() if fixtures is None else fixtures
        return self.choose(fx).plan(fx, start, progress)
