"""What one simulation step does to the player and the ball, from the commands the player sent.

The server (rcssserver 19, `Player::dash/turn/turn_neck/kick`, `MPObject::_inc`, `Stamina`) in the
step from t to t+1 applies each player's first body command of cycle t, then moves everything:
`vel += accel; pos += vel; vel *= decay`. These are its equations without the noise, used by the
world model (`world.py`) to carry its own pose, the ball and the stamina from one sensation to the
next, as librcsc's `SelfObject::update` and `BallObject::update` do:

* turn: `body += moment / (1 + inertia_moment * |vel|)` (the server adds +-player_rand of it);
* dash: acceleration `power * dash_power_rate * effort * dir_rate` along body + direction
  (`side_dash_rate`, `back_dash_rate`), stamina `-power` (`-2 power` backwards);
* turn_neck: `neck += moment`, bounded by min/max_neck_angle;
* kick: the ball gains `kick_power_rate * power * (1 - 0.25 dir_diff/180 - 0.25 dist/kickable_margin)`
  (at most `ball_accel_max`) along body + direction;
* move: the position is the target (before kick-off and after goals).

Written by hand: the agent-side copy of the server's step, which no library has.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from soccerdecide.angles import wrap_deg as norm_deg
from soccerdecide.soccer2d.server.commands import BODY_COMMANDS, parse_command, split_message
from soccerdecide.soccer2d.server.params import PlayerType, ServerParams
from soccerdecide.soccer2d.server.physics import dash_dir_rate, kick_effective_power

_D2R = math.pi / 180.0


@dataclass(frozen=True)
class SentCommands:
    """The commands a player sent in one cycle, as the server will execute them (first body command,
    first turn_neck, last change_view)."""

    body: tuple[str, tuple] | None = None
    neck: float | None = None
    view: str | None = None

    @classmethod
    def from_text(cls, text: str) -> SentCommands:
        body = neck = view = None
        for group in split_message(text) or []:
            parsed = parse_command(group)
            if parsed is None:
                break  # the server drops the rest of the message
            name, args = parsed
            if name in BODY_COMMANDS and body is None:
                body = (name, args)
            elif name == "turn_neck" and neck is None:
                neck = float(args[0])
            elif name == "change_view":
                view = str(args[0])
        return cls(body, neck, view)


@dataclass
class SelfState:
    """The player's own state in its team's frame (degrees; neck relative to the body)."""

    x: float
    y: float
    vx: float
    vy: float
    body: float
    neck: float
    stamina: float
    effort: float


def turn_angle(moment: float, speed: float, ptype: PlayerType, sp: ServerParams) -> float:
    moment = max(float(sp.minmoment), min(float(sp.maxmoment), moment))
    return moment / (1.0 + ptype.inertia_moment * speed)


def dash_accel(power: float, direction: float, body: float, effort: float, stamina: float,
               ptype: PlayerType, sp: ServerParams) -> tuple[float, float, float]:
    """(ax, ay, stamina used) of a dash, as `Player::dash` computes them."""
    power = max(float(sp.min_dash_power), min(float(sp.max_dash_power), power))
    direction = max(float(sp.min_dash_angle), min(float(sp.max_dash_angle), direction))
    if float(sp.dash_angle_step) > 1e-9:
        direction = float(sp.dash_angle_step) * round(direction / float(sp.dash_angle_step))
    back = power < 0.0
    need = min(-2.0 * power if back else power, stamina + ptype.extra_stamina)
    power = need / -2.0 if back else need
    rate = dash_dir_rate(direction, float(sp.side_dash_rate), float(sp.back_dash_rate))
    eff = abs(effort * power * rate * ptype.dash_power_rate)
    th = (body + direction + (180.0 if back else 0.0)) * _D2R
    return eff * math.cos(th), eff * math.sin(th), need


def kick_accel(power: float, direction: float, me: SelfState, ball_x: float, ball_y: float,
               ptype: PlayerType, sp: ServerParams) -> tuple[float, float]:
    """The ball's acceleration from a kick (0 if the ball is out of reach), as `Player::kick`."""
    power = max(float(sp.minpower), min(float(sp.maxpower), power))
    direction = max(float(sp.minmoment), min(float(sp.maxmoment), direction))
    rx, ry = ball_x - me.x, ball_y - me.y
    d = math.hypot(rx, ry)
    kickable = ptype.player_size + float(sp.ball_size) + ptype.kickable_margin
    if d > kickable:
        return 0.0, 0.0
    dir_diff = abs(norm_deg(math.degrees(math.atan2(ry, rx)) - me.body)) if d > 0 else 0.0
    dist_ball = max(0.0, d - ptype.player_size - float(sp.ball_size))
    eff = kick_effective_power(power, math.radians(dir_diff), dist_ball, ptype.kick_power_rate,
                               ptype.kickable_margin)
    eff = min(eff, float(sp.ball_accel_max))
    th = (me.body + direction) * _D2R
    return eff * math.cos(th), eff * math.sin(th)


def step_self(me: SelfState, sent: SentCommands, ptype: PlayerType, sp: ServerParams) -> SelfState:
    """The player's state one step later if the server executes `sent` (no noise, no collision)."""
    body, vx, vy, stamina = me.body, me.vx, me.vy, me.stamina
    x, y = me.x, me.y
    ax = ay = 0.0
    if sent.body is not None:
        name, args = sent.body
        if name == "turn":
            body = norm_deg(body + turn_angle(float(args[0]), math.hypot(vx, vy), ptype, sp))
        elif name == "dash":
            ax, ay, used = dash_accel(float(args[0]), float(args[1]) if len(args) > 1 else 0.0, body,
                                      me.effort, stamina, ptype, sp)
            stamina -= used
        elif name == "move":
            x, y = float(args[0]), float(args[1])
            vx = vy = 0.0
    neck = me.neck
    if sent.neck is not None:
        neck = max(float(sp.minneckang), min(float(sp.maxneckang), neck + sent.neck))
    vx, vy = vx + ax, vy + ay
    speed = math.hypot(vx, vy)
    if speed > ptype.player_speed_max:
        vx, vy = vx * ptype.player_speed_max / speed, vy * ptype.player_speed_max / speed
    if not (sent.body is not None and sent.body[0] == "move"):
        x, y = x + vx, y + vy
    decay = ptype.player_decay
    stamina = min(float(sp.stamina_max), stamina + ptype.stamina_inc_max * 1.0)
    return SelfState(x, y, vx * decay, vy * decay, body, neck, max(0.0, stamina), me.effort)


def step_ball(x: float, y: float, vx: float, vy: float, ax: float, ay: float,
              sp: ServerParams) -> tuple[float, float, float, float]:
    """The ball one step later with acceleration (ax, ay) from a kick (no noise, no collision)."""
    vx, vy = vx + ax, vy + ay
    speed = math.hypot(vx, vy)
    cap = float(sp.ball_speed_max)
    if speed > cap:
        vx, vy = vx * cap / speed, vy * cap / speed
    decay = float(sp.ball_decay)
    return x + vx, y + vy, vx * decay, vy * decay
