"""`talk`: the base team whose players tell each other where the players are (opt-in, #18's twelfth round).

What a game on the real server says (docs/rcss2d.md, "The twelfth round"): with the server's fullstate,
the base team conceded about three goals a game fewer against HELIOS-base, and the ball's estimate
alone given by the server (`--oracle ball`) did not help. In #18's lost passes the passer's world did
not hold the interceptor where he was (unknown, or more than 3 m off, in 8 of 20). So this team plays
as `base` and only its talk differs: on a real server its players say the ball and the players they
see, each field player in turn, and the player nearest the ball listens to that turn's speaker
(`rcss.comm.TeamTalk`, chosen by `RemotePlayer(talk=...)` from the team's `talk`). The embedded
simulator has no say channel for agents, so there it plays exactly as `base`.

Measured: over twelve full games paired with `base` on fresh seeds (500-511) it was not measurably
better (+0.83 a game, p = 0.34), so it stays opt-in.
"""

from __future__ import annotations

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.teams.base import BaseTeam


class TalkTeam(BaseTeam):
    """The base team, whose players on a real server say the players they see (`talk = "players"`)."""

    talk = "players"


def make(name: str, arg: str | None) -> TalkTeam:
    if arg:
        raise SoccerdecideError(f"team 'talk' takes no argument (got 'talk:{arg}')")
    return TalkTeam(name)
