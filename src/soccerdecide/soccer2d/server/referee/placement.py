"""Where the referees put the players: into their own half, back onto the pitch, away from the ball
(rcssserver's `Referee::placePlayersInTheirField`, `Stadium::placePlayersInField`,
`Referee::clearPlayersFromBall`, `FreeKickRef::placePlayersForGoalkick`).

Functions of the physics and the play mode, so that each referee (and the game that holds them)
calls the same code; the random draws use the physics' generator in the server's order.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.soccer2d.server.params import (
    GOAL_AREA_LENGTH,
    KICK_OFF_CLEAR_DISTANCE,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_MARGIN,
    PITCH_WIDTH,
)
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.server.playmodes import (
    BACK_PASSES,
    ILLEGAL_DEFENSES,
    INDIRECT_FREE_KICKS,
    KICK_OFFS,
    PlayMode,
    both,
)
from soccerdecide.soccer2d.server.referee.geometry import EPS, LEFT, NEUTRAL, RIGHT, in_penalty_area
from soccerdecide.soccer2d.server.sides import Side, side_of

# set plays whose clear distance is the goal area's length; set plays refereed as indirect
_SHORT_CLEAR = ILLEGAL_DEFENSES | BACK_PASSES
_FOULS = both("foul_charge") | both("foul_push")
_INDIRECT = BACK_PASSES | _FOULS | INDIRECT_FREE_KICKS


def side_mask(phys: Physics, side: int) -> np.ndarray:
    """The enabled players of `side` (+1 left, -1 right)."""
    return phys.enabled & ((phys.side > 0) if side == LEFT else (phys.side < 0))


def place_players_in_their_field(phys: Physics, playmode: PlayMode, kick_off_side: Side,
                                 forbid_kick_off_offside: bool) -> None:
    """`Referee::placePlayersInTheirField`: each team into its own half, out of the centre circle."""
    offside = forbid_kick_off_offside and playmode in KICK_OFFS
    rng = phys.rng
    for i in np.flatnonzero(phys.enabled):
        side = int(side_of(i))  # a plain int: IntEnum arithmetic is looked up per use
        x, y = phys.pos[i]
        if side * x > 0:
            if offside:
                phys.place_player(i, -side * phys.size[i], y)
            else:
                nx = float(rng.uniform(0.0, PITCH_LENGTH * 0.5)) * -side
                ny = float(rng.uniform(-PITCH_WIDTH * 0.5, PITCH_WIDTH * 0.5))
                phys.place_player(i, nx, ny)
        if side != kick_off_side:
            r = KICK_OFF_CLEAR_DISTANCE + phys.size[i]
            x, y = phys.pos[i]
            d = math.hypot(x, y)
            if d < r:
                if d == 0.0:
                    x, y, d = EPS, EPS, math.hypot(EPS, EPS)
                phys.place_player(i, x / d * r, y / d * r)


def place_players_in_field(phys: Physics) -> None:
    """`Stadium::placePlayersInField`: nobody beyond the pitch plus its 5 m margin."""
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


def clear_players_from_ball(phys: Physics, playmode: PlayMode, side: int, ball_size: float) -> None:
    """`Referee::clearPlayersFromBall`: players of `side` (NEUTRAL: all) out of the clear distance
    (the goal area's length after an illegal defence, a back pass, or a foul in the fouling side's
    own penalty area; 9.15 m otherwise)."""
    short = playmode in _SHORT_CLEAR or (
        playmode in _FOULS
        and in_penalty_area(playmode.side, float(phys.ball_pos[0]), float(phys.ball_pos[1]), ball_size))
    clear = GOAL_AREA_LENGTH if short else KICK_OFF_CLEAR_DISTANCE
    indirect = playmode in _INDIRECT
    max_x = PITCH_LENGTH * 0.5 + PITCH_MARGIN
    max_y = PITCH_WIDTH * 0.5 + PITCH_MARGIN
    bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
    corner = abs(bx) > max_x - clear and abs(by) > max_y - clear
    mask = phys.enabled.copy()
    if side != NEUTRAL:
        mask &= (phys.side > 0) if side == LEFT else (phys.side < 0)
    for _ in range(10):
        exist = False
        for i in np.flatnonzero(mask):
            px, py = float(phys.pos[i, 0]), float(phys.pos[i, 1])
            if indirect and abs(px) >= PITCH_LENGTH * 0.5:
                continue  # a defender may stand on the goal line
            r = clear + float(phys.size[i])
            if _length(bx - px, by - py) > r:  # `CArea::inArea`: distance <= radius
                continue
            # `CArea::nearestEdge` of the circle 1e-5 wider
            dx, dy = px - bx, py - by
            if dx == 0.0 and dy == 0.0:
                dx, dy = EPS, EPS
            k = (r + 1.0e-5) / max(_length(dx, dy), EPS)
            nx, ny = bx + dx * k, by + dy * k
            if corner and abs(nx) > PITCH_LENGTH * 0.5 and abs(ny) > PITCH_WIDTH * 0.5:
                nx, ny = _rotated_about(nx, ny, bx, by)
            if indirect and abs(nx) > PITCH_LENGTH * 0.5:
                tangent = (ny - by) / (nx - bx)
                nx = PITCH_LENGTH * 0.5 * (1.0 if nx > 0.0 else -1.0)
                ny = by + tangent * (nx - bx)
            if abs(nx) > max_x:
                theta = math.acos((max_x - abs(bx)) / r)
                tmp_y = abs(r * math.sin(theta))
                nx = -max_x if nx < 0.0 else max_x
                ny = by + (-tmp_y - 1.0e-5 if ny < by else tmp_y + 1.0e-5)
            if abs(ny) > max_y:
                theta = math.acos((max_y - abs(by)) / r)
                tmp_x = abs(r * math.sin(theta))
                nx = bx + (-tmp_x - 1.0e-5 if nx < bx else tmp_x + 1.0e-5)
                ny = -max_y if ny < 0.0 else max_y
            if abs(nx) > max_x or abs(ny) > max_y:
                nx, ny = _rotated_about(nx, ny, bx, by)
            phys.place_player(i, nx, ny)
            exist = True
        if not exist:
            return
        phys.collisions()


def _length(x: float, y: float) -> float:
    """`PVector::r` (sqrt(x*x + y*y), the server's rounding)."""
    return math.sqrt(x * x + y * y)


def _rotated_about(x: float, y: float, cx: float, cy: float) -> tuple[float, float]:
    """(x, y) turned by 180 degrees about (cx, cy) as the server does it (`rotate(M_PI)`)."""
    dx, dy = x - cx, y - cy
    c, s = math.cos(math.pi), math.sin(math.pi)
    return dx * c - dy * s + cx, dx * s + dy * c + cy


def place_players_for_goal_kick(phys: Physics, playmode: PlayMode) -> None:
    """Opponents out of the kicking team's penalty area (`FreeKickRef::placePlayersForGoalkick`)."""
    kicking = LEFT if playmode == PlayMode.GOAL_KICK_L else RIGHT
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
