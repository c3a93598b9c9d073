"""The go-behind-the-ball task from ground truth: target point, 'straight' angle, success test.

The target is on the line from the opponent goal centre through the ball, `behind_distance` beyond
the ball (spec `humanoid.md`, Operators). An episode succeeds when the robot (not fallen) is within
`target_tolerance` of the target and faces the goal within `facing_tolerance_deg`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from soccerdecide.angles import wrap_rad
from soccerdecide.humanoid.features import wrap_deg
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.world import Pose, State

_DEG = 180.0 / math.pi


def behind_ball_point(ball: tuple[float, float], goal: tuple[float, float], behind_distance: float) -> tuple[float, float]:
    """The point `behind_distance` m beyond the ball on the line goal centre -> ball."""
    dx, dy = ball[0] - goal[0], ball[1] - goal[1]
    norm = math.hypot(dx, dy)
    if norm < 1e-9:  # ball on the goal centre: approach from the field side
        return (ball[0] - behind_distance, ball[1])
    return (ball[0] + behind_distance * dx / norm, ball[1] + behind_distance * dy / norm)


def straight_deg(pose: Pose | tuple[float, float, float], ball: tuple[float, float], goal: tuple[float, float]) -> float:
    """Seed A's 'straight': angle (deg, [0, 180]) between robot->ball and robot->goal."""
    a = math.atan2(ball[1] - pose[1], ball[0] - pose[0])
    b = math.atan2(goal[1] - pose[1], goal[0] - pose[0])
    d = abs(wrap_rad(a - b))
    return d * _DEG


def heading_error_deg(pose: Pose | tuple[float, float, float], point: tuple[float, float]) -> float:
    """Signed angle (deg, (-180, 180]) from the heading to the direction of `point`."""
    a = math.atan2(point[1] - pose[1], point[0] - pose[0]) - pose[2]
    return wrap_deg(a * _DEG)


@dataclass(frozen=True)
class BehindBallGoal:
    """Success test of the task (ground truth). Distances in m, angles in deg."""

    behind_distance: float = 0.3
    target_tolerance: float = 0.2
    facing_tolerance_deg: float = 15.0

    def target(self, ball: tuple[float, float], field: Field) -> tuple[float, float]:
        return behind_ball_point(ball, field.opp_goal, self.behind_distance)

    def reached(self, state: State, field: Field) -> bool:
        """True if the robot stands at the target point facing the opponent goal."""
        if state.fallen:
            return False
        tx, ty = self.target(state.ball, field)
        r = state.robot
        if math.hypot(r.x - tx, r.y - ty) > self.target_tolerance:
            return False
        return abs(heading_error_deg(r, field.opp_goal)) <= self.facing_tolerance_deg
