"""Play modes of the 2D soccer server, in its enum order (`PLAYMODE_STRINGS` in `src/types.h`)."""

from __future__ import annotations

PLAYMODE_STRINGS: tuple[str, ...] = (
    "", "before_kick_off", "time_over", "play_on", "kick_off_l", "kick_off_r", "kick_in_l", "kick_in_r",
    "free_kick_l", "free_kick_r", "corner_kick_l", "corner_kick_r", "goal_kick_l", "goal_kick_r",
    "goal_l", "goal_r", "drop_ball", "offside_l", "offside_r", "penalty_kick_l", "penalty_kick_r",
    "first_half_over", "pause", "human_judge", "foul_charge_l", "foul_charge_r", "foul_push_l",
    "foul_push_r", "foul_multiple_attack_l", "foul_multiple_attack_r", "foul_ballout_l", "foul_ballout_r",
    "back_pass_l", "back_pass_r", "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l",
    "catch_fault_r", "indirect_free_kick_l", "indirect_free_kick_r", "penalty_setup_l", "penalty_setup_r",
    "penalty_ready_l", "penalty_ready_r", "penalty_taken_l", "penalty_taken_r", "penalty_miss_l",
    "penalty_miss_r", "penalty_score_l", "penalty_score_r", "illegal_defense_l", "illegal_defense_r",
)
PLAYMODE_INDEX: dict[str, int] = {name: i for i, name in enumerate(PLAYMODE_STRINGS)}

BEFORE_KICK_OFF = "before_kick_off"
TIME_OVER = "time_over"
PLAY_ON = "play_on"

# Modes in which the clock stops and objects still move (server `Stadium::step`); the after-goal
# modes are logged as goal_l / goal_r.
STOPPED_CLOCK = frozenset({
    "goal_l", "goal_r", "offside_l", "offside_r", "illegal_defense_l", "illegal_defense_r",
    "foul_charge_l", "foul_charge_r", "foul_push_l", "foul_push_r", "back_pass_l", "back_pass_r",
    "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l", "catch_fault_r",
})
# Modes in which a kick is a kick fault (server `Player::kick`).
NO_KICK = STOPPED_CLOCK | {BEFORE_KICK_OFF, TIME_OVER}
# Set plays whose taker must kick within drop_ball_time cycles (server `FreeKickRef::freeKick`).
FREE_KICK_LIKE = frozenset({
    "kick_off_l", "kick_off_r", "kick_in_l", "kick_in_r", "free_kick_l", "free_kick_r",
    "corner_kick_l", "corner_kick_r", "indirect_free_kick_l", "indirect_free_kick_r",
})
GOAL_KICKS = frozenset({"goal_kick_l", "goal_kick_r"})


def mode_side(mode: str) -> int:
    """+1 if the mode favours the left team (`..._l`), -1 for the right, 0 otherwise."""
    if mode.endswith("_l"):
        return 1
    if mode.endswith("_r"):
        return -1
    return 0
