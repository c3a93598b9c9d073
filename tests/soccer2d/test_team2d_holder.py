"""The base team's fifth round of #18: shots past the goalie, the ball cleared long from our half under
pressure, and forward anywhere after holding too long."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.team.teams import holder as H
from tests.soccer2d.test_team2d_offence import _world


def test_an_open_shot_is_taken_even_when_the_goalie_might_reach_it() -> None:
    # 18 m out in the middle, the goalie in the centre of his goal, no field player near the lines
    w, me, ball = _world((34.0, 0.0), (34.6, 0.0), {8: (20.0, -10.0)}, {11: (51.0, 0.0), 15: (30.0, 8.0)})
    pl = H.HolderPlanner(w, me, ball)
    assert pl.shots() == []  # the planner's safe shots: the goalie reaches every one
    opt = pl.choose()
    assert opt.kind == "shoot" and abs(opt.ty) <= H.GOAL_HALF
    c = Commands()
    H.play_ball(w, SimpleNamespace(me=me, ball=ball), c)
    assert c.queue and c.queue[0][0] == "kick"


def test_no_open_shot_through_a_defender_or_from_far() -> None:
    # defenders on every line to the goal: no shot
    blocked = {11: (51.0, 0.0), 15: (38.0, -3.0), 16: (38.0, 3.0), 17: (38.0, 0.0), 18: (38.0, -6.0), 19: (38.0, 6.0)}
    assert H.HolderPlanner(*_world((34.0, 0.0), (34.6, 0.0), {}, blocked)).open_shots() == []
    assert H.HolderPlanner(*_world((10.0, 0.0), (10.6, 0.0), {}, {11: (51.0, 0.0)})).open_shots() == []


def test_pressed_in_our_half_with_only_sideways_play_the_ball_is_cleared_long() -> None:
    # x = -20, an opponent 2 m away, the only team-mate level with me: clear it forward
    opps = {11: (50.0, 0.0), 12: (-18.5, 1.5), 13: (-5.0, 0.0)}
    w, me, ball = _world((-20.0, 0.0), (-19.4, 0.0), {5: (-20.0, 12.0)}, opps, index=6)
    opt = H.HolderPlanner(w, me, ball).choose()
    assert opt.kind == "clear"


def test_a_long_forward_pass_beats_the_clear_and_no_clear_in_their_half() -> None:
    # a free team-mate 28 m ahead (onside) with an open lane: the pass, not the clear
    opps = {11: (50.0, 0.0), 12: (-18.5, 1.5), 13: (30.0, 5.0)}
    w, me, ball = _world((-20.0, 0.0), (-19.4, 0.0), {9: (8.0, 0.0)}, opps, index=6)
    assert H.HolderPlanner(w, me, ball).choose().kind == "pass"
    # the same pressure at x = +10: no long clear (the planner's own choice)
    opps = {11: (50.0, 0.0), 12: (11.5, 1.5)}
    w, me, ball = _world((10.0, 0.0), (10.6, 0.0), {5: (10.0, 12.0)}, opps, index=6)
    pl = H.HolderPlanner(w, me, ball)
    assert pl.long_clear() is None and pl.choose().kind != "clear"


def test_after_holding_too_long_the_ball_goes_forward_anyway() -> None:
    opps = {11: (50.0, 0.0), 12: (11.6, 1.2), 13: (11.8, -1.0), 14: (9.5, 1.5), 15: (20.5, 0.5), 16: (0.5, 0.5)}
    w, me, ball = _world((10.0, 0.0), (10.6, 0.0), {8: (20.0, 0.0), 5: (0.0, 0.0)}, opps)
    assert H.HolderPlanner(w, me, ball, held=0).choose().kind == "hold"
    assert H.HolderPlanner(w, me, ball, held=H.HOLD_LIMIT).choose().kind == "clear"
