"""The engine's input sets: an engine meets exactly the columns it learned from, and the derived
robot-relative values mean what their names say."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.feature_sets import (
    FEATURE_SETS,
    check_feature_set,
    dataset_columns,
    feature_row,
    feature_set_of,
)
from soccerdecide.humanoid.features import FEATURE_NAMES, features_from_pose
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import State

GOAL = (15.0, 0.0)


def _state(pose, ball, skill=None):
    return State(0, 0.0, pose, ball, False, 0, skill, pose, ball, True, 0)


@settings(max_examples=60, deadline=None)
@given(x=st.floats(-14, 14), y=st.floats(-9, 9), th=st.floats(-math.pi, math.pi), bx=st.floats(-14, 14),
       by=st.floats(-9, 9), skill=st.sampled_from([None, *Skill]))
def test_engine_row_equals_the_logged_columns_for_every_set(x, y, th, bx, by, skill):
    pose, ball = (x, y, th), (bx, by)
    X8 = np.array([features_from_pose(pose, ball, GOAL)])
    label = -1 if skill is None else int(skill)
    for name, cols in FEATURE_SETS.items():
        live = feature_row(_state(pose, ball, skill), GOAL, cols)
        # the logged 'executing skill' of a row is the previous cycle's label: compare row 1 of a 2-row log
        logged = dataset_columns(np.vstack([X8, X8]), cols, GOAL, episodes=np.array([0, 0]),
                                 cycles=np.array([0, 1]), labels=np.array([label, 0]))[1]
        assert live.shape == (len(cols),), name
        np.testing.assert_allclose(live, logged, atol=1e-9, err_msg=name)


def test_ego_only_drops_the_field_coordinates():
    cols = FEATURE_SETS["ego-only"]
    assert not {"ball_x", "ball_y", "my_x", "my_y"} & set(cols)
    assert {"theta_to_opp_goal", "distance_to_target", "theta_to_target", "detour_angle"} <= set(cols)
    assert feature_set_of(cols) == "ego-only" and check_feature_set("ego-only") == cols


def test_target_in_the_robots_frame():
    # ball at (10, 0), goal (15, 0): the point behind the ball is (9.7, 0).
    facing_goal = feature_row(_state((8.7, 0.0, 0.0), (10.0, 0.0)), GOAL, FEATURE_SETS["ego-frame"])
    names = FEATURE_SETS["ego-frame"]
    ahead, left = facing_goal[names.index("target_ahead")], facing_goal[names.index("target_left")]
    assert ahead == pytest.approx(1.0) and left == pytest.approx(0.0, abs=1e-9)
    facing_up = feature_row(_state((8.7, 0.0, math.pi / 2), (10.0, 0.0)), GOAL, names)  # target on the right
    assert facing_up[names.index("target_ahead")] == pytest.approx(0.0, abs=1e-9)
    assert facing_up[names.index("target_left")] == pytest.approx(-1.0)
    assert facing_up[names.index("distance_to_target")] == pytest.approx(1.0)
    assert facing_up[names.index("theta_to_target")] == pytest.approx(-90.0)


def test_seed_set_is_the_eight_columns_and_unknown_sets_are_one_line_errors():
    assert FEATURE_SETS["seed"] == FEATURE_NAMES
    with pytest.raises(SoccerdecideError, match="unknown feature set 'polar'"):
        check_feature_set("polar")
    with pytest.raises(SoccerdecideError, match="model features do not match"):
        feature_set_of(("theta_to_ball", "distance_to_ball"))
