"""The 3D-league humanoid domain of seed A: worlds, skills, features, operators, data collection.

Importing this package registers the Gymnasium environment `soccerdecide/GoBehindBall-v0`.
Interface (stable): `skills.Skill`, `field.Field`, `world.HumanoidWorld` / `world.State`,
`features.features_from_state` / `features.humanoid_schema`, `placements.draw_placement`,
`referee.BehindBallGoal`.
"""

from soccerdecide.humanoid.field import DEFAULT_FIELD, Field, get_field
from soccerdecide.humanoid.skills import Skill, parse_skill
from soccerdecide.humanoid.world import CYCLE_S, HumanoidWorld, Pose, State


def _register_gymnasium_env() -> None:
    try:
        from soccerdecide.humanoid.env import register_env
    except ImportError:  # pragma: no cover - gymnasium is a dependency; tolerate a broken install
        return
    register_env()


_register_gymnasium_env()

__all__ = ["CYCLE_S", "DEFAULT_FIELD", "Field", "HumanoidWorld", "Pose", "Skill", "State", "get_field",
           "parse_skill"]
