"""The episode runner: one go-behind-the-ball episode of a controller in a world.

An episode starts from a placement (seeded or given) and ends when the robot stands behind the ball
facing the opponent goal (`referee.BehindBallGoal`, ground truth) or at the timeout. The runner is
shared by data collection, the Gymnasium env's tests and the trials of a later issue: it reports every
cycle to an optional `on_cycle(state, skill)` callback (the state the decision was made on, and the
skill chosen for the next cycle) and returns a summary.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from soccerdecide.humanoid.operators import Controller
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import HumanoidWorld, State

DEFAULT_TIMEOUT_S = 120.0
DEFAULT_GOAL = BehindBallGoal()


@dataclass
class EpisodeResult:
    """Summary of one episode. `trace` holds (state, skill) per cycle when asked for (keep_trace)."""

    seed: int
    success: bool
    cycles: int
    time_s: float
    falls: int
    action_changes: int
    start: State
    final: State
    trace: list[tuple[State, Skill]] = field(default_factory=list)


def run_episode(
    world: HumanoidWorld,
    controller: Controller,
    seed: int,
    *,
    ball: tuple[float, float] | None = None,
    robot: tuple[float, float, float] | None = None,
    goal: BehindBallGoal = DEFAULT_GOAL,
    timeout_s: float = DEFAULT_TIMEOUT_S,
    on_cycle: Callable[[State, Skill], None] | None = None,
    keep_trace: bool = False,
) -> EpisodeResult:
    """Run one episode; `seed` seeds the placement (when not given), the world and the controller."""
    state = world.reset(seed, ball=ball, robot=robot)
    start = state
    controller.reset(seed, world.field)
    max_cycles = int(round(timeout_s / world.dt))
    trace: list[tuple[State, Skill]] = []
    changes = 0
    last: Skill | None = None
    success = False
    reached = goal.reached
    fld = world.field
    while True:
        if reached(state, fld):
            success = True
            break
        if state.cycle >= max_cycles:
            break
        skill = controller.act(state)
        if last is not None and skill is not last:
            changes += 1
        last = skill
        if on_cycle is not None:
            on_cycle(state, skill)
        if keep_trace:
            trace.append((state, skill))
        state = world.step(skill)
    return EpisodeResult(seed=seed, success=success, cycles=state.cycle, time_s=state.time_s,
                         falls=state.falls, action_changes=changes, start=start, final=state, trace=trace)
