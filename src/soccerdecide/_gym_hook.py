"""Register `soccerdecide/GoBehindBall-v0` with Gymnasium on `import soccerdecide`, at no cost without it.

Gymnasium is optional (the `sim` extra) and takes a few tenths of a second to import, which every
`soccerdecide` command would pay if the package imported it eagerly. So: if Gymnasium is already
imported, register now; otherwise a one-shot import hook registers the env right after Gymnasium
is first imported (Gymnasium 1.x no longer loads plugin entry points). Either import order works:
`import soccerdecide; import gymnasium as gym; gym.make("soccerdecide/GoBehindBall-v0")`.
"""

from __future__ import annotations

import importlib.abc
import importlib.util
import sys


def _register() -> None:
    env = sys.modules.get("soccerdecide.humanoid.env")
    if env is not None and not hasattr(env, "register_env"):
        return  # Gymnasium was first imported by env.py itself, which registers when it is done
    from soccerdecide.humanoid.env import register_env

    register_env()


class _RegisterAfterGymnasium(importlib.abc.MetaPathFinder):
    """Finds nothing itself: wraps Gymnasium's own loader so that the env is registered after it runs."""

    def find_spec(self, fullname, path, target=None):
        if fullname != "gymnasium":
            return None
        if self in sys.meta_path:
            sys.meta_path.remove(self)  # one shot; let the real finders find Gymnasium
        spec = importlib.util.find_spec(fullname)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        original = spec.loader.exec_module

        def exec_module(module):
            original(module)
            _register()

        spec.loader.exec_module = exec_module
        return spec


def install() -> None:
    if "gymnasium" in sys.modules:
        _register()
    elif importlib.util.find_spec("gymnasium") is not None and not any(
            isinstance(f, _RegisterAfterGymnasium) for f in sys.meta_path):
        sys.meta_path.insert(0, _RegisterAfterGymnasium())
