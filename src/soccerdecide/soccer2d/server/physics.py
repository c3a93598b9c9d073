"""The soccer server's physics: the ball and 22 players as numpy arrays, commands, step, collisions.

A transcription of rcssserver 19.0.0 (`src/player.cpp`, `src/object.cpp`, `src/stadium.cpp`), in
the server's order of updates:

* Commands act when received (before the step): `dash` pushes an acceleration (power bounded to
  [min_dash_power, max_dash_power], direction bounded and rounded to `dash_angle_step`, stamina paid
  first, side/back dash rates, effort, `dash_power_rate`), `turn` sets the next body angle
  `moment / (1 + inertia_moment * speed)` with `player_rand` noise, `kick` pushes the ball with
  `kick_power_rate * power * (1 - 0.25 dir_diff/180 - 0.25 dist/kickable_margin)` plus kick noise,
  `catch` is the goalie model with the stretchable catchable area, `move` teleports (before kick-off,
  after a goal, and the goalie with a caught ball). One body command per cycle; `turn_neck` apart.
* The step (`MPObject::_inc` per object): accel capped by accel max, vel += accel, vel capped by speed
  max, angles committed, vel += noise (`rand * |vel|`, uniform radius and direction), goal-post
  collisions, pos += vel, vel *= decay, accel = 0. Then object collisions (separate overlapping
  circles, up to 10 rounds, velocity *= -0.1), then the caught ball in front of the goalie, then
  stamina/effort/recovery/capacity.

All positions are in the server's global frame (left team defends x = -52.5, y grows downward);
angles are radians internally and degrees at the command interface, as in the server. Noise comes
from one `numpy.random.Generator`; with `noise=False` no random number is drawn and every result is
the exact equation (the real server's noise-free traces are reproduced to the printed digit).
Wind is always off (the server default `wind_none` with `wind_force 0`).

Written by hand because no library implements the soccer server's model.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from soccerdecide.angles import server_normalize_angle as normalize_angle
from soccerdecide.soccer2d.server.params import (
    EPS,
    GOAL_POST_RADIUS,
    PITCH_LENGTH,
    PITCH_WIDTH,
    PlayerType,
    ServerParams,
)
from soccerdecide.soccer2d.server.playmodes import BEFORE_KICK_OFF, NO_KICK, NO_TACKLE, PLAY_ON

N_PLAYERS = 22
# Player state bits (rcssserver `enum PlayerState`).
STAND, KICK, KICK_FAULT, GOALIE = 0x1, 0x2, 0x4, 0x8
CATCH, CATCH_FAULT, BALL_TO_PLAYER, PLAYER_TO_BALL = 0x10, 0x20, 0x40, 0x80
BALL_COLLIDE, PLAYER_COLLIDE, TACKLE, TACKLE_FAULT = 0x400, 0x800, 0x1000, 0x2000
BACK_PASS, FREE_KICK_FAULT, POST_COLLIDE = 0x4000, 0x8000, 0x10000
DISCARD, FOUL_CHARGED, YELLOW_CARD, RED_CARD = 0x100, 0x20000, 0x40000, 0x80000
# Command counter columns, in the order of the log's `(c ...)` group.
COUNT_NAMES = ("kick", "dash", "turn", "catch", "move", "turn_neck", "change_view", "say", "tackle",
               "pointto", "attentionto", "change_focus")
C_KICK, C_DASH, C_TURN, C_CATCH, C_MOVE, C_TURN_NECK, C_CHANGE_VIEW, C_SAY, C_TACKLE = range(9)
C_POINTTO, C_ATTENTIONTO, C_CHANGE_FOCUS = 9, 10, 11
#: the pairs (i, j) with i < j, as `np.triu(m, k=1)` keeps them (a constant mask: `m & _UPPER` is the same)
_UPPER = np.triu(np.ones((N_PLAYERS, N_PLAYERS), dtype=bool), k=1)


@runtime_checkable
class PhysicsListener(Protocol):
    """What the referee hears from the physics (the server's `Referee` callbacks): the `Referee`, and
    each of its referees (`referee.base.BaseReferee`)."""

    def kick_taken(self, player: int) -> None: ...
    def failed_kick(self, player: int) -> None: ...
    def ball_touched(self, player: int) -> None: ...
    def ball_caught(self, player: int) -> None: ...
    def ball_punched(self, player: int) -> None: ...
    def tackle_taken(self, player: int, foul: bool) -> None: ...
    def failed_tackle(self, player: int, foul: bool) -> None: ...


try:  # numpy's C function itself (`np.count_nonzero` is a Python wrapper around it, ~2x its cost here)
    from numpy._core.multiarray import count_nonzero as _count_nonzero
except ImportError:  # another numpy layout: the public function, the same counts
    _count_nonzero = np.count_nonzero


def _any(a: np.ndarray) -> bool:
    """`a.any()` (a numpy bool) for the step's small masks, without a ufunc reduction's overhead (~3x cheaper)."""
    return _count_nonzero(a) > 0


def _all(a: np.ndarray) -> bool:
    """`a.all()` for a 1-d mask, likewise."""
    return _count_nonzero(a) == a.shape[0]


def _bound(lo: float, x: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def dash_dir_rate(direction_deg: float, side_rate: float, back_rate: float) -> float:
    """Power rate of a dash `direction_deg` away from the body (1 forward, side/back dash rates)."""
    d = abs(direction_deg)
    if d > 90.0:
        rate = back_rate - (back_rate - side_rate) * (1.0 - (d - 90.0) / 90.0)
    else:
        rate = side_rate + (1.0 - side_rate) * (1.0 - d / 90.0)
    return _bound(0.0, rate, 1.0)


def kick_effective_power(power: float, dir_diff_rad: float, dist_ball: float, kick_power_rate: float,
                         kickable_margin: float) -> float:
    """`Player::kick`: power * rate * (1 - 0.25 dir_diff/pi - 0.25 dist_ball/kickable_margin)."""
    return power * kick_power_rate * (1.0 - 0.25 * dir_diff_rad / math.pi
                                      - 0.25 * dist_ball / kickable_margin)


class Physics:
    """State of the ball and the 22 players, the commands acting on it, and the step."""

    def __init__(self, sp: ServerParams, player_types: Sequence[PlayerType], *, noise: bool = True,
                 rng: np.random.Generator | None = None) -> None:
        self.sp = sp
        self.player_types = list(player_types)
        self.noise = noise
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.listener: PhysicsListener | None = None
        # server 19's two-legs dash (`dash`): on in the UDP server mode and the trace replays; off by
        # default so that the in-process Match's seeded games (and what was measured on them) stay as
        # they were until they are re-measured (issue 24)
        self.two_legs = False
        self.playmode = BEFORE_KICK_OFF
        n = N_PLAYERS
        self.side = np.array([1.0] * 11 + [-1.0] * 11)
        self.unum = np.array(list(range(1, 12)) * 2)
        self.enabled = np.ones(n, dtype=bool)
        self.goalie = np.zeros(n, dtype=bool)
        self.goalie[[0, 11]] = True
        self.type_id = np.zeros(n, dtype=np.int64)
        self.pos = np.zeros((n, 2))
        self.pos[:, 0] = -(self.unum * 3.0 * self.side)
        self.pos[:, 1] = -34.0 - 3.0
        self.vel = np.zeros((n, 2))
        self.accel = np.zeros((n, 2))
        self.body = np.where(self.side > 0, 0.0, math.pi)  # committed body angle (radians)
        self.body_next = self.body.copy()
        self.neck = np.zeros(n)  # committed neck angle relative to the body (radians)
        self.neck_next = np.zeros(n)
        self.counts = np.zeros((n, len(COUNT_NAMES)), dtype=np.int64)
        self.state = np.where(self.goalie, STAND | GOALIE, STAND).astype(np.int64)
        self.command_done = np.zeros(n, dtype=bool)
        self.turn_neck_done = np.zeros(n, dtype=bool)
        self.tackle_cycles = np.zeros(n, dtype=np.int64)
        # `Player::M_dash_cycles` (1 after a dash, counted down at each step: `dashed()` is >= 0, so a
        # dash of the last cycle still counts in the foul referee's check) and `M_foul_cycles` (a
        # player charged by an intentional foul is frozen for `foul_cycles`)
        self.dash_cycles = np.zeros(n, dtype=np.int64)
        self.foul_cycles = np.zeros(n, dtype=np.int64)
        self.foul_count = np.zeros(n, dtype=np.int64)
        self.card_count = np.zeros(n, dtype=np.int64)  # 1 yellow, 2 red (`M_card_count`)
        self.catch_ban = np.zeros(n, dtype=np.int64)
        self.goalie_moves = np.zeros(n, dtype=np.int64)
        self.collided = np.zeros(n, dtype=bool)
        self.view_width = np.full(n, float(sp.visible_angle) * 4.0 / 3.0)  # synch_see, normal width
        self.high_quality = np.ones(n, dtype=bool)
        self.ball_pos = np.zeros(2)
        self.ball_vel = np.zeros(2)
        self.ball_accel = np.zeros(2)
        self.ball_collided = False
        self.ball_catcher = -1
        self.last_kick_accel = 0.0
        self.ball_size = float(sp.ball_size)
        self.ball_decay = float(sp.ball_decay)
        self.ball_rand = float(sp.ball_rand) if noise else 0.0
        self.player_rand = float(sp.player_rand) if noise else 0.0
        self.player_accel_max = float(sp.player_accel_max)
        self.set_types(np.zeros(n, dtype=np.int64))
        self.stamina = np.full(n, float(sp.stamina_max))
        self.recovery = np.full(n, float(sp.recover_init))
        self.effort = self.effort_max.copy()
        self.capacity = np.full(n, float(sp.stamina_capacity))

    # ------------------------------------------------------------------ types and state

    def set_types(self, type_ids: np.ndarray) -> None:
        """Give each player a heterogeneous type (columns copied into per-player arrays)."""
        self.type_id = np.asarray(type_ids, dtype=np.int64).copy()
        t = [self.player_types[i] for i in self.type_id]
        self.decay = np.array([x.player_decay for x in t])
        self.size = np.array([x.player_size for x in t])
        self.speed_max = np.array([x.player_speed_max for x in t])
        self.inertia = np.array([x.inertia_moment for x in t])
        self.dash_power_rate = np.array([x.dash_power_rate for x in t])
        self.kickable_margin = np.array([x.kickable_margin for x in t])
        self.kick_power_rate = np.array([x.kick_power_rate for x in t])
        self.stamina_inc_max = np.array([x.stamina_inc_max for x in t])
        self.extra_stamina = np.array([x.extra_stamina for x in t])
        self.effort_max = np.array([x.effort_max for x in t])
        self.effort_min = np.array([x.effort_min for x in t])
        self.kick_rand = np.array([x.kick_rand for x in t]) * (1.0 if self.noise else 0.0)
        self.catch_stretch = np.array([x.catchable_area_l_stretch for x in t])
        self.kickable_area = self.size + self.ball_size + self.kickable_margin
        self._reach_for = None  # `collisions` recomputes its contact distances for these sizes

    def recover_all(self) -> None:
        """Full stamina, recovery and capacity (`Player::recoverAll`, at each half's kick-off)."""
        self.stamina[:] = float(self.sp.stamina_max)
        self.recovery[:] = 1.0
        self.effort[:] = self.effort_max
        self.capacity[:] = float(self.sp.stamina_capacity)

    def ball_kickable(self, i: int) -> bool:
        dx = self.ball_pos[0] - self.pos[i, 0]
        dy = self.ball_pos[1] - self.pos[i, 1]
        return dx * dx + dy * dy <= self.kickable_area[i] ** 2

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.ball_pos[:] = (x, y)
        self.ball_vel[:] = (vx, vy)
        self.ball_accel[:] = 0.0

    def place_player(self, i: int, x: float, y: float, body_deg: float | None = None) -> None:
        """The trainer's / referee's placement: position set, velocity and acceleration zeroed."""
        self.pos[i] = (x, y)
        self.vel[i] = 0.0
        self.accel[i] = 0.0
        if body_deg is not None:
            self.body[i] = self.body_next[i] = math.radians(body_deg)

    def trainer_move(self, i: int, x: float, y: float, body_deg: float | None = None,
                     vel: tuple[float, float] | None = None) -> None:
        """The trainer's `(move (player T U) x y [body [vx vy]])` (`Stadium::movePlayer`): the position
        set; the body (committed and next) set to `body_deg` or kept as committed, the velocity set
        or kept, the acceleration kept; then the collisions are resolved."""
        self.pos[i] = (x, y)
        body = math.radians(body_deg) if body_deg is not None else float(self.body[i])
        self.body[i] = self.body_next[i] = body
        if vel is not None:
            self.vel[i] = vel
        self.collisions()

    def _drand(self, lo: float, hi: float) -> float:
        # `rng.uniform(lo, hi)` is `lo + (hi - lo) * next_double` (numpy's `random_uniform`): the same
        # draw and the same double from `rng.random()`, without `uniform`'s argument handling
        return lo + (hi - lo) * self.rng.random() if hi > lo else lo

    # ------------------------------------------------------------------ commands

    def dash(self, i: int, power: float, direction: float = 0.0) -> bool:
        """`Player::dash` with server 19's two legs (`Leg::dash`, `Player::applyDashEffect`); returns
        False if a body command was already done this cycle.

        Both legs dash with the same power and direction; each consumes half the stamina of a
        forward dash (the full |power| of a backward one). When the player cannot pay (stamina +
        extra stamina), the server scales the two shares in sequence, the second with the first's
        new value, so the legs get unequal power and the body turns by the difference of their
        speeds along it (`omega`), with turn noise. Stamina is paid as the server pays it, after
        the legs. A backward leg's acceleration is the negated forward vector, as in
        `Leg::calcDashAccel` (exact zeros, no 180-degree rotation)."""
        if not self.two_legs:
            return self._dash_one_body(i, power, direction)
        if self.command_done[i]:
            return False
        power, direction = self._dash_arguments(power, direction)
        self.counts[i, C_DASH] += 1
        self.command_done[i] = True
        self.dash_cycles[i] = 1
        leg = -power if power < 0.0 else power * 0.5  # each leg's stamina share
        consumed = leg + leg
        if consumed < 1.0e-5:
            return True  # no dash effect
        consumed = min(consumed, self.stamina[i] + self.extra_stamina[i])
        left = consumed * leg / (leg + leg)
        right = consumed * leg / (left + leg)  # the server's order: the left share already scaled
        if left == right:  # a paid dash: equal legs push as one body with the commanded power, no turn
            ax, ay = self._leg_accel(i, power, direction, power / 2.0 if power >= 0.0 else -power)
            self.accel[i, 0] += ax
            self.accel[i, 1] += ay
            self.stamina[i] = max(0.0, self.stamina[i] - consumed)
            return True
        lax, lay = self._leg_accel(i, power, direction, left)
        rax, ray = self._leg_accel(i, power, direction, right)
        vx, vy = self.vel[i, 0], self.vel[i, 1]
        bc, bs = math.cos(self.body[i]), math.sin(self.body[i])
        vlx, vly, vrx, vry = vx + lax, vy + lay, vx + rax, vy + ray
        self.accel[i, 0] += (vrx + vlx) / 2.0 - vx
        self.accel[i, 1] += (vry + vly) / 2.0 - vy
        omega = ((bc * vlx + bs * vly) - (bc * vrx + bs * vry)) / (self.size[i] * 2.0)
        if omega != 0.0:
            self.body_next[i] = normalize_angle(
                self.body[i] + (1.0 + self._drand(-self.player_rand, self.player_rand)) * omega)
        self.stamina[i] = max(0.0, self.stamina[i] - consumed)
        return True

    def _dash_arguments(self, power: float, direction: float) -> tuple[float, float]:
        """A dash's power and direction as the server takes them: bounded, the direction on its step."""
        sp = self.sp
        lo, hi = sp.min_dash_power, sp.max_dash_power
        power = lo if power < lo else hi if power > hi else power  # _bound, inline (a dash per player-cycle)
        lo, hi = sp.min_dash_angle, sp.max_dash_angle
        direction = lo if direction < lo else hi if direction > hi else direction
        step = sp.dash_angle_step
        if step >= EPS:
            direction = step * round(direction / step)
        return power, direction

    def _dash_one_body(self, i: int, power: float, direction: float) -> bool:
        """The dash before server 19's legs (the whole body pushed with the power paid), kept as the
        default of the in-process `Match` so that its seeded games stay as they were (see `two_legs`)."""
        command_done = self.command_done
        if command_done[i]:
            return False
        sp = self.sp
        power, direction = self._dash_arguments(power, direction)
        back = power < 0.0
        need = power * -2.0 if back else power
        # the array items read once as floats (the same doubles, without numpy's per-scalar cost)
        stamina = self.stamina
        left = stamina.item(i)
        need = min(need, left + self.extra_stamina.item(i))
        stamina[i] = max(0.0, left - need)
        power = need / -2.0 if back else need
        rate = dash_dir_rate(direction, sp.side_dash_rate, sp.back_dash_rate)
        eff = abs(self.effort.item(i) * power * rate * self.dash_power_rate.item(i))
        if self.pos.item(i, 1) < 0.0:
            eff /= sp.slowness_on_top_for_left_team if self.side.item(i) > 0 else sp.slowness_on_top_for_right_team
        if back:
            direction += 180.0
        th = normalize_angle(self.body.item(i) + math.radians(direction))
        accel = self.accel
        accel[i, 0] += eff * math.cos(th)
        accel[i, 1] += eff * math.sin(th)
        self.counts[i, C_DASH] += 1
        command_done[i] = True
        self.dash_cycles[i] = 1
        return True

    def _leg_accel(self, i: int, dash_power: float, direction: float, consumed: float) -> tuple[float, float]:
        """`Leg::calcDashAccel`: one leg's push from the stamina it consumed."""
        sp = self.sp
        power = _bound(sp.min_dash_power, -consumed if dash_power < 0.0 else consumed * 2.0, sp.max_dash_power)
        rate = dash_dir_rate(direction, sp.side_dash_rate, sp.back_dash_rate)
        mag = abs(self.effort[i] * power * rate * self.dash_power_rate[i])
        if self.pos[i, 1] < 0.0:
            mag /= sp.slowness_on_top_for_left_team if self.side[i] > 0 else sp.slowness_on_top_for_right_team
        th = normalize_angle(self.body[i] + math.radians(direction))
        ax, ay = mag * math.cos(th), mag * math.sin(th)
        return (-ax, -ay) if power < 0.0 else (ax, ay)

    def turn(self, i: int, moment: float) -> bool:
        command_done = self.command_done
        if command_done[i]:
            return False
        sp = self.sp
        moment = math.radians(_bound(sp.minmoment, moment, sp.maxmoment))
        vel = self.vel  # the array items as floats (the same doubles, cheaper arithmetic)
        speed = math.hypot(vel.item(i, 0), vel.item(i, 1))
        noise = 1.0 + self._drand(-self.player_rand, self.player_rand)
        self.body_next[i] = normalize_angle(self.body.item(i) + noise * moment / (1.0 + self.inertia.item(i) * speed))
        self.counts[i, C_TURN] += 1
        command_done[i] = True
        return True

    def turn_neck(self, i: int, moment: float) -> bool:
        if self.turn_neck_done[i]:
            return False
        sp = self.sp
        moment = math.radians(_bound(sp.minneckmoment, moment, sp.maxneckmoment))
        self.neck_next[i] = _bound(math.radians(sp.minneckang), float(self.neck[i]) + moment,
                                   math.radians(sp.maxneckang))
        self.counts[i, C_TURN_NECK] += 1
        self.turn_neck_done[i] = True
        return True

    def kick(self, i: int, power: float, direction: float) -> str:
        """`Player::kick`; returns 'kick', 'fault' (counted by the state flag) or 'repeated'."""
        if self.command_done[i]:
            return "repeated"
        sp = self.sp
        self.command_done[i] = True
        power = _bound(sp.minpower, power, sp.maxpower)
        direction = math.radians(_bound(sp.minmoment, direction, sp.maxmoment))
        self.state[i] |= KICK
        if self.playmode in NO_KICK:
            self.state[i] |= KICK_FAULT
            return "fault"
        if not self.ball_kickable(i):
            self.state[i] |= KICK_FAULT
            if self.listener is not None:
                self.listener.failed_kick(i)
            return "fault"
        rx = self.ball_pos[0] - self.pos[i, 0]
        ry = self.ball_pos[1] - self.pos[i, 1]
        dir_diff = abs(normalize_angle(math.atan2(ry, rx) - self.body[i]))
        dist_ball = math.hypot(rx, ry) - self.size[i] - self.ball_size
        eff = kick_effective_power(power, dir_diff, dist_ball, self.kick_power_rate[i], self.kickable_margin[i])
        th = direction + self.body[i]
        ax = eff * math.cos(th)
        ay = eff * math.sin(th)
        if self.kick_rand[i] > 0.0:
            pos_rate = 0.5 + 0.25 * (dir_diff / math.pi + dist_ball / self.kickable_margin[i])
            speed_rate = 0.5 + 0.5 * (math.hypot(self.ball_vel[0], self.ball_vel[1])
                                      / (sp.ball_speed_max * sp.ball_decay))
            max_rand = self.kick_rand[i] * (power / sp.maxpower) * (pos_rate + speed_rate)
            r = self._drand(0.0, max_rand)
            a = self._drand(-math.pi, math.pi)
            ax += r * math.cos(a)
            ay += r * math.sin(a)
        self.ball_catcher = -1
        self.ball_accel[0] += ax
        self.ball_accel[1] += ay
        self.last_kick_accel = math.hypot(ax, ay)
        if self.listener is not None:
            self.listener.kick_taken(i)
        self.counts[i, C_KICK] += 1
        return "kick"

    def catch(self, i: int, direction: float) -> str:
        """`Player::goalieCatch`; returns 'caught', 'punched', 'fault' or 'repeated'."""
        if self.command_done[i]:
            return "repeated"
        sp = self.sp
        direction = _bound(sp.min_catch_angle, direction, sp.max_catch_angle)
        self.command_done[i] = True
        self.state[i] |= CATCH
        if not self.goalie[i] or self.catch_ban[i] > 0 or self.playmode != PLAY_ON:
            self.state[i] |= CATCH_FAULT
            return "fault"
        self.catch_ban[i] = sp.catch_ban_cycle
        delta = sp.catchable_area_l * (self.catch_stretch[i] - 1.0)
        l_max = sp.catchable_area_l + delta
        l_min = sp.catchable_area_l - delta
        half_w = sp.catchable_area_w * 0.5
        angle = self.body[i] + math.radians(direction)
        rx = self.ball_pos[0] - self.pos[i, 0]
        ry = self.ball_pos[1] - self.pos[i, 1]
        ca, sa = math.cos(-angle), math.sin(-angle)
        x, y = rx * ca - ry * sa, rx * sa + ry * ca
        if not (0.0 <= x <= l_max and -half_w <= y <= half_w):
            self.state[i] |= CATCH_FAULT
            return "fault"
        if x <= l_min:
            prob = float(sp.catch_probability)
        else:
            prob = sp.catch_probability - sp.catch_probability * ((x - l_min) / (l_max - l_min))
            prob = min(max(0.0, prob), 1.0)
        success = prob >= 1.0 or (prob > 0.0 and self.rng.random() < prob)
        self.counts[i, C_CATCH] += 1
        self.goalie_moves[i] = 0
        if success:
            mag = math.hypot(rx, ry)
            new_mag = mag - sp.ball_size - self.size[i]
            if mag > 0.0:
                self.pos[i, 0] += rx / mag * new_mag
                self.pos[i, 1] += ry / mag * new_mag
                self.body_next[i] = math.atan2(ry, rx)
            self.vel[i] = 0.0
            self.collisions()
            if self.listener is not None:
                self.listener.ball_touched(i)
                self.listener.ball_caught(i)
            if self.playmode in ("free_kick_l", "free_kick_r"):
                self.ball_catcher = i
            return "caught"
        self.state[i] |= CATCH_FAULT
        vx, vy = self.ball_vel
        c, s = math.cos(-angle), math.sin(-angle)
        lx, ly = vx * c - vy * s, vx * s + vy * c
        lx = -lx
        c, s = math.cos(angle), math.sin(angle)
        nvx, nvy = lx * c - ly * s, lx * s + ly * c
        self.ball_accel[0] += nvx - vx
        self.ball_accel[1] += nvy - vy
        if self.listener is not None:
            self.listener.ball_touched(i)
            self.listener.ball_punched(i)
        return "punched"

    def move(self, i: int, x: float, y: float) -> str:
        """`Player::move` (x, y in the team's own frame); returns 'moved', 'not_allowed', 'too_many', 'repeated'."""
        if self.command_done[i]:
            return "repeated"
        side = self.side[i]
        if self.playmode in (BEFORE_KICK_OFF, "goal_l", "goal_r"):
            self.pos[i] = (x * side, y * side)
            self.collisions()
            result = "moved"
        elif self.playmode in ("free_kick_l", "free_kick_r") and self.ball_catcher == i:
            max_moves = self.sp.goalie_max_moves
            if max_moves < 0 or self.goalie_moves[i] < max_moves:
                self.pos[i] = (x * side, y * side)
                self.goalie_moves[i] += 1
                result = "moved"
            else:
                result = "too_many"
        else:
            return "not_allowed"
        self.command_done[i] = True
        self.counts[i, C_MOVE] += 1
        return result

    def change_view(self, i: int, width: str) -> bool:
        """Synch-see view widths: narrow 2/3, normal 4/3, wide 2 times visible_angle."""
        factor = {"narrow": 2.0 / 3.0, "normal": 4.0 / 3.0, "wide": 2.0}.get(width)
        if factor is None:
            return False
        self.view_width[i] = float(self.sp.visible_angle) * factor
        self.high_quality[i] = True
        self.counts[i, C_CHANGE_VIEW] += 1
        return True

    def tackle(self, i: int, angle: float, foul: bool = False) -> str:
        """`Player::tackle` (v12+ model) with the intentional-foul option (`(tackle P on)`): the foul
        counts only if an opponent has the ball in his kickable area; it uses `foul_exponent` for the
        failure probability and, when it succeeds, leaves the tackler free at once (no tackle
        cycles). The referees hear a success as `tackle_taken(i, foul)` (the foul referee judges it)
        and a failure as `failed_tackle(i, foul)`, as the server's `Stadium` tells its referees."""
        if self.command_done[i]:
            return "repeated"
        sp = self.sp
        self.command_done[i] = True
        self.tackle_cycles[i] = sp.tackle_cycles
        self.counts[i, C_TACKLE] += 1
        rx = self.ball_pos[0] - self.pos[i, 0]
        ry = self.ball_pos[1] - self.pos[i, 1]
        c, s = math.cos(-self.body[i]), math.sin(-self.body[i])
        bx, by = rx * c - ry * s, rx * s + ry * c
        dist = sp.tackle_dist if bx > 0.0 else sp.tackle_back_dist
        if abs(dist) <= 1.0e-5:
            self.state[i] |= TACKLE_FAULT
            return "fault"
        exponent = sp.tackle_exponent
        if foul:
            foul = bool(self._opponent_kickable(i).any())
            if foul:
                exponent = sp.foul_exponent
        prob = (abs(bx) / dist) ** exponent + (abs(by) / sp.tackle_width) ** exponent
        if prob >= 1.0:
            self.state[i] |= TACKLE_FAULT
            if self.listener is not None:
                self.listener.failed_tackle(i, foul)
            return "fault"
        if not self.rng.random() < 1.0 - prob:
            if self.listener is not None:
                self.listener.failed_tackle(i, foul)
            self.state[i] |= TACKLE | TACKLE_FAULT
            return "fault"
        self.state[i] |= TACKLE
        if self.playmode in NO_TACKLE:
            return "fault"
        if foul:
            self.tackle_cycles[i] = 0
        a = math.radians(_bound(sp.minmoment, angle, sp.maxmoment))
        eff = (sp.max_back_tackle_power + (sp.max_tackle_power - sp.max_back_tackle_power)
               * (1.0 - abs(a) / math.pi)) * sp.tackle_power_rate
        eff *= 1.0 - 0.5 * (abs(math.atan2(by, bx)) / math.pi)
        th = a + self.body[i]
        ax, ay = eff * math.cos(th), eff * math.sin(th)
        if self.kick_rand[i] > 0.0:
            pos_rate = 0.5 + 0.5 * (1.0 - prob)
            speed_rate = 0.5 + 0.5 * (math.hypot(*self.ball_vel) / (sp.ball_speed_max * sp.ball_decay))
            max_rand = self.kick_rand[i] * sp.tackle_rand_factor * (pos_rate + speed_rate)
            r = self._drand(0.0, max_rand)
            d = self._drand(-math.pi, math.pi)
            ax += r * math.cos(d)
            ay += r * math.sin(d)
        self.ball_catcher = -1
        self.ball_accel += (ax, ay)
        self.last_kick_accel = math.hypot(ax, ay)
        if self.listener is not None:
            self.listener.tackle_taken(i, foul)
        return "tackle"

    def _opponent_kickable(self, i: int) -> np.ndarray:
        """The enabled opponents of player `i` with the ball in their kickable area (`ballKickable`)."""
        d = self.pos - self.ball_pos
        return self.enabled & (self.side != self.side[i]) & \
            (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] <= self.kickable_area * self.kickable_area)

    def set_foul_charged(self, i: int) -> None:
        """`Player::setFoulCharged`: the victim of an intentional foul is frozen for `foul_cycles`."""
        self.foul_cycles[i] = int(self.sp.foul_cycles)
        self.command_done[i] = True
        self.state[i] |= FOUL_CHARGED

    def yellow_card(self, i: int) -> None:
        """`Player::yellowCard`: a second yellow is a red card."""
        if self.card_count[i] == 1:
            self.red_card(i)
        else:
            self.state[i] |= YELLOW_CARD
            self.card_count[i] += 1

    def red_card(self, i: int) -> None:
        """`Player::redCard`: the player leaves the game (`discard`)."""
        self.discard(i)
        self.state[i] = (self.state[i] & ~YELLOW_CARD) | RED_CARD
        self.card_count[i] = 2

    def discard(self, i: int) -> None:
        """`Player::discard`: a standing player is disabled (`Player::disable`: cards kept, parked
        off the pitch at (-3 unum side, -37), at rest) and marked DISCARD."""
        if not self.state[i] & STAND:
            return
        if self.goalie[i] and self.ball_catcher == i:
            self.ball_catcher = -1
        self.enabled[i] = False
        self.state[i] = (self.state[i] & (YELLOW_CARD | RED_CARD)) | DISCARD
        self.pos[i] = (-(self.unum[i] * 3.0 * self.side[i]), -PITCH_WIDTH / 2.0 - 3.0)
        self.vel[i] = 0.0
        self.accel[i] = 0.0

    # ------------------------------------------------------------------ step

    def reset_command_flags(self) -> None:
        """Start of a step (`Player::resetCommandFlags`): one new body command allowed."""
        np.subtract(self.dash_cycles, 1, out=self.dash_cycles, where=self.dash_cycles >= 0)
        if _any(self.tackle_cycles) or _any(self.foul_cycles):  # else (the usual case) nothing to count down
            np.subtract(self.tackle_cycles, 1, out=self.tackle_cycles, where=self.tackle_cycles > 0)
            np.subtract(self.foul_cycles, 1, out=self.foul_cycles, where=self.foul_cycles > 0)
            self.command_done[:] = (self.tackle_cycles > 0) | (self.foul_cycles > 0)
        else:
            self.command_done[:] = False
        self.turn_neck_done[:] = False

    def reset_state(self) -> None:
        """End of a step (`Player::resetState`): per-cycle flags cleared."""
        keep = STAND | GOALIE | DISCARD | YELLOW_CARD | RED_CARD
        if _any(self.tackle_cycles) or _any(self.foul_cycles):
            kept = np.where(self.tackle_cycles > 0, keep | TACKLE | TACKLE_FAULT, keep)
            self.state &= np.where(self.foul_cycles > 0, kept | FOUL_CHARGED, kept)
        else:
            self.state &= keep

    def turn_objects(self) -> None:
        """Before kick-off (`_turn`): commit angles, stop everything."""
        self.body[:] = self.body_next
        self.neck[:] = self.neck_next
        self.vel[:] = 0.0
        self.accel[:] = 0.0
        self.ball_vel[:] = 0.0
        self.ball_accel[:] = 0.0

    def inc_objects(self) -> None:
        """One step of motion for every object, then collisions and the caught ball."""
        self._inc_ball()
        self._inc_players()
        self.collisions()
        if self.ball_catcher >= 0:
            i = self.ball_catcher
            r = self.size[i] + self.ball_size
            self.ball_pos[0] = self.pos[i, 0] + r * math.cos(self.body[i])
            self.ball_pos[1] = self.pos[i, 1] + r * math.sin(self.body[i])

    def _inc_ball(self) -> None:
        # on the state as Python floats (the same doubles and operations as on the array items)
        sp = self.sp
        ax, ay = self.ball_accel.tolist()
        vx, vy = self.ball_vel.tolist()
        if ax or ay:
            amag = math.hypot(ax, ay)
            if amag > sp.ball_accel_max:
                ax *= sp.ball_accel_max / amag
                ay *= sp.ball_accel_max / amag
            vx += ax
            vy += ay
            vmag = math.hypot(vx, vy)
            if vmag > sp.ball_speed_max:
                f = sp.ball_speed_max / vmag
                vx *= f
                vy *= f
        if self.ball_rand > 0.0:
            r = self._drand(0.0, self.ball_rand * math.hypot(vx, vy))
            a = self._drand(-math.pi, math.pi)
            vx += r * math.cos(a)
            vy += r * math.sin(a)
        vx += 0.0  # the server's `M_vel += wind()`, (0, 0) without wind: a -0 left by a collision becomes 0
        vy += 0.0
        x, y = self.ball_pos.tolist()
        if self._near_post(x, y, vx, vy):
            (x, y), (vx, vy), hit = post_collide(x, y, vx, vy, self.ball_size, float(sp.goal_width))
        else:
            x += vx
            y += vy
        self.ball_pos[:] = (x, y)
        self.ball_vel[:] = (vx * self.ball_decay, vy * self.ball_decay)
        self.ball_accel[:] = 0.0

    def _inc_players(self) -> None:
        en = self.enabled
        every = _all(en)  # the usual case: the masked updates below are then whole-array ones
        acc = self.accel
        amag = np.hypot(acc[:, 0], acc[:, 1])
        pushed = amag > 0.0
        if not every:
            pushed &= en
        if _any(pushed):
            if every and not _any(amag > self.player_accel_max):
                # the usual case: no acceleration bounded, every player on the pitch: the same sums (a
                # row not pushed adds its zeros, at most turning a -0 into 0, as `vel += 0.0` below does)
                self.vel += acc
            else:
                scale = np.where(amag > self.player_accel_max,
                                 self.player_accel_max / np.where(amag > 0, amag, 1.0), 1.0)
                self.vel += np.where(pushed[:, None], acc * scale[:, None], 0.0)
            vmag = np.hypot(self.vel[:, 0], self.vel[:, 1])
            over = pushed & (vmag > self.speed_max)
            if _any(over):
                self.vel[over] *= (self.speed_max[over] / vmag[over])[:, None]
        if every:
            self.body[:] = self.body_next
            self.neck[:] = self.neck_next
        else:
            self.body[en] = self.body_next[en]
            self.neck[en] = self.neck_next[en]
        if self.player_rand > 0.0:
            speed = np.hypot(self.vel[:, 0], self.vel[:, 1])
            r = self.rng.uniform(0.0, 1.0, N_PLAYERS) * self.player_rand * speed
            a = self.rng.uniform(-math.pi, math.pi, N_PLAYERS)
            if every:
                self.vel[:, 0] += r * np.cos(a)
                self.vel[:, 1] += r * np.sin(a)
            else:
                self.vel[:, 0] += np.where(en, r * np.cos(a), 0.0)
                self.vel[:, 1] += np.where(en, r * np.sin(a), 0.0)
        self.vel += 0.0  # `M_vel += wind()`: (0, 0) without wind, which turns a collision's -0 into 0
        near = en & (np.abs(self.pos[:, 0]) > PITCH_LENGTH * 0.5 - 4.0) \
            & (np.abs(np.abs(self.pos[:, 1]) - self.sp.goal_width * 0.5) < 4.0)
        if _any(near):
            for i in np.flatnonzero(near):
                (x, y), (vx, vy), hit = post_collide(self.pos[i, 0], self.pos[i, 1], self.vel[i, 0],
                                                     self.vel[i, 1], self.size[i], float(self.sp.goal_width))
                self.pos[i] = (x, y)
                self.vel[i] = (vx, vy)
                if hit:
                    self.state[i] |= POST_COLLIDE
            moved = en & ~near
            self.pos[moved] += self.vel[moved]
        elif every:
            self.pos += self.vel
        else:
            self.pos[en] += self.vel[en]
        if every:
            self.vel *= self.decay[:, None]
        else:
            self.vel[en] *= self.decay[en, None]
        acc[:] = 0.0

    def _near_post(self, x: float, y: float, vx: float, vy: float) -> bool:
        reach = abs(vx) + abs(vy) + 1.0
        return abs(x) > PITCH_LENGTH * 0.5 - reach and abs(abs(y) - self.sp.goal_width * 0.5) < reach

    def collisions(self) -> None:
        """`Stadium::collisions`: separate overlapping ball/players; colliders' velocity *= -0.1."""
        en = self.enabled
        size = self.size
        if self._reach_for is not size:  # the squared contact distances, made once per set of sizes
            self._reach_for = size
            self._ball_reach = (self.ball_size + size) ** 2
            self._pair_reach = (size[:, None] + size[None, :]) ** 2
        ball_reach, pair_reach = self._ball_reach, self._pair_reach
        every = _all(en)
        upper = _UPPER if every else _UPPER & en[:, None] & en[None, :]
        pos = self.pos
        x, y = pos[:, 0], pos[:, 1]  # views: `_resolve` moves the players in place
        for _ in range(10):
            # the squared distances as `d = pos - ball; d[:, 0] ** 2 + d[:, 1] ** 2` makes them (x ** 2 is x * x)
            bx, by = self.ball_pos.tolist()
            dx, dy = x - bx, y - by
            ball_hit = dx * dx + dy * dy < ball_reach
            if not every:
                ball_hit &= en
            if self.ball_catcher >= 0:
                ball_hit[self.ball_catcher] = False
            dx, dy = x[:, None] - x, y[:, None] - y  # (22, 22): pos[i] - pos[j]
            pair = (dx * dx + dy * dy < pair_reach) & upper
            if not _any(ball_hit) and not _any(pair):
                break
            self._resolve(np.flatnonzero(ball_hit), np.argwhere(pair))
        if self.ball_collided:
            self.ball_vel *= -0.1
            self.ball_collided = False
        if _any(self.collided):
            self.vel[self.collided] *= -0.1
            self.collided[:] = False

    def _resolve(self, ball_hits: np.ndarray, pairs: np.ndarray) -> None:
        acc_b = [0.0, 0.0, 0]
        acc_p: dict[int, list[float]] = {}

        def add(i: int, x: float, y: float) -> None:
            entry = acc_p.setdefault(i, [0.0, 0.0, 0])
            entry[0] += x
            entry[1] += y
            entry[2] += 1
            self.collided[i] = True

        bx, by = float(self.ball_pos[0]), float(self.ball_pos[1])
        for i in ball_hits:
            i = int(i)
            self.state[i] |= BALL_TO_PLAYER | BALL_COLLIDE
            if self.listener is not None:
                self.listener.ball_touched(i)
            px, py = float(self.pos[i, 0]), float(self.pos[i, 1])
            if self.playmode == PLAY_ON:
                (ax, ay), (cx, cy) = self._separate(bx, by, self.ball_size, px, py, self.size[i])
                acc_b[0] += ax
                acc_b[1] += ay
                acc_b[2] += 1
                self.ball_collided = True
                add(i, cx, cy)
            else:
                r = self.ball_size + self.size[i] + EPS
                if bx == px and by == py:
                    a = self._drand(-math.pi, math.pi)
                    ux, uy = r * math.cos(a), r * math.sin(a)
                else:
                    ux, uy = _normalized(px - bx, py - by, r)
                acc_b[0] += bx
                acc_b[1] += by
                acc_b[2] += 1
                self.ball_collided = True
                add(i, bx + ux, by + uy)
        for i, j in pairs:
            i, j = int(i), int(j)
            self.state[i] |= PLAYER_COLLIDE
            self.state[j] |= PLAYER_COLLIDE
            (ax, ay), (cx, cy) = self._separate(float(self.pos[i, 0]), float(self.pos[i, 1]), self.size[i],
                                                float(self.pos[j, 0]), float(self.pos[j, 1]), self.size[j])
            add(i, ax, ay)
            add(j, cx, cy)
        if acc_b[2]:
            self.ball_pos[:] = (acc_b[0] / acc_b[2], acc_b[1] / acc_b[2])
        for i, (x, y, c) in acc_p.items():
            self.pos[i] = (x / c, y / c)

    def _separate(self, ax: float, ay: float, sa: float, bx: float, by: float,
                  sb: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """`Stadium::calcCollisionPos`: both circles pushed apart from their midpoint."""
        mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
        m2ax, m2ay = ax - mx, ay - my
        m2bx, m2by = bx - mx, by - my
        half = (sa + sb) / 2.0 + EPS
        if (ax == bx and ay == by) or (_length(m2ax, m2ay) < EPS and _length(m2bx, m2by) < EPS):
            a = self._drand(-math.pi, math.pi)
            b = normalize_angle(a + math.pi)
            m2ax, m2ay = half * math.cos(a), half * math.sin(a)
            m2bx, m2by = half * math.cos(b), half * math.sin(b)
        else:
            m2ax, m2ay = _normalized(m2ax, m2ay, half)
            m2bx, m2by = _normalized(m2bx, m2by, half)
        reach2 = (sa + sb) ** 2
        pa = (mx + m2ax, my + m2ay)
        pb = (mx + m2bx, my + m2by)
        count = 0
        while (pa[0] - pb[0]) ** 2 + (pa[1] - pb[1]) ** 2 < reach2 and count < 10:
            m2ax, m2ay = _normalized(m2ax, m2ay, _length(m2ax, m2ay) * 1.0001)
            m2bx, m2by = _normalized(m2bx, m2by, _length(m2bx, m2by) * 1.0001)
            pa = (mx + m2ax, my + m2ay)
            pb = (mx + m2bx, my + m2by)
            count += 1
        return pa, pb

    def update_stamina(self) -> None:
        """`Player::updateStamina` for every enabled player, then the goalie's catch ban countdown."""
        sp = self.sp
        en = self.enabled
        st = self.stamina
        rec = self.recovery
        every = _all(en)
        low = st <= sp.recover_dec_thr * sp.stamina_max
        if not every:
            low &= en
        if _any(low):  # the masked updates only when a mask can be non-empty (the same arrays)
            dec = low & (rec > sp.recover_min)
            rec[dec] -= sp.recover_dec
            rec[low & (rec < sp.recover_min)] = sp.recover_min
        eff = self.effort
        tired = st <= sp.effort_dec_thr * sp.stamina_max
        if not every:
            tired &= en
        if _any(tired):
            dec = tired & (eff > self.effort_min)
            eff[dec] -= sp.effort_dec
            fix = tired & (eff < self.effort_min)
            eff[fix] = self.effort_min[fix]
        fresh = (st >= sp.effort_inc_thr * sp.stamina_max) & (eff < self.effort_max)
        if not every:
            fresh &= en
        if _any(fresh):
            eff[fresh] = np.minimum(eff[fresh] + sp.effort_inc, self.effort_max[fresh])
        inc = np.minimum(rec * self.stamina_inc_max, sp.stamina_max - st)
        if sp.stamina_capacity >= 0.0:
            inc = np.minimum(inc, self.capacity)
        if not every:
            inc = np.where(en, inc, 0.0)
        st += inc
        np.minimum(st, float(sp.stamina_max), out=st)
        if sp.stamina_capacity >= 0.0:
            self.capacity -= inc
            np.maximum(self.capacity, 0.0, out=self.capacity)
        if _any(self.catch_ban):  # else (the usual case) nothing to count down
            np.subtract(self.catch_ban, 1, out=self.catch_ban, where=self.catch_ban > 0)


# ---------------------------------------------------------------------- goal posts

def _nearest_post(x: float, y: float, size: float, goal_width: float) -> tuple[float, float, float]:
    px = PITCH_LENGTH * 0.5 - GOAL_POST_RADIUS
    py = goal_width * 0.5 + GOAL_POST_RADIUS
    return (px if x > 0 else -px), (py if y > 0 else -py), GOAL_POST_RADIUS + size


def _between(px: float, py: float, b: tuple[float, float], e: tuple[float, float]) -> bool:
    if b[0] > e[0]:
        b, e = e, b
    if b[0] <= px <= e[0]:
        return b[1] <= py <= e[1] if b[1] < e[1] else b[1] >= py >= e[1]
    return False


def _intersect(b: tuple[float, float], e: tuple[float, float],
               circle: tuple[float, float, float]) -> tuple[float, float] | None:
    """Where the segment b->e first enters the circle (`intersect` in `src/object.cpp`), or None."""
    cx, cy, rad = circle
    if b == e:
        return None
    if _length(b[0] - e[0], b[1] - e[1]) < _length(b[0] - cx, b[1] - cy) - rad:
        return None
    b0 = (b[0] - cx, b[1] - cy)
    e0 = (e[0] - cx, e[1] - cy)
    dx, dy = e0[0] - b0[0], e0[1] - b0[1]
    dr = math.sqrt(dx * dx + dy * dy)
    dr2 = dr * dr  # the server squares the rounded root
    big_d = b0[0] * e0[1] - e0[0] * b0[1]
    disc = rad * rad * dr * dr - big_d * big_d
    if disc <= 0.0:
        return None
    disc = math.sqrt(disc)
    x1 = (big_d * dy + dx * disc) / dr2
    x2 = (big_d * dy - dx * disc) / dr2
    y1 = (-big_d * dx + abs(dy) * disc) / dr2
    y2 = (-big_d * dx - abs(dy) * disc) / dr2
    first, second = ((x2, y1), (x1, y2)) if dy < 0 else ((x1, y1), (x2, y2))
    fb, sb = _between(*first, b0, e0), _between(*second, b0, e0)
    if not fb and not sb:
        return None
    if not fb:
        inter, second = second, first
    elif not sb or _length(b0[0] - first[0], b0[1] - first[1]) < _length(b0[0] - second[0], b0[1] - second[1]):
        inter = first
    else:
        inter, second = second, first
    if inter == b0 and not _between(*second, b0, e0):
        return None
    return inter[0] + cx, inter[1] + cy


def _length(x: float, y: float) -> float:
    """`PVector::r`: sqrt(x*x + y*y), rounded as the server rounds it (not `hypot`)."""
    return math.sqrt(x * x + y * y)


def _normalized(x: float, y: float, length: float) -> tuple[float, float]:
    """`PVector::normalize(length)`: both components times length / max(r, EPS)."""
    k = length / max(_length(x, y), EPS)
    return x * k, y * k


def _head(x: float, y: float) -> float:
    """`PVector::th`: 0 for the zero vector, else atan2."""
    return 0.0 if x == 0.0 and y == 0.0 else math.atan2(y, x)


def _rotate(x: float, y: float, ang: float) -> tuple[float, float]:
    """`PVector::rotate`."""
    c, s = math.cos(ang), math.sin(ang)
    return x * c - y * s, x * s + y * c


def _reflect(vx: float, vy: float, nx: float, ny: float) -> tuple[float, float]:
    """Mirror (vx, vy) about the line perpendicular to (nx, ny): the server's `rotate(-th)`, `x = -x`,
    `rotate(th)` with th the head of (nx, ny)."""
    th = _head(nx, ny)
    lx, ly = _rotate(vx, vy, -th)
    return _rotate(-lx, ly, th)


def post_collide(x: float, y: float, vx: float, vy: float, size: float,
                 goal_width: float) -> tuple[tuple[float, float], tuple[float, float], bool]:
    """Move an object by its velocity with elastic goal-post collisions (`MPObject::_inc`): first out
    of an overlapped post (velocity mirrored), then along the path, reflected at each post it enters
    (the server's EPS nudge off the post after each hit, so that the next search does not find the
    same point again; its angle is `th + 180.0` in radians, as the server writes it)."""
    hit = False
    post = _nearest_post(x, y, size, goal_width)
    guard = 0
    while _length(x - post[0], y - post[1]) < post[2] and guard < 20:
        guard += 1
        dx, dy = x - post[0], y - post[1]
        if dx == 0.0 and dy == 0.0:
            dx, dy = post[2], 0.0  # the server draws a random direction here (never seen in play)
        else:
            dx, dy = _normalized(dx, dy, post[2])
        x, y = post[0] + dx, post[1] + dy
        while _length(x - post[0], y - post[1]) < post[2]:
            dx, dy = _normalized(dx, dy, _length(dx, dy) * 1.01)
            x, y = post[0] + dx, post[1] + dy
        if vx != 0.0 or vy != 0.0:
            vx, vy = _reflect(vx, vy, post[0] - x, post[1] - y)
        post = _nearest_post(x, y, size, goal_width)
        hit = True
    nx, ny = x + vx, y + vy
    second_post = _nearest_post(nx, ny, size, goal_width)
    guard = 0
    while (x, y) != (nx, ny) and guard < 20:
        guard += 1
        inter = _intersect((x, y), (nx, ny), post)
        use = post
        if inter is None and post != second_post:
            inter = _intersect((x, y), (nx, ny), second_post)
            use = second_post
        if inter is None:
            break
        x, y = inter
        remx, remy = nx - x, ny - y
        th = _head(use[0] - x, use[1] - y)
        x += EPS * math.cos(th + 180.0)  # `PVector::fromPolar(EPS, coll_2_circle.th() + 180.0)`
        y += EPS * math.sin(th + 180.0)
        remx, remy = _rotate(remx, remy, -th)
        remx, remy = _rotate(-remx, remy, th)
        nx, ny = x + remx, y + remy
        post = _nearest_post(x, y, size, goal_width)
        second_post = _nearest_post(nx, ny, size, goal_width)
        speed = _length(vx, vy)
        head = _head(remx, remy)
        vx, vy = speed * math.cos(head), speed * math.sin(head)
        hit = True
    return (nx, ny), (vx, vy), hit
