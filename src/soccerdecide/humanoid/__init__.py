"""The 3D-league humanoid domain of seed A: worlds, skills, features, operators, data collection.

Importing `soccerdecide` registers the Gymnasium environment `soccerdecide/GoBehindBall-v0`
(`soccerdecide._gym_hook`).
Interface (stable): `skills.Skill`, `field.Field`, `world.HumanoidWorld` / `world.State`,
`features.features_from_state` / `features.humanoid_schema`, `placements.draw_placement`,
`referee.BehindBallGoal`.
"""

from soccerdecide.humanoid.field import DEFAULT_FIELD, Field, get_field
from soccerdecide.humanoid.skills import Skill, parse_skill
from soccerdecide.humanoid.world import CYCLE_S, HumanoidWorld, Pose, State

__all__ = ["CYCLE_S", "DEFAULT_FIELD", "Field", "HumanoidWorld", "Pose", "Skill", "State", "get_field",
           "parse_skill"]
