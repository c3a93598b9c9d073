"""The world interface every humanoid world implements (`kinematic` here, `mujoco` in `mujoco.py`).

A world is stepped in 20 ms cycles (50 Hz), one skill per cycle:

    world.reset(seed, ball=(x, y) | None, robot=(x, y, theta) | None) -> State
    world.step(skill) -> State

`reset` places ball and robot (given, or drawn from `seed` by `placements.draw_placement`, so two
worlds given the same seed start from the same placement) and seeds every random process of the world:
the same seed and the same skill sequence give the same states. Units: metres, radians in the field
frame (see `field.py`); features (degrees) are computed from a State by `features.py`.

A `State` holds two views of the same instant:
- ground truth (`robot`, `ball`, `fallen`, `falls`, `skill`), for the referee of a trial
  (`referee.py`) and for plots;
- the agent's world model (`believed`, `seen_ball`, `ball_seen`, `ball_seen_cycle`): what the robot
  believes from odometry, localisation and its camera. The features, and hence the datasets and the
  decision engines, only ever use the world model, as on a real robot.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol, runtime_checkable

from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.skills import Skill

#: Length of one agent cycle, s (rcsssmj and SimSpark agents run at 50 Hz).
CYCLE_S = 0.02


class Pose(NamedTuple):
    """A robot pose in the field frame: x, y in m, theta (heading) in rad, counter-clockwise from +x."""

    x: float
    y: float
    theta: float


@dataclass(slots=True)
class State:
    """One cycle of a world, as returned by `reset` (cycle 0) and `step`.

    Ground truth:
      cycle, time_s   cycles since reset and cycle * 0.02 s
      robot           true pose (Pose)
      ball            true ball position (x, y), m
      fallen          True while the robot lies or gets up (commands are ignored meanwhile)
      falls           falls since reset
      skill           the skill being executed this cycle (None before the first command and while fallen)
    World model (the agent's belief):
      believed        believed own pose (odometry corrected by localisation)
      seen_ball       last seen ball position (x, y) in the field frame (from the believed pose)
      ball_seen       True if the ball was seen in this cycle's vision
      ball_seen_cycle cycle of the last sighting (-1: never seen, seen_ball is the drop-ball announcement)
    """

    cycle: int
    time_s: float
    robot: Pose
    ball: tuple[float, float]
    fallen: bool
    falls: int
    skill: Skill | None
    believed: Pose
    seen_ball: tuple[float, float]
    ball_seen: bool
    ball_seen_cycle: int


@runtime_checkable
class HumanoidWorld(Protocol):
    """What a humanoid world offers (see the module docstring for the contract).

    Attributes: `name` ("kinematic", "mujoco"), `field` (its Field), `dt` (CYCLE_S), `state` (the last
    State returned, None before the first reset).
    """

    name: str
    field: Field
    dt: float

    @property
    def state(self) -> State | None: ...

    def reset(
        self,
        seed: int,
        ball: tuple[float, float] | None = None,
        robot: tuple[float, float, float] | None = None,
    ) -> State:
        """Start an episode: place ball and robot (drawn from `seed` when None), seed all randomness."""
        ...

    def step(self, skill: Skill | int) -> State:
        """Execute `skill` for one 20 ms cycle and return the new State (unknown skill: SoccerdecideError)."""
        ...

    def info(self) -> dict[str, Any]:
        """Provenance of the world: at least {"world": name, "field": field.name}, plus e.g. "profile"."""
        ...

    def throw_ball(self, vx: float, vy: float) -> None:
        """Give the ball a velocity (m/s, field frame) from the next cycle on (the Trainer's thrown drop);
        a world that cannot: SoccerdecideError."""
        ...

    def close(self) -> None:
        """Release resources (simulator processes, sockets). Safe to call twice."""
        ...
