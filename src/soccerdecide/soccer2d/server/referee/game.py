"""The game the referees share: play mode, clock, score and the kick-off side, the Stadium actions
they call (change the play mode, place the ball, award a set play, place the players), and the
referees themselves in rcssserver's registration order.

`Referee` is what the match loop and the physics see: it is the physics' listener and hands each
event (kick, touch, catch, punch), each play-mode change and each cycle's analysis to its referees in
order (rcssserver's `Stadium` with its `M_referees`). `Stadium::changePlayMode`, `placeBall`,
`kickOff` and the `Referee::award*` helpers live here because every referee uses them.
"""

from __future__ import annotations

from collections.abc import Callable

from soccerdecide.soccer2d.server.params import (
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_WIDTH,
    ServerParams,
)
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.server.playmodes import (
    BEFORE_KICK_OFF,
    DROP_BALL,
    GOALS,
    KICKER_SIDE,
    PLAY_ON,
    PlayMode,
)
from soccerdecide.soccer2d.server.referee import placement
from soccerdecide.soccer2d.server.referee.base import BaseReferee
from soccerdecide.soccer2d.server.referee.catch import CatchRef
from soccerdecide.soccer2d.server.referee.clock import BallStuckRef, TimeRef
from soccerdecide.soccer2d.server.referee.foul import FoulRef
from soccerdecide.soccer2d.server.referee.freekick import FreeKickRef
from soccerdecide.soccer2d.server.referee.geometry import (
    LEFT,
    NEUTRAL,
    RIGHT,
    move_out_of_penalty,
    truncate_to_pitch,
)
from soccerdecide.soccer2d.server.referee.offside import OffsideRef
from soccerdecide.soccer2d.server.referee.touch import TouchRef
from soccerdecide.soccer2d.server.sides import Side


class Referee:
    """Play mode, clock and score; listens to the physics (kicks, touches, catches) for its referees."""

    def __init__(self, phys: Physics, sp: ServerParams, say: Callable[[str], None] | None = None) -> None:
        self.phys = phys
        self.sp = sp
        self.say = say or (lambda msg: None)
        self.playmode: PlayMode = BEFORE_KICK_OFF
        phys.playmode = BEFORE_KICK_OFF
        phys.listener = self
        self.time = 0
        self.stoppage = 0
        self.score = [0, 0]  # left, right
        self.kick_off_side: Side = LEFT
        # called at the first kick-off, before its play mode (`Stadium::assignPlayerTypes`); the UDP
        # server sets it (the in-process game's agents keep the types their scene gives them)
        self.before_first_kick_off: Callable[[], None] | None = None
        self.time_ref = TimeRef(self)
        self.ball_stuck_ref = BallStuckRef(self)
        self.offside_ref = OffsideRef(self)
        self.free_kick_ref = FreeKickRef(self)
        self.touch_ref = TouchRef(self)
        self.catch_ref = CatchRef(self)
        self.foul_ref = FoulRef(self)
        # the server's order: analysis, events and play-mode changes reach them in this order
        self.referees: tuple[BaseReferee, ...] = (self.time_ref, self.ball_stuck_ref, self.offside_ref,
                                                  self.free_kick_ref, self.touch_ref, self.catch_ref,
                                                  self.foul_ref)

    # ------------------------------------------------------------------ what the referees tell

    @property
    def last_touched(self) -> int:
        """Index of the player who touched the ball last in play (-1: nobody since the last set play)."""
        return self.touch_ref.last_touched

    @last_touched.setter
    def last_touched(self, player: int) -> None:
        self.touch_ref.last_touched = player

    @property
    def prev_ball(self) -> tuple[float, float]:
        """The ball's position a cycle ago (for the goal-line crossing)."""
        return self.touch_ref.prev_ball

    @prev_ball.setter
    def prev_ball(self, pos: tuple[float, float]) -> None:
        self.touch_ref.prev_ball = pos

    @property
    def offside_candidates(self) -> list[tuple[int, float, float]]:
        """(player, x, y) of the players marked offside at the last kick or touch."""
        return self.offside_ref.offside_candidates

    # ------------------------------------------------------------------ Stadium actions

    def change_play_mode(self, pm: PlayMode | str) -> None:
        """`Stadium::changePlayMode`: the referees' reactions, the kick-off side, the referee message."""
        pm = PlayMode(pm)
        self.playmode = pm
        self.phys.playmode = pm
        for referee in self.referees:
            referee.play_mode_change(pm)
        kicker = KICKER_SIDE.get(pm)
        if kicker is not None:
            self.kick_off_side = kicker
        elif pm == DROP_BALL:
            self.kick_off_side = NEUTRAL
        if pm not in GOALS:
            self.say(pm.value)

    def place_ball(self, pm: PlayMode | str | None, side: int, x: float, y: float) -> None:
        """`Stadium::placeBall`: ball at rest at (x, y); then the play mode, if given."""
        self.phys.place_ball(x, y)
        self.kick_off_side = Side(side)
        if pm is not None:
            self.change_play_mode(pm)

    def kick_off(self) -> None:
        """`Stadium::kickOff`, called in before_kick_off (after `kick_off_wait`)."""
        half = self.sp.half_time_cycles
        normal = half * self.sp.nr_normal_halfs
        if half > 0 and not (self.time <= normal and self.time % half == 0):
            return
        first_side = half <= 0 or (self.time // half) % 2 == 0
        if self.time < normal:
            self.phys.recover_all()
        side = LEFT if first_side else RIGHT
        self.place_ball(None, side, 0.0, 0.0)
        if self.time == 0 and self.before_first_kick_off is not None:
            self.before_first_kick_off()
        self.change_play_mode(PlayMode.of("kick_off", side))

    # ------------------------------------------------------------------ analyse (once per step)

    def analyse(self) -> None:
        """All referees in the server's registration order."""
        for referee in self.referees:
            referee.analyse()

    # ------------------------------------------------------------------ PhysicsListener

    def kick_taken(self, player: int) -> None:
        for referee in self.referees:
            referee.kick_taken(player)

    def failed_kick(self, player: int) -> None:
        for referee in self.referees:
            referee.failed_kick(player)

    def tackle_taken(self, player: int, foul: bool) -> None:
        for referee in self.referees:
            referee.tackle_taken(player, foul)

    def failed_tackle(self, player: int, foul: bool) -> None:
        for referee in self.referees:
            referee.failed_tackle(player, foul)

    def ball_touched(self, player: int) -> None:
        for referee in self.referees:
            referee.ball_touched(player)

    def ball_caught(self, player: int) -> None:
        for referee in self.referees:
            referee.ball_caught(player)

    def ball_punched(self, player: int) -> None:
        for referee in self.referees:
            referee.ball_punched(player)

    # ------------------------------------------------------------------ player placement

    def place_players_in_their_field(self) -> None:
        """Each team into its own half, out of the centre circle (`Referee::placePlayersInTheirField`)."""
        placement.place_players_in_their_field(self.phys, self.playmode, self.kick_off_side,
                                               bool(self.sp.forbid_kick_off_offside))

    def place_players_in_field(self) -> None:
        """Nobody beyond the pitch plus its 5 m margin (`Stadium::placePlayersInField`)."""
        placement.place_players_in_field(self.phys)

    def clear_players_from_ball(self, side: int) -> None:
        """Players of `side` (NEUTRAL: all) out of the clear distance (`Referee::clearPlayersFromBall`)."""
        placement.clear_players_from_ball(self.phys, self.playmode, side, float(self.sp.ball_size))

    def place_players_for_goal_kick(self) -> None:
        """Opponents out of the kicking team's penalty area (`FreeKickRef::placePlayersForGoalkick`)."""
        placement.place_players_for_goal_kick(self.phys, self.playmode)

    # ------------------------------------------------------------------ awards (`Referee::award*`)

    def call_fault(self, base: str, side: Side,
                   move_out: Callable[[int, float, float], tuple[float, float]] = move_out_of_penalty) -> None:
        """A fault of `side` (catch fault, back pass, free kick fault): the ball stopped on the pitch,
        out of `side`'s area, the mode `base` of `side`; the other side takes the set play after it."""
        x, y = truncate_to_pitch(float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1]))
        x, y = move_out(side, x, y)
        self.phys.ball_catcher = -1
        self.place_ball(PlayMode.of(base, side), -side, x, y)

    def award_free_kick(self, side: int, x: float, y: float) -> None:
        x, y = truncate_to_pitch(x, y)
        x, y = move_out_of_penalty(-side, x, y)
        self.place_ball(PlayMode.of("free_kick", side), side, x, y)

    def award_goal_kick(self, side: int, x: float, y: float) -> None:
        y = GOAL_AREA_WIDTH * 0.5 if y > 0 else -GOAL_AREA_WIDTH * 0.5
        self.phys.ball_catcher = -1
        x = -side * (PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH)
        self.place_ball(PlayMode.of("goal_kick", side), side, x, y)

    def award_drop_ball(self, x: float, y: float) -> None:
        self.phys.ball_catcher = -1
        x, y = truncate_to_pitch(x, y)
        x, y = move_out_of_penalty(NEUTRAL, x, y)
        self.place_ball(DROP_BALL, NEUTRAL, x, y)
        self.place_players_in_field()
        self.change_play_mode(PLAY_ON)

    def award_kick_in(self, side: int, x: float, y: float) -> None:
        self.phys.ball_catcher = -1
        x, y = truncate_to_pitch(x, y)
        self.place_ball(PlayMode.of("kick_in", side), side, x, y)

    def award_corner_kick(self, side: int, x: float, y: float) -> None:
        self.phys.ball_catcher = -1
        m = float(self.sp.ckick_margin)
        y = PITCH_WIDTH * 0.5 - m if y > 0 else -PITCH_WIDTH * 0.5 + m
        x = side * (PITCH_LENGTH * 0.5 - m)
        self.place_ball(PlayMode.of("corner_kick", side), side, x, y)
