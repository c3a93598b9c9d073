"""Who chooses the skill: scripted operators (simulated humans) and the naive baseline controller.

A controller has `name`, `label`, `reset(seed, field)` and `act(state) -> Skill` (called once per
20 ms cycle). `FeatureController` turns any `decide(features) -> skill code` (e.g. a decision engine)
into a controller that sees only the robot's world model. Scripted operators stand in for the people who drove the robot in seed A's Trainer; like
them they watch the scene (ground truth), not the robot's world model, while the dataset records the
robot's world model. They are labelled "(simulated)" everywhere.

`plan_skill` is the planner: go to the point behind the ball (on the line from the opponent goal
centre through the ball, `behind_distance` beyond it), detouring around the ball when it lies in the
way; turn when the waypoint is off the heading, walk forward when roughly facing it; near the target
use side and back steps for the final alignment, then turn to face the goal with the ball in front.

Human-likeness (`OperatorProfile`): a decision only every reaction interval (drawn uniformly from
`reaction_s`), hysteresis on the heading thresholds (keep walking until the error exceeds
`walk_cone_deg + hysteresis_deg`, keep turning until it falls below `walk_cone_deg - hysteresis_deg`),
and occasional wrong choices (probability `mistake_prob` per decision: a random other skill).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.features import N_FEATURES, features_from_state, wrap_deg
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import SKILLS, Skill, parse_skill
from soccerdecide.humanoid.world import CYCLE_S, State

_DEG = 180.0 / math.pi


class Controller(Protocol):
    """Chooses one skill per cycle."""

    name: str
    label: str

    def reset(self, seed: int, field: Field) -> None: ...

    def act(self, state: State) -> Skill: ...


@dataclass(frozen=True)
class OperatorProfile:
    """How a simulated person drives the robot. Angles in deg, times in s, distances in m."""

    name: str
    label: str
    reaction_s: tuple[float, float]
    hysteresis_deg: float
    mistake_prob: float
    walk_cone_deg: float
    align_radius: float = 0.4
    position_tolerance: float = 0.08
    facing_tolerance_deg: float = 8.0
    clearance: float = 0.6


OPERATOR_PROFILES: dict[str, OperatorProfile] = {
    "expert": OperatorProfile("expert", "expert (simulated)", (0.15, 0.30), 8.0, 0.01, 14.0),
    "footballer": OperatorProfile("footballer", "footballer (simulated)", (0.25, 0.50), 6.0, 0.04, 22.0,
                                  align_radius=0.45, position_tolerance=0.1, facing_tolerance_deg=10.0,
                                  clearance=0.8),
    "regular": OperatorProfile("regular", "regular person (simulated)", (0.40, 0.80), 4.0, 0.08, 32.0,
                               align_radius=0.5, position_tolerance=0.12, facing_tolerance_deg=12.0,
                               clearance=1.0),
}
OPERATOR_NAMES: tuple[str, ...] = (*OPERATOR_PROFILES, "naive")


_wrap_deg = wrap_deg


def _waypoint(x: float, y: float, ball: tuple[float, float], target: tuple[float, float],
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


def plan_skill(state: State, field: Field, goal: BehindBallGoal, prof: OperatorProfile,
               current: Skill | None) -> Skill:
    """The planner's skill for this state (ground truth), with hysteresis around `current`."""
    x, y, th = state.robot
    target = goal.target(state.ball, field)
    dist = math.hypot(target[0] - x, target[1] - y)
    hyst = prof.hysteresis_deg
    if dist > prof.align_radius:
        wx, wy = _waypoint(x, y, state.ball, target, prof.clearance)
        err = _wrap_deg(math.atan2(wy - y, wx - x) * _DEG - th * _DEG)
        if current is Skill.FORWARD_WALK:
            walk = abs(err) <= prof.walk_cone_deg + hyst
        elif current in (Skill.TURN_LEFT, Skill.TURN_RIGHT):
            walk = abs(err) <= max(1.0, prof.walk_cone_deg - hyst)
        else:
            walk = abs(err) <= prof.walk_cone_deg
        if walk:
            return Skill.FORWARD_WALK
        return Skill.TURN_LEFT if err > 0.0 else Skill.TURN_RIGHT
    # Final alignment: face the goal roughly, step sideways/back to the target, fine-turn.
    gx, gy = field.opp_goal
    gerr = _wrap_deg(math.atan2(gy - y, gx - x) * _DEG - th * _DEG)
    tol = prof.facing_tolerance_deg
    if abs(gerr) > 4.0 * tol:
        return Skill.TURN_LEFT if gerr > 0.0 else Skill.TURN_RIGHT
    c, s = math.cos(th), math.sin(th)
    dx, dy = target[0] - x, target[1] - y
    fwd, left = c * dx + s * dy, -s * dx + c * dy
    ptol = prof.position_tolerance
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


class ScriptedOperator:
    """A simulated person driving the planner with reaction intervals, hysteresis and mistakes."""

    def __init__(self, profile: OperatorProfile | str = "expert", goal: BehindBallGoal | None = None) -> None:
        if isinstance(profile, str):
            profile = get_operator_profile(profile)
        self.profile = profile
        self.name = profile.name
        self.label = profile.label
        self.goal = goal or BehindBallGoal()
        self._rng = random.Random(0)
        self._field: Field | None = None
        self._current: Skill | None = None
        self._next_decision = 0

    def reset(self, seed: int, field: Field) -> None:
        self._rng = random.Random(f"operator:{self.name}:{int(seed)}")
        self._field = field
        self._current = None
        self._next_decision = 0

    def act(self, state: State) -> Skill:
        if self._field is None:
            raise RuntimeError("reset() the operator before act()")
        if state.cycle >= self._next_decision or self._current is None:
            rng = self._rng
            lo, hi = self.profile.reaction_s
            self._next_decision = state.cycle + max(1, round(rng.uniform(lo, hi) / CYCLE_S))
            choice = plan_skill(state, self._field, self.goal, self.profile, self._current)
            if rng.random() < self.profile.mistake_prob:
                choice = rng.choice([s for s in SKILLS if s is not choice])
            self._current = choice
        return self._current


class NaiveController:
    """The naive baseline: turn until facing the ball, walk to it, then turn to face the goal and walk on.

    Stands in for the earlier hand-written controller of seed A's Delta3D 2011 row. Decides every cycle.
    """

    name = "naive"
    label = "naive turn-then-walk"

    def __init__(self, reach_radius: float = 0.45, cone_deg: float = 10.0, facing_tolerance_deg: float = 8.0) -> None:
        self.reach_radius = reach_radius
        self.cone_deg = cone_deg
        self.facing_tolerance_deg = facing_tolerance_deg
        self._field: Field | None = None
        self._current: Skill = Skill.FORWARD_WALK
        self._at_ball = False

    def reset(self, seed: int, field: Field) -> None:
        self._field = field
        self._current = Skill.FORWARD_WALK
        self._at_ball = False

    def act(self, state: State) -> Skill:
        if self._field is None:
            raise RuntimeError("reset() the controller before act()")
        x, y, th = state.robot
        bx, by = state.ball
        at_ball = self._at_ball
        reach = self.reach_radius * (1.6 if at_ball else 1.0)  # hysteresis between the two phases
        if math.hypot(bx - x, by - y) > reach:
            self._at_ball = False
            err = _wrap_deg(math.atan2(by - y, bx - x) * _DEG - th * _DEG)
            cone = self.cone_deg * (2.0 if self._current is Skill.FORWARD_WALK else 1.0)
            if abs(err) <= cone:
                self._current = Skill.FORWARD_WALK
            else:
                self._current = Skill.TURN_LEFT if err > 0.0 else Skill.TURN_RIGHT
            return self._current
        self._at_ball = True
        gx, gy = self._field.opp_goal
        gerr = _wrap_deg(math.atan2(gy - y, gx - x) * _DEG - th * _DEG)
        tol = self.facing_tolerance_deg * (2.0 if self._current is Skill.FORWARD_WALK else 1.0)
        if abs(gerr) <= tol:
            self._current = Skill.FORWARD_WALK
        else:
            self._current = Skill.TURN_LEFT if gerr > 0.0 else Skill.TURN_RIGHT
        return self._current


class FeatureController:
    """A decision engine as a controller: `decide(features) -> skill code` consulted every cycle.

    `features` is a float64 array of the 8 features (seed A's Figure 3 order) from the robot's world
    model, exactly what a collected dataset holds; `decide` may be a `DecisionEngine.decide` or any
    callable (the humanoid package does not import the engine).
    """

    def __init__(self, decide: Callable[[np.ndarray], int], name: str = "engine", label: str = "decision engine") -> None:
        self.decide = decide
        self.name = name
        self.label = label
        self._field: Field | None = None

    def reset(self, seed: int, field: Field) -> None:
        self._field = field

    def act(self, state: State) -> Skill:
        if self._field is None:
            raise RuntimeError("reset() the controller before act()")
        x = np.fromiter(features_from_state(state, self._field), dtype=np.float64, count=N_FEATURES)
        return parse_skill(self.decide(x))


def get_operator_profile(name: str) -> OperatorProfile:
    try:
        return OPERATOR_PROFILES[name]
    except KeyError:
        raise SoccerdecideError(f"unknown operator '{name}' (expected one of: {', '.join(OPERATOR_NAMES)})") from None


def make_controller(name: str, goal: BehindBallGoal | None = None) -> Controller:
    """A controller by name: expert, footballer, regular (simulated operators) or naive."""
    if name == "naive":
        return NaiveController()
    return ScriptedOperator(get_operator_profile(name), goal)
