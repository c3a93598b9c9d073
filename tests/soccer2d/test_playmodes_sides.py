"""Play modes and sides as enums with the server's spellings; the referees in the server's order."""

from __future__ import annotations

import pytest

from soccerdecide.soccer2d.server.physics import PhysicsListener
from soccerdecide.soccer2d.server.playmodes import (
    FREE_KICK_LIKE,
    KICKER_SIDE,
    PLAYMODE_INDEX,
    PLAYMODE_STRINGS,
    STOPPED_CLOCK,
    PlayMode,
    side_letter,
)
from soccerdecide.soccer2d.server.referee import (
    BallStuckRef,
    CatchRef,
    FoulRef,
    FreeKickRef,
    OffsideRef,
    TimeRef,
    TouchRef,
)
from soccerdecide.soccer2d.server.sides import Side, same_team, side_of, team_of, unum_of

from .helpers import IdleTeam


def test_play_modes_are_the_server_strings_in_its_enum_order() -> None:
    # rcssserver's PLAYMODE_STRINGS (src/types.h): index = the byte binary logs store
    assert PLAYMODE_STRINGS[:5] == ("", "before_kick_off", "time_over", "play_on", "kick_off_l")
    assert PLAYMODE_STRINGS[-2:] == ("illegal_defense_l", "illegal_defense_r") and len(PLAYMODE_STRINGS) == 52
    assert PLAYMODE_INDEX["free_kick_fault_r"] == 35
    assert [m.value for m in PlayMode] == list(PLAYMODE_STRINGS)


def test_a_play_mode_is_its_string_byte_for_byte() -> None:
    mode = PlayMode.CORNER_KICK_R
    assert mode == "corner_kick_r" and f"(playmode 12 {mode})" == "(playmode 12 corner_kick_r)"
    assert str(mode) == "corner_kick_r" and {"corner_kick_r": 1}[mode] == 1
    assert PlayMode("offside_l") is PlayMode.OFFSIDE_L
    with pytest.raises(ValueError):
        PlayMode("offside")


def test_sides_of_modes() -> None:
    assert PlayMode.of("goal_kick", Side.RIGHT) is PlayMode.GOAL_KICK_R
    assert PlayMode.of("free_kick", -Side.RIGHT) is PlayMode.FREE_KICK_L  # -side is a plain int
    assert PlayMode.KICK_IN_L.side is Side.LEFT and PlayMode.PLAY_ON.side is Side.NEUTRAL
    assert KICKER_SIDE[PlayMode.ILLEGAL_DEFENSE_L] is Side.RIGHT  # the other side gets the ball
    assert PlayMode.FREE_KICK_FAULT_L not in KICKER_SIDE and PlayMode.OFFSIDE_L in STOPPED_CLOCK
    assert PlayMode.FREE_KICK_FAULT_L not in FREE_KICK_LIKE
    assert side_letter("goal_l") == "l" and side_letter("playmode_60") is None


def test_player_indices() -> None:
    assert [side_of(i) for i in (0, 10, 11, 21)] == [Side.LEFT, Side.LEFT, Side.RIGHT, Side.RIGHT]
    assert [team_of(i) for i in (0, 10, 11, 21)] == [0, 0, 1, 1]
    assert [unum_of(i) for i in (0, 10, 11, 21)] == [1, 11, 1, 11]
    assert side_of(3).char == "l" and Side.from_char("r") is Side.RIGHT
    assert same_team(2, 9) and not same_team(2, 12) and not same_team(-1, 0)
    with pytest.raises(ValueError, match="side must be 'l' or 'r', not 'x'"):
        Side.from_char("x")


def test_the_referees_are_physics_listeners_in_the_servers_order() -> None:
    from soccerdecide.soccer2d.server.match import Match

    m = Match(IdleTeam("L"), IdleTeam("R"), seed=0, noise=False)
    assert [type(r) for r in m.ref.referees] == [TimeRef, BallStuckRef, OffsideRef, FreeKickRef, TouchRef,
                                                 CatchRef, FoulRef]
    assert all(isinstance(r, PhysicsListener) for r in (m.ref, *m.ref.referees))
    assert m.phys.listener is m.ref
    m.ref.change_play_mode("kick_in_r")
    assert m.ref.playmode is PlayMode.KICK_IN_R and m.ref.kick_off_side is Side.RIGHT
