"""The egocentric world model and the 35 attributes on hand-built situations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.soccer2d.server.agent import WorldModel
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES, FEATURES, INDEX, compute_attributes
from soccerdecide.soccer2d.team.regions import region_of
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

from .helpers import IdleTeam


def scene(me=(0.0, 0.0), body=0.0, neck=0.0, mates=(), opps=(), goalie=None, ball=(0.6, 0.0), width=120.0):
    """Global arrays for the left team's unum 7 (index 6); unused players absent (NaN, never seen)."""
    pos = np.full((22, 2), np.nan)
    pos[6] = me
    for k, p in zip([1, 2, 3, 4, 5, 7, 8, 9, 10], mates, strict=False):
        pos[k] = p
    for k, p in zip(range(12, 22), opps, strict=False):
        pos[k] = p
    if goalie is not None:
        pos[11] = goalie
    bodies = np.zeros(22)
    bodies[6] = body
    necks = np.zeros(22)
    necks[6] = neck
    return pos, bodies, necks, np.full(22, width), np.array(ball)


def attrs(**kw) -> dict[str, float]:
    pos, body, neck, width, ball = scene(**kw)
    ego = EgoWorld.from_global("l", 7, pos, body, neck, width, ball)
    return dict(zip(ATTRIBUTE_NAMES, compute_attributes(ego), strict=True))


def test_35_names_and_schema_features() -> None:
    assert len(ATTRIBUTE_NAMES) == 35 == len(FEATURES)
    assert ATTRIBUTE_NAMES[0] == "MyPlayerType" and ATTRIBUTE_NAMES[-1] == "NumberOfVisibleOpponents"
    assert FEATURES[INDEX["MyPlayerType"]].values == ("goalie", "defender", "midfielder", "attacker")
    assert FEATURES[INDEX["MyAngleToBall"]].unit == "deg"


def test_distances_angles_and_sorting_of_visible_teammates() -> None:
    # (-2, 0) is behind but within the 3 m feel radius; (0, 5) is outside the +-60 deg cone
    a = attrs(mates=[(10.0, 0.0), (0.0, 5.0), (3.0, 4.0), (-2.0, 0.0)])
    assert a["NumberOfVisibleTeammates"] == 3
    assert a["MyDistanceToFirstVisibleTeammate"] == pytest.approx(2.0)
    assert a["MyAngleToFirstVisibleTeammate"] == 180.0  # (-180, 180]: directly behind is +180
    assert a["MyDistanceToSecondVisibleTeammate"] == pytest.approx(5.0)
    assert a["MyAngleToSecondVisibleTeammate"] == pytest.approx(math.degrees(math.atan2(4, 3)))
    assert a["MyDistanceToThirdVisibleTeammate"] == pytest.approx(10.0)
    assert a["MyAngleToThirdVisibleTeammate"] == pytest.approx(0.0)


def test_fewer_visible_opponents_are_unknown() -> None:
    a = attrs(opps=[(8.0, -2.0), (-20.0, 0.0)])
    assert a["NumberOfVisibleOpponents"] == 1
    assert a["MyDistanceToFirstVisibleOpponent"] == pytest.approx(math.hypot(8, 2))
    assert a["MyAngleToFirstVisibleOpponent"] == pytest.approx(math.degrees(math.atan2(-2, 8)))
    for name in ("MyDistanceToSecondVisibleOpponent", "MyAngleToThirdVisibleOpponent"):
        assert math.isnan(a[name])
    # the opponent goalie is out of sight: his attributes are unknown
    for name in ("MyDistanceToOpponentGoalie", "OpponentGoalieGoalLeftCornerDistance",
                 "OpponentGoalieGoalRightCornerAngle"):
        assert math.isnan(a[name])


def test_neck_turns_the_view_cone() -> None:
    assert attrs(mates=[(0.0, 5.0)])["NumberOfVisibleTeammates"] == 0
    a = attrs(mates=[(0.0, 5.0)], neck=90.0)
    assert a["NumberOfVisibleTeammates"] == 1
    assert a["MyAngleToFirstVisibleTeammate"] == pytest.approx(90.0)  # relative to the body, not the head


def test_goals_ball_and_goalie_geometry() -> None:
    a = attrs(me=(40.0, 0.0), body=90.0, goalie=(50.0, 0.0), ball=(40.0, 0.8), neck=-90.0)
    assert a["MyDistanceToOpponentGoal"] == pytest.approx(12.5)
    assert a["MyAngleToOpponentGoal"] == pytest.approx(-90.0)
    assert a["MyDistanceToOurGoal"] == pytest.approx(92.5)
    assert a["MyAngleToOurGoal"] == pytest.approx(90.0)
    assert a["MyDistanceToBall"] == pytest.approx(0.8)
    assert a["MyAngleToBall"] == pytest.approx(0.0)
    assert a["MyDistanceToOpponentGoalie"] == pytest.approx(10.0)
    assert a["OpponentGoalieGoalLeftCornerDistance"] == pytest.approx(math.hypot(2.5, 7.01))
    assert a["OpponentGoalieGoalLeftCornerAngle"] == pytest.approx(math.degrees(math.atan2(-7.01, 2.5)) - 90.0)
    assert a["OpponentGoalieGoalRightCornerAngle"] == pytest.approx(math.degrees(math.atan2(7.01, 2.5)) - 90.0)
    assert a["BallDistanceToOpponentGoal"] == pytest.approx(math.hypot(12.5, 0.8))
    assert a["BallAngleToOurGoal"] == pytest.approx(math.degrees(math.atan2(-0.8, -92.5)) - 90.0 + 360.0)


def test_types_closest_and_possession() -> None:
    a = attrs(opps=[(1.2, 0.4)])
    assert a["MyPlayerType"] == 2  # unum 7 is a midfielder
    assert a["AmIClosestToBall"] == 1 and a["ClosestTeamToBall"] == 1
    assert a["BallPossessingTeam"] == 1  # both can kick; I am closer
    b = attrs(opps=[(0.9, 0.1)], ball=(1.0, 0.0))
    assert b["AmIClosestToBall"] == 0 and b["ClosestTeamToBall"] == 2 and b["BallPossessingTeam"] == 2
    far = attrs(ball=(-20.0, 30.0))  # ball out of sight: unknown
    assert far["ClosestTeamToBall"] == 0 and far["BallPossessingTeam"] == 0 and math.isnan(far["MyDistanceToBall"])


@pytest.mark.parametrize(("x", "y", "region"), [
    (-30.0, -25.0, 1), (-20.0, 0.0, 2), (-30.0, 25.0, 3), (0.0, -20.0, 4), (0.0, 0.0, 5), (10.0, 30.0, 6),
    (30.0, -30.0, 7), (25.0, 5.0, 8), (40.0, 25.0, 9), (-45.0, 10.0, 10), (45.0, -19.0, 11),
    (60.0, 0.0, 11), (-17.5, 11.0, 5), (-17.6, 11.4, 3),
])
def test_region_numbers(x: float, y: float, region: int) -> None:
    assert region_of(x, y) == region
    assert attrs(me=(x, y), ball=(x + 0.5, y))["MyCurrentPlayingRegion"] == region


def test_right_side_is_mirrored_into_the_own_frame() -> None:
    pos, body, neck, width, ball = scene(mates=[(10.0, 3.0)], opps=[(6.0, -2.0)], goalie=(50.0, 1.0))
    left = compute_attributes(EgoWorld.from_global("l", 7, pos, body, neck, width, ball))
    order = np.r_[11:22, 0:11]  # the same situation played by the right team
    right = compute_attributes(EgoWorld.from_global("r", 7, -pos[order], body[order] + 180.0, neck[order],
                                                    width[order], -ball))
    np.testing.assert_allclose(left, right, equal_nan=True, atol=1e-9)


def test_live_world_and_global_data_give_the_same_attributes() -> None:
    m = Match(IdleTeam("L"), IdleTeam("R"), seed=1, kick_off_wait=1)
    m.cycle()
    m.ref.change_play_mode("play_on")
    rng = np.random.default_rng(5)
    for i in range(22):
        m.phys.place_player(i, float(rng.uniform(-40, 40)), float(rng.uniform(-30, 30)), float(rng.uniform(-180, 180)))
    m.phys.neck[:] = np.radians(rng.uniform(-90, 90, 22))
    m.phys.place_ball(float(m.phys.pos[16, 0]) + 0.5, float(m.phys.pos[16, 1]))
    for side, k in (("l", 3), ("r", 5)):
        view = m.team_view(side)
        live = EgoWorld.from_world(WorldModel(view, k))
        logged = EgoWorld.from_global(side, k + 1, m.phys.pos, np.degrees(m.phys.body), np.degrees(m.phys.neck),
                                      m.phys.view_width, m.phys.ball_pos, goalie=m.phys.goalie)
        np.testing.assert_allclose(compute_attributes(live), compute_attributes(logged), equal_nan=True, atol=1e-9)
        cone = WorldModel(view, k, view_cone=True).visible
        seen = {int(u) for u in live.mates.unum} | {int(u) + 11 for u in live.opponents.unum}
        assert seen == {j + 1 for j in np.flatnonzero(cone) if j != k}


def test_bad_side_and_unum_are_rejected() -> None:
    pos, body, neck, width, ball = scene()
    with pytest.raises(ValueError, match="side must be 'l' or 'r', got 'x'"):
        EgoWorld.from_global("x", 7, pos, body, neck, width, ball)
    with pytest.raises(ValueError, match="unum must be 1..11, got 12"):
        EgoWorld.from_global("l", 12, pos, body, neck, width, ball)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-50, 50), st.floats(-33, 33)), min_size=21, max_size=21),
       st.floats(-180, 180), st.floats(-90, 90))
def test_angles_in_range_and_distances_sorted(points, body, neck) -> None:
    pos = np.array([(0.0, 0.0)] + list(points))
    ego = EgoWorld.from_own_frame(0, pos, np.full(22, body), np.full(22, neck), np.full(22, 120.0), (0.5, 0.0))
    a = compute_attributes(ego)
    angles = np.array([a[k] for k, n in enumerate(ATTRIBUTE_NAMES) if "Angle" in n])
    angles = angles[np.isfinite(angles)]
    assert ((angles > -180.0) & (angles <= 180.0)).all()
    for first in ("Teammate", "Opponent"):
        d = [a[INDEX[f"MyDistanceTo{o}Visible{first}"]] for o in ("First", "Second", "Third")]
        known = [x for x in d if math.isfinite(x)]
        assert known == sorted(known)
        assert all(math.isnan(x) for x in d[len(known):])


def test_attributes_from_the_game_log_match_the_live_ones(tmp_path) -> None:
    from soccerdecide.soccer2d.server.logs.rcg import read_rcg
    from soccerdecide.soccer2d.team.teams.base import BaseTeam

    live: dict[int, np.ndarray] = {}

    class Recording(BaseTeam):
        def create_agents(self, side):
            agents = super().create_agents(side)
            inner = agents[6].act

            def act(w, c):
                live[w.time] = compute_attributes(EgoWorld.from_world(w))
                inner(w, c)
            agents[6].act = act
            return agents

    rcg = tmp_path / "g.rcg"
    Match(Recording("rec"), BaseTeam("other"), seed=3, rcg=rcg, kick_off_wait=5).run(150)
    log = read_rcg(rcg)
    compared = discrete_differ = 0
    for show in log.shows:
        if show.time in live and show.playmode == "play_on" and show.time > 10:
            logged = compute_attributes(EgoWorld.from_show(show, "l", 7))
            # the log rounds positions to 0.0001 and angles to 0.001 degrees
            np.testing.assert_allclose(logged[5:], live[show.time][5:], atol=0.02, equal_nan=True)
            discrete_differ += int(not np.array_equal(logged[:5], live[show.time][:5]))
            compared += 1
    assert compared > 100
    assert discrete_differ <= 0.03 * compared  # only exact ties of "closest to the ball" may flip
