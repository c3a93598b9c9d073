"""The base team's ball holder and support play (issue #18, third round): shoot when the goal is open,
pass to the team-mate who wins the race for the ball (not to a marked one, not through a blocked lane),
hold when pressed with nothing safe, and support runs that stay onside."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.team.skills.low import Ball, Me
from soccerdecide.soccer2d.team.teams import offence as O
from soccerdecide.soccer2d.team.teams.base import BaseTeam


def _world(me_xy, ball_xy, mates: dict[int, tuple[float, float]], opps: dict[int, tuple[float, float]],
           index: int = 9):
    """A world with the holder (index) at me_xy, the others given by index (ours 1..10, theirs 11..21;
    11 their goalie)."""
    sp = ServerParams()
    pos = np.full((22, 2), np.nan)
    pos[index] = me_xy
    for k, p in {**mates, **opps}.items():
        pos[k] = p
    goalie = np.zeros(22, dtype=bool)
    goalie[[0, 11]] = True
    view = SimpleNamespace(pos=pos, goalie=goalie, type_id=np.zeros(22, dtype=int),
                           player_types=[default_player_type(sp)], sp=sp, cache={},
                           ball_pos=np.array(ball_xy, dtype=float), ball_vel=np.zeros(2))
    w = SimpleNamespace(view=view, index=index, time=100, playmode="play_on")
    me = Me(me_xy[0], me_xy[1], 0.0, 0.0, 0.0, 8000.0, 1.0, default_player_type(sp), sp)
    return w, me, Ball(ball_xy[0], ball_xy[1], 0.0, 0.0)


def test_an_open_goal_within_range_is_shot_at() -> None:
    # 16 m out, the goalie on the far left of his goal, a defender beside me: shoot at the open side
    w, me, ball = _world((36.0, 0.0), (36.6, 0.0), {8: (30.0, -10.0)}, {11: (51.5, -5.0), 15: (34.0, 4.0)})
    opt = O.Planner(w, me, ball).choose()
    assert opt.kind == "shoot" and opt.ty > 0.0
    c = Commands()
    O.play_ball(w, SimpleNamespace(me=me, ball=ball), c)
    assert c.queue and c.queue[0][0] == "kick"


def test_no_shot_from_far_or_with_the_goal_covered() -> None:
    far = O.Planner(*_world((10.0, 0.0), (10.6, 0.0), {}, {11: (51.0, 0.0)})).shots()
    assert far == []
    # the goalie and two defenders stand on every line to the goal
    covered = O.Planner(*_world((40.0, 0.0), (40.6, 0.0), {},
                                {11: (50.0, 0.0), 15: (44.0, -3.0), 16: (44.0, 3.0), 17: (44.0, 0.0)})).shots()
    assert covered == []


def test_the_pass_goes_to_the_free_team_mate_forward_not_the_marked_one() -> None:
    # midfield: team-mate 9 (index 8) ahead is marked at 0.8 m; team-mate 11 (index 10) ahead is free;
    # the holder is pressed
    mates = {8: (15.0, -8.0), 10: (14.0, 10.0), 5: (-5.0, 0.0)}
    opps = {11: (50.0, 0.0), 12: (15.8, -8.3), 13: (-0.5, -1.8), 14: (25.0, 0.0)}
    w, me, ball = _world((0.0, 0.0), (0.6, 0.0), mates, opps)
    pl = O.Planner(w, me, ball)
    opt = pl.choose()
    assert opt.kind == "pass"
    assert np.hypot(opt.tx - 14.0, opt.ty - 10.0) < 7.0  # to team-mate 11 or just ahead of him
    receivers = {(round(o.tx), round(o.ty)) for o in pl.passes()}
    assert (15, -8) not in receivers


def test_no_pass_through_an_opponent_in_the_lane() -> None:
    # the only team-mate ahead; an opponent stands on the line halfway
    w, me, ball = _world((0.0, 0.0), (0.6, 0.0), {8: (16.0, 0.0)}, {11: (50.0, 0.0), 12: (8.0, 0.3)})
    assert all(not (abs(o.ty) < 2.0 and o.tx > 10.0) for o in O.Planner(w, me, ball).passes())


def test_pressed_with_nothing_safe_the_holder_keeps_the_ball() -> None:
    # surrounded at midfield, every team-mate marked: no pass, no dribble: hold (shield) it
    opps = {11: (50.0, 0.0), 12: (1.6, 1.2), 13: (1.8, -1.0), 14: (-0.5, 1.5), 15: (10.5, 0.5), 16: (-9.5, 0.5)}
    w, me, ball = _world((0.0, 0.0), (0.6, 0.0), {8: (10.0, 0.0), 5: (-10.0, 0.0)}, opps)
    opt = O.Planner(w, me, ball).choose()
    assert opt.kind == "hold"


def test_a_pass_to_an_offside_team_mate_is_not_considered() -> None:
    # team-mate 10 stands beyond the second-last opponent (offside); team-mate 9 is onside
    mates = {9: (30.0, 0.0), 8: (18.0, -12.0)}
    opps = {11: (51.0, 0.0), 12: (25.0, 5.0), 13: (24.0, -5.0)}
    w, me, ball = _world((10.0, 0.0), (10.6, 0.0), mates, opps)
    targets = [(o.tx, o.ty) for o in O.Planner(w, me, ball).passes()]
    assert targets and all(np.hypot(x - 30.0, y) > 7.0 for x, y in targets)


def test_support_runs_stay_onside_and_away_from_opponents() -> None:
    # we have the ball at midfield; the opponents' second-last defender is at x = 20
    opps = {11: (51.0, 0.0), 12: (20.0, 5.0), 13: (18.0, -5.0), 14: (19.0, 13.0)}
    w, _, _ = _world((0.0, 0.0), (0.6, 0.0), {}, opps)
    x, y = O.support_position(w, 9, 16.0, 13.0, 46.0)  # his place pushed up would be offside, by an opponent
    assert x <= 20.0 - O.ONSIDE_GAP + 1e-9
    assert min(np.hypot(x - ox, y - oy) for ox, oy in opps.values()) > 3.0


def test_the_planner_is_the_base_team_holder_only_for_its_own_rule() -> None:
    assert BaseTeam().offence
    assert not BaseTeam(action_selector=lambda a, e: 1).offence  # scheme and model teams choose themselves
    assert not BaseTeam(defend=False).offence  # the team before #18 (the observed labeller's check)


def test_a_set_play_kick_is_a_safe_one_kick_pass_or_nothing() -> None:
    # goal kick: a team-mate free on the wing, the opponents 9 m and more away
    w, me, ball = _world((-47.0, -9.0), (-46.6, -9.0), {5: (-32.0, -25.0), 6: (-36.0, -2.0)},
                         {11: (50.0, 0.0), 18: (-36.5, -3.5), 19: (-30.0, 0.0)})
    c = Commands()
    assert O.set_play_pass(w, me, ball, c)
    assert len(c.queue) == 1 and c.queue[0][0] == "kick"
    # every team-mate marked: no pass (the caller clears)
    w, me, ball = _world((-47.0, -9.0), (-46.6, -9.0), {6: (-36.0, -2.0)},
                         {11: (50.0, 0.0), 18: (-36.5, -2.5), 19: (-37.0, -1.5)})
    assert not O.set_play_pass(w, me, ball, Commands())
