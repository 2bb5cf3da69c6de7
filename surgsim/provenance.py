"""What produced a figure: the versions of surgsim and of the libraries its numbers depend on.

Simulated outcomes (which seeds tie, success rates) change with MuJoCo's release: its solver's
arithmetic is reordered between versions (4.1 vectorised it), and the tie is chaotic at the
tremor's scale. Every JSON report therefore says what it was measured with.
"""

from __future__ import annotations

import platform
from importlib import metadata

from surgsim import __version__

__all__ = ["software_versions"]

#: Distributions whose versions a report records, besides surgsim itself.
_LIBRARIES = ("mujoco", "numpy", "scipy", "numba", "topoly")


def software_versions() -> dict[str, str]:
    """Versions of Python, surgsim and the numerical libraries, e.g. ``{"python": "3.12.3",
    "surgsim": "0.1.0", "mujoco": "4.1.0", ...}``; a library not installed reads ``"absent"``."""
    out = {"python": platform.python_version(), "surgsim": __version__}
    for name in _LIBRARIES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "absent"
    return out
