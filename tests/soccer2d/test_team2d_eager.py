"""The `eager` team: a field player goes for a free ball he reaches within three cycles, as HELIOS-base's."""

from __future__ import annotations

import math

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.eager import EagerAgent

from .helpers import IdleTeam


def _second_man_gap(spec: str, seed: int) -> tuple[float, float]:
    """A still ball in midfield; our player 7 (index 6) 1.2 m from it, player 8 (index 7) 2.6 m away
    and facing it; the rest far off. (7's distance, 8's distance) to where the ball was, after a cycle
    (in the next one 7 reaches it and dribbles on)."""
    m = Match(make_team(spec), IdleTeam("opp"), seed=seed, noise=False, kick_off_wait=1)
    m.cycle()
    m.ref.change_play_mode("play_on")
    phys = m.phys
    for k in range(11):
        phys.place_player(k, -50.0 + 2.0 * k, -30.0, 0.0)
        phys.place_player(11 + k, 30.0 + 1.5 * k, 30.0, 180.0)
    phys.place_player(6, 0.0, 8.8, 90.0)  # 1.2 m from the ball, facing it
    phys.place_player(7, 0.0, 12.6, -90.0)  # 2.6 m on the other side, facing it
    phys.place_ball(0.0, 10.0)
    m.cycle()
    return math.hypot(*(phys.pos[6] - (0.0, 10.0))), math.hypot(*(phys.pos[7] - (0.0, 10.0)))


def test_the_second_man_goes_for_the_ball_in_eager_and_not_in_base() -> None:
    for seed in range(2):
        _, base_second = _second_man_gap("base", seed)
        first, eager_second = _second_man_gap("eager", seed)
        assert first < 1.0  # the chaser goes in both
        assert eager_second < 2.3 and base_second > 2.55, (seed, eager_second, base_second)  # 8 started 2.6 m off


def test_the_eager_team_is_registered_and_takes_no_argument() -> None:
    agents = make_team("eager").create_agents("l")
    assert len(agents) == 11 and all(isinstance(a, EagerAgent) for a in agents)
    with pytest.raises(SoccerdecideError, match="eager:x"):
        make_team("eager:x")


def test_the_eager_team_plays_a_seeded_embedded_game_without_errors() -> None:
    m = Match(make_team("eager"), make_team("base", "base"), seed=3, kick_off_wait=1)
    for _ in range(300):
        m.cycle()
    assert m.agent_errors == 0
