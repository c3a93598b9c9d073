"""`FoulRef`: the foul referee. After a tackle that moved the ball, each opponent who had the ball in
his kickable area, had dashed (this or the last cycle), stood between the tackler and the ball
(within the two players' widths of the line to it) and faced the ball (body within 90 degrees of
the tackle's line) is a charge, called with the tackler type's `foul_detect_probability`
(`Referee::checkFoul`); an intentional foul (`(tackle P on)`) charges every opponent who had the
ball kickable (he is frozen for `foul_cycles`), is called with that probability whatever the
geometry, and is a yellow card when the geometry holds (a red one with `red_card_probability`).

A called foul: the ball placed at the tackler (on the pitch, out of both goal areas, out of the
other team's penalty area), foul_charge_l/r (the fouling side's letter) for 30 stopped-clock cycles,
the fouling side cleared from the ball in the last `CLEAR_PLAYER_TIME` of them, then a free kick for
the other side (an indirect one if the ball is in the fouling side's penalty area). Cards:
`yellow_card_l_5`, `red_card_r_3` referee messages; a second yellow is a red card; a red card
disables the player (`Player::discard`). Penalty shoot-outs and keepaway are not played here.
As rcssserver 19's `FoulRef` (`src/referee.cpp`) and the `Stadium` actions it calls; the
random draws (`std::bernoulli_distribution`: one uniform number each) in the server's order.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from soccerdecide.angles import server_normalize_angle as normalize_angle
from soccerdecide.soccer2d.server.playmodes import PlayMode, both
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.geometry import (
    LEFT,
    NEUTRAL,
    RIGHT,
    in_penalty_area,
    move_out_of_goal_area,
    move_out_of_penalty,
    truncate_to_pitch,
)
from soccerdecide.soccer2d.server.referee.offside import CLEAR_PLAYER_TIME
from soccerdecide.soccer2d.server.sides import Side, side_of

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee

AFTER_FOUL_WAIT = 30
FOUL_MODES = both("foul_charge") | both("foul_push")


class FoulRef(BaseReferee):
    """Charges and intentional fouls after a tackle; the foul's wait; the free kick; the cards."""

    def __init__(self, game: Referee) -> None:
        super().__init__(game)
        self.after_foul_time = 0

    def kick_taken(self, player: int) -> None:
        """A kick is no foul (`FoulRef::kickTaken` is empty)."""

    def tackle_taken(self, player: int, foul: bool) -> None:
        """`FoulRef::tackleTaken`: the checks, then the most severe call."""
        charge, yellow, red = self.check_foul(player, foul)
        if red:
            self.call_red_card(player)
        elif yellow:
            self.call_yellow_card(player)
        elif charge:
            self.call_foul(player)

    def failed_tackle(self, player: int, foul: bool) -> None:
        """A missed tackle is no foul (`FoulRef::failedTackleTaken` is empty)."""

    def check_foul(self, tackler: int, foul: bool) -> tuple[bool, bool, bool]:
        """`Referee::checkFoul`: (charge, yellow card, red card) for the tackle of `tackler`, with the
        detection draws in the server's order (players in index order: left 1-11, then right)."""
        phys, sp = self.phys, self.sp
        rng = phys.rng
        detect_p = float(phys.player_types[int(phys.type_id[tackler])].foul_detect_probability)
        red_p = float(sp.red_card_probability)
        tx, ty = float(phys.pos[tackler, 0]), float(phys.pos[tackler, 1])
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        ball_dist2 = (tx - bx) * (tx - bx) + (ty - by) * (ty - by)
        ball_angle = math.atan2(by - ty, bx - tx)
        c, s = math.cos(-ball_angle), math.sin(-ball_angle)
        charge = yellow = red = False
        tackler_side = phys.side[tackler]
        for p in range(len(phys.enabled)):
            if not phys.enabled[p] or phys.side[p] == tackler_side or not phys.ball_kickable(p):
                continue
            pre_check = False
            if foul:
                phys.set_foul_charged(p)
                if rng.random() < detect_p:
                    pre_check = charge = True
            if phys.dash_cycles[p] < 0:
                continue  # no dash
            rx, ry = float(phys.pos[p, 0]) - tx, float(phys.pos[p, 1]) - ty
            if rx * rx + ry * ry > ball_dist2:
                continue  # further than the ball
            rx, ry = rx * c - ry * s, rx * s + ry * c
            if rx < 0.0 or abs(ry) > float(phys.size[p]) + float(phys.size[tackler]):
                continue  # behind the tackler, or off the line to the ball
            if abs(normalize_angle(float(phys.body[p]) - ball_angle)) > math.pi * 0.5:
                continue  # not facing the ball
            if foul:
                if pre_check:
                    yellow = True
                    if rng.random() < red_p:
                        yellow, red = False, True
            elif rng.random() < detect_p:
                charge = True
                if rng.random() < red_p:
                    yellow = True
        return charge, yellow, red

    def call_foul(self, tackler: int) -> None:
        """`FoulRef::callFoul`: the ball at the tackler, foul_charge of his side, his foul counted."""
        phys, game = self.phys, self.game
        x, y = truncate_to_pitch(float(phys.pos[tackler, 0]), float(phys.pos[tackler, 1]))
        x, y = move_out_of_goal_area(NEUTRAL, x, y)
        phys.ball_catcher = -1
        side = side_of(tackler)
        other = Side(-side)
        x, y = move_out_of_penalty(other, x, y)
        game.place_ball(PlayMode.of("foul_charge", side), other, x, y)
        phys.foul_count[tackler] += 1  # `Stadium::punishFoulPlay`
        self.after_foul_time = 0

    def call_yellow_card(self, tackler: int) -> None:
        """`FoulRef::callYellowCard` and `Stadium::yellowCard` (a second yellow is also a red)."""
        self.call_foul(tackler)
        letter, unum = "l" if side_of(tackler) == LEFT else "r", int(self.phys.unum[tackler])
        if not self.phys.enabled[tackler]:
            return
        self.game.say(f"yellow_card_{letter}_{unum}")
        if self.phys.card_count[tackler] == 1:
            self.game.say(f"red_card_{letter}_{unum}")
        self.phys.yellow_card(tackler)

    def call_red_card(self, tackler: int) -> None:
        """`FoulRef::callRedCard` and `Stadium::redCard`."""
        self.call_foul(tackler)
        if not self.phys.enabled[tackler]:
            return
        letter = "l" if side_of(tackler) == LEFT else "r"
        self.game.say(f"red_card_{letter}_{int(self.phys.unum[tackler])}")
        self.phys.red_card(tackler)

    def analyse(self) -> None:
        """`FoulRef::analyse`: the wait after a foul, then the other side's (indirect) free kick."""
        game = self.game
        pm = game.playmode
        if pm not in FOUL_MODES:
            return
        fouler = pm.side
        self.after_foul_time += 1
        if self.after_foul_time > AFTER_FOUL_WAIT - CLEAR_PLAYER_TIME:
            game.clear_players_from_ball(fouler)
        if self.after_foul_time > AFTER_FOUL_WAIT:
            bx, by = float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1])
            indirect = in_penalty_area(fouler, bx, by, float(self.sp.ball_size))
            game.change_play_mode(PlayMode.of("indirect_free_kick" if indirect else "free_kick",
                                              RIGHT if fouler == LEFT else LEFT))

    def play_mode_change(self, mode: PlayMode) -> None:
        if mode in FOUL_MODES:
            self.after_foul_time = 0
