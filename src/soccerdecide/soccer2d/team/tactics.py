"""Situation tests shared by the meta-level actions and the supervision scheme, made numeric.

All of them read only the egocentric world model (`EgoWorld`: what the ball holder sees), so the
same test gives the same answer on-line and on a game log. Thresholds are module constants and are
listed in docs/team2d.md.

Pass safety is judged by interception time: a kicked ball is followed along its path (the server's
decay), and an opponent blocks the pass if he can reach some point of the path (running at
`OPPONENT_SPEED`, one cycle to turn, within his kickable area, the goalie within his catch reach)
no later than the ball gets there plus `LANE_MARGIN_CYCLES`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soccerdecide.angles import wrap_deg
from soccerdecide.soccer2d.server._defaults import SERVER_DEFAULTS
from soccerdecide.soccer2d.team.geometry import first_speed_for, norm_deg
from soccerdecide.soccer2d.team.regions import HALF_LENGTH
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

BALL_DECAY = float(SERVER_DEFAULTS["ball_decay"])
BALL_SPEED_MAX = float(SERVER_DEFAULTS["ball_accel_max"])  # the fastest one-kick ball, m/cycle
OPPONENT_SPEED = 1.0  # m/cycle, a default player at full dash (player_speed_max 1.05 less the start)
OPPONENT_REACH = 1.0  # m, about the kickable area
GOALIE_REACH = 1.6  # m, catchable area length with stretch, plus a step
GOALIE_REACTION = 1.0  # cycles the goalie needs to react to a shot (on top of the turn cycle)
LANE_MARGIN_CYCLES = 1.0
PASS_END_SPEED = 0.9
PASS_MIN, PASS_MAX = 4.0, 35.0  # m: shorter or longer direct passes are not considered
# "very free" / "free" team-mate: no visible opponent within this distance of him
VERY_FREE_RADIUS, FREE_RADIUS = 8.0, 5.0
CONGESTION_RADIUS = 7.0
AHEAD_MARGIN = 2.0  # m in x: "ahead" / "behind"
# path toward the opponent goal: no visible opponent in the sector (half-angle deg, length m)
PATH_FREE_SECTOR = (35.0, 15.0)
PATH_FAIRLY_FREE_SECTOR = (20.0, 7.0)
OPPONENT_CLOSE = 6.0  # m: "no opponent close" = nearest visible opponent farther than this
OPPONENT_VERY_CLOSE = 3.0
# scoring probability: the shot lane margin (cycles) and the distance to the goal
SCORE_VERY_HIGH = (0.5, 22.0)  # margin >= 0.5 cycles and distance <= 22 m
SCORE_HIGH = (0.0, 25.0)
SHOT_POST_MARGIN = (1.0, 0.12)  # aim this far inside a post: max(1 m, 12 % of the shot distance)
GOAL_HALF_WIDTH = float(SERVER_DEFAULTS["goal_width"]) / 2.0


def _opponent_reach(ego: EgoWorld) -> np.ndarray:
    return np.where(ego.opponents.goalie, GOALIE_REACH, OPPONENT_REACH)


def lane_margin(ego: EgoWorld, sx: float, sy: float, tx: float, ty: float, speed: float,
                ignore_goalie: bool = False) -> float:
    """Smallest (opponent cycles - ball cycles) over the path from (sx, sy) to (tx, ty) at `speed`.

    Positive = every visible opponent arrives later than the ball. +inf with no opponent in reach.
    """
    opp = ego.opponents.pos
    if len(opp) == 0:
        return math.inf
    length = math.hypot(tx - sx, ty - sy)
    n = max(2, int(length / 1.0) + 1)
    s = np.linspace(0.0, length, n)
    # cycles for the ball to roll s metres from `speed` (inf when it stops before)
    inside = 1.0 - s * (1.0 - BALL_DECAY) / max(speed, 1e-6)
    ball_t = np.where(inside > 0, np.log(np.maximum(inside, 1e-12)) / math.log(BALL_DECAY), np.inf)
    ux, uy = ((tx - sx) / length, (ty - sy) / length) if length > 0 else (0.0, 0.0)
    px, py = sx + ux * s, sy + uy * s
    d = np.hypot(opp[:, 0, None] - px[None, :], opp[:, 1, None] - py[None, :])
    reach = _opponent_reach(ego)
    if ignore_goalie:
        reach = np.where(ego.opponents.goalie, -1e9, reach)
    opp_t = np.maximum(d - reach[:, None], 0.0) / OPPONENT_SPEED + 1.0
    opp_t += np.where(ego.opponents.goalie, GOALIE_REACTION, 0.0)[:, None]
    return float((opp_t - ball_t[None, :]).min())


def pass_speed(distance: float, end_speed: float = PASS_END_SPEED) -> float:
    return min(first_speed_for(distance, end_speed, BALL_DECAY), BALL_SPEED_MAX)


def pass_is_safe(ego: EgoWorld, tx: float, ty: float, end_speed: float = PASS_END_SPEED) -> bool:
    d = math.hypot(tx - ego.ball_x, ty - ego.ball_y)
    return lane_margin(ego, ego.ball_x, ego.ball_y, tx, ty, pass_speed(d, end_speed)) >= LANE_MARGIN_CYCLES


def nearest_opponent_distance(ego: EgoWorld, x: float, y: float) -> float:
    opp = ego.opponents.pos
    if len(opp) == 0:
        return math.inf
    return float(np.hypot(opp[:, 0] - x, opp[:, 1] - y).min())


def opponents_near(ego: EgoWorld, x: float, y: float, radius: float) -> int:
    opp = ego.opponents.pos
    return int((np.hypot(opp[:, 0] - x, opp[:, 1] - y) < radius).sum()) if len(opp) else 0


@dataclass(frozen=True)
class Receiver:
    k: int  # index into ego.mates
    unum: int
    x: float
    y: float
    score: float
    free: float  # nearest opponent distance


def least_congested_teammate(ego: EgoWorld, where: str = "any", types: tuple[int, ...] = (),
                             min_free: float = 0.0, keep=None, max_length: float = PASS_MAX) -> Receiver | None:
    """The direct-pass receiver of seed B: few opponents around him, a free pass lane, and more.

    `where`: 'any', 'ahead' (x > mine + AHEAD_MARGIN) or 'behind'; `types`: player types allowed
    (1 defender, 2 midfielder, 3 attacker; empty = all field players). Score = -2 x opponents within
    CONGESTION_RADIUS of him + 0.3 x nearest opponent distance (capped at 15) + 0.08 x his x
    (further forward is better) - 0.05 x pass length. Lane must be safe. `keep(x, y)` filters
    receivers by position (e.g. the far wing).
    """
    from soccerdecide.soccer2d.team.attributes import player_type_of

    best: Receiver | None = None
    for k in range(len(ego.mates)):
        mx, my = (float(v) for v in ego.mates.pos[k])
        unum = int(ego.mates.unum[k])
        if ego.mates.goalie[k]:
            continue
        if types and player_type_of(unum) not in types:
            continue
        if where == "ahead" and mx <= ego.x + AHEAD_MARGIN:
            continue
        if where == "behind" and mx >= ego.x - AHEAD_MARGIN:
            continue
        d = math.hypot(mx - ego.ball_x, my - ego.ball_y)
        if not PASS_MIN <= d <= max_length or (keep is not None and not keep(mx, my)):
            continue
        free = nearest_opponent_distance(ego, mx, my)
        if free < min_free or not pass_is_safe(ego, mx, my):
            continue
        score = (-2.0 * opponents_near(ego, mx, my, CONGESTION_RADIUS) + 0.3 * min(free, 15.0)
                 + 0.08 * mx - 0.05 * d)
        if best is None or score > best.score:
            best = Receiver(k, unum, mx, my, score, free)
    return best


def very_free_teammate_ahead(ego: EgoWorld) -> Receiver | None:
    return least_congested_teammate(ego, "ahead", min_free=VERY_FREE_RADIUS)


def _sector_empty(ego: EgoWorld, direction: float, half_angle: float, length: float) -> bool:
    opp = ego.opponents.pos
    if len(opp) == 0:
        return True
    rel = opp - (ego.x, ego.y)
    d = np.hypot(rel[:, 0], rel[:, 1])
    ang = np.abs(wrap_deg(np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - direction))
    return not bool(((d <= length) & (ang <= half_angle)).any())


def distance_to_goal(ego: EgoWorld) -> float:
    return math.hypot(HALF_LENGTH - ego.x, ego.y)


def direction_to_goal(ego: EgoWorld) -> float:
    return math.degrees(math.atan2(-ego.y, HALF_LENGTH - ego.x))


def path_to_goal_free(ego: EgoWorld) -> bool:
    """The sector toward the goal is empty and no opponent marks me tightly (within 3 m)."""
    return _sector_empty(ego, direction_to_goal(ego), *PATH_FREE_SECTOR) and not opponent_very_close(ego)


def path_to_goal_fairly_free(ego: EgoWorld) -> bool:
    return _sector_empty(ego, direction_to_goal(ego), *PATH_FAIRLY_FREE_SECTOR)


def no_opponent_close(ego: EgoWorld) -> bool:
    return nearest_opponent_distance(ego, ego.x, ego.y) > OPPONENT_CLOSE


def opponent_very_close(ego: EgoWorld) -> bool:
    return nearest_opponent_distance(ego, ego.x, ego.y) <= OPPONENT_VERY_CLOSE


def faces_our_goal(ego: EgoWorld) -> bool:
    """The body points into the half-plane of our goal (|angle to our goal| < 90 deg)."""
    a = math.degrees(math.atan2(-ego.y, -HALF_LENGTH - ego.x))
    return abs(norm_deg(a - ego.body)) < 90.0


def shot_target(ego: EgoWorld) -> float:
    """y of the point on the goal line farthest from the goalie.

    The candidate points stay `max(1 m, 12 % of the distance)` inside the posts (kick and ball
    noise grow with the distance); with the goalie not visible, the goal centre.
    """
    goalie = ego.opponent_goalie
    if goalie is None:
        return 0.0
    d = math.hypot(HALF_LENGTH - ego.ball_x, ego.ball_y)
    edge = max(GOAL_HALF_WIDTH - max(SHOT_POST_MARGIN[0], SHOT_POST_MARGIN[1] * d), 0.0)
    return -edge if goalie[1] > 0 else edge


def shot_margin(ego: EgoWorld, target_y: float | None = None) -> float:
    """Lane margin in cycles of a full-speed shot at the target (goalie included)."""
    ty = shot_target(ego) if target_y is None else target_y
    return lane_margin(ego, ego.ball_x, ego.ball_y, HALF_LENGTH, ty, BALL_SPEED_MAX)


def scoring_chance(ego: EgoWorld) -> tuple[float, float]:
    """(lane margin in cycles, distance to the target point) of the best shot."""
    ty = shot_target(ego)
    return shot_margin(ego, ty), math.hypot(HALF_LENGTH - ego.ball_x, ty - ego.ball_y)


def scoring_probability_very_high(ego: EgoWorld) -> bool:
    margin, d = scoring_chance(ego)
    return margin >= SCORE_VERY_HIGH[0] and d <= SCORE_VERY_HIGH[1]


def scoring_probability_high(ego: EgoWorld) -> bool:
    margin, d = scoring_chance(ego)
    return margin >= SCORE_HIGH[0] and d <= SCORE_HIGH[1]


def defensive_line_x(ego: EgoWorld) -> float:
    """x of the last visible field opponent (the defensive line); the goal line if none is seen."""
    opp = ego.opponents.pos[~ego.opponents.goalie]
    return float(opp[:, 0].max()) if len(opp) else HALF_LENGTH


def pass_race(ego: EgoWorld, k: int, tx: float, ty: float, end_speed: float) -> float:
    """Margin (cycles) by which team-mate k wins the ball of a pass to (tx, ty) against the opponents.

    Along the ball path, the team-mate receives at the first point he reaches no later than the ball
    (the target itself at the latest, where he may arrive `LANE_MARGIN_CYCLES` late); up to there no
    opponent may reach the path before the ball, and at the receiving point nobody before him.
    Returns -inf when the team-mate cannot receive; +inf when no opponent is visible.
    """
    sx, sy = ego.ball_x, ego.ball_y
    length = math.hypot(tx - sx, ty - sy)
    speed = pass_speed(length, end_speed)
    n = max(2, int(length / 1.0) + 1)
    s = np.linspace(0.0, length, n)
    inside = 1.0 - s * (1.0 - BALL_DECAY) / max(speed, 1e-6)
    ball_t = np.where(inside > 0, np.log(np.maximum(inside, 1e-12)) / math.log(BALL_DECAY), np.inf)
    ux, uy = ((tx - sx) / length, (ty - sy) / length) if length > 0 else (0.0, 0.0)
    px, py = sx + ux * s, sy + uy * s
    mx, my = ego.mates.pos[k]
    mate_t = np.maximum(np.hypot(px - mx, py - my) - OPPONENT_REACH, 0.0) / OPPONENT_SPEED + 1.0
    wins = np.flatnonzero(mate_t <= ball_t)
    if len(wins):
        j = int(wins[0])
    elif mate_t[-1] <= ball_t[-1] + LANE_MARGIN_CYCLES:
        j = n - 1
    else:
        return -math.inf
    opp = ego.opponents.pos
    if len(opp) == 0:
        return math.inf
    d = np.hypot(opp[:, 0, None] - px[None, : j + 1], opp[:, 1, None] - py[None, : j + 1])
    opp_t = (np.maximum(d - _opponent_reach(ego)[:, None], 0.0) / OPPONENT_SPEED + 1.0).min(axis=0)
    first = np.maximum(ball_t[: j + 1], 0.0)
    first[-1] = max(first[-1], mate_t[j])
    return float((opp_t - first).min())
