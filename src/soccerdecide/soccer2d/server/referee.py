"""The soccer server's referee: play modes, time, goals, ball out of play, set plays, goalie catch.

A transcription of rcssserver 19.0.0 `src/referee.cpp` (TimeRef, FreeKickRef, TouchRef, CatchRef) and
the parts of `src/stadium.cpp` it drives (kick-off, half time, placing the ball and the players):

* before_kick_off -> kick_off_l at time 0 (kick_off_r in the second half); the kick-off side, and
  every set play's side, is stored as `kick_off_side` (+1 left, -1 right).
* Set plays (kick_off, kick_in, corner_kick, free_kick, goal_kick): the opponents are teleported out
  of `KICK_OFF_CLEAR_DISTANCE` (9.15 m) of the ball every cycle (goal kicks: out of the penalty area),
  players outside the pitch plus margin are put back on it, the first kick (or a moving ball) starts
  play_on, and after `drop_ball_time` cycles without a kick the ball is dropped (play_on).
  A set-play kicker who dashes and touches the ball again before anyone else makes a free kick fault.
* The ball beyond a goal line between the posts is a goal (goal_l / goal_r for 50 + 1 stopped-clock
  cycles, then kick-off for the other side with players put back into their own half); beyond the
  goal line otherwise is a corner kick or a goal kick (by who touched it last); beyond a touch line a
  kick-in for the team that did not touch it last.
* A goalie catch in his own penalty area gives his team a free kick (he may then move twice); a
  catch outside, or leaving the area with the ball, is a catch fault; a catch after a team-mate's
  kick (back pass) is a back_pass followed by an indirect free kick.
* half_time at `half_time` (3000 cycles): before_kick_off with the clock at 3000, players moved into
  their own half; time_over at 6000.

* A ball that stays within `ball_stuck_area` (3 m) for `drop_ball_time` cycles of play_on is dropped.
* Offside (`use_offside`, on by default): at each kick or touch the players of the kicker's team
  beyond the second-last opponent, the ball and the half-way line are marked; a marked player who
  then plays the ball (or tries to, within `offside_active_area_size`) is offside: offside_l/r for
  30 stopped-clock cycles, then a free kick for the other team. Kick-offs are protected
  (`forbid_kick_off_offside`: everyone into his own half before and during the kick-off).

Not refereed (as allowed by the spec): fouls and cards (there is no foul tackle), extra time and
penalty shoot-outs (a drawn game ends at full time, as with `nr_extra_halfs 0`,
`penalty_shoot_outs 0`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from soccerdecide.soccer2d.server.params import (
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    GOAL_POST_RADIUS,
    KICK_OFF_CLEAR_DISTANCE,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_MARGIN,
    PITCH_WIDTH,
    ServerParams,
)
from soccerdecide.soccer2d.server.physics import BACK_PASS, C_DASH, FREE_KICK_FAULT, Physics
from soccerdecide.soccer2d.server.playmodes import (
    BEFORE_KICK_OFF,
    FREE_KICK_LIKE,
    GOAL_KICKS,
    PLAY_ON,
    STOPPED_CLOCK,
    TIME_OVER,
)

LEFT, RIGHT, NEUTRAL = 1, -1, 0
AFTER_GOAL_WAIT = 50
AFTER_FAULT_WAIT = 30
CLEAR_PLAYER_TIME = 5
EPS = 1.0e-10


def side_str(side: int) -> str:
    return "l" if side == LEFT else "r"


def truncate_to_pitch(x: float, y: float) -> tuple[float, float]:
    return (min(max(x, -PITCH_LENGTH * 0.5), PITCH_LENGTH * 0.5),
            min(max(y, -PITCH_WIDTH * 0.5), PITCH_WIDTH * 0.5))


def move_out_of_penalty(side: int, x: float, y: float) -> tuple[float, float]:
    """Out of the penalty area of `side` (NEUTRAL: both), as `Referee::moveOutOfPenalty`."""
    for s in (LEFT, RIGHT):
        if side == -s:
            continue
        inside = (x <= -PITCH_LENGTH * 0.5 + PENALTY_AREA_LENGTH if s == LEFT
                  else x >= PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH)
        if inside and abs(y) <= PENALTY_AREA_WIDTH * 0.5:
            x = -s * (PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH - EPS)
            y = PENALTY_AREA_WIDTH * 0.5 + EPS if y > 0 else -PENALTY_AREA_WIDTH * 0.5 - EPS
    return x, y


def move_out_of_goal_area(side: int, x: float, y: float) -> tuple[float, float]:
    for s in (LEFT, RIGHT):
        if side == -s:
            continue
        inside = (x <= -PITCH_LENGTH * 0.5 + GOAL_AREA_LENGTH if s == LEFT
                  else x >= PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH)
        if inside and abs(y) <= GOAL_AREA_WIDTH * 0.5:
            x = -s * (PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH - EPS)
    return x, y


def in_penalty_area(side: int, x: float, y: float, ball_size: float) -> bool:
    """Ball at least partly inside the penalty area of `side` (NEUTRAL: either)."""
    half_w = PENALTY_AREA_WIDTH * 0.5 + ball_size
    if abs(y) > half_w:
        return False
    if side != RIGHT and -PITCH_LENGTH * 0.5 - ball_size <= x <= -PITCH_LENGTH * 0.5 + PENALTY_AREA_LENGTH + ball_size:
        return True
    return side != LEFT and PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH - ball_size <= x <= PITCH_LENGTH * 0.5 + ball_size


class Referee:
    """Play mode, clock and score; listens to the physics (kicks, touches, catches)."""

    def __init__(self, phys: Physics, sp: ServerParams, say: Callable[[str], None] | None = None) -> None:
        self.phys = phys
        self.sp = sp
        self.say = say or (lambda msg: None)
        self.playmode = BEFORE_KICK_OFF
        phys.playmode = BEFORE_KICK_OFF
        phys.listener = self
        self.time = 0
        self.stoppage = 0
        self.score = [0, 0]  # left, right
        self.kick_off_side = LEFT
        self.half_count = 0
        self.last_touched = -1
        self.after_goal_time = 0
        self.prev_ball = (0.0, 0.0)
        self.stuck_pos = (0.0, 0.0)
        self.stuck_count = 0
        # OffsideRef
        self.offside_candidates: list[tuple[int, float, float]] = []
        self.last_kick_time = -1
        self.last_kick_stoppage = -1
        self.last_kick_accel_r = 0.0
        self.last_kicker_side = NEUTRAL
        self.offside_pos = (0.0, 0.0)
        self.after_offside_time = 0
        self.indirect_mode = False
        self.last_indirect_kicker = -1
        # FreeKickRef
        self.fk_taken = False
        self.kick_taker = -1
        self.kick_taker_dashes = 0
        self.timer = -1
        self.goal_kick_count = 0
        self.after_fault_time = 0
        # CatchRef
        self.team_touched = {LEFT: False, RIGHT: False}
        self.last_back_passer = -1
        self.before_last_back_passer = -1
        self.last_back_passer_time = -1
        self.after_back_pass_time = 0
        self.after_catch_fault_time = 0

    # ------------------------------------------------------------------ helpers

    def _side(self, i: int) -> int:
        return LEFT if i < 11 else RIGHT

    def change_play_mode(self, pm: str) -> None:
        """`Stadium::changePlayMode`: the referees' reactions, the kick-off side, the referee message."""
        self.playmode = pm
        self.phys.playmode = pm
        self._offside_mode_change(pm)
        self._free_kick_mode_change(pm)
        self._touch_mode_change(pm)
        self._catch_mode_change(pm)
        if pm.startswith(("kick_off_", "kick_in_", "free_kick_l", "free_kick_r", "indirect_free_kick_",
                          "corner_kick_", "goal_kick_")) or pm.startswith("illegal_defense_"):
            side = LEFT if pm.endswith("_l") else RIGHT
            self.kick_off_side = -side if pm.startswith("illegal_defense_") else side
        elif pm == "drop_ball":
            self.kick_off_side = NEUTRAL
        if pm not in ("goal_l", "goal_r"):
            self.say(pm)

    def place_ball(self, pm: str | None, side: int, x: float, y: float) -> None:
        """`Stadium::placeBall`: ball at rest at (x, y); then the play mode, if given."""
        self.phys.place_ball(x, y)
        self.kick_off_side = side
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
        self.place_ball(None, LEFT if first_side else RIGHT, 0.0, 0.0)
        self.change_play_mode("kick_off_l" if first_side else "kick_off_r")

    # ------------------------------------------------------------------ analyse (once per step)

    def analyse(self) -> None:
        """All referees in the server's registration order."""
        self._time_ref()
        self._ball_stuck_ref()
        self._offside_ref()
        self._free_kick_ref()
        self._touch_ref()
        self.prev_ball = (float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1]))
        self._catch_ref()

    def _time_ref(self) -> bool:
        pm = self.playmode
        if pm in (BEFORE_KICK_OFF, TIME_OVER) or pm in STOPPED_CLOCK:
            return False
        half = self.sp.half_time_cycles
        if half <= 0:
            return False
        normal = half * self.sp.nr_normal_halfs
        if self.time >= normal:
            self.say("time_up")
            self.change_play_mode(TIME_OVER)
            return True
        if self.time >= half * (self.half_count + 1):
            self.half_count += 1
            side = LEFT if self.half_count % 2 == 0 else RIGHT
            self.say("half_time")
            self.phys.ball_catcher = -1
            self.place_ball(None, side, 0.0, 0.0)
            self.change_play_mode(BEFORE_KICK_OFF)
            self.time = half * self.half_count
            self.place_players_in_their_field()
            return True
        return False

    def _ball_stuck_ref(self) -> None:
        """`BallStuckRef`: a drop ball when the ball stays within `ball_stuck_area` for `drop_ball_time`."""
        area, limit = float(self.sp.ball_stuck_area), int(self.sp.drop_ball_time)
        if area <= 0.0 or limit <= 0:
            return
        bx, by = float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1])
        if self.playmode != PLAY_ON:
            self.stuck_pos, self.stuck_count = (bx, by), 0
            return
        if (bx - self.stuck_pos[0]) ** 2 + (by - self.stuck_pos[1]) ** 2 <= area * area:
            self.stuck_count += 1
            if self.stuck_count >= limit:
                self.stuck_pos, self.stuck_count = (bx, by), 0
                self.award_drop_ball(bx, by)
        else:
            self.stuck_pos, self.stuck_count = (bx, by), 0

    # ------------------------------------------------------------------ OffsideRef

    def _offside_ref(self) -> None:
        if not self.sp.use_offside:
            return
        pm = self.playmode
        if pm in (BEFORE_KICK_OFF, "kick_off_l", "kick_off_r"):
            if self.sp.forbid_kick_off_offside:
                self.place_players_in_their_field()
            return
        if pm in ("offside_l", "offside_r"):
            side = LEFT if pm == "offside_l" else RIGHT
            self.after_offside_time += 1
            if self.after_offside_time > AFTER_FAULT_WAIT - CLEAR_PLAYER_TIME:
                self.clear_players_from_ball(side)
            self._check_players_after_offside(side)
            if self.after_offside_time > AFTER_FAULT_WAIT:
                self.change_play_mode("free_kick_r" if side == LEFT else "free_kick_l")
            return
        if pm != PLAY_ON:
            self.offside_candidates.clear()

    def _set_offside_mark(self, i: int, accel_r: float) -> None:
        """`OffsideRef::setOffsideMark`: who is offside when this kick or touch happens."""
        if not self.sp.use_offside:
            return
        if self.last_kick_time == self.time and self.last_kick_stoppage == self.stoppage:
            self.last_kicker_side = NEUTRAL
            self.offside_candidates.clear()
            return
        if self.last_kick_time != self.time:
            self.last_kick_accel_r = 0.0
        self.last_kick_time, self.last_kick_stoppage = self.time, self.stoppage
        side = self._side(i)
        if self.last_kick_accel_r < accel_r:
            self.last_kicker_side = side
            self.last_kick_accel_r = accel_r
        for player, x, y in self.offside_candidates:
            if player == i:
                self.offside_pos = (x, y)
                self._call_offside()
                return
        self.offside_candidates.clear()
        if self.playmode in ("goal_kick_l", "goal_kick_r", "kick_in_l", "kick_in_r", "corner_kick_l",
                             "corner_kick_r"):
            return
        phys = self.phys
        defenders = phys.enabled & ((phys.side < 0) if side == LEFT else (phys.side > 0))
        first = second = 0.0
        for x in (phys.pos[defenders, 0] * side).tolist():  # mirrored for the right team
            if x > second:
                second = x
                if second > first:
                    first, second = second, first
        line = max(second, float(phys.ball_pos[0]) * side)
        attackers = phys.enabled & ((phys.side > 0) if side == LEFT else (phys.side < 0))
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
        if self.last_kicker_side == LEFT:
            self.place_ball("offside_l", RIGHT, x, y)
        else:
            self.place_ball("offside_r", LEFT, x, y)
        self.phys.ball_catcher = -1
        self.offside_candidates.clear()
        self.place_players_in_field()
        self.after_offside_time = 0

    def _check_players_after_offside(self, side: int) -> None:
        """`OffsideRef::checkPlayerAfterOffside`: the offside team 2.5 m from the ball, behind the line."""
        phys = self.phys
        ox, oy = self.offside_pos
        margin = float(self.sp.offside_kick_margin)
        for k in np.flatnonzero(phys.enabled & ((phys.side > 0) if side == LEFT else (phys.side < 0))):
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

    # ------------------------------------------------------------------ player placement

    def place_players_in_their_field(self) -> None:
        """`Referee::placePlayersInTheirField`: each team into its own half, out of the centre circle."""
        phys = self.phys
        offside = bool(self.sp.forbid_kick_off_offside) and self.playmode in ("kick_off_l", "kick_off_r")
        rng = phys.rng
        for i in np.flatnonzero(phys.enabled):
            side = self._side(i)
            x, y = phys.pos[i]
            if side * x > 0:
                if offside:
                    phys.place_player(i, -side * phys.size[i], y)
                else:
                    nx = float(rng.uniform(0.0, PITCH_LENGTH * 0.5)) * -side
                    ny = float(rng.uniform(-PITCH_WIDTH * 0.5, PITCH_WIDTH * 0.5))
                    phys.place_player(i, nx, ny)
            if side != self.kick_off_side:
                r = KICK_OFF_CLEAR_DISTANCE + phys.size[i]
                x, y = phys.pos[i]
                d = math.hypot(x, y)
                if d < r:
                    if d == 0.0:
                        x, y, d = EPS, EPS, math.hypot(EPS, EPS)
                    phys.place_player(i, x / d * r, y / d * r)

    def place_players_in_field(self) -> None:
        """`Stadium::placePlayersInField`: nobody beyond the pitch plus its 5 m margin."""
        phys = self.phys
        max_x = PITCH_LENGTH * 0.5 + PITCH_MARGIN
        max_y = PITCH_WIDTH * 0.5 + PITCH_MARGIN
        out = phys.enabled & ((np.abs(phys.pos[:, 0]) > max_x) | (np.abs(phys.pos[:, 1]) > max_y))
        for i in np.flatnonzero(out):
            x, y = phys.pos[i]
            if min(abs(x - -max_x), abs(x - max_x)) < min(abs(y - -max_y), abs(y - max_y)):
                nx, ny = (-max_x if abs(x + max_x) < abs(x - max_x) else max_x), min(max(y, -max_y), max_y)
            else:
                nx, ny = min(max(x, -max_x), max_x), (-max_y if abs(y + max_y) < abs(y - max_y) else max_y)
            phys.pos[i] = (nx, ny)

    def clear_players_from_ball(self, side: int) -> None:
        """`Referee::clearPlayersFromBall`: players of `side` (NEUTRAL: all) out of the clear distance."""
        phys = self.phys
        pm = self.playmode
        clear = KICK_OFF_CLEAR_DISTANCE
        if pm in ("illegal_defense_l", "illegal_defense_r", "back_pass_l", "back_pass_r"):
            clear = GOAL_AREA_LENGTH
        indirect = pm in ("back_pass_l", "back_pass_r", "foul_charge_l", "foul_charge_r", "foul_push_l",
                          "foul_push_r", "indirect_free_kick_l", "indirect_free_kick_r")
        max_x = PITCH_LENGTH * 0.5 + PITCH_MARGIN
        max_y = PITCH_WIDTH * 0.5 + PITCH_MARGIN
        for _ in range(10):
            bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
            mask = phys.enabled.copy()
            if side != NEUTRAL:
                mask &= (phys.side > 0) if side == LEFT else (phys.side < 0)
            d = np.hypot(phys.pos[:, 0] - bx, phys.pos[:, 1] - by)
            inside = mask & (d < clear + phys.size)
            if indirect:
                inside &= np.abs(phys.pos[:, 0]) < PITCH_LENGTH * 0.5
            if not inside.any():
                return
            corner = abs(bx) > max_x - clear and abs(by) > max_y - clear
            for i in np.flatnonzero(inside):
                r = clear + phys.size[i]
                px, py = phys.pos[i]
                dx, dy = px - bx, py - by
                m = math.hypot(dx, dy)
                if m == 0.0:
                    dx, dy, m = EPS, EPS, math.hypot(EPS, EPS)
                rr = r + 1.0e-5
                nx, ny = bx + dx / m * rr, by + dy / m * rr
                if corner and abs(nx) > PITCH_LENGTH * 0.5 and abs(ny) > PITCH_WIDTH * 0.5:
                    nx, ny = 2 * bx - nx, 2 * by - ny
                if abs(nx) > max_x:
                    theta = math.acos(max(-1.0, min(1.0, (max_x - abs(bx)) / r)))
                    tmp_y = abs(r * math.sin(theta))
                    nx = -max_x if nx < 0.0 else max_x
                    ny = by + (-tmp_y - 1.0e-5 if ny < by else tmp_y + 1.0e-5)
                if abs(ny) > max_y:
                    theta = math.acos(max(-1.0, min(1.0, (max_y - abs(by)) / r)))
                    tmp_x = abs(r * math.sin(theta))
                    nx = bx + (-tmp_x - 1.0e-5 if nx < bx else tmp_x + 1.0e-5)
                    ny = -max_y if ny < 0.0 else max_y
                if abs(nx) > max_x or abs(ny) > max_y:
                    nx, ny = 2 * bx - nx, 2 * by - ny
                phys.place_player(i, nx, ny)
            phys.collisions()

    def place_players_for_goal_kick(self) -> None:
        """Opponents out of the kicking team's penalty area (`FreeKickRef::placePlayersForGoalkick`)."""
        phys = self.phys
        kicking = LEFT if self.playmode == "goal_kick_l" else RIGHT
        opp = -kicking
        left = -PITCH_LENGTH * 0.5 if kicking == LEFT else PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH
        right = left + PENALTY_AREA_LENGTH
        top, bottom = -PENALTY_AREA_WIDTH * 0.5, PENALTY_AREA_WIDTH * 0.5
        for i in np.flatnonzero(phys.enabled & (phys.side == opp)):
            s = phys.size[i]
            lo_x, hi_x, lo_y, hi_y = left - s, right + s, top - s, bottom + s
            x, y = phys.pos[i]
            if not (lo_x <= x <= hi_x and lo_y <= y <= hi_y):
                continue
            if min(abs(x - lo_x), abs(x - hi_x)) < min(abs(y - lo_y), abs(y - hi_y)):
                nx, ny = (lo_x if abs(x - lo_x) < abs(x - hi_x) else hi_x), min(max(y, lo_y), hi_y)
            else:
                nx, ny = min(max(x, lo_x), hi_x), (lo_y if abs(y - lo_y) < abs(y - hi_y) else hi_y)
            if nx * opp >= PITCH_LENGTH / 2:
                nx = (PITCH_LENGTH / 2 - PENALTY_AREA_LENGTH - s) * opp
            phys.pos[i] = (nx, ny)

    # ------------------------------------------------------------------ awards

    def award_free_kick(self, side: int, x: float, y: float) -> None:
        x, y = truncate_to_pitch(x, y)
        x, y = move_out_of_penalty(-side, x, y)
        self.place_ball("free_kick_l" if side == LEFT else "free_kick_r", side, x, y)

    def award_goal_kick(self, side: int, x: float, y: float) -> None:
        y = GOAL_AREA_WIDTH * 0.5 if y > 0 else -GOAL_AREA_WIDTH * 0.5
        self.phys.ball_catcher = -1
        x = -side * (PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH)
        self.place_ball("goal_kick_l" if side == LEFT else "goal_kick_r", side, x, y)

    def award_drop_ball(self, x: float, y: float) -> None:
        self.phys.ball_catcher = -1
        x, y = truncate_to_pitch(x, y)
        x, y = move_out_of_penalty(NEUTRAL, x, y)
        self.place_ball("drop_ball", NEUTRAL, x, y)
        self.place_players_in_field()
        self.change_play_mode(PLAY_ON)

    def award_kick_in(self, side: int, x: float, y: float) -> None:
        self.phys.ball_catcher = -1
        x, y = truncate_to_pitch(x, y)
        self.place_ball("kick_in_l" if side == LEFT else "kick_in_r", side, x, y)

    def award_corner_kick(self, side: int, x: float, y: float) -> None:
        self.phys.ball_catcher = -1
        m = float(self.sp.ckick_margin)
        y = PITCH_WIDTH * 0.5 - m if y > 0 else -PITCH_WIDTH * 0.5 + m
        x = side * (PITCH_LENGTH * 0.5 - m)
        self.place_ball("corner_kick_l" if side == LEFT else "corner_kick_r", side, x, y)

    # ------------------------------------------------------------------ FreeKickRef

    def _free_kick_mode_change(self, pm: str) -> None:
        if pm != PLAY_ON:
            self.fk_taken = False
        if pm in ("kick_off_l", "kick_in_l", "free_kick_l", "indirect_free_kick_l", "corner_kick_l", "goal_kick_l"):
            self.clear_players_from_ball(RIGHT)
        elif pm in ("kick_off_r", "kick_in_r", "free_kick_r", "indirect_free_kick_r", "corner_kick_r",
                    "goal_kick_r"):
            self.clear_players_from_ball(LEFT)
        elif pm == "drop_ball":
            self.clear_players_from_ball(NEUTRAL)
        if pm in GOAL_KICKS:
            self.timer = int(self.sp.drop_ball_time)
            self.goal_kick_count = self.goal_kick_count + 1 if self.playmode in GOAL_KICKS else 0
        else:
            self.goal_kick_count = 0
        if pm in FREE_KICK_LIKE:
            self.timer = int(self.sp.drop_ball_time)
        if pm not in FREE_KICK_LIKE and pm not in GOAL_KICKS:
            self.timer = -1
        if pm in ("free_kick_fault_l", "free_kick_fault_r"):
            self.phys.ball_catcher = -1
            self.after_fault_time = 0

    def _free_kick_ref(self) -> None:
        pm = self.playmode
        phys = self.phys
        if pm in ("free_kick_fault_l", "free_kick_fault_r"):
            side = LEFT if pm.endswith("_l") else RIGHT
            self.after_fault_time += 1
            if self.after_fault_time > AFTER_FAULT_WAIT - CLEAR_PLAYER_TIME:
                self.clear_players_from_ball(side)
            if self.after_fault_time > AFTER_FAULT_WAIT:
                self.change_play_mode("free_kick_r" if side == LEFT else "free_kick_l")
            return
        if pm in ("back_pass_l", "back_pass_r", "catch_fault_l", "catch_fault_r"):
            return
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        if pm in GOAL_KICKS:
            self.place_players_for_goal_kick()
            self.place_players_in_field()
            if not in_penalty_area(NEUTRAL, bx, by, phys.ball_size):
                self.change_play_mode(PLAY_ON)
            else:
                if self.timer > -1:
                    self.timer -= 1
                if self.timer == 0:
                    self.award_drop_ball(bx, by)
            return
        moving = phys.ball_vel[0] != 0.0 or phys.ball_vel[1] != 0.0
        if pm not in (PLAY_ON, BEFORE_KICK_OFF, TIME_OVER) and pm not in STOPPED_CLOCK and moving:
            self.change_play_mode(PLAY_ON)
        self.place_players_in_field()
        no_clear = STOPPED_CLOCK - {"goal_l", "goal_r"} | {PLAY_ON, TIME_OVER} | GOAL_KICKS
        if pm not in no_clear:
            self.clear_players_from_ball(-self.kick_off_side)
        if pm in FREE_KICK_LIKE:
            if self.timer > -1:
                self.timer -= 1
            if self.timer == 0:
                self.award_drop_ball(float(phys.ball_pos[0]), float(phys.ball_pos[1]))

    def _call_free_kick_fault(self, side: int) -> None:
        x, y = truncate_to_pitch(float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1]))
        x, y = move_out_of_penalty(side, x, y)
        self.phys.ball_catcher = -1
        self.place_ball("free_kick_fault_l" if side == LEFT else "free_kick_fault_r", -side, x, y)
        self.after_fault_time = 0

    def _free_kick_kick_taken(self, i: int) -> None:
        pm = self.playmode
        phys = self.phys
        side = self._side(i)
        dashes = int(phys.counts[i, C_DASH])
        if pm in GOAL_KICKS:
            mode_side = LEFT if pm == "goal_kick_l" else RIGHT
            if side != mode_side:
                self.award_goal_kick(-side, *phys.ball_pos)
                self.goal_kick_count = -1
                self.fk_taken = False
                return
            if self.fk_taken and i == self.kick_taker and self.kick_taker_dashes != dashes \
                    and self.sp.free_kick_faults:
                phys.state[i] |= FREE_KICK_FAULT
                self._call_free_kick_fault(side)
            self.fk_taken, self.kick_taker, self.kick_taker_dashes = True, i, dashes
        elif pm in ("offside_l", "offside_r"):
            pass
        elif pm != PLAY_ON:
            self.fk_taken, self.kick_taker, self.kick_taker_dashes = True, i, dashes
            self.change_play_mode(PLAY_ON)
        elif self.fk_taken:
            if self.kick_taker == i and self.sp.free_kick_faults:
                if dashes > self.kick_taker_dashes:
                    phys.state[i] |= FREE_KICK_FAULT
                    self._call_free_kick_fault(side)
            else:
                self.fk_taken = False

    def _free_kick_ball_touched(self, i: int) -> None:
        pm = self.playmode
        side = self._side(i)
        if (pm == "goal_kick_l" and side != LEFT) or (pm == "goal_kick_r" and side != RIGHT):
            self.award_goal_kick(-side, *self.phys.ball_pos)
            self.goal_kick_count = -1
            self.fk_taken = False
            return
        if self.fk_taken:
            if self.kick_taker == i and self.sp.free_kick_faults:
                if int(self.phys.counts[i, C_DASH]) > self.kick_taker_dashes:
                    self.phys.state[i] |= FREE_KICK_FAULT
                    self._call_free_kick_fault(side)
            else:
                self.fk_taken = False

    # ------------------------------------------------------------------ TouchRef

    def _offside_mode_change(self, pm: str) -> None:
        if pm != PLAY_ON:
            self.offside_candidates.clear()

    def _touch_mode_change(self, pm: str) -> None:
        if pm != PLAY_ON:
            self.last_touched = -1
        if pm in ("indirect_free_kick_l", "indirect_free_kick_r"):
            self.last_indirect_kicker = -1
            self.indirect_mode = True
        elif pm not in (PLAY_ON, "drop_ball"):
            self.last_indirect_kicker = -1
            self.indirect_mode = False

    def _touch(self, i: int) -> None:
        if abs(self.phys.ball_pos[0]) <= PITCH_LENGTH * 0.5 + self.phys.ball_size:
            if self.playmode == PLAY_ON and self.last_indirect_kicker >= 0 and self.last_indirect_kicker != i:
                self.last_indirect_kicker = -1
                self.indirect_mode = False
            if self.indirect_mode:
                self.last_indirect_kicker = i
            self.last_touched = i

    def _touch_ref(self) -> None:
        pm = self.playmode
        phys = self.phys
        if pm in ("goal_l", "goal_r"):
            self.after_goal_time += 1
            if self.after_goal_time > AFTER_GOAL_WAIT:
                if pm == "goal_l":
                    self.place_ball("kick_off_r", RIGHT, 0.0, 0.0)
                else:
                    self.place_ball("kick_off_l", LEFT, 0.0, 0.0)
                self.place_players_in_their_field()
            return
        if self._check_goal():
            return
        if pm == TIME_OVER:
            return
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        bs = phys.ball_size
        last_side = self._side(self.last_touched) if self.last_touched >= 0 else NEUTRAL
        if abs(bx) > PITCH_LENGTH * 0.5 + bs:
            if phys.ball_catcher >= 0:
                return
            if bx > 0:
                if last_side == RIGHT:
                    self.award_corner_kick(LEFT, bx, by)
                else:
                    self.award_goal_kick(RIGHT, bx, by)
            else:
                if last_side == LEFT:
                    self.award_corner_kick(RIGHT, bx, by)
                else:
                    self.award_goal_kick(LEFT, bx, by)
        elif abs(by) > PITCH_WIDTH * 0.5 + bs:
            if last_side == NEUTRAL:
                self.award_drop_ball(bx, by)
            else:
                self.award_kick_in(-last_side, bx, by)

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
        phys = self.phys
        if abs(phys.ball_pos[0]) <= PITCH_LENGTH * 0.5 + phys.ball_size:
            return False
        catcher_side = self._side(phys.ball_catcher) if phys.ball_catcher >= 0 else NEUTRAL
        for defending, scorer in ((LEFT, RIGHT), (RIGHT, LEFT)):
            if catcher_side in (NEUTRAL, defending) and self._cross_goal_line(defending):
                idx = 0 if scorer == LEFT else 1
                self.score[idx] += 1
                self.say(f"goal_{side_str(scorer)}_{self.score[idx]}")
                self.after_goal_time = 0
                self.place_ball(None, defending, float(phys.ball_pos[0]), float(phys.ball_pos[1]))
                self.change_play_mode("goal_l" if scorer == LEFT else "goal_r")
                return True
        return False

    # ------------------------------------------------------------------ CatchRef

    def _catch_mode_change(self, pm: str) -> None:
        if pm != PLAY_ON:
            self.before_last_back_passer = -1
            self.last_back_passer = -1
        if pm in ("back_pass_l", "back_pass_r"):
            self.phys.ball_catcher = -1
            self.after_back_pass_time = 0
        elif pm in ("catch_fault_l", "catch_fault_r"):
            self.phys.ball_catcher = -1
            self.after_catch_fault_time = 0

    def _catch_kick_taken(self, i: int) -> None:
        self.team_touched[self._side(i)] = True
        if self.team_touched[LEFT] and self.team_touched[RIGHT]:
            self.last_back_passer = self.before_last_back_passer = -1
            return
        if self.last_back_passer != i:
            self.before_last_back_passer = self.last_back_passer
            self.last_back_passer = i
        self.last_back_passer_time = self.time

    def _catch_ref(self) -> None:
        pm = self.playmode
        phys = self.phys
        self.team_touched = {LEFT: False, RIGHT: False}
        for mode, attr, nxt_l, nxt_r in (("back_pass", "after_back_pass_time", "indirect_free_kick_r",
                                          "indirect_free_kick_l"),
                                         ("catch_fault", "after_catch_fault_time", "free_kick_r", "free_kick_l")):
            if pm in (f"{mode}_l", f"{mode}_r"):
                side = LEFT if pm.endswith("_l") else RIGHT
                setattr(self, attr, getattr(self, attr) + 1)
                if getattr(self, attr) > AFTER_FAULT_WAIT - CLEAR_PLAYER_TIME:
                    self.clear_players_from_ball(side)
                if getattr(self, attr) > AFTER_FAULT_WAIT:
                    self.change_play_mode(nxt_l if side == LEFT else nxt_r)
                return
        c = phys.ball_catcher
        if c >= 0 and pm not in ("goal_l", "goal_r", TIME_OVER) \
                and not in_penalty_area(self._side(c), *phys.ball_pos, phys.ball_size):
            self._call_catch_fault(self._side(c))

    def _call_catch_fault(self, side: int) -> None:
        x, y = truncate_to_pitch(float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1]))
        x, y = move_out_of_penalty(side, x, y)
        self.phys.ball_catcher = -1
        self.place_ball("catch_fault_l" if side == LEFT else "catch_fault_r", -side, x, y)
        self.after_catch_fault_time = 0

    def _call_back_pass(self, side: int) -> None:
        x, y = truncate_to_pitch(float(self.phys.ball_pos[0]), float(self.phys.ball_pos[1]))
        x, y = move_out_of_goal_area(side, x, y)
        self.phys.ball_catcher = -1
        self.place_ball("back_pass_l" if side == LEFT else "back_pass_r", -side, x, y)
        self.last_back_passer = -1
        self.after_back_pass_time = 0

    def _same_team(self, a: int, b: int) -> bool:
        return a >= 0 and b >= 0 and (a < 11) == (b < 11)

    # ------------------------------------------------------------------ PhysicsListener

    def kick_taken(self, player: int) -> None:
        self._set_offside_mark(player, self.phys.last_kick_accel)
        self._free_kick_kick_taken(player)
        self._touch(player)
        self._catch_kick_taken(player)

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

    def ball_touched(self, player: int) -> None:
        self._set_offside_mark(player, 0.0)
        self._free_kick_ball_touched(player)
        self._touch(player)
        self.team_touched[self._side(player)] = True
        if self.team_touched[LEFT] and self.team_touched[RIGHT]:
            self.last_back_passer = self.before_last_back_passer = -1

    def ball_caught(self, player: int) -> None:
        phys = self.phys
        side = self._side(player)
        bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
        self.say(f"goalie_catch_ball_{side_str(side)}")
        if self.playmode not in ("goal_l", "goal_r", TIME_OVER) and not in_penalty_area(side, bx, by, phys.ball_size):
            self._call_catch_fault(side)
            return
        if self.sp.back_passes and self.playmode not in ("goal_l", "goal_r", TIME_OVER) \
                and self._same_team(self.last_back_passer, player):
            own_after_opponent = (self.last_back_passer == player and self.before_last_back_passer >= 0
                                  and not self._same_team(self.before_last_back_passer, player))
            simultaneous = (self.time == self.last_back_passer_time
                            and (self.before_last_back_passer < 0
                                 or not self._same_team(self.before_last_back_passer, player)))
            if not own_after_opponent and not simultaneous:
                phys.state[self.last_back_passer] |= BACK_PASS
                self._call_back_pass(side)
                return
        self.last_back_passer = self.before_last_back_passer = -1
        self.award_free_kick(side, bx, by)

    def ball_punched(self, player: int) -> None:
        phys = self.phys
        side = self._side(player)
        if self.playmode not in ("goal_l", "goal_r", TIME_OVER) \
                and not in_penalty_area(side, float(phys.ball_pos[0]), float(phys.ball_pos[1]), phys.ball_size):
            self._call_catch_fault(side)
