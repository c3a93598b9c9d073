"""What a driver intends: the go-behind-the-ball planner shared by the simulated people and the naive controller.

`plan(x, y, theta, ball, field, goal, precision, current)` answers the skill to press now for a pose
as the driver sees it (a person's perception, or ground truth for the hand-written controller):
target = the point `behind_distance` behind the ball on the line from the opponent goal centre through
the ball. If, seen from the ball, the robot is more than 45 degrees round from the target, it walks
round the ball on a circle of radius `clearance`; otherwise straight to the target: turn when the
waypoint is off the heading, walk forward when roughly facing it (hysteresis: keep walking until the
error exceeds `walk_cone_deg + hysteresis_deg`, keep turning until it falls below `walk_cone_deg -
hysteresis_deg`). Within `align_radius` of the target: turn to face the goal roughly, side- and
back-steps to the point, fine turn.

`Precision` is how precisely a driver asks the robot to do it (cones and tolerances); each simulated
person (`operators.OperatorProfile`) carries one. `operators.plan_skill(state, ...)` applies `plan` to
a State's ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from soccerdecide.humanoid.features import wrap_deg
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import Skill

_DEG = 180.0 / math.pi
_wrap_deg = wrap_deg


@dataclass(frozen=True)
class Precision:
    """Cones and tolerances of a driver. Angles deg, distances m."""

    walk_cone_deg: float
    hysteresis_deg: float
    align_radius: float = 0.4
    position_tolerance: float = 0.08
    facing_tolerance_deg: float = 8.0
    clearance: float = 0.6


def waypoint(x: float, y: float, ball: tuple[float, float], target: tuple[float, float],
             clearance: float, direct_deg: float = 45.0, step_deg: float = 60.0) -> tuple[float, float]:
    """Where to walk now: the target when approaching from behind the ball, else round the ball.

    Seen from the ball, if the robot's direction and the target's direction differ by more than
    `direct_deg`, the waypoint is on the circle of radius `clearance` round the ball, `step_deg`
    further round towards the target (the shorter way): the robot circles the ball without touching it.
    """
    bx, by = ball
    phi_r = math.atan2(y - by, x - bx)
    phi_t = math.atan2(target[1] - by, target[0] - bx)
    delta = math.pi - ((math.pi - (phi_t - phi_r)) % (2.0 * math.pi))
    if abs(delta) * _DEG <= direct_deg:
        return target
    step = min(abs(delta), step_deg / _DEG)
    a = phi_r + (step if delta > 0.0 else -step)
    return (bx + clearance * math.cos(a), by + clearance * math.sin(a))


def plan(x: float, y: float, th: float, ball: tuple[float, float], field: Field, goal: BehindBallGoal,
         prec: Precision, current: Skill | None) -> Skill:
    """The skill for a robot at (x, y, th rad) and a ball, with hysteresis around `current`."""
    target = goal.target(ball, field)
    dist = math.hypot(target[0] - x, target[1] - y)
    hyst = prec.hysteresis_deg
    if dist > prec.align_radius:
        wx, wy = waypoint(x, y, ball, target, prec.clearance)
        err = _wrap_deg(math.atan2(wy - y, wx - x) * _DEG - th * _DEG)
        if current is Skill.FORWARD_WALK:
            walk = abs(err) <= prec.walk_cone_deg + hyst
        elif current in (Skill.TURN_LEFT, Skill.TURN_RIGHT):
            walk = abs(err) <= max(1.0, prec.walk_cone_deg - hyst)
        else:
            walk = abs(err) <= prec.walk_cone_deg
        if walk:
            return Skill.FORWARD_WALK
        return Skill.TURN_LEFT if err > 0.0 else Skill.TURN_RIGHT
    # Final alignment: face the goal roughly, step sideways/back to the target, fine-turn.
    gx, gy = field.opp_goal
    gerr = _wrap_deg(math.atan2(gy - y, gx - x) * _DEG - th * _DEG)
    tol = prec.facing_tolerance_deg
    if abs(gerr) > 4.0 * tol:
        return Skill.TURN_LEFT if gerr > 0.0 else Skill.TURN_RIGHT
    c, s = math.cos(th), math.sin(th)
    dx, dy = target[0] - x, target[1] - y
    fwd, left = c * dx + s * dy, -s * dx + c * dy
    ptol = prec.position_tolerance
    keep = 0.5 * ptol  # hysteresis: keep stepping until well inside the tolerance
    if current is Skill.BACKWARD_WALK and fwd < -keep or fwd < -ptol:
        return Skill.BACKWARD_WALK
    if current is Skill.LEFT_WALK and left > keep or left > ptol:
        return Skill.LEFT_WALK
    if current is Skill.RIGHT_WALK and left < -keep or left < -ptol:
        return Skill.RIGHT_WALK
    if fwd > ptol and (current is not Skill.FORWARD_WALK or fwd > keep):
        return Skill.FORWARD_WALK
    if current in (Skill.TURN_LEFT, Skill.TURN_RIGHT):
        if abs(gerr) > 0.4 * tol:
            return Skill.TURN_LEFT if gerr > 0.0 else Skill.TURN_RIGHT
    elif abs(gerr) > tol:
        return Skill.TURN_LEFT if gerr > 0.0 else Skill.TURN_RIGHT
    return current if current is not None else Skill.FORWARD_WALK

