"""`TouchRef`: goals and the ball out of play. The ball beyond a goal line between the posts is a goal
(goal_l / goal_r for 50 + 1 stopped-clock cycles, then kick-off for the other side with the players put
back into their own half); beyond the goal line otherwise a corner kick or a goal kick (by who
touched it last); beyond a touch line a kick-in for the team that did not touch it last. No goal
straight from an indirect free kick. As rcssserver's `TouchRef`.

The last touch of a cycle in which several players touched the ball is the one that accelerated it
most (a collision counts as 0, so it takes the last touch only from another collision), whatever
order the touches came in (`TouchRef::kickTaken` / `ballTouched` keep the time and the acceleration
of the last touch): an attacker's dribble and a defender's tackle in one cycle near the goal line
are the defender's touch, a corner kick or a kick-in for the attackers when the ball goes out."""

from __future__ import annotations

from typing import TYPE_CHECKING

from soccerdecide.soccer2d.server.params import GOAL_POST_RADIUS, PITCH_LENGTH, PITCH_WIDTH
from soccerdecide.soccer2d.server.playmodes import (
    DROP_BALL,
    GOALS,
    INDIRECT_FREE_KICKS,
    PLAY_ON,
    TIME_OVER,
    PlayMode,
)
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.geometry import LEFT, NEUTRAL, RIGHT
from soccerdecide.soccer2d.server.sides import Side, side_of

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee

AFTER_GOAL_WAIT = 50


class TouchRef(BaseReferee):
    """Who touched the ball last, goals, goal kicks, corner kicks, kick-ins."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.last_touched = -1
        self.last_touched_time = 0  # when, and with what acceleration (`M_last_touched_time`, `_accel_r`)
        self.last_touched_accel_r = 0.0
        self.after_goal_time = 0
        self.prev_ball = (0.0, 0.0)
        self.indirect_mode = False
        self.last_indirect_kicker = -1

    def play_mode_change(self, mode: PlayMode) -> None:
        if mode != PLAY_ON:
            self.last_touched = -1
        if mode in INDIRECT_FREE_KICKS:
            self.last_indirect_kicker = -1
            self.indirect_mode = True
        elif mode != PLAY_ON and mode != DROP_BALL:
            self.last_indirect_kicker = -1
            self.indirect_mode = False

    def kick_taken(self, player: int) -> None:
        self._touch(player, float(self.phys.last_kick_accel))

    def ball_touched(self, player: int) -> None:
        self._touch(player, 0.0)

    def _touch(self, i: int, accel_r: float) -> None:
        if abs(self.phys.ball_pos[0]) <= PITCH_LENGTH * 0.5 + self.phys.ball_size:
            if self.game.playmode == PLAY_ON and self.last_indirect_kicker >= 0 and self.last_indirect_kicker != i:
                self.last_indirect_kicker = -1
                self.indirect_mode = False
            if self.indirect_mode:
                self.last_indirect_kicker = i
            now = self.game.time
            if self.last_touched_time == now and self.last_touched_accel_r <= accel_r:
                self.last_touched, self.last_touched_accel_r = i, accel_r
            elif self.last_touched_time < now:
                self.last_touched, self.last_touched_time, self.last_touched_accel_r = i, now, accel_r

    def analyse(self) -> None:
        self._analyse()
        self.prev_ball = (float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1]))

    def _analyse(self) -> None:
        game = self.game
        pm = game.playmode
        phys = self.phys
        if pm in GOALS:
            self.after_goal_time += 1
            if self.after_goal_time > AFTER_GOAL_WAIT:
                conceding = Side(-pm.side)
                game.place_ball(PlayMode.of("kick_off", conceding), conceding, 0.0, 0.0)
                game.place_players_in_their_field()
            return
        if self._check_goal():
            return
        if pm == TIME_OVER:
            return
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        bs = phys.ball_size
        last_side = side_of(self.last_touched) if self.last_touched >= 0 else NEUTRAL
        if abs(bx) > PITCH_LENGTH * 0.5 + bs:
            if phys.ball_catcher >= 0:
                return
            if bx > 0:
                if last_side == RIGHT:
                    game.award_corner_kick(LEFT, bx, by)
                else:
                    game.award_goal_kick(RIGHT, bx, by)
            else:
                if last_side == LEFT:
                    game.award_corner_kick(RIGHT, bx, by)
                else:
                    game.award_goal_kick(LEFT, bx, by)
        elif abs(by) > PITCH_WIDTH * 0.5 + bs:
            if last_side == NEUTRAL:
                game.award_drop_ball(bx, by)
            else:
                game.award_kick_in(-last_side, bx, by)

    def _cross_goal_line(self, side: int) -> bool:
        """`Referee::crossGoalLine`: the ball went over `side`'s goal line between the posts."""
        px, py = self.prev_ball
        bx, by = float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1])
        bs = self.phys.ball_size
        half_goal = self.sp.goal_width * 0.5 + GOAL_POST_RADIUS
        if px == bx or abs(bx) <= PITCH_LENGTH * 0.5 + bs or abs(px) > PITCH_LENGTH * 0.5 + bs:
            return False
        if side * bx >= 0:
            return False
        if abs(py) > half_goal and abs(px) > PITCH_LENGTH * 0.5:
            return False
        gradient = (by - py) / (bx - px)
        offset = py - gradient * px
        x = (PITCH_LENGTH * 0.5 + bs) * -side
        return abs(gradient * x + offset) <= half_goal

    def _check_goal(self) -> bool:
        if self.indirect_mode:
            return False
        game = self.game
        phys = self.phys
        if abs(phys.ball_pos[0]) <= PITCH_LENGTH * 0.5 + phys.ball_size:
            return False
        catcher_side = side_of(phys.ball_catcher) if phys.ball_catcher >= 0 else NEUTRAL
        for defending, scorer in ((LEFT, RIGHT), (RIGHT, LEFT)):
            if catcher_side in (NEUTRAL, defending) and self._cross_goal_line(defending):
                idx = 0 if scorer == LEFT else 1
                game.score[idx] += 1
                game.say(f"goal_{scorer.char}_{game.score[idx]}")
                self.after_goal_time = 0
                game.place_ball(None, defending, float(phys.ball_pos[0]), float(phys.ball_pos[1]))
                game.change_play_mode(PlayMode.of("goal", scorer))
                return True
        return False
