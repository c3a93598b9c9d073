"""The soccer server's referee: play modes, time, goals, ball out of play, set plays, goalie catch.

A transcription of rcssserver 19.0.0 `src/referee.cpp` and the parts of `src/stadium.cpp` it drives,
shaped as the server shapes it: one small class per referee, each a listener of the physics
(`base.BaseReferee`: kicks, failed kicks, touches, catches, punches, play-mode changes, the analysis
once per cycle), held in the server's order by the `Referee` of `game.py` (rcssserver's `Stadium`:
play mode, clock, score, kick-off side, and the actions every referee calls):

* `clock.TimeRef`: half_time at `half_time` (3000 cycles): before_kick_off with the clock at 3000,
  players moved into their own half; time_over at 6000. `clock.BallStuckRef`: a ball that stays
  within `ball_stuck_area` (3 m) for `drop_ball_time` cycles of play_on is dropped.
* `offside.OffsideRef` (`use_offside`, on by default): marks at each kick or touch, the call, the
  wait, the free kick; kick-offs are protected (`forbid_kick_off_offside`).
* `freekick.FreeKickRef`: set plays (kick_off, kick_in, corner_kick, free_kick, goal_kick): opponents
  teleported out of 9.15 m of the ball every cycle (goal kicks: out of the penalty area), players
  outside the pitch plus margin put back on it, the first kick (or a moving ball) starts play_on,
  after `drop_ball_time` cycles without a kick the ball is dropped; the free kick fault.
* `touch.TouchRef`: goals (goal_l / goal_r for 50 + 1 stopped-clock cycles, then kick-off for the
  other side), corner kicks, goal kicks, kick-ins.
* `catch.CatchRef`: the goalie's catch in and out of his penalty area, back passes.
* `foul.FoulRef`: charges after a tackle through a dribbling opponent (`foul_detect_probability`),
  the intentional foul (`(tackle P on)`), yellow and red cards; foul_charge_l/r for 30 stopped-clock
  cycles, then a free kick (indirect in the fouler's penalty area) for the other side.

before_kick_off -> kick_off_l at time 0 (kick_off_r in the second half); the kick-off side, and every
set play's side, is `Referee.kick_off_side` (a `Side`). Play modes are `PlayMode` members (the
server's spellings), sides `Side` members, a player's team `side_of(index)`.

Not refereed (as allowed by the spec): pushing fouls (`foul_push`: the server never calls one), extra time and
penalty shoot-outs (a drawn game ends at full time, as with `nr_extra_halfs 0`,
`penalty_shoot_outs 0`).
"""

from __future__ import annotations

from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.catch import CatchRef
from soccerdecide.soccer2d.server.referee.clock import BallStuckRef, TimeRef
from soccerdecide.soccer2d.server.referee.foul import AFTER_FOUL_WAIT, FoulRef
from soccerdecide.soccer2d.server.referee.freekick import AFTER_FAULT_WAIT, FreeKickRef
from soccerdecide.soccer2d.server.referee.game import Referee
from soccerdecide.soccer2d.server.referee.geometry import (
    EPS,
    LEFT,
    NEUTRAL,
    RIGHT,
    in_penalty_area,
    move_out_of_goal_area,
    move_out_of_penalty,
    truncate_to_pitch,
)
from soccerdecide.soccer2d.server.referee.offside import CLEAR_PLAYER_TIME, OffsideRef
from soccerdecide.soccer2d.server.referee.touch import AFTER_GOAL_WAIT, TouchRef
from soccerdecide.soccer2d.server.sides import Side, side_of


def side_str(side: int) -> str:
    """'l' for the left side, 'r' otherwise (the letter in play modes and referee messages)."""
    return "l" if side == LEFT else "r"


__all__ = [
    "AFTER_FAULT_WAIT", "AFTER_FOUL_WAIT", "AFTER_GOAL_WAIT", "CLEAR_PLAYER_TIME", "EPS", "LEFT", "NEUTRAL", "RIGHT",
    "BallStuckRef", "BaseReferee", "CatchRef", "FoulRef", "FreeKickRef", "OffsideRef", "Referee", "Side", "TimeRef",
    "TouchRef", "in_penalty_area", "move_out_of_goal_area", "move_out_of_penalty", "side_of", "side_str",
    "truncate_to_pitch",
]
