"""High-level skills: intercept, dribble (fast / slow), pass to a team-mate, shoot (on `intermediate`).

Interception predicts the ball path with the server's decay (`p_k = b + v (1 - decay^k)/(1 - decay)`)
and takes the earliest cycle k at which the player can be within its kickable area of `p_k`
(running at its maximum speed, plus one cycle to turn when the point is off the body line).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from soccerdecide.angles import wrap_deg as norm_deg_arr
from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.team.geometry import norm_deg
from soccerdecide.soccer2d.team.skills import _kernels
from soccerdecide.soccer2d.team.skills.intermediate import kick_to_point, move_to
from soccerdecide.soccer2d.team.skills.low import Ball, Me, accelerate_ball, freeze_ball, turn_to

HORIZON = 60  # cycles of ball path considered
DRIBBLE_FAST = "fast"
DRIBBLE_SLOW = "slow"
# ball speed right after a dribble kick: fast = the player runs to it at full speed (~1 m/cycle),
# slow = it stays within a few metres while the player follows at a jog
DRIBBLE_KICK_SPEED = {DRIBBLE_FAST: 0.95, DRIBBLE_SLOW: 0.55}
DRIBBLE_DASH = {DRIBBLE_FAST: 100.0, DRIBBLE_SLOW: 60.0}
PASS_END_SPEED = 0.9  # m/cycle at the receiver: fast enough to beat defenders, slow enough to control


def ball_path(bx: float, by: float, bvx: float, bvy: float, decay: float, horizon: int = HORIZON) -> np.ndarray:
    """Ball positions after 0..horizon cycles (no noise), shape (horizon + 1, 2)."""
    f = _path_factors(decay, horizon)
    path = np.empty((f.shape[0], 2))  # `np.column_stack([bx + bvx * f, by + bvy * f])` without its overhead
    path[:, 0] = bx + bvx * f
    path[:, 1] = by + bvy * f
    return path


@functools.lru_cache(maxsize=16)
def _path_factors(decay: float, horizon: int) -> np.ndarray:
    """(1 - decay^k) / (1 - decay) for k = 0..horizon (made once per decay: every agent's path uses it)."""
    k = np.arange(horizon + 1)
    f = (1.0 - decay ** k) / (1.0 - decay)
    f.flags.writeable = False
    return f


REACH_SHARE = 0.8  # the share of the kickable area a player must bring the ball into (also `_kernels.intercept_into`'s literal)


def intercept_cycles(pos: np.ndarray, body: np.ndarray, speed_max: np.ndarray, kickable_area: np.ndarray,
                     path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For n players: the earliest cycle each can reach the ball path, and the path index.

    `pos` (n, 2), `body` (n,) degrees, `speed_max`, `kickable_area` (n,); `path` from `ball_path`.
    Players that cannot reach it within the horizon get the last index and cycles = inf.
    The compiled loop (`_kernels.intercept_into`) when there is one, else the numpy reference
    (`intercept_cycles_numpy`): the same answers.
    """
    if _kernels.compiled():
        f8 = np.float64
        n = pos.shape[0]
        cycles, idx = np.empty(n), np.empty(n, dtype=np.int64)
        _kernels.intercept_into(np.ascontiguousarray(pos, f8), np.ascontiguousarray(body, f8),
                                np.ascontiguousarray(speed_max, f8), np.ascontiguousarray(kickable_area, f8),
                                np.ascontiguousarray(path, f8), cycles, idx)
        return cycles, idx
    return intercept_cycles_numpy(pos, body, speed_max, kickable_area, path)


def intercept_cycles_numpy(pos: np.ndarray, body: np.ndarray, speed_max: np.ndarray, kickable_area: np.ndarray,
                           path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`intercept_cycles` on whole arrays (the reference; runs when no compiled loop can be had)."""
    n_points = path.shape[0]
    k = _point_index(n_points)
    rel_x = path[None, :, 0] - pos[:, 0, None]
    rel_y = path[None, :, 1] - pos[:, 1, None]
    d = np.hypot(rel_x, rel_y)
    reach = np.maximum(d - kickable_area[:, None] * REACH_SHARE, 0.0)
    run = reach / np.maximum(speed_max[:, None], 1e-6)  # cycles without a turn (`run + 0.0 == run`)
    ok = run <= k
    # A turn (one more cycle) matters only where the point is out of reach now, reachable without
    # a turn but not with one: the body angle is worked out for those points alone (the same
    # element-wise arithmetic as for the whole array, so the same decisions, fewer arctan2s).
    doubt = ok & (reach > 0.0) & (run + 1.0 > k)
    if doubt.any():
        rows, cols = np.nonzero(doubt)
        ang = np.abs(norm_deg_arr(np.degrees(np.arctan2(rel_y[rows, cols], rel_x[rows, cols])) - body[rows]))
        turned = ang > 25.0
        ok[rows[turned], cols[turned]] = False
    first = ok.argmax(axis=1)  # the first reachable point (0 where there is none)
    hit = ok[np.arange(ok.shape[0]), first]
    idx = np.where(hit, first, n_points - 1)
    cycles = np.where(hit, idx.astype(float), math.inf)
    return cycles, idx


@functools.lru_cache(maxsize=8)
def _point_index(n: int) -> np.ndarray:
    """0..n-1 as floats, the cycle of each point of a ball path (made once: every plan uses it)."""
    k = np.arange(n, dtype=float)
    k.flags.writeable = False
    return k


def intercept_point(me: Me, ball: Ball) -> tuple[float, float, float]:
    """(cycles, x, y) of my earliest interception of the ball (see module docstring)."""
    path = ball_path(ball.x, ball.y, ball.vx, ball.vy, float(me.sp.ball_decay))
    cyc, idx = intercept_cycles(np.array([[me.x, me.y]]), np.array([me.body]),
                                np.array([me.ptype.player_speed_max]), np.array([me.kickable_area]), path)
    x, y = path[int(idx[0])]
    return float(cyc[0]), float(x), float(y)


def intercept(me: Me, ball: Ball, c: Commands, omni: bool = False) -> str:
    """Run to the earliest interception point. 'kickable' if the ball is already in reach.
    `omni`: a near point is reached by a dash in its direction, not a turn (`low.dash_to_position`)."""
    if math.hypot(ball.x - me.x, ball.y - me.y) <= me.kickable_area:
        return "kickable"
    _, x, y = intercept_point(me, ball)
    move_to(me, x, y, c, tolerance=0.3 * me.kickable_area, omni=omni)
    if not c.queue:  # standing on the point: wait facing the ball
        rel = me.angle_to(ball.x, ball.y)
        if abs(rel) > 5.0:
            turn_to(me, me.body + rel, c)
    return "moving"


def dribble(me: Me, ball: Ball, direction: float, kind: str, c: Commands) -> str:
    """One cycle of dribbling toward the global `direction` (degrees), fast or slow.

    Kickable ball: turn the body to the direction first (freezing the ball if it would roll out of
    reach), then kick it ahead at the kind's speed. Ball not kickable: intercept it.
    Returns 'turned', 'froze', 'kicked' or what `intercept` returned.
    """
    if math.hypot(ball.x - me.x, ball.y - me.y) > me.kickable_area:
        return intercept(me, ball, c)
    rel = norm_deg(direction - me.body)
    if abs(rel) > 20.0:
        # will the ball still be kickable after a turn (it rolls, I drift)?
        nx, ny = ball.x + ball.vx, ball.y + ball.vy
        mx, my = me.x + me.vx, me.y + me.vy
        if math.hypot(nx - mx, ny - my) > me.kickable_area * 0.85:
            rvx, rvy = ball.vx - me.vx, ball.vy - me.vy
            if math.hypot(rvx, rvy) < 0.1:
                # already still at the edge of reach: freezing would repeat forever; pull it in
                rx, ry = ball.x - me.x, ball.y - me.y
                d = max(math.hypot(rx, ry), 1e-6)
                near = me.ptype.player_size + float(me.sp.ball_size) + 0.25
                tx, ty = mx + rx / d * near, my + ry / d * near
                accelerate_ball(me, ball, tx - ball.x, ty - ball.y, c, several=False)
                return "pulled"
            freeze_ball(me, ball, c)
            return "froze"
        turn_to(me, direction, c)
        return "turned"
    speed = DRIBBLE_KICK_SPEED[kind]
    rad = math.radians(direction)
    accelerate_ball(me, ball, speed * math.cos(rad) + me.vx * 0.5, speed * math.sin(rad) + me.vy * 0.5, c,
                    several=False)
    return "kicked"


def pass_ball(me: Me, ball: Ball, tx: float, ty: float, c: Commands, *,
              end_speed: float = PASS_END_SPEED) -> str:
    """Pass to the point (tx, ty) arriving at `end_speed` (the receiver intercepts it)."""
    return kick_to_point(me, ball, tx, ty, c, end_speed=end_speed)


def shoot(me: Me, ball: Ball, tx: float, ty: float, c: Commands) -> str:
    """Kick as hard as the kick model allows toward (tx, ty) (two kicks if that is faster)."""
    return kick_to_point(me, ball, tx, ty, c, end_speed=float(me.sp.ball_speed_max))
