"""The 15 parameter-free meta-level actions of seed B (section 3.1), numbered as in the spec.

Each action computes its own arguments from the ball holder's egocentric world model (what he
sees), then calls the high-level skills for one cycle. An action is chosen again every cycle the
ball is kickable (as the paper consults its tree); after DRIBBLE and OUTPLAY_OPPONENT kick the ball
ahead, the team lets the kicker intercept it (the paper's "followed by an intercept action").

`execute(action, ctx, commands)` runs one; every action returns a short status string ('kicked',
'turned', ...).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from soccerdecide.angles import wrap_deg
from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.team import tactics as T
from soccerdecide.soccer2d.team.geometry import norm_deg
from soccerdecide.soccer2d.team.regions import HALF_LENGTH, HALF_WIDTH
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.skills.intermediate import kick_to_point
from soccerdecide.soccer2d.team.skills.low import Ball, Me, accelerate_ball, freeze_ball, turn_to
from soccerdecide.soccer2d.team.worldmodel import EgoWorld


class Action(IntEnum):
    DRIBBLE = 1
    OUTPLAY_OPPONENT = 2
    DIRECT_PASS_ATTACK = 3
    THROUGH_PASS = 4
    LEADING_PASS = 5
    DIRECT_PASS_BUILDUP = 6
    BACK_PASS = 7
    FORWARD_PASS = 8
    CROSS = 9
    HOLD_BALL = 10
    SHOOT = 11
    CLEAR_BALL = 12
    TURN_TO_OPPONENT_GOAL = 13
    SWITCH_WING = 14
    KICK_OUT = 15


ACTION_NAMES: tuple[str, ...] = tuple(a.name for a in Action)
DESCRIPTIONS: dict[Action, str] = {
    Action.DRIBBLE: "dribble toward the goal (fast if the path is free, slow if fairly free), else into "
                    "the widest gap between opponents (Figure 2)",
    Action.OUTPLAY_OPPONENT: "play the ball past the nearest opponent into the space behind him, then "
                             "intercept it",
    Action.DIRECT_PASS_ATTACK: "direct pass to the least congested attacker",
    Action.THROUGH_PASS: "pass behind the defensive line to a point a team-mate reaches before any opponent",
    Action.LEADING_PASS: "pass into a team-mate's run-way, checked by interception times",
    Action.DIRECT_PASS_BUILDUP: "direct pass to the least congested midfielder (defender to midfielder)",
    Action.BACK_PASS: "direct pass to the least congested team-mate behind",
    Action.FORWARD_PASS: "direct pass to the least congested team-mate in front",
    Action.CROSS: "from the wing into the penalty area (to a team-mate there, else the penalty spot)",
    Action.HOLD_BALL: "shield the ball: keep it on the side away from the nearest opponent, and wait",
    Action.SHOOT: "full-speed shot at the point of the goal line farthest from the goalie",
    Action.CLEAR_BALL: "kick as far as possible away from our goal, into the freest direction ahead",
    Action.TURN_TO_OPPONENT_GOAL: "turn with the ball toward the opponent goal without losing it",
    Action.SWITCH_WING: "long pass to the far side of the pitch",
    Action.KICK_OUT: "play the ball out over the nearest touch line under pressure",
}

# DRIBBLE: a gap of at least this half-width (degrees) between opponents is "wide" (fast dribble)
WIDE_GAP = 45.0
DRIBBLE_LOOK = 20.0  # m: opponents farther away are ignored for the gap
CROSS_END_SPEED = 1.2
LONG_END_SPEED = 1.0
OUTPLAY_RANGE = 8.0
THROUGH_END_SPEED = 1.0  # m/cycle where the receiver should meet the ball
LEADING_END_SPEED = 0.9


@dataclass
class Context:
    """What an action needs: my state, the ball (true state, as the server's sense_body/see give
    it within kickable range) and the egocentric world model for its arguments."""

    me: Me
    ball: Ball
    ego: EgoWorld
    safe_clear: bool = True  # False: clear_ball as before #18's second round (BaseTeam(defend=False))

    @classmethod
    def from_world(cls, world) -> Context:
        return cls(Me.from_world(world), Ball.from_world(world), EgoWorld.from_world(world))


def _kickable(ctx: Context) -> bool:
    return math.hypot(ctx.ball.x - ctx.me.x, ctx.ball.y - ctx.me.y) <= ctx.me.kickable_area


def _on_pitch(x: float, y: float, margin: float = 2.0) -> bool:
    return abs(x) <= HALF_LENGTH - margin and abs(y) <= HALF_WIDTH - margin


# ---------------------------------------------------------------------- 1, 2: with the ball

def widest_direction(ego: EgoWorld) -> tuple[float, float]:
    """(global direction, half-gap in degrees) of the widest opening ahead between visible opponents."""
    goal_dir = T.direction_to_goal(ego)
    opp = ego.opponents.pos
    rel = opp - (ego.x, ego.y)
    d = np.hypot(rel[:, 0], rel[:, 1]) if len(opp) else np.zeros(0)
    angs = np.degrees(np.arctan2(rel[:, 1], rel[:, 0]))[d <= DRIBBLE_LOOK] if len(opp) else np.zeros(0)
    best, best_gap = goal_dir, -1.0
    for off in range(-90, 91, 10):
        direction = norm_deg(goal_dir + off)
        rad = math.radians(direction)
        if not _on_pitch(ego.x + 8.0 * math.cos(rad), ego.y + 8.0 * math.sin(rad)):
            continue
        gap = float(np.abs(wrap_deg(angs - direction)).min()) if len(angs) else 180.0
        gap -= abs(off) * 0.1  # prefer directions toward the goal on a near tie
        if gap > best_gap:
            best, best_gap = direction, gap
    return best, max(best_gap, 0.0)


def dribble(ctx: Context, c: Commands) -> str:
    if not _kickable(ctx):
        return high.intercept(ctx.me, ctx.ball, c)
    ego = ctx.ego
    if T.path_to_goal_free(ego):
        ang, kind = T.direction_to_goal(ego), high.DRIBBLE_FAST
    elif T.path_to_goal_fairly_free(ego):
        ang, kind = T.direction_to_goal(ego), high.DRIBBLE_SLOW
    else:
        ang, gap = widest_direction(ego)
        kind = high.DRIBBLE_FAST if gap >= WIDE_GAP else high.DRIBBLE_SLOW
    return high.dribble(ctx.me, ctx.ball, ang, kind, c)


def outplay_opponent(ctx: Context, c: Commands) -> str:
    ego = ctx.ego
    opp = ego.opponents
    if len(opp) == 0 or opp.dist[0] > OUTPLAY_RANGE:
        return dribble(ctx, c)
    ox, oy = (float(v) for v in opp.pos[0])
    goal_dir = math.radians(T.direction_to_goal(ego))
    ux, uy = math.cos(goal_dir), math.sin(goal_dir)
    best, best_free = None, -1.0
    for side in (-1.0, 1.0):
        tx = ox + 5.0 * ux - side * 3.5 * uy
        ty = oy + 5.0 * uy + side * 3.5 * ux
        if not _on_pitch(tx, ty):
            continue
        free = T.nearest_opponent_distance(ego, tx, ty)
        if free > best_free:
            best, best_free = (tx, ty), free
    if best is None:
        return dribble(ctx, c)
    return kick_to_point(ctx.me, ctx.ball, best[0], best[1], c, end_speed=0.5)


# ---------------------------------------------------------------------- passes

def _pass_to(ctx: Context, c: Commands, receiver: T.Receiver | None, fallback: Callable) -> str:
    if receiver is None:
        return fallback(ctx, c)
    return high.pass_ball(ctx.me, ctx.ball, receiver.x, receiver.y, c)


def direct_pass_attack(ctx: Context, c: Commands) -> str:
    r = T.least_congested_teammate(ctx.ego, "any", types=(3,)) or T.least_congested_teammate(ctx.ego, "ahead")
    return _pass_to(ctx, c, r, hold_ball)


def direct_pass_buildup(ctx: Context, c: Commands) -> str:
    r = T.least_congested_teammate(ctx.ego, "any", types=(2,)) or T.least_congested_teammate(ctx.ego, "any")
    return _pass_to(ctx, c, r, clear_ball)


def back_pass(ctx: Context, c: Commands) -> str:
    return _pass_to(ctx, c, T.least_congested_teammate(ctx.ego, "behind"), hold_ball)


def forward_pass(ctx: Context, c: Commands) -> str:
    return _pass_to(ctx, c, T.least_congested_teammate(ctx.ego, "ahead"), dribble)


def through_pass_target(ego: EgoWorld) -> tuple[float, float] | None:
    line = T.defensive_line_x(ego)
    best, best_score = None, -math.inf
    for k in range(len(ego.mates)):
        if ego.mates.goalie[k]:
            continue
        mx, my = (float(v) for v in ego.mates.pos[k])
        if mx < ego.x - 5.0 or mx < line - 15.0:
            continue
        for ahead in (3.0, 6.0, 9.0):
            for dy in (-4.0, 0.0, 4.0):
                tx, ty = min(max(line, mx) + ahead, HALF_LENGTH - 4.0), max(-30.0, min(30.0, my + dy))
                if tx <= line or math.hypot(tx - ego.ball_x, ty - ego.ball_y) > 40.0:
                    continue
                margin = T.pass_race(ego, k, tx, ty, THROUGH_END_SPEED)
                if margin < T.LANE_MARGIN_CYCLES:
                    continue
                score = min(margin, 5.0) + 0.1 * tx
                if score > best_score:
                    best, best_score = (tx, ty), score
    return best


def through_pass(ctx: Context, c: Commands) -> str:
    target = through_pass_target(ctx.ego)
    if target is None:
        return forward_pass(ctx, c)
    return kick_to_point(ctx.me, ctx.ball, *target, c, end_speed=THROUGH_END_SPEED)


def leading_pass_target(ego: EgoWorld) -> tuple[float, float] | None:
    best, best_score = None, -math.inf
    for k in range(len(ego.mates)):
        if ego.mates.goalie[k]:
            continue
        mx, my = (float(v) for v in ego.mates.pos[k])
        if mx < ego.x - 3.0:
            continue
        run = math.atan2(my * 0.5 - my, HALF_LENGTH - mx)  # his run-way: toward the goal, inward
        for lead in (3.0, 5.0, 7.0, 9.0):
            tx, ty = mx + lead * math.cos(run), my + lead * math.sin(run)
            d = math.hypot(tx - ego.ball_x, ty - ego.ball_y)
            if not _on_pitch(tx, ty) or not T.PASS_MIN <= d <= T.PASS_MAX:
                continue
            margin = T.pass_race(ego, k, tx, ty, LEADING_END_SPEED)
            if margin < T.LANE_MARGIN_CYCLES:
                continue
            score = min(margin, 5.0) + 0.1 * tx + 0.2 * lead
            if score > best_score:
                best, best_score = (tx, ty), score
    return best


def leading_pass(ctx: Context, c: Commands) -> str:
    target = leading_pass_target(ctx.ego)
    if target is None:
        return forward_pass(ctx, c)
    return kick_to_point(ctx.me, ctx.ball, *target, c, end_speed=LEADING_END_SPEED)


def cross(ctx: Context, c: Commands) -> str:
    ego = ctx.ego
    r = T.least_congested_teammate(ego, "any", keep=lambda x, y: x > 36.0 and abs(y) < 20.16, max_length=45.0)
    tx, ty = (r.x, r.y) if r is not None else (HALF_LENGTH - 11.0, 0.0)
    return kick_to_point(ctx.me, ctx.ball, tx, ty, c, end_speed=CROSS_END_SPEED)


def switch_wing(ctx: Context, c: Commands) -> str:
    ego = ctx.ego
    side = 1.0 if ego.y >= 0 else -1.0
    r = T.least_congested_teammate(ego, "any", keep=lambda x, y: y * side < -5.0 and abs(y - ego.y) >= 15.0,
                                   max_length=45.0)
    if r is not None:
        return kick_to_point(ctx.me, ctx.ball, r.x, r.y, c, end_speed=LONG_END_SPEED)
    tx, ty = min(ego.x + 10.0, HALF_LENGTH - 6.0), -side * 22.0
    return kick_to_point(ctx.me, ctx.ball, tx, ty, c, end_speed=LONG_END_SPEED)


# ---------------------------------------------------------------------- keeping, shooting, clearing

def hold_ball(ctx: Context, c: Commands) -> str:
    me, ball, ego = ctx.me, ctx.ball, ctx.ego
    if not _kickable(ctx):
        return high.intercept(me, ball, c)
    if len(ego.opponents) == 0:
        return "froze" if freeze_ball(me, ball, c) == "kicked" else "idle"
    ox, oy = (float(v) for v in ego.opponents.pos[0])
    away = math.atan2(me.y - oy, me.x - ox)
    r = me.ptype.player_size + float(me.sp.ball_size) + 0.3
    tx, ty = me.x + me.vx + r * math.cos(away), me.y + me.vy + r * math.sin(away)
    accelerate_ball(me, ball, tx - ball.x, ty - ball.y, c, several=False)
    return "held"


def shoot(ctx: Context, c: Commands) -> str:
    return high.shoot(ctx.me, ctx.ball, HALF_LENGTH, T.shot_target(ctx.ego), c)


CLEAR_OUTWARD_X = -30.0  # from deeper than this (and off the middle) a clear goes out along its own wing
CLEAR_AT_ONCE = 4.5  # m: an opponent this near the ball: clear with one kick, no preparing kick first


def clear_ball(ctx: Context, c: Commands) -> str:
    """Kick the ball 40 m away, in the direction (-60..60 deg) whose lane the opponents reach last.

    From our defensive third off the middle (|y| >= 5 m) only directions toward the ball's own wing
    (0..80 deg outward): read from real games against HELIOS-base, clears across the front of our goal
    were taken by its forwards and scored. With an opponent within `CLEAR_AT_ONCE` the clear is one
    kick, as strong as the ball's place allows: the preparing kick that a stronger kick needs let him
    take the ball (several cycles of small kicks in our penalty area on the real server, whose noise
    keeps the ball off the prepared place)."""
    ego = ctx.ego
    best, best_score = 0.0, -math.inf
    directions = range(-60, 61, 10)
    if ctx.safe_clear and ego.ball_x < CLEAR_OUTWARD_X and abs(ego.ball_y) >= 5.0:
        directions = range(0, 81, 10) if ego.ball_y > 0 else range(-80, 1, 10)
    for direction in directions:
        rad = math.radians(direction)
        tx, ty = ego.ball_x + 40.0 * math.cos(rad), ego.ball_y + 40.0 * math.sin(rad)
        ty = max(-HALF_WIDTH + 3.0, min(HALF_WIDTH - 3.0, ty))
        margin = T.lane_margin(ego, ego.ball_x, ego.ball_y, tx, ty, T.BALL_SPEED_MAX)
        score = min(margin, 10.0) - abs(direction) * 0.02
        if score > best_score:
            best, best_score = direction, score
    rad = math.radians(best)
    tx = ego.ball_x + 40.0 * math.cos(rad)
    ty = max(-HALF_WIDTH + 3.0, min(HALF_WIDTH - 3.0, ego.ball_y + 40.0 * math.sin(rad)))
    several = not ctx.safe_clear or T.nearest_opponent_distance(ego, ego.ball_x, ego.ball_y) > CLEAR_AT_ONCE
    return kick_to_point(ctx.me, ctx.ball, tx, ty, c, end_speed=float(ctx.me.sp.ball_speed_max), several=several)


def turn_to_opponent_goal(ctx: Context, c: Commands) -> str:
    me, ball = ctx.me, ctx.ball
    if not _kickable(ctx):
        return high.intercept(me, ball, c)
    goal_dir = math.degrees(math.atan2(-me.y, HALF_LENGTH - me.x))
    rel = norm_deg(goal_dir - me.body)
    nx, ny = ball.x + ball.vx, ball.y + ball.vy
    mx, my = me.x + me.vx, me.y + me.vy
    if abs(rel) <= 10.0 or math.hypot(nx - mx, ny - my) > me.kickable_area * 0.8:
        freeze_ball(me, ball, c)
        return "froze" if abs(rel) > 10.0 else "facing"
    turn_to(me, goal_dir, c)
    return "turned"


def kick_out(ctx: Context, c: Commands) -> str:
    ego = ctx.ego
    side = 1.0 if ego.y > 0 else -1.0
    if ego.y == 0:
        side = 1.0 if T.opponents_near(ego, ego.x, 15.0, 15.0) <= T.opponents_near(ego, ego.x, -15.0, 15.0) else -1.0
    dy = HALF_WIDTH + 6.0 - side * ego.ball_y
    tx = max(-HALF_LENGTH + 2.0, min(HALF_LENGTH - 2.0, ego.ball_x + 0.5 * dy))
    return kick_to_point(ctx.me, ctx.ball, tx, side * (HALF_WIDTH + 6.0), c,
                         end_speed=float(ctx.me.sp.ball_speed_max))


ACTIONS: dict[Action, Callable[[Context, Commands], str]] = {
    Action.DRIBBLE: dribble, Action.OUTPLAY_OPPONENT: outplay_opponent,
    Action.DIRECT_PASS_ATTACK: direct_pass_attack, Action.THROUGH_PASS: through_pass,
    Action.LEADING_PASS: leading_pass, Action.DIRECT_PASS_BUILDUP: direct_pass_buildup,
    Action.BACK_PASS: back_pass, Action.FORWARD_PASS: forward_pass, Action.CROSS: cross,
    Action.HOLD_BALL: hold_ball, Action.SHOOT: shoot, Action.CLEAR_BALL: clear_ball,
    Action.TURN_TO_OPPONENT_GOAL: turn_to_opponent_goal, Action.SWITCH_WING: switch_wing,
    Action.KICK_OUT: kick_out,
}
assert set(ACTIONS) == set(Action)


def execute(action: int, ctx: Context, c: Commands) -> str:
    """Run meta-level action number `action` (1..15) for one cycle."""
    try:
        fn = ACTIONS[Action(int(action))]
    except ValueError:
        raise ValueError(f"meta-level action must be 1..15, got {action!r}") from None
    return fn(ctx, c)

