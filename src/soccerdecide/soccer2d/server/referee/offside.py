"""`OffsideRef`: at each kick or touch the kicker's team-mates beyond the second-last opponent, the ball
and the half-way line are marked; a marked player who then plays the ball (or tries to, within
`offside_active_area_size`) is offside: offside_l/r for 30 stopped-clock cycles, then a free kick for
the other team. Kick-offs are protected (`forbid_kick_off_offside`: everyone into his own half before
and during the kick-off). As rcssserver's `OffsideRef`."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from soccerdecide.soccer2d.server.params import GOAL_AREA_LENGTH, GOAL_AREA_WIDTH, PITCH_LENGTH, PITCH_WIDTH
from soccerdecide.soccer2d.server.playmodes import (
    BEFORE_KICK_OFF,
    CORNER_KICKS,
    GOAL_KICKS,
    KICK_INS,
    KICK_OFFS,
    OFFSIDES,
    PLAY_ON,
    PlayMode,
)
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.geometry import EPS, LEFT, NEUTRAL, RIGHT
from soccerdecide.soccer2d.server.referee.placement import side_mask
from soccerdecide.soccer2d.server.sides import side_of

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee

AFTER_OFFSIDE_WAIT = 30
CLEAR_PLAYER_TIME = 5
# set plays from which nobody can be offside
_NO_OFFSIDE_FROM = GOAL_KICKS | KICK_INS | CORNER_KICKS


class OffsideRef(BaseReferee):
    """Offside marks at each kick and touch; the call, the wait, the free kick."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.offside_candidates: list[tuple[int, float, float]] = []
        self.last_kick_time = -1
        self.last_kick_stoppage = -1
        self.last_kick_accel_r = 0.0
        self.last_kicker_side = NEUTRAL
        self.offside_pos = (0.0, 0.0)
        self.after_offside_time = 0

    def analyse(self) -> None:
        if not self.sp.use_offside:
            return
        game = self.game
        pm = game.playmode
        if pm == BEFORE_KICK_OFF or pm in KICK_OFFS:
            if self.sp.forbid_kick_off_offside:
                game.place_players_in_their_field()
            return
        if pm in OFFSIDES:
            side = pm.side
            self.after_offside_time += 1
            if self.after_offside_time > AFTER_OFFSIDE_WAIT - CLEAR_PLAYER_TIME:
                game.clear_players_from_ball(side)
            self._check_players_after_offside(side)
            if self.after_offside_time > AFTER_OFFSIDE_WAIT:
                game.change_play_mode(PlayMode.of("free_kick", -side))
            return
        if pm != PLAY_ON:
            self.offside_candidates.clear()

    def play_mode_change(self, mode: PlayMode) -> None:
        if mode != PLAY_ON:
            self.offside_candidates.clear()

    def kick_taken(self, player: int) -> None:
        self._set_offside_mark(player, self.phys.last_kick_accel)

    def ball_touched(self, player: int) -> None:
        self._set_offside_mark(player, 0.0)

    def failed_kick(self, player: int) -> None:
        """`OffsideRef::checkIntentionalAction`: an offside player trying to play the ball."""
        if not self.sp.use_offside:
            return
        for k, x, y in self.offside_candidates:
            d = self.phys.pos[k] - self.phys.ball_pos
            if k == player and float(d @ d) < float(self.sp.offside_active_area_size) ** 2:
                self.offside_pos = (x, y)
                self._call_offside()
                return

    def _set_offside_mark(self, i: int, accel_r: float) -> None:
        """`OffsideRef::setOffsideMark`: who is offside when this kick or touch happens."""
        if not self.sp.use_offside:
            return
        game = self.game
        if self.last_kick_time == game.time and self.last_kick_stoppage == game.stoppage:
            self.last_kicker_side = NEUTRAL
            self.offside_candidates.clear()
            return
        if self.last_kick_time != game.time:
            self.last_kick_accel_r = 0.0
        self.last_kick_time, self.last_kick_stoppage = game.time, game.stoppage
        side = side_of(i)
        if self.last_kick_accel_r < accel_r:
            self.last_kicker_side = side
            self.last_kick_accel_r = accel_r
        for player, x, y in self.offside_candidates:
            if player == i:
                self.offside_pos = (x, y)
                self._call_offside()
                return
        self.offside_candidates.clear()
        if game.playmode in _NO_OFFSIDE_FROM:
            return
        phys = self.phys
        side = int(side)  # plain int for the arithmetic below (an IntEnum operand is looked up per use)
        defenders = side_mask(phys, -side)
        first = second = 0.0
        for x in (phys.pos[defenders, 0] * side).tolist():  # mirrored for the right team
            if x > second:
                second = x
                if second > first:
                    first, second = second, first
        line = max(second, float(phys.ball_pos[0]) * side)
        attackers = side_mask(phys, side)
        for k in np.flatnonzero(attackers):
            if k != i and phys.pos[k, 0] * side > line:
                self.offside_candidates.append((int(k), line * side, float(phys.pos[k, 1])))

    def _call_offside(self) -> None:
        if self.last_kicker_side == NEUTRAL:
            return
        m = float(self.sp.ckick_margin)
        x, y = self.offside_pos
        half_l, half_w = PITCH_LENGTH / 2.0, PITCH_WIDTH / 2.0
        in_goal_area = abs(y) <= GOAL_AREA_WIDTH / 2.0 and abs(x) >= half_l - GOAL_AREA_LENGTH
        if x > half_l or (in_goal_area and x > 0):
            x, y = half_l - GOAL_AREA_LENGTH, (1 if y > 0 else -1) * GOAL_AREA_WIDTH / 2.0
        elif x < -half_l or (in_goal_area and x < 0):
            x, y = -half_l + GOAL_AREA_LENGTH, (1 if y > 0 else -1) * GOAL_AREA_WIDTH / 2.0
        elif abs(x) > half_l - m or abs(y) > half_w - m:
            lx, ly = half_l - m, half_w - m
            if min(abs(x + lx), abs(x - lx)) < min(abs(y + ly), abs(y - ly)):
                x, y = (-lx if abs(x + lx) < abs(x - lx) else lx), min(max(y, -ly), ly)
            else:
                x, y = min(max(x, -lx), lx), (-ly if abs(y + ly) < abs(y - ly) else ly)
        offender = LEFT if self.last_kicker_side == LEFT else RIGHT
        self.game.place_ball(PlayMode.of("offside", offender), -offender, x, y)
        self.phys.ball_catcher = -1
        self.offside_candidates.clear()
        self.game.place_players_in_field()
        self.after_offside_time = 0

    def _check_players_after_offside(self, side: int) -> None:
        """`OffsideRef::checkPlayerAfterOffside`: the offside team 2.5 m from the ball, behind the line."""
        phys = self.phys
        ox, oy = self.offside_pos
        margin = float(self.sp.offside_kick_margin)
        for k in np.flatnonzero(side_mask(phys, side)):
            x, y = phys.pos[k]
            d = math.hypot(x - ox, y - oy)
            if d < 2.5:
                if d == 0.0:
                    x, y, d = ox + EPS, oy + EPS, math.hypot(EPS, EPS)
                x, y = ox + (x - ox) / d * 2.5, oy + (y - oy) / d * 2.5
                phys.place_player(k, x, y)
            if side == LEFT:
                lo, hi = -PITCH_LENGTH / 2.0, ox
            else:
                lo, hi = ox, PITCH_LENGTH / 2.0
            if not (lo <= x <= hi and -PITCH_WIDTH / 2.0 <= y <= PITCH_WIDTH / 2.0):
                ex = lo if abs(x - lo) < abs(x - hi) else hi
                ey = min(max(y, -PITCH_WIDTH / 2.0), PITCH_WIDTH / 2.0)
                phys.place_player(k, ex - margin if side == LEFT else ex + margin, ey)
