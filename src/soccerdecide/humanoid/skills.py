"""The six walking skills of seed A (Table 1); the numbers are the dataset labels.

`POLICY_COMMANDS` gives the velocity command (vx m/s, vy m/s, yaw rate rad/s) that the MuJoCo world
sends to the T1 locomotion policy for each skill (spec `humanoid.md`, table "Skills").
"""

from __future__ import annotations

from enum import IntEnum

from soccerdecide.errors import SoccerdecideError


class Skill(IntEnum):
    """A skill; its integer value is the label written in datasets ("0".."5")."""

    FORWARD_WALK = 0
    TURN_LEFT = 1
    TURN_RIGHT = 2
    LEFT_WALK = 3
    RIGHT_WALK = 4
    BACKWARD_WALK = 5


SKILLS: tuple[Skill, ...] = tuple(Skill)
SKILL_NAMES: tuple[str, ...] = tuple(s.name for s in Skill)
N_SKILLS = len(SKILLS)

#: Velocity command per skill for a learned walking policy: (vx m/s, vy m/s, yaw rate rad/s), body frame.
POLICY_COMMANDS: dict[Skill, tuple[float, float, float]] = {
    Skill.FORWARD_WALK: (0.4, 0.0, 0.0),
    Skill.TURN_LEFT: (0.0, 0.0, 0.4),
    Skill.TURN_RIGHT: (0.0, 0.0, -0.4),
    Skill.LEFT_WALK: (0.0, 0.15, 0.0),
    Skill.RIGHT_WALK: (0.0, -0.15, 0.0),
    Skill.BACKWARD_WALK: (-0.25, 0.0, 0.0),
}


def parse_skill(value: object) -> Skill:
    """A skill from its number (0-5, int or digit string) or name (any case); one-line error otherwise."""
    if isinstance(value, Skill):
        return value
    if isinstance(value, bool):
        raise SoccerdecideError(f"unknown skill {value!r} (expected 0-5 or one of {', '.join(SKILL_NAMES)})")
    if isinstance(value, int):
        if 0 <= value < N_SKILLS:
            return Skill(value)
    elif isinstance(value, str):
        text = value.strip()
        if text.isdigit() and 0 <= int(text) < N_SKILLS:
            return Skill(int(text))
        if text.upper() in SKILL_NAMES:
            return Skill[text.upper()]
    else:
        try:  # numpy integers and the like
            as_int = int(value)  # type: ignore[call-overload]
        except (TypeError, ValueError):
            as_int = -1
        if 0 <= as_int < N_SKILLS and as_int == value:
            return Skill(as_int)
    raise SoccerdecideError(f"unknown skill {value!r} (expected 0-5 or one of {', '.join(SKILL_NAMES)})")
