"""Scheme team against base team: both score, nobody is stuck at kick-offs, no agent errors."""

from __future__ import annotations

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.games import STUCK_LIMIT, play_game
from soccerdecide.soccer2d.teams import make_team


@pytest.mark.slow
def test_scheme_and_base_both_score_and_never_get_stuck() -> None:
    # two half-length games (the full 10-game run is benchmarks/bench_team2d.py)
    reports = [play_game("scheme", "base", seed=1, cycles=3000), play_game("base", "scheme", seed=2, cycles=3000)]
    scheme_goals = reports[0].score[0] + reports[1].score[1]
    base_goals = reports[0].score[1] + reports[1].score[0]
    assert scheme_goals >= 1 and base_goals >= 1
    for r in reports:
        assert r.agent_errors == 0
        assert r.kick_off_escape, "no kick-off seen"
        assert max(r.kick_off_escape) <= STUCK_LIMIT
        assert r.decision_seconds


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
