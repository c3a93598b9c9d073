"""Scheme team against base team: nobody is stuck at kick-offs, both can score, no agent errors."""

from __future__ import annotations

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.labels.games import STUCK_LIMIT, play_game
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team

from .helpers import IdleTeam


@pytest.mark.slow
def test_scheme_and_base_never_get_stuck() -> None:
    # a half-length game (the full 10-game run, with the scores, is benchmarks/bench_team2d.py)
    r = play_game("scheme", "base", seed=1, cycles=3000)
    assert r.agent_errors == 0
    assert len(r.kick_off_escape) >= 1
    assert max(r.kick_off_escape) <= STUCK_LIMIT
    assert r.decision_seconds["scheme"] and r.decision_seconds["base"]


@pytest.mark.slow
@pytest.mark.parametrize("team", ["scheme", "base"])
def test_each_team_scores_against_a_team_that_stands_still(team: str) -> None:
    m = Match(make_team(team), IdleTeam("idle"), seed=3, kick_off_wait=5)
    m.run(800)
    assert m.score[0] >= 2


def test_teams_are_registered_by_name() -> None:
    assert make_team("base").name == "base"
    assert make_team("scheme", "S").name == "S"
    with pytest.raises(SoccerdecideError, match="team 'scheme' takes no argument \\(got 'scheme:x'\\)"):
        make_team("scheme:x")


def test_short_game_is_reproducible() -> None:
    a = play_game("scheme", "base", seed=4, cycles=300)
    b = play_game("scheme", "base", seed=4, cycles=300)
    assert (a.score, a.kick_off_escape) == (b.score, b.kick_off_escape)
    assert a.kick_off_escape and a.kick_off_escape[0] <= STUCK_LIMIT


def test_teams_play_with_the_view_cone_filter() -> None:
    # agents that do not see the ball search for it; the ball holder decides on what he sees
    r = play_game("scheme", "base", seed=2, cycles=300, view_cone=True)
    assert r.agent_errors == 0
    assert r.kick_off_escape and r.kick_off_escape[0] <= STUCK_LIMIT
    assert r.decision_seconds["scheme"] and r.decision_seconds["base"]
