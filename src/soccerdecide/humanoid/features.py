"""The nine columns of seed A's Figure 3, computed from a State's world model, and the dataset schema.

Columns, in order: distance_to_ball (m), theta_to_ball (deg), ball_x, ball_y, my_x, my_y (m, field
frame), theta_to_opp_goal (deg), distance_to_opp_goal (m), current_skill (label "0".."5").
Angles are relative to the body heading, counter-clockwise positive, in (-180, 180].
Bookkeeping columns (not features): episode, cycle, time_s, operator, world.

Only the world model is used (believed pose, last seen ball), never ground truth: a decision engine
on a real robot sees the same thing.
"""

from __future__ import annotations

import math

from soccerdecide.angles import wrap_deg_incl_180 as wrap_deg  # (-180, 180], seed A's features
from soccerdecide.data import Bookkeeping, Feature, Schema
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES
from soccerdecide.humanoid.world import Pose, State

FEATURES: tuple[Feature, ...] = (
    Feature("distance_to_ball", "m", "distance from the robot to the ball (world model)"),
    Feature("theta_to_ball", "deg", "ball direction relative to the body heading, (-180, 180]"),
    Feature("ball_x", "m", "ball x in the field frame (last seen)"),
    Feature("ball_y", "m", "ball y in the field frame (last seen)"),
    Feature("my_x", "m", "robot x in the field frame (believed)"),
    Feature("my_y", "m", "robot y in the field frame (believed)"),
    Feature("theta_to_opp_goal", "deg", "opponent goal centre direction relative to the body heading, (-180, 180]"),
    Feature("distance_to_opp_goal", "m", "distance from the robot to the opponent goal centre"),
)
FEATURE_NAMES: tuple[str, ...] = tuple(f.name for f in FEATURES)
N_FEATURES = len(FEATURES)
LABEL = "current_skill"
BOOKKEEPING: tuple[Bookkeeping, ...] = (
    Bookkeeping("episode", "int"),
    Bookkeeping("cycle", "int"),
    Bookkeeping("time_s", "float", "s"),
    Bookkeeping("operator", "str"),
    Bookkeeping("world", "str"),
)
BOOKKEEPING_NAMES: tuple[str, ...] = tuple(b.name for b in BOOKKEEPING)

_DEG = 180.0 / math.pi


def features_from_pose(pose: Pose, ball: tuple[float, float], goal: tuple[float, float]) -> tuple[float, ...]:
    """The 8 feature values for a robot `pose` (rad), a `ball` position and the opponent `goal` centre."""
    x, y, theta = pose
    bx, by = ball
    gx, gy = goal
    heading = theta * _DEG
    dbx, dby = bx - x, by - y
    dgx, dgy = gx - x, gy - y
    return (
        math.hypot(dbx, dby),
        wrap_deg(math.atan2(dby, dbx) * _DEG - heading),
        bx,
        by,
        x,
        y,
        wrap_deg(math.atan2(dgy, dgx) * _DEG - heading),
        math.hypot(dgx, dgy),
    )


def features_from_state(state: State, field: Field) -> tuple[float, ...]:
    """The 8 feature values of a State, from its world model (believed pose, last seen ball)."""
    return features_from_pose(state.believed, state.seen_ball, field.opp_goal)


def humanoid_schema() -> Schema:
    """The dataset schema of seed A: 8 features, label current_skill ("0".."5"), bookkeeping columns."""
    return Schema(
        features=FEATURES,
        label=LABEL,
        classes=tuple(str(i) for i in range(N_SKILLS)),
        class_names=SKILL_NAMES,
        bookkeeping=BOOKKEEPING,
        allow_nan=False,
        name="humanoid-go-behind-ball",
    )
