"""Low-level skills: turn / dash to a position, accelerate the ball to a velocity, freeze the ball.

These translate directly into the server's `turn`, `dash` and `kick` commands, using the server's
own models (from `params` and `physics`): the turn `moment / (1 + inertia_moment * speed)`, the dash
acceleration `power * dash_power_rate * effort`, and the kick's effective power
`kick_power_rate * power * (1 - 0.25 dir_diff/180 - 0.25 dist/kickable_margin)` capped by
`ball_accel_max` and `ball_speed_max` (`physics.kick_effective_power`).

Written by hand: these are the agent-side inverses of the server's equations, which no library has.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.server.params import PlayerType, ServerParams
from soccerdecide.soccer2d.server.physics import kick_effective_power
from soccerdecide.soccer2d.team.geometry import norm_deg

# Ball kept this far from the body surface when it is prepared for a strong kick: close enough for a
# good kick rate, far enough not to collide with the player (player_size + ball_size = 0.385 m).
PREPARE_GAP = 0.15
LOW_STAMINA = 2500.0  # below this the player dashes gently (stamina_max 8000)


@dataclass
class Me:
    """The acting player's own state (own frame, degrees) with its type and the server parameters."""

    x: float
    y: float
    vx: float
    vy: float
    body: float
    stamina: float
    effort: float
    ptype: PlayerType
    sp: ServerParams

    @classmethod
    def from_world(cls, world: WorldModel) -> Me:
        v, i = world.view, world.index
        (x, y), (vx, vy) = v.pos_list[i], v.vel_list[i]
        return cls(x, y, vx, vy, v.body_list[i], v.stamina_list[i], v.effort_list[i],
                   v.player_types[v.type_list[i]], v.sp)

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    @property
    def kickable_area(self) -> float:
        return self.ptype.player_size + float(self.sp.ball_size) + self.ptype.kickable_margin

    def angle_to(self, x: float, y: float) -> float:
        """Direction of (x, y) relative to the body, (-180, 180]."""
        return norm_deg(math.degrees(math.atan2(y - self.y, x - self.x)) - self.body)


@dataclass
class Ball:
    x: float
    y: float
    vx: float
    vy: float

    @classmethod
    def from_world(cls, world: WorldModel) -> Ball:
        return cls(*world.view.ball_tuple)

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)


# ---------------------------------------------------------------------- movement

def turn_to(me: Me, global_dir: float, c: Commands) -> float:
    """Turn the body toward a global direction; the moment undoes the inertia. Returns the angle left."""
    rel = norm_deg(global_dir - me.body)
    moment = rel * (1.0 + me.ptype.inertia_moment * me.speed)
    c.turn(max(-180.0, min(180.0, moment)))
    reach = 180.0 / (1.0 + me.ptype.inertia_moment * me.speed)
    return rel - max(-reach, min(reach, rel))


def dash_power_for(me: Me, distance: float, power: float) -> float:
    """Dash power that does not overshoot `distance` this cycle (and spares stamina when tired)."""
    rate = me.ptype.dash_power_rate * max(me.effort, 1e-6)
    forward_speed = me.vx * math.cos(math.radians(me.body)) + me.vy * math.sin(math.radians(me.body))
    needed = (distance - forward_speed) / rate
    if me.stamina < LOW_STAMINA:
        power = min(power, me.ptype.stamina_inc_max * 0.9)
    return max(0.0, min(power, needed))


def dash_to_position(me: Me, tx: float, ty: float, c: Commands, *, power: float = 100.0,
                     tolerance: float = 0.5, omni: bool = False) -> bool:
    """One cycle toward (tx, ty): turn if the target is off the body line, else dash.

    `omni`: a target nearer than `OMNI_DISTANCE` off the body line is reached by a dash in its
    direction (v19's dash takes a direction, at the server's side/back dash rate) instead of a turn,
    so the body keeps facing where it faces (the ball): a presser next to a dribbler or an
    interceptor near a moving ball stops turning to and fro around a point that shifts each cycle.
    Returns True when already within `tolerance` (no command sent).
    """
    d = math.hypot(tx - me.x, ty - me.y)
    if d <= tolerance:
        return True
    rel = me.angle_to(tx, ty)
    # a small lateral error is corrected on the way; the allowed angle widens as the target nears
    allowed = max(12.0, math.degrees(math.atan2(tolerance, d)))
    if abs(rel) > allowed:
        if omni and d < OMNI_DISTANCE:
            omni_dash(me, tx, ty, c, power)
            return False
        if d < 2.0 and abs(rel) > 90.0:
            # a short step back (dash direction 180: min_dash_power is 0 in v19) rather than a half turn
            c.dash(min(power, 30.0 + 20.0 * d), 180.0)
            return False
        turn_to(me, me.body + rel, c)
        return False
    c.dash(dash_power_for(me, d, power))
    return False


OMNI_DISTANCE = 3.0  # m: `dash_to_position(omni=True)` dashes sideways / back to nearer targets


def omni_dash(me: Me, tx: float, ty: float, c: Commands, power: float = 100.0) -> None:
    """Dash toward (tx, ty) in its direction off the body (rounded to whole degrees, the server's
    `dash_angle_step`), with the power that does not overshoot it this cycle."""
    from soccerdecide.soccer2d.server.physics import dash_dir_rate

    d = math.hypot(tx - me.x, ty - me.y)
    rel = float(round(me.angle_to(tx, ty)))
    rate = dash_dir_rate(rel, float(me.sp.side_dash_rate), float(me.sp.back_dash_rate))
    ux, uy = (tx - me.x) / max(d, 1e-6), (ty - me.y) / max(d, 1e-6)
    along = me.vx * ux + me.vy * uy
    needed = (d - along) / max(me.ptype.dash_power_rate * max(me.effort, 1e-6) * rate, 1e-9)
    if me.stamina < LOW_STAMINA:
        power = min(power, me.ptype.stamina_inc_max * 0.9)
    c.dash(max(0.0, min(power, needed)), rel if rel != 0.0 else 0.0)


# ---------------------------------------------------------------------- the ball

def kick_rate(me: Me, ball: Ball) -> float:
    """Acceleration per unit of kick power for the ball where it is now (0 if not kickable)."""
    rx, ry = ball.x - me.x, ball.y - me.y
    d = math.hypot(rx, ry)
    if d > me.kickable_area:
        return 0.0
    dir_diff = abs(norm_deg(math.degrees(math.atan2(ry, rx)) - me.body)) if d > 0 else 0.0
    dist_ball = max(0.0, d - me.ptype.player_size - float(me.sp.ball_size))
    return kick_effective_power(1.0, math.radians(dir_diff), dist_ball, me.ptype.kick_power_rate,
                                me.ptype.kickable_margin)


def _kick_accel(me: Me, ax: float, ay: float, c: Commands, rate: float) -> None:
    """Send the kick that gives the ball acceleration (ax, ay) at kick rate `rate`."""
    power = min(float(me.sp.maxpower), math.hypot(ax, ay) / max(rate, 1e-9))
    direction = norm_deg(math.degrees(math.atan2(ay, ax)) - me.body)
    c.kick(power, direction)


def _reachable_speed(ux: float, uy: float, bvx: float, bvy: float, accel: float) -> float:
    """Largest s with |s*u - v_ball| <= accel (u a unit vector); -1 if the direction is out of reach."""
    along = ux * bvx + uy * bvy
    disc = along * along - (bvx * bvx + bvy * bvy) + accel * accel
    if disc < 0.0:
        return -1.0
    return along + math.sqrt(disc)


def accelerate_ball(me: Me, ball: Ball, vx: float, vy: float, c: Commands, *, several: bool = True) -> str:
    """Kick so the ball moves at velocity (vx, vy) right after the kick.

    Returns 'kicked' (the final kick, possibly as close as the kick model allows), 'prepared' (a
    first kick that puts the ball where the kick rate is high, so the next kick reaches the wanted
    velocity) or 'unreachable' (the ball is not kickable; no command).
    """
    rate = kick_rate(me, ball)
    if rate <= 0.0:
        return "unreachable"
    sp = me.sp
    speed = math.hypot(vx, vy)
    if speed > float(sp.ball_speed_max):
        vx, vy = vx * float(sp.ball_speed_max) / speed, vy * float(sp.ball_speed_max) / speed
        speed = float(sp.ball_speed_max)
    max_accel = min(rate * float(sp.maxpower), float(sp.ball_accel_max))
    ax, ay = vx - ball.vx, vy - ball.vy
    if math.hypot(ax, ay) <= max_accel + 1e-9:
        _kick_accel(me, ax, ay, c, rate)
        return "kicked"
    ux, uy = (vx / speed, vy / speed) if speed > 0 else (1.0, 0.0)
    if several:
        kick_dir = math.degrees(math.atan2(uy, ux))
        best = me.ptype.kick_power_rate * (1.0 - 0.25 * abs(norm_deg(kick_dir - me.body)) / 180.0
                                           - 0.25 * PREPARE_GAP / me.ptype.kickable_margin)
        best_accel = min(best * float(sp.maxpower), float(sp.ball_accel_max))
        reachable_now = _reachable_speed(ux, uy, ball.vx, ball.vy, max_accel)
        if best_accel > max(reachable_now, 0.0) * 1.1 and best_accel > 0.0:
            # put the ball next to where I will be, on the side of the coming kick
            r = me.ptype.player_size + float(sp.ball_size) + PREPARE_GAP
            tx = me.x + me.vx + r * ux
            ty = me.y + me.vy + r * uy
            px, py = tx - ball.x - ball.vx, ty - ball.y - ball.vy
            mag = math.hypot(px, py)
            if mag > max_accel:
                px, py = px * max_accel / mag, py * max_accel / mag
            _kick_accel(me, px, py, c, rate)
            return "prepared"
    s = _reachable_speed(ux, uy, ball.vx, ball.vy, max_accel)
    if s > 0.0:
        s = min(s, speed)
        _kick_accel(me, s * ux - ball.vx, s * uy - ball.vy, c, rate)
    else:
        _kick_accel(me, ax, ay, c, rate)
    return "kicked"


def freeze_ball(me: Me, ball: Ball, c: Commands) -> str:
    """Stop the ball relative to me: it moves with my velocity, so it stays where it is relative to me."""
    return accelerate_ball(me, ball, me.vx, me.vy, c, several=False)
