"""The base team's ball holder, fifth round of #18: `offence.Planner` plus shots past the goalie.

Read from five full games on the real rcssserver against HELIOS-base: we took 0 shots a game. The
planner's shots (`offence.Planner.shots`) need every opponent, the goalie with his catch reach and a
reaction cycle, to be later than the ball all along its path; against a goalie who stands on the
bisector of the goal that never holds from farther than a few metres, so the holder passed or held
near the goal until HELIOS took the ball back. Any shot is a gain here: one the goalie catches or
one that goes out gives the ball away at HELIOS's goal, where we otherwise lose it at x = -22.

`HolderPlanner` adds **open shots** (`open_shots`): the same 9 aims of the goal mouth at the fastest
speed, taken when no field player of theirs reaches the ball's path before it (the goalie left out:
beating him is the shot's chance), within `OPEN_SHOT_RANGE`; within `OPEN_SHOT_SURE` an open shot is
preferred to any pass, farther out it is worth the ball's field value plus `OPEN_SHOT_BONUS` (a
pass that takes the ball much nearer the goal still wins). The planner's own safe shots come first.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team import actions as A
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.skills.low import accelerate_ball
from soccerdecide.soccer2d.team.teams import offence
from soccerdecide.soccer2d.team.teams.offence import GOAL_HALF, HALF_LENGTH, OPP_REACH, OPP_START, Option

OPEN_SHOT_RANGE = 28.0  # m from the goal centre
OPEN_SHOT_SURE = 20.0  # m: nearer than this an open shot beats every pass
OPEN_SHOT_BONUS = 15.0  # value over the ball's field value farther out
OPEN_SHOT_MARGIN = 0.0  # cycles every field player of theirs must be later than the ball
LONG_CLEAR = True
LONG_CLEAR_X = 0.0  # clear long only from our half
LONG_CLEAR_PRESS = 7.0  # m: ... with an opponent this near the ball
LONG_CLEAR_GAIN, LONG_CLEAR_COST = 25.0, 5.0
HOLD_LIMIT = 6  # cycles of holding (no pass or dribble safe) before the ball is cleared forward anyway


class HolderPlanner(offence.Planner):
    """`offence.Planner` with open shots (module docstring)."""

    def open_shots(self) -> list[Option]:
        bx, by = self.ball.x, self.ball.y
        d_goal = math.hypot(HALF_LENGTH - bx, by)
        if d_goal > OPEN_SHOT_RANGE:
            return []
        field = ~self.opp_goalie
        field_pos = self.opp_pos[field] if len(self.opps) else np.zeros((0, 2))
        field_speed = self.opp_speed[field] if len(self.opps) else np.zeros(0)
        here = offence.field_value(bx, by)
        out = []
        for ty in np.linspace(-GOAL_HALF + 0.9, GOAL_HALF - 0.9, 9):
            dx, dy = HALF_LENGTH - bx, float(ty) - by
            L = math.hypot(dx, dy)
            ux, uy = dx / L, dy / L
            fs = self._first_speed(ux, uy, float(self.me.sp.ball_speed_max))
            if fs is None:
                continue
            speed, several = fs
            pts, ts = offence._ball_path(bx, by, ux, uy, speed, self.decay, L + 0.5, 1 if several else 0)
            if math.hypot(pts[-1, 0] - bx, pts[-1, 1] - by) < L - 0.1:
                continue  # it stops short
            if len(field_pos):
                t = offence._reach_times(field_pos, pts, OPP_REACH, field_speed, OPP_START)
                margin = float((t - ts[None, :]).min())
            else:
                margin = math.inf
            if margin < OPEN_SHOT_MARGIN:
                continue
            # the goalie's margin: the aim he reaches last is the best
            goalie = self._path_margin(pts, ts)
            value = (900.0 if d_goal < OPEN_SHOT_SURE else here + OPEN_SHOT_BONUS) + max(min(goalie, 3.0), -3.0) - 0.1 * L
            out.append(Option("shoot", value, HALF_LENGTH, float(ty), speed, several))
        return out

    def long_clear(self) -> Option | None:
        """In our half with an opponent near: the ball cleared 40 m forward (`actions.clear_ball`),
        worth the field value `LONG_CLEAR_GAIN` m ahead of the ball less `LONG_CLEAR_COST` (it is
        contested where it lands): a pass forward that gains more still wins, sideways play and holding
        near HELIOS's pressers do not. Anywhere, after `HOLD_LIMIT` cycles of holding (read from a
        real game: a forward held the ball in place for 35 cycles, no pass or dribble safe)."""
        bx, by = self.ball.x, self.ball.y
        if self.held >= HOLD_LIMIT:  # nothing safe for a while: the ball goes forward, whatever the risk
            return Option("clear", math.inf)
        if bx >= LONG_CLEAR_X or self.nearest_opp >= LONG_CLEAR_PRESS:
            return None
        return Option("clear", offence.field_value(bx + LONG_CLEAR_GAIN, by) - LONG_CLEAR_COST)

    def choose(self) -> Option:
        best = super().choose()
        if best.kind == "shoot":
            return best
        if LONG_CLEAR:
            clear = self.long_clear()
            if clear is not None and clear.value > best.value:
                best = clear
        shots = self.open_shots()
        if shots:
            shot = max(shots, key=lambda o: o.value)
            if shot.value > best.value:
                return shot
        return best


def play_ball(w: WorldModel, ctx: A.Context, c: Commands, held: int = 0) -> tuple[Option, str]:
    """`offence.play_ball` with the `HolderPlanner`: choose and play one kick (or dribble step, hold,
    clear) for the player who has the ball (`held`: the cycles he has held it so far)."""
    me, ball = ctx.me, ctx.ball
    pl = HolderPlanner(w, me, ball, held)
    opt = pl.choose()
    if opt.kind in ("pass", "shoot"):
        dx, dy = opt.tx - ball.x, opt.ty - ball.y
        L = max(math.hypot(dx, dy), 1e-6)
        status = accelerate_ball(me, ball, dx / L * opt.speed, dy / L * opt.speed, c, several=opt.several)
    elif opt.kind == "dribble":
        status = high.dribble(me, ball, opt.speed, high.DRIBBLE_FAST if me.stamina > 3000 else high.DRIBBLE_SLOW, c)
    elif opt.kind == "clear":
        status = A.clear_ball(ctx, c)
    else:
        status = offence._hold(pl, c)
    return opt, status
