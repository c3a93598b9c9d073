"""Intermediate skills: move to a position, kick the ball to a point (built on `low`)."""

from __future__ import annotations

import math

from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.team.geometry import first_speed_for
from soccerdecide.soccer2d.team.skills.low import Ball, Me, dash_to_position, turn_to


def move_to(me: Me, tx: float, ty: float, c: Commands, *, power: float = 100.0, tolerance: float = 1.0,
            face: tuple[float, float] | None = None, omni: bool = False) -> bool:
    """Go to (tx, ty); once there, turn to face the point `face` (if given). True when arrived.
    `omni`: near targets are reached by dashing in their direction (`low.dash_to_position`)."""
    if dash_to_position(me, tx, ty, c, power=power, tolerance=tolerance, omni=omni):
        if face is not None:
            rel = me.angle_to(*face)
            if abs(rel) > 10.0:
                turn_to(me, me.body + rel, c)
        return True
    return False


def kick_to_point(me: Me, ball: Ball, tx: float, ty: float, c: Commands, *, end_speed: float = 0.0,
                  max_speed: float | None = None, several: bool = True) -> str:
    """Kick the ball so it reaches (tx, ty) with `end_speed` (m/cycle), the decay accounted for.

    The first speed is `end_speed + distance * (1 - ball_decay)`, capped by `max_speed` (default
    the server's `ball_speed_max`). Returns what `low.accelerate_ball` returned.
    """
    from soccerdecide.soccer2d.team.skills.low import accelerate_ball

    decay = float(me.sp.ball_decay)
    d = math.hypot(tx - ball.x, ty - ball.y)
    cap = float(me.sp.ball_speed_max) if max_speed is None else max_speed
    speed = min(first_speed_for(d, end_speed, decay), cap)
    if d < 1e-6:
        return accelerate_ball(me, ball, 0.0, 0.0, c, several=False)
    ux, uy = (tx - ball.x) / d, (ty - ball.y) / d
    return accelerate_ball(me, ball, ux * speed, uy * speed, c, several=several)
