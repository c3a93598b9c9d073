"""The `cutback` team (issue #18, ninth round): with an opponent on the ball deep and wide in our half,
one of ours takes the cut-back lane, the receivers in front of our goal are marked first on the ball's
side, and the goalie keeps his line and leaves it only for a ball he wins."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import WorldModel
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.base import TeamBrain
from soccerdecide.soccer2d.team.teams.cutback import (
    GOALIE_LINE_DEPTH,
    GUARD_GAP,
    PENALTY_SPOT,
    CutbackAgent,
    CutbackBrain,
    CutbackTeam,
    in_cutback_zone,
    lane_point,
    receiver_targets,
)

from .helpers import IdleTeam

# a HELIOS-like cut-back: their wide forward has the ball at our byline by the corner of the area, a
# team-mate waits at our penalty spot and another at the far side of the goal area; our nearest player
# is 2.7 m off the ball, our pressers come from 11-12 m (the situation lasts until one reaches the ball)
CARRIER, BALL = (-49.8, 15.6, 180.0), (-49.2, 15.3)
RECEIVER = (-41.0, 1.0, 0.0)
FAR = (-47.5, -6.5, 0.0)
OURS = {0: (-51.0, 3.0, 0.0), 1: (-46.0, -12.0, 0.0), 2: (-44.0, -4.0, 0.0), 3: (-44.0, 5.0, 0.0),
        4: (-38.0, 20.0, 180.0), 5: (-36.0, -8.0, 0.0), 6: (-34.0, 2.0, 0.0), 7: (-46.5, 15.5, 180.0),
        8: (-25.0, -12.0, 0.0), 9: (-22.0, 0.0, 0.0), 10: (-25.0, 14.0, 0.0)}


def test_the_lane_point_lies_between_the_ball_and_both_cut_back_targets() -> None:
    for by in (15.6, -15.6, 11.0):
        bx = -49.2
        lx, ly = lane_point(bx, by)
        assert math.isclose(math.hypot(lx - bx, ly - by), GUARD_GAP, rel_tol=1e-9)
        lane = math.atan2(ly - by, lx - bx)
        for tx, ty in (PENALTY_SPOT, (-47.0, math.copysign(9.16, by))):
            off = math.degrees(abs((math.atan2(ty - by, tx - bx) - lane + math.pi) % (2 * math.pi) - math.pi))
            assert off < 25.0  # one player near the ball covers both passes
    assert lane_point(-49.2, 15.6)[1] == pytest.approx(-lane_point(-49.2, -15.6)[1])
    assert in_cutback_zone(-49.0, 15.0) and in_cutback_zone(-40.0, -10.0)
    assert not in_cutback_zone(-49.0, 5.0) and not in_cutback_zone(-30.0, 15.0)


def test_the_receivers_in_front_of_our_goal_are_matched_first_by_where_the_markers_stand() -> None:
    pos = [[math.nan, math.nan]] * 22
    pos = [list(p) for p in pos]
    pos[2], pos[3], pos[6] = [-44.0, -4.0], [-44.0, 5.0], [-30.0, 0.0]
    pos[12], pos[13] = [-41.0, 1.0], [-20.0, 10.0]  # the receiver at the spot; one in midfield
    goalie = [False] * 22
    # formation places that would give the receiver to the far midfielder (the base matching's fault)
    homes = {2: (-30.0, 15.0), 3: (-20.0, 12.0), 6: (-41.0, 0.0)}
    targets = receiver_targets(pos, goalie, -49.0, 15.0, [2, 3, 6], homes)
    assert targets[3] == 12  # the nearest marker where he stands (1.0 x 4.1 m away), not the place
    assert 13 in targets.values()


def _game(team, seed: int) -> Match:
    m = Match(team, IdleTeam("opp"), seed=seed, noise=True, kick_off_wait=1)
    m.cycle()
    m.ref.change_play_mode("play_on")
    phys = m.phys
    theirs = {9: CARRIER, 10: RECEIVER, 8: FAR}
    for k in range(11):
        phys.place_player(k, *OURS[k])
        phys.place_player(11 + k, *theirs.get(k, (20.0 + 2.0 * k, 30.0, 180.0)))
        phys.neck[k] = phys.neck_next[k] = 0.0
    phys.place_ball(*BALL)
    return m


def _lane_held(team_spec: str, seed: int) -> tuple[int, int, float]:
    """Cycles (of 5, after 5 to get there, before our first presser reaches the ball) in which one of
    ours stood within 1 m of the lane point; in which the receiver had one of ours within 2.5 m on the
    ball's side; the goalie's largest distance from the goal line then."""
    m = _game(make_team(team_spec), seed)
    lx, ly = lane_point(*BALL)
    for _ in range(5):
        m.cycle()
    lane = marked = 0
    deepest = 0.0
    for _ in range(5):
        m.cycle()
        assert float(np.min(np.hypot(*(m.phys.pos[1:11] - m.phys.ball_pos).T))) > 1.1  # still theirs
        pos = m.phys.pos
        field = pos[1:11]
        lane += bool(np.min(np.hypot(field[:, 0] - lx, field[:, 1] - ly)) <= 1.0)
        rx, ry = pos[21]  # their unum 11 (index 10) is the receiver
        d = np.hypot(field[:, 0] - rx, field[:, 1] - ry)
        k = int(np.argmin(d))
        toward_ball = (BALL[0] - rx) * (field[k, 0] - rx) + (BALL[1] - ry) * (field[k, 1] - ry) > 0.0
        marked += bool(d[k] <= 2.5 and toward_ball)
        deepest = max(deepest, float(pos[0, 0]) + 52.5)
    return lane, marked, deepest


def test_in_a_cut_back_one_of_ours_takes_the_lane_and_the_receiver_is_marked_on_the_ball_side() -> None:
    for seed in range(3):
        lane, marked, _ = _lane_held("cutback", seed)
        assert lane >= 4, (seed, lane)
        assert marked >= 4, (seed, marked)
    # the base team leaves the lane open and the receiver unmarked in the same set-up (the test can fail)
    base = [_lane_held("base", seed) for seed in range(3)]
    assert sum(b[0] for b in base) <= 3 and sum(b[1] for b in base) <= 3


class _Mode:
    playmode = "play_on"


def test_the_goalie_keeps_his_line_while_the_ball_is_deep_and_wide() -> None:
    base, cut = make_team("base").create_agents("l")[0], make_team("cutback").create_agents("l")[0]
    w = _Mode()
    # the ball wide at the edge of the area (x -38, y 14): the base goalie stands 2.6 m out, ours 1.5
    d = math.hypot(-38.0 + 52.5, 14.0 - 3.5)
    assert base.guard_depth(w, -38.0, 14.0, d) > GOALIE_LINE_DEPTH + 0.5
    assert cut.guard_depth(w, -38.0, 14.0, d) == GOALIE_LINE_DEPTH
    # in the middle, as the base goalie
    assert cut.guard_depth(w, -35.0, 0.0, 17.5) == base.guard_depth(w, -35.0, 0.0, 17.5)
    assert make_team("cutback:guard").create_agents("l")[0].guard_depth(w, -38.0, 14.0, d) == \
        base.guard_depth(w, -38.0, 14.0, d)


def _chasers(opponent_x: float) -> tuple[int, int]:
    """A slow cut-back rolling from our byline toward the penalty spot; our goalie (at (-49.5, 5)) is
    the nearest of ours, an opponent waits on the ball's path at x = `opponent_x`: the chaser the base
    team's plan and the cutback team's plan name."""
    m = _game(make_team("base"), 0)
    for k in range(1, 11):
        m.phys.place_player(k, -30.0, -20.0 + 4.0 * k, 0.0)
    m.phys.place_ball(-47.0, 8.0, 0.45, -0.75)
    m.phys.place_player(0, -49.5, 5.0, 0.0)
    m.phys.place_player(21, opponent_x, 8.0 + (opponent_x + 47.0) * (-0.75 / 0.45), 180.0)
    view = m.team_view("l")
    base = TeamBrain().plan(WorldModel(view, 0))["chaser"]
    view.cache.clear()
    return base, CutbackBrain(guard=True, goalie_race=True).plan(WorldModel(view, 0))["chaser"]


def test_the_goalie_leaves_a_ball_an_opponent_reaches_first_to_a_field_player() -> None:
    base, cutback = _chasers(-46.0)  # the opponent gets there first (2 cycles against the goalie's 3)
    assert base == 0 and cutback not in (0, -1)
    base, cutback = _chasers(-44.0)  # the goalie gets there a cycle sooner: he goes
    assert base == 0 and cutback == 0
    team = CutbackTeam("cutback")
    agents = team.create_agents("l")
    assert all(isinstance(a, CutbackAgent) for a in agents) and agents[0].brain.goalie_race
    assert not CutbackTeam("c", frozenset({"guard"})).create_agents("l")[0].brain.goalie_race


def test_the_cutback_team_is_registered_with_its_parts_and_rejects_other_arguments() -> None:
    assert make_team("cutback").parts == {"guard", "goalie"}
    assert make_team("cutback:guard").parts == {"guard"}
    assert make_team("cutback:goalie").parts == {"goalie"}
    with pytest.raises(SoccerdecideError, match="cutback:zone"):
        make_team("cutback:zone")


def test_the_cutback_team_plays_a_seeded_embedded_game_without_errors() -> None:
    m = Match(make_team("cutback"), make_team("base", "base"), seed=3, kick_off_wait=1)
    for _ in range(160):
        m.cycle()
    assert m.agent_errors == 0
