"""soccerdecide: teach simulated soccer robots what to do next from human examples.

Two published systems on one pipeline: fuzzy rules for a humanoid's walking decisions (RoboCup 3D,
seed A) and C4.5 trees for the 2D ball holder (seed B). See docs/DESIGN.md for the shape.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("soccerdecide")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

from soccerdecide import _gym_hook

_gym_hook.install()  # registers soccerdecide/GoBehindBall-v0 with Gymnasium (now, or once it is imported)

__all__ = ["__version__"]
