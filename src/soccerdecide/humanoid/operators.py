"""Who chooses the skill: simulated people at the Trainer, the hand-written controller, and engines.

A controller has `name`, `label`, `reset(seed, field)` and `act(state) -> Skill` (called once per
20 ms cycle). `FeatureController` turns any `decide(features) -> skill code` (e.g. a decision engine)
into a controller that sees only the robot's world model.

**Simulated people** (`ScriptedOperator` with an `OperatorProfile`) stand in for the people who drove
the robot in seed A's Trainer. Like them they watch the Trainer's field view (ground truth, with the
perception error of a person reading a screen), not the robot's world model, while the dataset
records the robot's world model. They are labelled "(simulated)" everywhere. A person, each cycle:

1. *perceives* the robot's position and heading with an error that wanders slowly (an Ornstein-
   Uhlenbeck process: `heading_sd_deg`, `position_sd_m`, correlation time `perception_tau_s`), and,
   with practice, *anticipates* where the robot will be when their key press takes effect
   (`anticipation` x their mean reaction time, from the motion they see);
2. asks the planner (`planner.plan`, with the person's `precision`) which key the situation calls
   for; while it is the key already pressed, nothing happens;
3. when it differs, *reacts*: the press follows after a choice reaction time drawn from an
   ex-Gaussian (`reaction_mu_s`, `reaction_sigma_s`, `reaction_tau_s`), with the key chosen when the
   change was noticed (the robot meanwhile keeps doing what it did: overshoot is real); with
   probability `hesitation_prob` the person first *hesitates* for an exponential time
   (`hesitation_mean_s`), looks again and presses only if a change is still needed;
4. *slips* with probability `slip_prob` per press: a neighbouring key of the Trainer's keyboard (W
   forward, Q / E turns, A / D side steps, S back) is hit instead; the planner then sees the wrong
   skill running and the person *corrects* it after another reaction;
5. while collecting data (`pauses=True`), presses **STOP** before a new action with probability
   `stop_prob`: STOP needs only a simple reaction (`STOP_REACTION`), the Trainer freezes the world and
   pauses logging while the person thinks, and the new key is chosen on the frozen scene (no world
   time passes, no rows are logged). In trials STOP ends the trial (seed A's timer), so people do
   not pause there (`OperatorSpec` builds them with `pauses=False`).

The first key of an episode is chosen before the clock starts (the Trainer's timer starts with the
first action), so it has no reaction time. Every random draw comes from one `random.Random` seeded
with the profile's name and the episode seed. docs/humanoid.md says which human factor each parameter
models and where its value comes from.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.features import N_FEATURES, features_from_state, wrap_deg
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.planner import Precision, plan, waypoint
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import Skill, parse_skill
from soccerdecide.humanoid.world import CYCLE_S, State

_DEG = 180.0 / math.pi


class Controller(Protocol):
    """Chooses one skill per cycle."""

    name: str
    label: str

    def reset(self, seed: int, field: Field) -> None: ...

    def act(self, state: State) -> Skill: ...


@dataclass(frozen=True)
class ExGaussian:
    """A response-time distribution: normal(mu, sigma) + exponential(tau), seconds (floor 0.1 s)."""

    mu: float
    sigma: float
    tau: float

    @property
    def mean(self) -> float:
        return self.mu + self.tau

    def draw(self, rng: random.Random) -> float:
        return max(0.1, rng.gauss(self.mu, self.sigma) + (rng.expovariate(1.0 / self.tau) if self.tau > 0 else 0.0))


#: Simple (one-key) visual reaction time, the same for everyone: pressing STOP needs no choice.
STOP_REACTION = ExGaussian(0.22, 0.03, 0.05)


@dataclass(frozen=True)
class OperatorProfile:
    """How a simulated person drives the robot at the Trainer (see the module docstring). s, deg, m."""

    name: str
    label: str
    precision: Precision
    reaction: ExGaussian
    anticipation: float
    heading_sd_deg: float
    position_sd_m: float
    perception_tau_s: float
    hesitation_prob: float
    hesitation_mean_s: float
    slip_prob: float
    stop_prob: float

    # the planner reads a profile's precision directly (plan_skill(state, field, goal, profile, ...))
    def __getattr__(self, item: str):
        if item in Precision.__dataclass_fields__:
            return getattr(self.precision, item)
        raise AttributeError(item)


OPERATOR_PROFILES: dict[str, OperatorProfile] = {
    "expert": OperatorProfile(
        "expert", "expert (simulated)", Precision(14.0, 8.0, 0.4, 0.08, 8.0, 0.6),
        reaction=ExGaussian(0.30, 0.04, 0.08), anticipation=0.8, heading_sd_deg=3.0, position_sd_m=0.03,
        perception_tau_s=0.5, hesitation_prob=0.05, hesitation_mean_s=0.3, slip_prob=0.01, stop_prob=0.1),
    "footballer": OperatorProfile(
        "footballer", "footballer (simulated)", Precision(22.0, 6.0, 0.45, 0.1, 10.0, 0.8),
        reaction=ExGaussian(0.36, 0.05, 0.12), anticipation=0.4, heading_sd_deg=4.0, position_sd_m=0.04,
        perception_tau_s=0.5, hesitation_prob=0.10, hesitation_mean_s=0.4, slip_prob=0.03, stop_prob=0.2),
    "regular": OperatorProfile(
        "regular", "regular person (simulated)", Precision(32.0, 4.0, 0.5, 0.12, 12.0, 1.0),
        reaction=ExGaussian(0.42, 0.06, 0.18), anticipation=0.1, heading_sd_deg=6.0, position_sd_m=0.06,
        perception_tau_s=0.5, hesitation_prob=0.20, hesitation_mean_s=0.6, slip_prob=0.05, stop_prob=0.3),
}
OPERATOR_NAMES: tuple[str, ...] = (*OPERATOR_PROFILES, "naive")

#: Keys next to each other on the Trainer's keyboard (W forward, Q/E turns, A/D side steps, S back).
NEIGHBOUR_KEYS: dict[Skill, tuple[Skill, ...]] = {
    Skill.FORWARD_WALK: (Skill.TURN_LEFT, Skill.TURN_RIGHT, Skill.BACKWARD_WALK),
    Skill.TURN_LEFT: (Skill.FORWARD_WALK, Skill.LEFT_WALK),
    Skill.TURN_RIGHT: (Skill.FORWARD_WALK, Skill.RIGHT_WALK),
    Skill.LEFT_WALK: (Skill.TURN_LEFT, Skill.BACKWARD_WALK),
    Skill.RIGHT_WALK: (Skill.TURN_RIGHT, Skill.BACKWARD_WALK),
    Skill.BACKWARD_WALK: (Skill.FORWARD_WALK, Skill.LEFT_WALK, Skill.RIGHT_WALK),
}

_wrap_deg = wrap_deg
_waypoint = waypoint


def plan_skill(state: State, field: Field, goal: BehindBallGoal, prof: OperatorProfile | Precision,
               current: Skill | None) -> Skill:
    """The planner's key for a State's ground truth (no perception error, no delay)."""
    x, y, th = state.robot
    return plan(x, y, th, state.ball, field, goal, getattr(prof, "precision", prof), current)


@dataclass
class OperatorStats:
    """What the person did in the current episode (for tests and docs)."""

    presses: int = 0
    slips: int = 0
    hesitations: int = 0
    cancelled: int = 0
    stops: int = 0
    reaction_s: list[float] = field(default_factory=list)


class ScriptedOperator:
    """A simulated person at the Trainer (see the module docstring)."""

    def __init__(self, profile: OperatorProfile | str = "expert", goal: BehindBallGoal | None = None, *,
                 pauses: bool = True) -> None:
        if isinstance(profile, str):
            profile = get_operator_profile(profile)
        self.profile = profile
        self.name = profile.name
        self.label = profile.label
        self.goal = goal or BehindBallGoal()
        self.pauses = pauses
        self._rng = random.Random(0)
        self._field: Field | None = None
        self._decay = math.exp(-CYCLE_S / profile.perception_tau_s) if profile.perception_tau_s > 0 else 0.0
        self._horizon = profile.anticipation * profile.reaction.mean
        self._reset_state()

    def _reset_state(self) -> None:
        self._current: Skill | None = None
        self._pending: tuple[int, str, Skill | None] | None = None  # (cycle, 'press' | 'look' | 'stop', key)
        self._err = [0.0, 0.0, 0.0]  # perception error: x (m), y (m), heading (deg)
        self._last_pose: tuple[float, float, float] | None = None
        self.stats = OperatorStats()

    def reset(self, seed: int, field: Field) -> None:
        self._rng = random.Random(f"operator:{self.name}:{int(seed)}")
        self._field = field
        self._reset_state()
        p = self.profile
        g = self._rng.gauss
        self._err = [g(0.0, p.position_sd_m), g(0.0, p.position_sd_m), g(0.0, p.heading_sd_deg)]

    # ---- perception ---------------------------------------------------------------------------------
    def _perceive(self, state: State) -> tuple[float, float, float]:
        """The pose as this person reads it off the screen, anticipated by their horizon."""
        p, err, a = self.profile, self._err, self._decay
        g = self._rng.gauss
        k = math.sqrt(1.0 - a * a)
        err[0] = a * err[0] + k * g(0.0, p.position_sd_m)
        err[1] = a * err[1] + k * g(0.0, p.position_sd_m)
        err[2] = a * err[2] + k * g(0.0, p.heading_sd_deg)
        x, y, th = state.robot
        last = self._last_pose
        self._last_pose = (x, y, th)
        if last is not None and self._horizon > 0.0 and not state.fallen:
            h = self._horizon / CYCLE_S
            x += (x - last[0]) * h
            y += (y - last[1]) * h
            th += math.remainder(th - last[2], 2.0 * math.pi) * h
        return x + err[0], y + err[1], th + err[2] / _DEG

    def _intended(self, state: State, pose: tuple[float, float, float]) -> Skill:
        return plan(pose[0], pose[1], pose[2], state.ball, self._field, self.goal, self.profile.precision,
                    self._current)

    def would_choose(self, state: State, running: Skill | None) -> Skill:
        """The key this person would choose for `state` while `running` is the skill being executed.

        A label, not a press: what they see (perception error and anticipation, as when driving) and
        what their planner makes of it, with no reaction time and no slip. DAgger asks this on the
        states an engine visits (`experiments.dagger`); `act` is not affected beyond the shared
        perception process (call one or the other in an episode, not both).
        """
        if self._field is None:
            raise RuntimeError("reset() the operator before would_choose()")
        pose = self._perceive(state)
        return plan(pose[0], pose[1], pose[2], state.ball, self._field, self.goal, self.profile.precision, running)

    # ---- acting -------------------------------------------------------------------------------------
    def _press(self, key: Skill) -> None:
        rng, p = self._rng, self.profile
        self.stats.presses += 1
        if rng.random() < p.slip_prob:
            key = rng.choice(NEIGHBOUR_KEYS[key])
            self.stats.slips += 1
        self._current = key

    def _cycles(self, seconds: float) -> int:
        return max(1, round(seconds / CYCLE_S))

    def act(self, state: State) -> Skill:
        if self._field is None:
            raise RuntimeError("reset() the operator before act()")
        pose = self._perceive(state)
        if self._current is None:  # the first key: chosen before the clock starts
            self._press(self._intended(state, pose))
            return self._current
        pending = self._pending
        if pending is not None:
            at, kind, key = pending
            if state.cycle < at:
                return self._current
            self._pending = None
            if kind == "press":
                self._press(key)
                return self._current
            want = self._intended(state, pose)  # after a hesitation or at STOP: look again
            if want is self._current:
                self.stats.cancelled += 1
            elif kind == "stop":
                self._press(want)  # chosen while the world is frozen: takes effect on this very cycle
            else:
                self._schedule(state, want, hesitate=False)
            return self._current
        want = self._intended(state, pose)
        if want is not self._current:
            self._schedule(state, want, hesitate=True)
        return self._current

    def _schedule(self, state: State, want: Skill, *, hesitate: bool) -> None:
        rng, p = self._rng, self.profile
        if hesitate and p.hesitation_prob > 0.0 and rng.random() < p.hesitation_prob:
            self.stats.hesitations += 1
            self._pending = (state.cycle + self._cycles(rng.expovariate(1.0 / p.hesitation_mean_s)), "look", None)
            return
        if self.pauses and p.stop_prob > 0.0 and rng.random() < p.stop_prob:
            self.stats.stops += 1
            t = STOP_REACTION.draw(rng)
            self.stats.reaction_s.append(t)
            self._pending = (state.cycle + self._cycles(t), "stop", None)
            return
        t = p.reaction.draw(rng)
        self.stats.reaction_s.append(t)
        self._pending = (state.cycle + self._cycles(t), "press", want)


class NaiveController:
    """The hand-written controller of seed A's "Delta3D 2011" row: plan, turn in place, walk, align.

    What a team writes by hand before learning anything: the planner of the simulated people
    (`planner.plan`: the point behind the ball, round the ball when it lies in the way, final
    alignment with side and back steps) applied strictly, turn-then-walk: it walks only when the
    waypoint is within `cone_deg` of the heading and turns in place until it is within half of it
    again; it decides every cycle from the robot's *world model* (believed pose, last seen ball), as
    a controller on the robot must, with no reaction time and no mistakes. Slow (it stops to turn)
    but it gets there.
    """

    name = "naive"
    label = "naive turn-then-walk"

    def __init__(self, cone_deg: float = 6.0, facing_tolerance_deg: float = 6.0, position_tolerance: float = 0.06,
                 clearance: float = 0.8, goal: BehindBallGoal | None = None) -> None:
        self.precision = Precision(walk_cone_deg=cone_deg, hysteresis_deg=cone_deg / 2.0, align_radius=0.35,
                                   position_tolerance=position_tolerance, facing_tolerance_deg=facing_tolerance_deg,
                                   clearance=clearance)
        self.goal = goal or BehindBallGoal()
        self._field: Field | None = None
        self._current: Skill | None = None

    @property
    def facing_tolerance_deg(self) -> float:
        return self.precision.facing_tolerance_deg

    def reset(self, seed: int, field: Field) -> None:
        self._field = field
        self._current = None

    def act(self, state: State) -> Skill:
        if self._field is None:
            raise RuntimeError("reset() the controller before act()")
        x, y, th = state.believed
        self._current = plan(x, y, th, state.seen_ball, self._field, self.goal, self.precision, self._current)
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


def make_controller(name: str, goal: BehindBallGoal | None = None, *, pauses: bool = True) -> Controller:
    """A controller by name: expert, footballer, regular (simulated people) or naive (hand-written).

    `pauses`: whether a simulated person may press STOP to think (collecting data: yes; trials: no).
    """
    if name == "naive":
        return NaiveController(goal=goal)
    return ScriptedOperator(get_operator_profile(name), goal, pauses=pauses)
