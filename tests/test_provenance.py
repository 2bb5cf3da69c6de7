"""Reports say what they were measured with."""

from __future__ import annotations

import mujoco
import numpy as np

import surgsim
from surgsim.provenance import software_versions


def test_versions_are_the_installed_ones() -> None:
    v = software_versions()
    assert v["surgsim"] == surgsim.__version__
    assert v["mujoco"] == mujoco.__version__
    assert v["numpy"] == np.__version__
    assert set(v) == {"python", "surgsim", "mujoco", "numpy", "scipy", "numba", "topoly"}
