"""The `wary` team: its plan gives an opponent not seen lately up to three cycles on the ball, as librcsc's."""

from __future__ import annotations

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import WorldModel
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.base import TeamBrain
from soccerdecide.soccer2d.team.teams.wary import BONUS_CAP, WaryBrain

from .helpers import IdleTeam


def _race(count: int) -> tuple[dict, dict]:
    """A still ball at the centre; our player 7 (index 6) 4 m behind it and facing it, an opponent
    5.5 m beyond it, last seen `count` cycles ago; the rest far off. (base plan, wary plan)."""
    m = Match(make_team("base"), IdleTeam("opp"), seed=0, noise=False, kick_off_wait=1)
    m.cycle()
    m.ref.change_play_mode("play_on")
    for k in range(11):
        m.phys.place_player(k, -50.0 + 2.0 * k, -30.0, 0.0)
        m.phys.place_player(11 + k, 30.0 + 1.5 * k, 30.0, 180.0)
    m.phys.place_player(6, -4.0, 0.0, 0.0)
    m.phys.place_player(19, 5.5, 0.0, 180.0)
    m.phys.place_ball(0.0, 0.0)
    plans = []
    for brain in (TeamBrain(), WaryBrain()):
        view = m.team_view("l")
        counts = np.zeros(22, dtype=np.int64)
        counts[19] = count
        view.cache["counts"] = counts
        plans.append(brain.plan(WorldModel(view, 6)))
    return plans[0], plans[1]


def test_an_opponent_seen_three_cycles_ago_is_first_to_the_ball_in_wary_and_not_in_base() -> None:
    base, wary = _race(3)
    assert base["opp_first"] > min(base["cycles"][:11]) and not base["defending"]
    assert wary["opp_first"] == base["opp_first"] - BONUS_CAP
    assert wary["opp_first"] < min(wary["cycles"][:11]) and wary["defending"]
    assert list(wary["cycles"][:11]) == list(base["cycles"][:11])  # team-mates get no bonus


def test_an_opponent_seen_now_gets_no_bonus_and_the_bonus_stops_at_three() -> None:
    base, wary = _race(0)
    assert wary["opp_first"] == base["opp_first"] and wary["defending"] == base["defending"]
    _, long_ago = _race(20)
    assert long_ago["opp_first"] == _race(3)[1]["opp_first"]


def test_in_an_embedded_game_wary_plays_exactly_as_base() -> None:
    # the embedded world has no counts: the same seed gives the same game
    games = []
    for spec in ("base", "wary"):
        m = Match(make_team(spec, "ours"), make_team("scheme", "them"), seed=4, kick_off_wait=1)
        for _ in range(300):
            m.cycle()
        games.append((m.phys.pos.copy(), m.phys.ball_pos.copy(), m.ref.score))
    assert np.array_equal(games[0][0], games[1][0]) and np.array_equal(games[0][1], games[1][1])
    assert games[0][2] == games[1][2]


def test_the_wary_team_is_registered_and_takes_no_argument() -> None:
    agents = make_team("wary").create_agents("l")
    assert len(agents) == 11 and all(isinstance(a.brain, WaryBrain) for a in agents)
    with pytest.raises(SoccerdecideError, match="wary:x"):
        make_team("wary:x")
