"""`keeper`: the base team whose ball holder keeps possession (opt-in, issue #18's tenth round; `base` is unchanged).

Read from real games against HELIOS-base (docs/rcss2d.md): HELIOS has the ball 70-75 % of the time and
wins it in our half 39-57 times a game, and nine rounds that changed our defence did not lower the goals
against. This team keeps the base team's defence and changes only what the ball holder does
(`KeepPlanner`, on the base planner's races, `offence.Planner`):

* shoot when within `SHOT_RANGE` of the goal with a lane (`offence.Planner.shots`: no opponent reaches
  the shot's path before the ball);
* under pressure (an opponent within `PRESSURE` of the ball): the safe pass with the largest margin,
  whatever its direction (backward and sideways passes allowed): the team-mate who reaches the ball
  before every opponent by the most cycles (`offence.Planner.pass_kicks` with `PASS_MARGIN`: the
  first-to-reach races with the ball's decay and each player's type speed); ties go to the pass that
  ends farther up the field;
* else shield the ball (kick it within the kickable area to the side away from the nearest opponent,
  `offence._hold`), for at most `SHIELD_MAX` cycles in a row; after that, and whenever not pressed,
  the base planner's choice.

`SHIELD_MAX` is a first guess (one second), not tuned on games.
"""

from __future__ import annotations

import math

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team.actions import Context
from soccerdecide.soccer2d.team.teams import base as B
from soccerdecide.soccer2d.team.teams import offence as O

SHOT_RANGE = 25.0  # m from the goal centre
PRESSURE = 4.0  # m: an opponent this near the ball presses the holder
SHIELD_MAX = 10  # cycles held in a row under pressure before the base planner's choice


class KeepPlanner(O.Planner):
    """The keeper team's choice for the player who can kick (module docstring)."""

    def shots(self) -> list[O.Option]:
        if math.hypot(O.HALF_LENGTH - self.ball.x, self.ball.y) > SHOT_RANGE:
            return []
        return super().shots()

    def keep_pass(self) -> O.Option | None:
        """The safe pass with the largest margin (ties: the farther up the field), or None."""
        kicks = self.pass_kicks(min_margin=O.PASS_MARGIN)
        if not kicks:
            return None
        tx, ty, margin, speed, several = max(kicks, key=lambda k: (k[2], O.field_value(k[0], k[1])))
        return O.Option("pass", margin, tx, ty, speed, several)

    def choose(self) -> O.Option:
        shots = self.shots()
        if shots:
            return max(shots, key=lambda o: o.value)
        if self.nearest_opp < PRESSURE:
            best = self.keep_pass()
            if best is not None:
                return best
            if self.held < SHIELD_MAX:
                return O.Option("hold", 0.0)
        return super().choose()


class KeeperAgent(B.BaseAgent):
    """A base agent whose ball holder plays `KeepPlanner`'s choice."""

    def play_ball(self, w: WorldModel, ctx: Context, c: Commands, held: int) -> tuple[O.Option, str]:
        return O.play_ball(w, ctx, c, held, planner=KeepPlanner)


class KeeperTeam(B.BaseTeam):
    """The base team (its defence, set plays and support runs) with `KeeperAgent`s."""

    agent_class = KeeperAgent

    def __init__(self, name: str = "keeper") -> None:
        super().__init__(name)


def make(name: str, arg: str | None) -> KeeperTeam:
    """The registry's factory: `keeper` (no argument)."""
    if arg:
        raise SoccerdecideError(f"team 'keeper' takes no argument (got 'keeper:{arg}')")
    return KeeperTeam(name)
