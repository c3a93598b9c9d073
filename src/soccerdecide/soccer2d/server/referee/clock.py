"""The referees of time: `TimeRef` (half time, full time) and `BallStuckRef` (a ball that does not
move is dropped), as rcssserver's `TimeRef::analyse` and `BallStuckRef::analyse`."""

from __future__ import annotations

from typing import TYPE_CHECKING

from soccerdecide.soccer2d.server.playmodes import BEFORE_KICK_OFF, PLAY_ON, STOPPED_CLOCK, TIME_OVER
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.geometry import LEFT, RIGHT

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee


class TimeRef(BaseReferee):
    """half_time at `half_time` cycles (before_kick_off, players into their own half), time_over at the
    end of the normal halves (no extra time)."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.half_count = 0

    def analyse(self) -> None:
        game = self.game
        pm = game.playmode
        if pm in (BEFORE_KICK_OFF, TIME_OVER) or pm in STOPPED_CLOCK:
            return
        half = self.sp.half_time_cycles
        if half <= 0:
            return
        normal = half * self.sp.nr_normal_halfs
        if game.time >= normal:
            game.say("time_up")
            game.change_play_mode(TIME_OVER)
            return
        if game.time >= half * (self.half_count + 1):
            self.half_count += 1
            side = LEFT if self.half_count % 2 == 0 else RIGHT
            game.say("half_time")
            self.phys.ball_catcher = -1
            game.place_ball(None, side, 0.0, 0.0)
            game.change_play_mode(BEFORE_KICK_OFF)
            game.time = half * self.half_count
            game.place_players_in_their_field()


class BallStuckRef(BaseReferee):
    """A drop ball when the ball stays within `ball_stuck_area` for `drop_ball_time` cycles of play_on."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.stuck_pos = (0.0, 0.0)
        self.stuck_count = 0

    def analyse(self) -> None:
        area, limit = float(self.sp.ball_stuck_area), int(self.sp.drop_ball_time)
        if area <= 0.0 or limit <= 0:
            return
        bx, by = float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1])
        if self.game.playmode != PLAY_ON:
            self.stuck_pos, self.stuck_count = (bx, by), 0
            return
        if (bx - self.stuck_pos[0]) ** 2 + (by - self.stuck_pos[1]) ** 2 <= area * area:
            self.stuck_count += 1
            if self.stuck_count >= limit:
                self.stuck_pos, self.stuck_count = (bx, by), 0
                self.game.award_drop_ball(bx, by)
        else:
            self.stuck_pos, self.stuck_count = (bx, by), 0
