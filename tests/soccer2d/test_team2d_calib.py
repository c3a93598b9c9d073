"""The `calib` team (issue #18, eleventh round): the base team whose passes from our own third are judged
by the team's own interception (`high.intercept_cycles` on the whole rolling path, for all 22 players,
opponents' reach grown for tackles and for the cycles since they were seen)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams import offence as O
from soccerdecide.soccer2d.team.teams.calib import PASS_MARGIN, CalibAgent, CalibPlanner

from .test_team2d_offence import _world


def _full_world(me_xy, ball_xy, mates, opps, index, bodies=(), counts=()):
    """`_world` with what the team's interception needs: bodies (degrees), kickable areas, the
    confidence counters (cycles since each player was seen)."""
    w, me, ball = _world(me_xy, ball_xy, mates, opps, index=index)
    v = w.view
    v.body = np.zeros(22)
    for k, a in dict(bodies).items():
        v.body[k] = a
    v.kickable_area = np.full(22, 1.085)
    c = np.zeros(22, dtype=int)
    for k, n in dict(counts).items():
        c[k] = n
    v.cache["counts"] = c
    return w, me, ball


# our third: the holder (index 4) at (-31.6, -0.8), an opponent 2.3 m off; team-mate 6 (index 5) 5 m away
# at (-35.1, -6.0), his body at -103 deg (the ball would come from about 60 deg); opponents farther on
MATES = {0: (-50.0, 0.0), 1: (-21.8, 9.7), 2: (-25.6, 8.6), 5: (-35.1, -6.0), 6: (-14.5, -11.3), 7: (-30.7, -0.5)}
BODIES = {1: -19.0, 2: -179.0, 5: -103.0, 6: -141.0, 7: 116.0}
OPPS = {11: (50.0, 0.0), 12: (-28.6, 1.4), 13: (-18.3, -14.6), 14: (-34.7, 3.2), 15: (-12.0, -7.8), 16: (-7.5, 0.8)}
HOLDER, BALL = (-32.2, -0.8), (-31.6, -0.8)


def _pressed():
    return _full_world(HOLDER, BALL, MATES, OPPS, 4, BODIES)


def _margin(pl: CalibPlanner, o: O.Option) -> tuple[float, int]:
    L = math.hypot(o.tx - pl.ball.x, o.ty - pl.ball.y)
    return pl.team_margin((o.tx - pl.ball.x) / L, (o.ty - pl.ball.y) / L, o.speed, o.several)


def test_the_base_planner_passes_a_ball_its_own_team_would_not_win_and_calib_does_not() -> None:
    w, me, ball = _pressed()
    base = O.Planner(w, me, ball).choose()
    assert base.kind == "pass" and math.hypot(base.tx + 32.1, base.ty + 5.9) < 1.0  # 3 m ahead of team-mate 6, hard
    margin, _ = _margin(CalibPlanner(w, me, ball), base)
    assert margin < 0.0  # by the team's interception an opponent reaches that ball first
    calib = CalibPlanner(w, me, ball)
    choice = calib.choose()
    assert not (choice.kind == "pass" and math.hypot(choice.tx - base.tx, choice.ty - base.ty) < 0.5
                and abs(choice.speed - base.speed) < 0.05)
    # every pass it considers is won by a field player of ours by the safe margin
    for tx, ty, m, speed, several in calib.pass_kicks():
        L = math.hypot(tx - ball.x, ty - ball.y)
        got, first = calib.team_margin((tx - ball.x) / L, (ty - ball.y) / L, speed, several)
        assert got == m and m >= PASS_MARGIN and first != 0


def test_an_opponent_unseen_for_a_while_is_given_the_run_he_may_have_made() -> None:
    w, me, ball = _pressed()
    kicks = CalibPlanner(w, me, ball).pass_kicks()
    assert kicks
    tx, ty, m, speed, several = max(kicks, key=lambda k: k[2])
    L = math.hypot(tx - ball.x, ty - ball.y)
    u = ((tx - ball.x) / L, (ty - ball.y) / L)
    seen_now = CalibPlanner(w, me, ball).team_margin(*u, speed, several)[0]
    # every opponent last seen 6 cycles ago: each may be 3 m nearer: the margin can only fall
    stale = _full_world(HOLDER, BALL, MATES, OPPS, 4, BODIES, {k: 6 for k in range(11, 22)})
    assert CalibPlanner(*stale).team_margin(*u, speed, several)[0] < seen_now


def test_outside_our_third_the_passes_are_the_base_planners() -> None:
    shift = {k: (x + 30.0, y) for k, (x, y) in MATES.items() if k}
    opps = {k: (x + 30.0, y) for k, (x, y) in OPPS.items() if k != 11} | {11: (50.0, 0.0)}
    w, me, ball = _full_world((-2.2, -0.8), (-1.6, -0.8), shift, opps, 4, BODIES)
    assert CalibPlanner(w, me, ball).pass_kicks() == O.Planner(w, me, ball).pass_kicks()
    a, b = CalibPlanner(w, me, ball).choose(), O.Planner(w, me, ball).choose()
    assert (a.kind, a.tx, a.ty, a.speed) == (b.kind, b.tx, b.ty, b.speed)


def test_the_calib_agent_kicks_its_choice() -> None:
    w, me, ball = _pressed()
    c = Commands()
    opt, status = make_team("calib").create_agents("l")[4].play_ball(w, SimpleNamespace(me=me, ball=ball), c, 0)
    assert opt.kind in ("pass", "clear", "dribble") and status and c.queue and c.queue[0][0] == "kick"


def test_the_calib_team_is_registered_and_takes_no_argument() -> None:
    agents = make_team("calib").create_agents("l")
    assert len(agents) == 11 and all(isinstance(a, CalibAgent) for a in agents)
    with pytest.raises(SoccerdecideError, match="calib:x"):
        make_team("calib:x")


def test_the_calib_team_plays_a_seeded_embedded_game_without_errors() -> None:
    m = Match(make_team("calib"), make_team("base", "base"), seed=3, kick_off_wait=1)
    for _ in range(300):
        m.cycle()
    assert m.agent_errors == 0
