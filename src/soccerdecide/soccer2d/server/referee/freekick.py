"""`FreeKickRef`: set plays (kick-off, kick-in, corner, free and goal kicks). The opponents are kept out
of 9.15 m of the ball (goal kicks: out of the penalty area), the first kick or a moving ball starts
play_on, after `drop_ball_time` cycles without a kick the ball is dropped, and a set-play kicker who
dashes and touches the ball again before anyone else makes a free kick fault (30 stopped-clock
cycles, then a free kick for the other team). As rcssserver's `FreeKickRef`."""

from __future__ import annotations

from typing import TYPE_CHECKING

from soccerdecide.soccer2d.server.physics import C_DASH, FREE_KICK_FAULT
from soccerdecide.soccer2d.server.playmodes import (
    BACK_PASSES,
    BEFORE_KICK_OFF,
    CATCH_FAULTS,
    DROP_BALL,
    FREE_KICK_FAULTS,
    FREE_KICK_LIKE,
    GOAL_KICKS,
    GOALS,
    OFFSIDES,
    PLAY_ON,
    STOPPED_CLOCK,
    TIME_OVER,
    PlayMode,
)
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.geometry import (
    NEUTRAL,
    in_penalty_area,
)
from soccerdecide.soccer2d.server.referee.offside import AFTER_OFFSIDE_WAIT, CLEAR_PLAYER_TIME
from soccerdecide.soccer2d.server.sides import Side, side_of

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee

AFTER_FAULT_WAIT = AFTER_OFFSIDE_WAIT
# set plays in which the other team is cleared from the ball every cycle
_SET_PLAYS = FREE_KICK_LIKE | GOAL_KICKS
# modes in which nobody is cleared from the ball each cycle
_NO_CLEAR = (STOPPED_CLOCK - GOALS) | {PLAY_ON, TIME_OVER} | GOAL_KICKS


class FreeKickRef(BaseReferee):
    """Set plays: clearing, the taker, the drop-ball timer, free kick faults."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.fk_taken = False
        self.kick_taker = -1
        self.kick_taker_dashes = 0
        self.timer = -1
        self.goal_kick_count = 0
        self.after_fault_time = 0

    def play_mode_change(self, mode: PlayMode) -> None:
        game = self.game
        if mode != PLAY_ON:
            self.fk_taken = False
        if mode in _SET_PLAYS:
            game.clear_players_from_ball(-mode.side)
        elif mode == DROP_BALL:
            game.clear_players_from_ball(NEUTRAL)
        if mode in GOAL_KICKS:
            self.timer = int(self.sp.drop_ball_time)
            self.goal_kick_count = self.goal_kick_count + 1 if game.playmode in GOAL_KICKS else 0
        else:
            self.goal_kick_count = 0
        if mode in FREE_KICK_LIKE:
            self.timer = int(self.sp.drop_ball_time)
        if mode not in _SET_PLAYS:
            self.timer = -1
        if mode in FREE_KICK_FAULTS:
            self.phys.ball_catcher = -1
            self.after_fault_time = 0

    def analyse(self) -> None:
        game = self.game
        pm = game.playmode
        phys = self.phys
        if pm in FREE_KICK_FAULTS:
            side = pm.side
            self.after_fault_time += 1
            if self.after_fault_time > AFTER_FAULT_WAIT - CLEAR_PLAYER_TIME:
                game.clear_players_from_ball(side)
            if self.after_fault_time > AFTER_FAULT_WAIT:
                game.change_play_mode(PlayMode.of("free_kick", -side))
            return
        if pm in BACK_PASSES or pm in CATCH_FAULTS:
            return
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        if pm in GOAL_KICKS:
            game.place_players_for_goal_kick()
            game.place_players_in_field()
            if not in_penalty_area(NEUTRAL, bx, by, phys.ball_size):
                game.change_play_mode(PLAY_ON)
            else:
                if self.timer > -1:
                    self.timer -= 1
                if self.timer == 0:
                    game.award_drop_ball(bx, by)
            return
        moving = phys.ball_vel[0] != 0.0 or phys.ball_vel[1] != 0.0
        if pm not in (PLAY_ON, BEFORE_KICK_OFF, TIME_OVER) and pm not in STOPPED_CLOCK and moving:
            game.change_play_mode(PLAY_ON)
        game.place_players_in_field()
        if pm not in _NO_CLEAR:
            game.clear_players_from_ball(-game.kick_off_side)
        if pm in FREE_KICK_LIKE:
            if self.timer > -1:
                self.timer -= 1
            if self.timer == 0:
                game.award_drop_ball(float(phys.ball_pos[0]), float(phys.ball_pos[1]))

    def kick_taken(self, player: int) -> None:
        game = self.game
        pm = game.playmode
        phys = self.phys
        side = side_of(player)
        dashes = int(phys.counts[player, C_DASH])
        if pm in GOAL_KICKS:
            if side != pm.side:
                game.award_goal_kick(-side, *phys.ball_pos)
                self.goal_kick_count = -1
                self.fk_taken = False
                return
            if self.fk_taken and player == self.kick_taker and self.kick_taker_dashes != dashes \
                    and self.sp.free_kick_faults:
                phys.state[player] |= FREE_KICK_FAULT
                self._call_free_kick_fault(side)
            self.fk_taken, self.kick_taker, self.kick_taker_dashes = True, player, dashes
        elif pm in OFFSIDES:
            pass
        elif pm != PLAY_ON:
            self.fk_taken, self.kick_taker, self.kick_taker_dashes = True, player, dashes
            game.change_play_mode(PLAY_ON)
        elif self.fk_taken:
            if self.kick_taker == player and self.sp.free_kick_faults:
                if dashes > self.kick_taker_dashes:
                    phys.state[player] |= FREE_KICK_FAULT
                    self._call_free_kick_fault(side)
            else:
                self.fk_taken = False

    def ball_touched(self, player: int) -> None:
        pm = self.game.playmode
        side = side_of(player)
        if pm in GOAL_KICKS and side != pm.side:
            self.game.award_goal_kick(-side, *self.phys.ball_pos)
            self.goal_kick_count = -1
            self.fk_taken = False
            return
        if self.fk_taken:
            if self.kick_taker == player and self.sp.free_kick_faults:
                if int(self.phys.counts[player, C_DASH]) > self.kick_taker_dashes:
                    self.phys.state[player] |= FREE_KICK_FAULT
                    self._call_free_kick_fault(side)
            else:
                self.fk_taken = False

    def _call_free_kick_fault(self, side: Side) -> None:
        self.game.call_fault("free_kick_fault", side)
        self.after_fault_time = 0
