"""Build a humanoid world by name (`kinematic`; `mujoco` once its module is installed)."""

from __future__ import annotations

import importlib

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.field import Field, get_field
from soccerdecide.humanoid.world import HumanoidWorld

WORLD_NAMES: tuple[str, ...] = ("kinematic", "mujoco")


def make_world(name: str = "kinematic", profile: str = "t1", field: str | Field = "simspark") -> HumanoidWorld:
    """A world by name. `profile` applies to the kinematic world only (a name or a JSON path)."""
    fld = get_field(field)
    if name == "kinematic":
        from soccerdecide.humanoid.kinematic import KinematicWorld

        return KinematicWorld(profile=profile, field=fld)
    if name == "mujoco":
        try:
            module = importlib.import_module("soccerdecide.humanoid.mujoco")
        except ImportError:
            module = None
        factory = getattr(module, "make_mujoco_world", None)
        if factory is None:
            raise SoccerdecideError("world 'mujoco' is not available in this build (use --world kinematic)")
        return factory(field=fld)
    raise SoccerdecideError(f"unknown world '{name}' (expected one of: {', '.join(WORLD_NAMES)})")
