"""`calib`: the base team whose passes from our own third are judged by the team's own interception
(opt-in, issue #18's eleventh round; `base` is unchanged).

Read from a real full game against HELIOS-base (player seed 210, docs/rcss2d.md, "The eleventh round"):
of our 45 turnovers from our own third, 19-28 were passes; about half of those were cut out before the
receiver, and half ran past him: the receiver never went for the ball, because his own interception
plan (`TeamBrain.plan`, `high.intercept_cycles`: a turn when the ball is off his body, the ball's path
rolling on past the target) gave the ball to a team-mate farther on, while the planner's race
(`offence.Planner._race`: a 0.7 m reach, a cycle to start whatever his body, the path cut at the
target) had said he would take it. So the planner passed balls its own team would not go for.

`CalibPlanner` judges every pass from our third (ball x < `THIRD_X`) with the interception the
players themselves run: the kick's ball path, rolling on to its end (not cut at the target), and
`high.intercept_cycles` for all 22 players in the holder's world model (body directions, each type's
speed, kickable areas). A pass is kept when the first of ours to reach the path is a field player
other than the kicker (the one whose own plan will make him the chaser), and every opponent is at
least `PASS_MARGIN` cycles later, each opponent's reach grown by `OPP_EXTRA` (HELIOS-base also
tackles, `tackle_dist` 2 m ahead) and by what he may have run since he was last seen
(`STALE_RUN` of his speed per cycle unseen, at most `STALE_CAP` cycles; the same game's losses had 4
of 9 cut-out interceptors placed more than 3 m off or unknown in the passer's world). Passes from
farther up, shots, dribbles, holding and clearing are the base planner's.

`OPP_EXTRA`, `STALE_RUN` and `STALE_CAP` are first guesses, not tuned on games.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team.actions import Context
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.teams import base as B
from soccerdecide.soccer2d.team.teams import offence as O

THIRD_X = -52.5 / 3.0  # our own third (where the measured losses were)
PASS_MARGIN = 1.0  # cycles every opponent must be later than our first receiver
OPP_EXTRA = 0.5  # m added to an opponent's kickable area (tackles)
STALE_RUN = 0.5  # of an opponent's speed per cycle since he was last seen, added to his reach
STALE_CAP = 6  # cycles
FAR = 1.0e6  # m: a path point nobody reaches
ROLL = 60.0  # m: the path is followed until the ball stops (or `high.ball_path`'s horizon)


class CalibPlanner(O.Planner):
    """The calib team's choice for the player who can kick (module docstring)."""

    def _team_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(pos, body, speed, reach of ours, reach of theirs) of the 22, as the team's plan uses them;
        the kicker (and unknown players) get no position."""
        v = self.w.view
        pos = np.array(v.pos, dtype=float, copy=True)
        pos[self.w.index] = np.nan
        body = np.asarray(getattr(v, "body", np.zeros(22)), dtype=float)
        types = v.player_types
        speed = np.array([types[int(t)].player_speed_max for t in v.type_id], dtype=float)
        default = float(types[0].player_size + types[0].kickable_margin + float(v.sp.ball_size))
        area = np.asarray(getattr(v, "kickable_area", np.full(22, default)), dtype=float)
        counts = v.cache.get("counts")
        seen = np.zeros(22) if counts is None else np.minimum(np.asarray(counts, dtype=float), STALE_CAP)
        # `intercept_cycles` reaches within 0.8 of the area: the opponents' extra metres scaled to match
        theirs = area + (OPP_EXTRA + STALE_RUN * speed * seen) / 0.8
        return pos, body, speed, area, theirs

    def team_margin(self, ux: float, uy: float, speed: float, several: bool) -> tuple[float, int]:
        """(margin, first of ours) of a kick in direction u at first `speed`: the cycles by which every
        opponent is later to the rolling path than the first of ours, by `high.intercept_cycles`; -inf
        when the first of ours is the goalie or nobody of ours reaches it."""
        bx, by = self.ball.x, self.ball.y
        pts, _ = O._ball_path(bx, by, ux, uy, speed, self.decay, ROLL, 1 if several else 0)
        # path index = cycle: at the kick's cycle the ball is being kicked (nobody can take it: a point
        # out of everyone's reach); after a preparing kick it waits a cycle near the kicker
        lead = [(FAR, FAR)] + ([(bx, by)] if several else [])
        path = np.vstack([np.array(lead), pts])
        pos, body, sp, area, theirs = self._cached_arrays()
        ours, _ = high.intercept_cycles(pos[:11], body[:11], sp[:11], area[:11], path)
        opp, _ = high.intercept_cycles(pos[11:], body[11:], sp[11:], theirs[11:], path)
        first = int(np.argmin(ours))
        if not math.isfinite(float(ours[first])) or first == 0:
            return -math.inf, first
        return float(opp.min()) - float(ours[first]), first

    def _cached_arrays(self):
        if not hasattr(self, "_arrays"):
            self._arrays = self._team_arrays()
        return self._arrays

    def pass_kicks(self, min_margin: float | None = None) -> list[tuple[float, float, float, float, bool]]:
        """From our third: the base planner's pass targets (team-mates' places and the points ahead of
        them), each with its kick (of the three end speeds) whose `team_margin` is largest, at least
        `PASS_MARGIN`; elsewhere the base planner's passes."""
        if self.ball.x >= THIRD_X:
            return super().pass_kicks(min_margin)
        least = PASS_MARGIN if min_margin is None else max(min_margin, PASS_MARGIN)
        bx, by = self.ball.x, self.ball.y
        top = float(self.me.sp.ball_speed_max)
        out = []
        for tx, ty, *_ in super().pass_kicks(-math.inf):
            dx, dy = tx - bx, ty - by
            L = math.hypot(dx, dy)
            ux, uy = dx / L, dy / L
            best = None
            for end in O.PASS_END_SPEEDS:
                fs = self._first_speed(ux, uy, min(end + L * (1.0 - self.decay), top))
                if fs is None:
                    continue
                speed, several = fs
                margin, _first = self.team_margin(ux, uy, speed, several)
                if margin >= least and (best is None or margin > best[0]):
                    best = (margin, speed, several)
            if best is not None:
                out.append((tx, ty, *best))
        return out


class CalibAgent(B.BaseAgent):
    """A base agent whose ball holder plays `CalibPlanner`'s choice."""

    def play_ball(self, w: WorldModel, ctx: Context, c: Commands, held: int) -> tuple[O.Option, str]:
        return O.play_ball(w, ctx, c, held, planner=CalibPlanner)


class CalibTeam(B.BaseTeam):
    """The base team (its defence, set plays and support runs) with `CalibAgent`s."""

    agent_class = CalibAgent

    def __init__(self, name: str = "calib") -> None:
        super().__init__(name)


def make(name: str, arg: str | None) -> CalibTeam:
    """The registry's factory: `calib` (no argument)."""
    if arg:
        raise SoccerdecideError(f"team 'calib' takes no argument (got 'calib:{arg}')")
    return CalibTeam(name)
