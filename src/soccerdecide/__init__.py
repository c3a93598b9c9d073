"""soccerdecide: teach simulated soccer robots what to do next from human examples.

Two published systems on one pipeline: fuzzy rules for a humanoid's walking decisions (RoboCup 3D,
seed A) and C4.5 trees for the 2D ball holder (seed B). See docs/DESIGN.md for the shape.
"""

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    """`__version__`, read from the installed metadata on first use: importlib.metadata costs a
    tenth of a second, which `soccerdecide --help` and every command would otherwise pay."""
    if name != "__version__":
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        value = version("soccerdecide")
    except PackageNotFoundError:  # running from a source tree that is not installed
        value = "0.0.0+unknown"
    globals()["__version__"] = value
    return value


# last, when the package is complete: with Gymnasium already imported this imports the env at once
from soccerdecide import _gym_hook  # noqa: E402

_gym_hook.install()  # registers soccerdecide/GoBehindBall-v0 with Gymnasium (now, or once it is imported)
