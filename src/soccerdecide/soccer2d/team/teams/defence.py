"""The base team's pressers against passes in flight (issue #18, fifth round).

Read from five full games on the real rcssserver against HELIOS-base: HELIOS shot 24 times a game,
mostly from about 15 m straight after a pass to a receiver none of ours was near, and won the ball
from us about 50 times a game in our half. While a HELIOS pass rolled, our two pressers
(`BaseAgent.press`) ran at the ball's place a few cycles ahead on a straight line (no decay), that is
behind the ball, and reached the receiver after he had turned with it.

`contest_pass` instead reads the ball's path with its decay and the intercept table the team plan
already holds (`TeamBrain.plan`: every player's earliest cycle on the path, `high.intercept_cycles`),
as librcsc's interception does: a presser who reaches the path no later than `CONTEST_SLACK` cycles
after the first opponent goes for the ball on it (`high.intercept`: the earliest point he reaches);
the others run to the point where that opponent will take the ball, `RECEIVER_GAP` goal-side of it,
so that the receiver meets one of ours as the ball arrives.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.skills.intermediate import move_to
from soccerdecide.soccer2d.team.skills.low import Ball, Me

MOVING = 0.6  # m/cycle: a slower ball is no pass in flight (pressing as before)
CONTEST_SLACK = 1.0  # cycles a presser may be later than the first opponent and still go for the ball
RECEIVER_GAP = 1.0  # m goal-side of the receiving point
ENABLED = False


def contest_pass(w: WorldModel, c: Commands, me: Me, plan: dict, index: int) -> bool:
    """A pass of theirs in flight (the ball free and moving, an opponent first on its path): go for
    the ball or meet the receiver (module docstring). False when this is no such ball."""
    if not ENABLED or plan["opp_control"] or plan["ours_kickable"]:
        return False
    v = w.view
    if math.hypot(float(v.ball_vel[0]), float(v.ball_vel[1])) < MOVING:
        return False
    cycles, idx, path = plan["cycles"], plan["idx"], plan["path"]
    theirs = cycles[11:]
    if not np.isfinite(theirs).any():
        return False
    o = int(np.argmin(theirs))
    t_opp = float(theirs[o])
    j = min(int(idx[11 + o]), len(path) - 1)
    if float(cycles[index]) <= t_opp + CONTEST_SLACK:
        high.intercept(me, Ball.from_world(w), c, omni=True)
        return True
    rx, ry = float(path[j][0]), float(path[j][1])
    gx, gy = -52.5 - rx, -ry
    d = max(math.hypot(gx, gy), 1e-6)
    tx, ty = rx + RECEIVER_GAP * gx / d, ry + RECEIVER_GAP * gy / d
    move_to(me, tx, ty, c, tolerance=0.5, face=(rx, ry), omni=True)
    return True


# ---------------------------------------------------------------------- pressing high

PRESS_HIGH = True
PRESS_HIGH_X = 0.0  # the ball beyond this (HELIOS's half) and theirs: a third presser, the block steps up
STEP_UP = 8.0  # m the defending block's places move up with the ball at HELIOS's goal (less nearer the middle)


def pressers(plan: dict, bx: float) -> list[int]:
    """The team's pressers this cycle: the plan's two (the fastest to the ball by the intercept
    table), and in HELIOS's half a third, the next fastest field player (librcsc's idea: whoever
    reaches the ball first goes; here the next ones close the holder's short passes too)."""
    base = list(plan["pressers"])
    if not PRESS_HIGH or bx <= PRESS_HIGH_X or len(base) < 2:
        return base
    field = np.array(plan["cycles"][:11], dtype=float)
    field[0] = np.inf
    order = [int(k) for k in np.argsort(field, kind="stable") if np.isfinite(field[k]) and int(k) not in base]
    return base + order[:1]


def step_up(index: int, bx: float) -> float:
    """How far (m, toward HELIOS's goal) the defending block's place of player `index` moves up with
    the ball at x = `bx`: up to `STEP_UP` with the ball at HELIOS's goal line, nothing in our half."""
    if not PRESS_HIGH or index == 0 or bx <= PRESS_HIGH_X:
        return 0.0
    return STEP_UP * min(bx - PRESS_HIGH_X, 52.5) / 52.5
