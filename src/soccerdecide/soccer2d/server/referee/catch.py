"""`CatchRef`: the goalie's catch. A catch in his own penalty area gives his team a free kick (he may
then move twice); a catch outside, or leaving the area with the ball, is a catch fault; a catch
after a team-mate's kick (back pass) is a back_pass followed by an indirect free kick (each fault:
30 stopped-clock cycles, then the set play). As rcssserver's `CatchRef`."""

from __future__ import annotations

from typing import TYPE_CHECKING

from soccerdecide.soccer2d.server.physics import BACK_PASS
from soccerdecide.soccer2d.server.playmodes import (
    BACK_PASSES,
    CATCH_FAULTS,
    GOALS,
    PLAY_ON,
    TIME_OVER,
    PlayMode,
)
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.freekick import AFTER_FAULT_WAIT
from soccerdecide.soccer2d.server.referee.geometry import (
    LEFT,
    RIGHT,
    in_penalty_area,
    move_out_of_goal_area,
)
from soccerdecide.soccer2d.server.referee.offside import CLEAR_PLAYER_TIME
from soccerdecide.soccer2d.server.sides import Side, same_team, side_of

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee

# modes in which a catch is neither a fault nor a back pass
_NOT_REFEREED = GOALS | {TIME_OVER}


class CatchRef(BaseReferee):
    """Catches in and out of the penalty area, back passes."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.team_touched = {LEFT: False, RIGHT: False}
        self.last_back_passer = -1
        self.before_last_back_passer = -1
        self.last_back_passer_time = -1
        self.after_back_pass_time = 0
        self.after_catch_fault_time = 0

    def play_mode_change(self, mode: PlayMode) -> None:
        if mode != PLAY_ON:
            self.before_last_back_passer = -1
            self.last_back_passer = -1
        if mode in BACK_PASSES:
            self.phys.ball_catcher = -1
            self.after_back_pass_time = 0
        elif mode in CATCH_FAULTS:
            self.phys.ball_catcher = -1
            self.after_catch_fault_time = 0

    def kick_taken(self, player: int) -> None:
        self.team_touched[side_of(player)] = True
        if self.team_touched[LEFT] and self.team_touched[RIGHT]:
            self.last_back_passer = self.before_last_back_passer = -1
            return
        if self.last_back_passer != player:
            self.before_last_back_passer = self.last_back_passer
            self.last_back_passer = player
        self.last_back_passer_time = self.game.time

    def ball_touched(self, player: int) -> None:
        self.team_touched[side_of(player)] = True
        if self.team_touched[LEFT] and self.team_touched[RIGHT]:
            self.last_back_passer = self.before_last_back_passer = -1

    def analyse(self) -> None:
        game = self.game
        pm = game.playmode
        phys = self.phys
        self.team_touched = {LEFT: False, RIGHT: False}
        if pm in BACK_PASSES:
            self.after_back_pass_time += 1
            self._after_fault(pm.side, self.after_back_pass_time, "indirect_free_kick")
            return
        if pm in CATCH_FAULTS:
            self.after_catch_fault_time += 1
            self._after_fault(pm.side, self.after_catch_fault_time, "free_kick")
            return
        c = phys.ball_catcher
        if c >= 0 and pm not in _NOT_REFEREED \
                and not in_penalty_area(side_of(c), *phys.ball_pos, phys.ball_size):
            self._call_catch_fault(side_of(c))

    def _after_fault(self, side: Side, waited: int, then: str) -> None:
        """The wait after a fault of `side`: its players cleared at the end, then `then` for the others."""
        if waited > AFTER_FAULT_WAIT - CLEAR_PLAYER_TIME:
            self.game.clear_players_from_ball(side)
        if waited > AFTER_FAULT_WAIT:
            self.game.change_play_mode(PlayMode.of(then, -side))

    def ball_caught(self, player: int) -> None:
        game = self.game
        phys = self.phys
        side = side_of(player)
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        game.say(f"goalie_catch_ball_{side.char}")
        if game.playmode not in _NOT_REFEREED and not in_penalty_area(side, bx, by, phys.ball_size):
            self._call_catch_fault(side)
            return
        if self.sp.back_passes and game.playmode not in _NOT_REFEREED \
                and same_team(self.last_back_passer, player):
            own_after_opponent = (self.last_back_passer == player and self.before_last_back_passer >= 0
                                  and not same_team(self.before_last_back_passer, player))
            simultaneous = (game.time == self.last_back_passer_time
                            and (self.before_last_back_passer < 0
                                 or not same_team(self.before_last_back_passer, player)))
            if not own_after_opponent and not simultaneous:
                phys.state[self.last_back_passer] |= BACK_PASS
                self._call_back_pass(side)
                return
        self.last_back_passer = self.before_last_back_passer = -1
        game.award_free_kick(side, bx, by)

    def ball_punched(self, player: int) -> None:
        phys = self.phys
        side = side_of(player)
        if self.game.playmode not in _NOT_REFEREED \
                and not in_penalty_area(side, float(phys.ball_pos[0]), float(phys.ball_pos[1]), phys.ball_size):
            self._call_catch_fault(side)

    def _call_catch_fault(self, side: Side) -> None:
        self.game.call_fault("catch_fault", side)
        self.after_catch_fault_time = 0

    def _call_back_pass(self, side: Side) -> None:
        self.game.call_fault("back_pass", side, move_out_of_goal_area)
        self.last_back_passer = -1
        self.after_back_pass_time = 0
