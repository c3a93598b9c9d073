"""The world interface: skills, field, features geometry, schema, placements, referee."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.features import (
    FEATURE_NAMES,
    features_from_pose,
    humanoid_schema,
    wrap_deg,
)
from soccerdecide.humanoid.field import RCSSSMJ_7V7, SIMSPARK_2012, get_field
from soccerdecide.humanoid.placements import PlacementRules, check_placement, draw_placement
from soccerdecide.humanoid.referee import behind_ball_point, straight_deg
from soccerdecide.humanoid.skills import SKILL_NAMES, Skill, parse_skill
from soccerdecide.humanoid.world import Pose


def test_skill_numbers_are_table_1():
    assert [(s.value, s.name) for s in Skill] == [
        (0, "FORWARD_WALK"), (1, "TURN_LEFT"), (2, "TURN_RIGHT"),
        (3, "LEFT_WALK"), (4, "RIGHT_WALK"), (5, "BACKWARD_WALK")]


@pytest.mark.parametrize("value,expected", [(0, Skill.FORWARD_WALK), ("5", Skill.BACKWARD_WALK),
                                            ("turn_left", Skill.TURN_LEFT), (Skill.RIGHT_WALK, Skill.RIGHT_WALK)])
def test_parse_skill(value, expected):
    assert parse_skill(value) is expected


@pytest.mark.parametrize("value", [6, -1, "JUMP", 2.5, True, None])
def test_unknown_skill_is_one_line(value):
    with pytest.raises(SoccerdecideError) as exc:
        parse_skill(value)
    assert str(exc.value) == f"unknown skill {value!r} (expected 0-5 or one of {', '.join(SKILL_NAMES)})"


def test_fields():
    assert get_field("simspark").opp_goal == (15.0, 0.0)
    assert (SIMSPARK_2012.length, SIMSPARK_2012.width, SIMSPARK_2012.goal_width) == (30.0, 20.0, 2.1)
    assert get_field("RCSSSMJ").opp_goal == (27.5, 0.0) and RCSSSMJ_7V7.goal_width == 3.66
    with pytest.raises(SoccerdecideError, match="unknown field 'moon' \\(expected one of: simspark, rcsssmj\\)"):
        get_field("moon")


@given(st.floats(-1e4, 1e4, allow_nan=False))
def test_wrap_deg_range(a):
    w = wrap_deg(a)
    assert -180.0 < w <= 180.0
    assert math.isclose(math.cos(math.radians(w)), math.cos(math.radians(a)), abs_tol=1e-6)


def test_wrap_deg_edges():
    assert wrap_deg(180.0) == 180.0 and wrap_deg(-180.0) == 180.0 and wrap_deg(540.0) == 180.0
    assert wrap_deg(-90.0) == -90.0 and wrap_deg(270.0) == -90.0


def test_feature_geometry():
    goal = (15.0, 0.0)
    # Robot at origin facing +y; ball 2 m ahead on +y; goal to its right (-90 deg).
    f = dict(zip(FEATURE_NAMES, features_from_pose(Pose(0.0, 0.0, math.pi / 2), (0.0, 2.0), goal), strict=True))
    assert f["distance_to_ball"] == pytest.approx(2.0)
    assert f["theta_to_ball"] == pytest.approx(0.0)
    assert f["theta_to_opp_goal"] == pytest.approx(-90.0)
    assert f["distance_to_opp_goal"] == pytest.approx(15.0)
    assert (f["ball_x"], f["ball_y"], f["my_x"], f["my_y"]) == (0.0, 2.0, 0.0, 0.0)
    # Ball straight behind: +180 (never -180).
    f2 = features_from_pose(Pose(1.0, 1.0, 0.0), (0.0, 1.0), goal)
    assert f2[1] == 180.0
    # Ball to the left (+y) of a robot facing +x: +90.
    assert features_from_pose(Pose(0.0, 0.0, 0.0), (0.0, 3.0), goal)[1] == pytest.approx(90.0)


@given(st.floats(-15, 15), st.floats(-10, 10), st.floats(-10, 10), st.floats(-10, 10), st.floats(-4, 4))
def test_feature_angles_in_range(x, y, bx, by, th):
    f = features_from_pose(Pose(x, y, th), (bx, by), (15.0, 0.0))
    assert -180.0 < f[1] <= 180.0 and -180.0 < f[6] <= 180.0
    assert f[0] >= 0 and f[7] >= 0


def test_schema_columns():
    s = humanoid_schema()
    assert s.column_order == ["distance_to_ball", "theta_to_ball", "ball_x", "ball_y", "my_x", "my_y",
                              "theta_to_opp_goal", "distance_to_opp_goal", "current_skill",
                              "episode", "cycle", "time_s", "operator", "world"]
    assert s.classes == ("0", "1", "2", "3", "4", "5") and s.class_names == SKILL_NAMES
    assert [f.unit for f in s.features] == ["m", "deg", "m", "m", "m", "m", "deg", "m"]


def test_placements_bounded_and_seeded():
    rules = PlacementRules(margin=1.0, min_distance=1.0, max_distance=8.0)
    for seed in range(200):
        p = draw_placement(seed, SIMSPARK_2012, rules)
        assert SIMSPARK_2012.contains(*p.ball, margin=1.0)
        assert SIMSPARK_2012.contains(*p.robot[:2], margin=1.0)
        d = math.dist(p.ball, p.robot[:2])
        assert 1.0 <= d <= 8.0
        assert -math.pi <= p.robot[2] <= math.pi
    assert draw_placement(7, SIMSPARK_2012) == draw_placement(7, SIMSPARK_2012)
    assert draw_placement(7, SIMSPARK_2012) != draw_placement(8, SIMSPARK_2012)


def test_check_placement_messages():
    with pytest.raises(SoccerdecideError, match=r"^ball \(16, 0\) is off the simspark field \(\|x\| <= 15, \|y\| <= 10\)$"):
        check_placement(SIMSPARK_2012, (16.0, 0.0), None)
    with pytest.raises(SoccerdecideError, match=r"^robot \(0, 12\) is outside the simspark field and its 1 m border$"):
        check_placement(SIMSPARK_2012, None, (0.0, 12.0, 0.0))
    check_placement(SIMSPARK_2012, (15.0, -10.0), (15.5, 0.0, 3.0))


def test_behind_point_and_straight():
    goal = (15.0, 0.0)
    assert behind_ball_point((5.0, 0.0), goal, 0.3) == pytest.approx((4.7, 0.0))
    tx, ty = behind_ball_point((15.0, 10.0), goal, 1.0)
    assert (tx, ty) == pytest.approx((15.0, 11.0))
    assert straight_deg((0.0, 0.0, 0.0), (1.0, 0.0), goal) == pytest.approx(0.0)
    assert straight_deg((0.0, 0.0, 0.0), (0.0, 1.0), goal) == pytest.approx(90.0)
    assert straight_deg((0.0, 0.0, 0.0), (-1.0, 0.0), goal) == pytest.approx(180.0)


def test_features_use_the_world_model_not_ground_truth():
    from soccerdecide.humanoid.features import features_from_state
    from soccerdecide.humanoid.world import State

    truth, belief = Pose(0.0, 0.0, 0.0), Pose(1.0, -1.0, math.pi / 2)
    st = State(cycle=5, time_s=0.1, robot=truth, ball=(3.0, 0.0), fallen=False, falls=0, skill=None,
               believed=belief, seen_ball=(1.0, 2.0), ball_seen=False, ball_seen_cycle=2)
    f = features_from_state(st, SIMSPARK_2012)
    assert f == features_from_pose(belief, (1.0, 2.0), SIMSPARK_2012.opp_goal)
    assert f[0] == pytest.approx(3.0) and f[1] == pytest.approx(0.0) and f[4:6] == (1.0, -1.0)


def test_wrap_at_the_rounding_edge():
    from soccerdecide.humanoid.kinematic import _wrap

    assert wrap_deg(180.0 + 2e-14) == 180.0
    assert features_from_pose(Pose(1.0, 0.0, -3.7869622384042354e-16), (0.0, 0.0), (15.0, 0.0))[1] == 180.0
    assert _wrap(math.pi + 1e-16) == math.pi and -math.pi < _wrap(-math.pi) <= math.pi
