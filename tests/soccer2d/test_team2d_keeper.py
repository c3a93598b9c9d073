"""The `keeper` team (issue #18, tenth round): the base team whose ball holder keeps possession: under
pressure the safe pass with the largest margin (backward and sideways too), never one an opponent
reaches first; else shield; a shot within 25 m with a lane."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams import offence as O
from soccerdecide.soccer2d.team.teams.keeper import SHIELD_MAX, SHOT_RANGE, KeeperAgent, KeepPlanner

from .test_team2d_offence import _world

# midfield, the holder pressed from the side at 2.6 m; team-mate 10 (index 9) is ahead (a safe pass, by
# about 2 cycles), team-mate 6 (index 5) behind and to the side with nobody near (by about 3)
PRESSED_MATES = {9: (14.0, -3.0), 5: (-12.0, -10.0)}
PRESSED_OPPS = {11: (50.0, 0.0), 12: (1.0, 2.6), 13: (18.5, -6.0), 14: (25.0, -10.0)}


def _pressed():
    return _world((0.0, 0.0), (0.6, 0.0), PRESSED_MATES, PRESSED_OPPS, index=7)


def test_under_pressure_the_pass_with_the_largest_margin_is_chosen_even_backward() -> None:
    w, me, ball = _pressed()
    pl = KeepPlanner(w, me, ball)
    opt = pl.choose()
    assert opt.kind == "pass"
    safe = KeepPlanner(w, me, ball)
    safe.risky = O.PASS_MARGIN
    kicks = safe.pass_kicks()
    best = max(k[2] for k in kicks)
    assert opt.value == best  # the option carries its margin
    assert opt.tx < 0.0  # the free team-mate behind, not the one ahead
    assert any(k[0] > 10.0 for k in kicks)  # a safe forward pass was there to choose
    # the base planner, on field value, passes forward from the same place
    base = O.Planner(w, me, ball).choose()
    assert base.kind == "pass" and base.tx > 10.0


def test_no_pass_goes_where_an_opponent_reaches_the_ball_first() -> None:
    # pressed; the only team-mates: one marked at 0.8 m, one behind an opponent standing in the lane
    mates = {9: (12.0, 6.0), 5: (-12.0, 0.0)}
    opps = {11: (50.0, 0.0), 12: (2.4, 0.8), 13: (12.6, 6.5), 14: (-6.0, 0.2)}
    w, me, ball = _world((0.0, 0.0), (0.6, 0.0), mates, opps, index=7)
    opt = KeepPlanner(w, me, ball).choose()
    assert opt.kind == "hold"  # shield: nothing safe
    # every pass it would consider is won by our receiver by the safe margin
    pl = KeepPlanner(w, me, ball)
    pl.risky = O.PASS_MARGIN
    assert all(k[2] >= O.PASS_MARGIN for k in pl.pass_kicks())
    assert not any(math.hypot(k[0] - 12.0, k[1] - 6.0) < 4.0 or math.hypot(k[0] + 12.0, k[1]) < 4.0
                   for k in pl.pass_kicks())


def test_shielding_is_bounded_then_the_base_planner_chooses() -> None:
    mates = {9: (12.0, 6.0)}
    opps = {11: (50.0, 0.0), 12: (2.4, 0.8), 13: (12.6, 6.5)}
    w, me, ball = _world((0.0, 0.0), (0.6, 0.0), mates, opps, index=7)
    assert KeepPlanner(w, me, ball, held=SHIELD_MAX - 1).choose().kind == "hold"
    late = KeepPlanner(w, me, ball, held=SHIELD_MAX).choose()
    base = O.Planner(w, me, ball, held=SHIELD_MAX).choose()
    assert (late.kind, late.tx, late.ty) == (base.kind, base.tx, base.ty)


def test_a_shot_within_range_with_a_lane_and_none_beyond_it() -> None:
    # the goalie on the far left of his goal: the lane to the right side is open
    near = KeepPlanner(*_world((36.0, 0.0), (36.6, 0.0), {8: (30.0, -10.0)}, {11: (51.5, -5.0), 15: (34.0, 4.0)}))
    opt = near.choose()
    assert opt.kind == "shoot" and opt.ty > 0.0
    x = O.HALF_LENGTH - SHOT_RANGE - 0.8  # 25.8 m out: the base planner (26 m) would consider it
    far = _world((x - 0.6, 0.0), (x, 0.0), {}, {11: (45.0, -25.0)})  # the goalie far off his goal
    assert KeepPlanner(*far).shots() == []
    assert O.Planner(*far).shots()  # (the same place is within the base planner's range)


def test_not_pressed_the_holder_plays_as_the_base_team() -> None:
    w, me, ball = _world((0.0, 0.0), (0.6, 0.0), PRESSED_MATES, {11: (50.0, 0.0), 13: (18.5, 4.0)}, index=7)
    keep, base = KeepPlanner(w, me, ball).choose(), O.Planner(w, me, ball).choose()
    assert (keep.kind, keep.tx, keep.ty, keep.speed) == (base.kind, base.tx, base.ty, base.speed)


def test_the_keeper_agent_kicks_its_choice() -> None:
    w, me, ball = _pressed()
    c = Commands()
    opt, status = make_team("keeper").create_agents("l")[7].play_ball(w, SimpleNamespace(me=me, ball=ball), c, 0)
    assert opt.kind == "pass" and status and c.queue and c.queue[0][0] == "kick"


def test_the_keeper_team_is_registered_and_takes_no_argument() -> None:
    agents = make_team("keeper").create_agents("l")
    assert len(agents) == 11 and all(isinstance(a, KeeperAgent) for a in agents)
    with pytest.raises(SoccerdecideError, match="keeper:x"):
        make_team("keeper:x")


def test_the_keeper_team_plays_a_seeded_embedded_game_without_errors() -> None:
    m = Match(make_team("keeper"), make_team("base", "base"), seed=3, kick_off_wait=1)
    for _ in range(300):
        m.cycle()
    assert m.agent_errors == 0
