"""The `talk` team: the base team whose players, on a real server, say where the players are."""

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.comm import TeamTalk
from soccerdecide.soccer2d.team.rcss.play import _agent_factory
from soccerdecide.soccer2d.team.rcss.player import RemotePlayer
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.base import BaseAgent


class _NoClient:
    stats = None


def test_the_talk_team_plays_base_and_talks_players() -> None:
    agents = make_team("talk").create_agents("l")
    assert len(agents) == 11 and all(type(a) is BaseAgent for a in agents)  # base's agents, unchanged
    factory, talk = _agent_factory("talk", "T")
    assert talk == "players" and _agent_factory("base", "T")[1] == "ball"
    assert isinstance(RemotePlayer(_NoClient(), "T", factory, talk=talk).talk, TeamTalk)
    assert RemotePlayer(_NoClient(), "T", factory).talk is None  # the default says the ball alone
    with pytest.raises(ValueError, match="unknown talk 'all'"):
        RemotePlayer(_NoClient(), "T", factory, talk="all")


def test_the_talk_team_takes_no_argument() -> None:
    with pytest.raises(SoccerdecideError, match="talk:x"):
        make_team("talk:x")
