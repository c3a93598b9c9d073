"""Play modes of the 2D soccer server, in its enum order (`PLAYMODE_STRINGS` in `src/types.h`).

`PlayMode` is a `StrEnum`: each member *is* the server's spelling, so a mode is written to logs and
messages byte for byte as the server writes it, compares equal to its string and can be looked up
in dicts keyed by strings. Modes that come in a left and a right version are built from their base
and a `Side` (`PlayMode.of("free_kick", Side.LEFT)`), and `mode.side` says whose they are.
"""

from __future__ import annotations

from enum import StrEnum

from soccerdecide.soccer2d.server.sides import Side


class PlayMode(StrEnum):
    """rcssserver's `PlayMode`, members in its enum order, values its `PLAYMODE_STRINGS`."""

    NULL = ""
    BEFORE_KICK_OFF = "before_kick_off"
    TIME_OVER = "time_over"
    PLAY_ON = "play_on"
    KICK_OFF_L = "kick_off_l"
    KICK_OFF_R = "kick_off_r"
    KICK_IN_L = "kick_in_l"
    KICK_IN_R = "kick_in_r"
    FREE_KICK_L = "free_kick_l"
    FREE_KICK_R = "free_kick_r"
    CORNER_KICK_L = "corner_kick_l"
    CORNER_KICK_R = "corner_kick_r"
    GOAL_KICK_L = "goal_kick_l"
    GOAL_KICK_R = "goal_kick_r"
    GOAL_L = "goal_l"
    GOAL_R = "goal_r"
    DROP_BALL = "drop_ball"
    OFFSIDE_L = "offside_l"
    OFFSIDE_R = "offside_r"
    PENALTY_KICK_L = "penalty_kick_l"
    PENALTY_KICK_R = "penalty_kick_r"
    FIRST_HALF_OVER = "first_half_over"
    PAUSE = "pause"
    HUMAN_JUDGE = "human_judge"
    FOUL_CHARGE_L = "foul_charge_l"
    FOUL_CHARGE_R = "foul_charge_r"
    FOUL_PUSH_L = "foul_push_l"
    FOUL_PUSH_R = "foul_push_r"
    FOUL_MULTIPLE_ATTACK_L = "foul_multiple_attack_l"
    FOUL_MULTIPLE_ATTACK_R = "foul_multiple_attack_r"
    FOUL_BALLOUT_L = "foul_ballout_l"
    FOUL_BALLOUT_R = "foul_ballout_r"
    BACK_PASS_L = "back_pass_l"
    BACK_PASS_R = "back_pass_r"
    FREE_KICK_FAULT_L = "free_kick_fault_l"
    FREE_KICK_FAULT_R = "free_kick_fault_r"
    CATCH_FAULT_L = "catch_fault_l"
    CATCH_FAULT_R = "catch_fault_r"
    INDIRECT_FREE_KICK_L = "indirect_free_kick_l"
    INDIRECT_FREE_KICK_R = "indirect_free_kick_r"
    PENALTY_SETUP_L = "penalty_setup_l"
    PENALTY_SETUP_R = "penalty_setup_r"
    PENALTY_READY_L = "penalty_ready_l"
    PENALTY_READY_R = "penalty_ready_r"
    PENALTY_TAKEN_L = "penalty_taken_l"
    PENALTY_TAKEN_R = "penalty_taken_r"
    PENALTY_MISS_L = "penalty_miss_l"
    PENALTY_MISS_R = "penalty_miss_r"
    PENALTY_SCORE_L = "penalty_score_l"
    PENALTY_SCORE_R = "penalty_score_r"
    ILLEGAL_DEFENSE_L = "illegal_defense_l"
    ILLEGAL_DEFENSE_R = "illegal_defense_r"

    @property
    def side(self) -> Side:
        """Whose mode it is: LEFT for `..._l`, RIGHT for `..._r`, NEUTRAL otherwise."""
        return _SIDE[self]

    @classmethod
    def of(cls, base: str, side: Side) -> PlayMode:
        """The `base` mode of `side`: ("goal_kick", RIGHT) -> GOAL_KICK_R."""
        return _BY_BASE[base, side]


_SIDE: dict[PlayMode, Side] = {
    m: Side.LEFT if m.value.endswith("_l") else Side.RIGHT if m.value.endswith("_r") else Side.NEUTRAL
    for m in PlayMode}
_BY_BASE: dict[tuple[str, Side], PlayMode] = {(m.value[:-2], _SIDE[m]): m for m in PlayMode if _SIDE[m]}


def both(base: str) -> frozenset[PlayMode]:
    """The left and the right `base` mode."""
    return frozenset({PlayMode.of(base, Side.LEFT), PlayMode.of(base, Side.RIGHT)})


PLAYMODE_STRINGS: tuple[str, ...] = tuple(m.value for m in PlayMode)
PLAYMODE_INDEX: dict[str, int] = {name: i for i, name in enumerate(PLAYMODE_STRINGS)}

BEFORE_KICK_OFF = PlayMode.BEFORE_KICK_OFF
TIME_OVER = PlayMode.TIME_OVER
PLAY_ON = PlayMode.PLAY_ON
DROP_BALL = PlayMode.DROP_BALL

KICK_OFFS = both("kick_off")
KICK_INS = both("kick_in")
FREE_KICKS = both("free_kick")
INDIRECT_FREE_KICKS = both("indirect_free_kick")
CORNER_KICKS = both("corner_kick")
GOAL_KICKS = both("goal_kick")
GOALS = both("goal")
OFFSIDES = both("offside")
BACK_PASSES = both("back_pass")
FREE_KICK_FAULTS = both("free_kick_fault")
CATCH_FAULTS = both("catch_fault")
ILLEGAL_DEFENSES = both("illegal_defense")

# Modes in which the clock stops and objects still move (server `Stadium::step`); the after-goal
# modes are logged as goal_l / goal_r.
STOPPED_CLOCK = GOALS | OFFSIDES | ILLEGAL_DEFENSES | both("foul_charge") | both("foul_push") \
    | BACK_PASSES | FREE_KICK_FAULTS | CATCH_FAULTS
# Modes in which a kick is a kick fault (server `Player::kick`).
NO_KICK = STOPPED_CLOCK | {BEFORE_KICK_OFF, TIME_OVER}
# Modes in which a successful tackle does not move the ball (server `Player::tackle`: the kick's
# list without the catch faults).
NO_TACKLE = NO_KICK - CATCH_FAULTS
# Set plays whose taker must kick within drop_ball_time cycles (server `FreeKickRef::freeKick`).
FREE_KICK_LIKE = KICK_OFFS | KICK_INS | FREE_KICKS | CORNER_KICKS | INDIRECT_FREE_KICKS
# Set plays, and whose they are: the side that kicks (`Stadium::changePlayMode`; an illegal
# defence gives the ball to the other side).
KICKER_SIDE: dict[PlayMode, Side] = {
    **{m: m.side for m in FREE_KICK_LIKE | GOAL_KICKS},
    **{m: Side(-m.side) for m in ILLEGAL_DEFENSES},
}


def side_letter(mode: str) -> str | None:
    """'l' or 'r' for a mode of the left or the right team (`..._l`, `..._r`), else None (any string:
    logs may hold modes this server does not know)."""
    if mode.endswith("_l"):
        return "l"
    if mode.endswith("_r"):
        return "r"
    return None


def mode_side(mode: str) -> int:
    """+1 if the mode favours the left team (`..._l`), -1 for the right, 0 otherwise."""
    letter = side_letter(mode)
    return 1 if letter == "l" else -1 if letter == "r" else 0
