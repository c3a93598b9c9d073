"""`eager`: the base team whose field players go for any ball they reach soon (opt-in, #18's twelfth round).

What real games said (docs/rcss2d.md, "The twelfth round"): the base team conceded about three goals a
game fewer when the server's fullstate gave every player the same exact world, but *more* when only
the team-mates were exact (`--oracle mates`: 6, 13 and 17 against HELIOS-base on seeds 100-102). In the
base team only the chaser of a player's own plan goes for a free ball (the team-mate with the fewest
intercept cycles); a player who does not see a team-mate counts himself first, so two often go, and
with the team-mates known each defers to the one his own ball estimate makes faster, which another
player's estimate may not. HELIOS-base's `Bhv_BasicMove` goes for the ball when the player reaches it
within three cycles, whoever else is faster (`self_min <= 3`), or when he is the fastest team-mate.
This team is `base` with that rule (`EAGER_CYCLES`, HELIOS-base's number, not tuned here); the
pressers, the goalie and everything else are base's.
"""

from __future__ import annotations

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.teams.base import BaseAgent, BaseTeam

EAGER_CYCLES = 3.0  # HELIOS-base `Bhv_BasicMove::execute`: intercept when self_min <= 3


class EagerAgent(BaseAgent):
    """A base agent who also goes for the ball when he reaches it within `EAGER_CYCLES`."""

    def goes_for_ball(self, plan: dict) -> bool:
        return plan["chaser"] == self.index or float(plan["cycles"][self.index]) <= EAGER_CYCLES


class EagerTeam(BaseTeam):
    agent_class = EagerAgent


def make(name: str, arg: str | None) -> EagerTeam:
    if arg:
        raise SoccerdecideError(f"team 'eager' takes no argument (got 'eager:{arg}')")
    return EagerTeam(name)
