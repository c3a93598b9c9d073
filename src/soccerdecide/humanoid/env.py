"""Gymnasium environment `soccerdecide/GoBehindBall-v0`: walk behind the ball, facing the goal.

Actions: `Discrete(6)`, the skills of seed A's Table 1 (one per 20 ms cycle). Observations: the 8
features of seed A's Figure 3 from the robot's world model (float32 `Box`, clipped to its bounds).
Reward: 10 x the decrease in distance (m) to the point behind the ball, -0.01 per cycle, -1 per fall,
+10 on success. `terminated` on success (`referee.BehindBallGoal`, ground truth); `truncated` at
the timeout. `reset(seed=..., options={"ball": (x, y), "robot": (x, y, theta)})` places the scene.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from soccerdecide.humanoid.episode import DEFAULT_GOAL, DEFAULT_TIMEOUT_S
from soccerdecide.humanoid.features import N_FEATURES, features_from_state
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import N_SKILLS, SKILLS
from soccerdecide.humanoid.world import HumanoidWorld, State
from soccerdecide.humanoid.worlds import make_world

ENV_ID = "soccerdecide/GoBehindBall-v0"


class GoBehindBallEnv(gym.Env[np.ndarray, np.int64]):
    """Wraps a humanoid world (kinematic by default) as a Gymnasium env. See the module docstring."""

    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 50}

    def __init__(self, world: str | HumanoidWorld = "kinematic", profile: str = "t1", field: str = "simspark",
                 timeout_s: float = DEFAULT_TIMEOUT_S, goal: BehindBallGoal = DEFAULT_GOAL,
                 render_mode: str | None = None) -> None:
        self.world = make_world(world, profile, field) if isinstance(world, str) else world
        self.goal = goal
        self.timeout_s = float(timeout_s)
        self.render_mode = render_mode
        self._max_cycles = int(round(self.timeout_s / self.world.dt))
        fld = self.world.field
        reach = fld.diagonal() + 4.0 * fld.border
        xr, yr = fld.half_length + fld.border, fld.half_width + fld.border
        low = np.array([0.0, -180.0, -fld.half_length, -fld.half_width, -xr, -yr, -180.0, 0.0], dtype=np.float32)
        high = np.array([reach, 180.0, fld.half_length, fld.half_width, xr, yr, 180.0, reach], dtype=np.float32)
        self.observation_space = spaces.Box(low, high, shape=(N_FEATURES,), dtype=np.float32)
        self.action_space = spaces.Discrete(N_SKILLS)
        self._state: State | None = None
        self._dist = 0.0

    def _obs(self, state: State) -> np.ndarray:
        obs = np.asarray(features_from_state(state, self.world.field), dtype=np.float32)
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def _target_distance(self, state: State) -> float:
        tx, ty = self.goal.target(state.ball, self.world.field)
        return math.hypot(state.robot.x - tx, state.robot.y - ty)

    def _info(self, state: State, success: bool) -> dict[str, Any]:
        return {"success": success, "falls": state.falls, "fallen": state.fallen, "cycle": state.cycle,
                "time_s": state.time_s}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        world_seed = int(self.np_random.integers(0, 2**62))
        state = self.world.reset(world_seed, ball=options.get("ball"), robot=options.get("robot"))
        self._state = state
        self._dist = self._target_distance(state)
        return self._obs(state), self._info(state, False)

    def step(self, action):
        if self._state is None:
            raise RuntimeError("reset() the environment before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not in Discrete({N_SKILLS})")
        prev = self._state
        state = self.world.step(SKILLS[int(action)])
        self._state = state
        dist = self._target_distance(state)
        reward = 10.0 * (self._dist - dist) - 0.01 - 1.0 * (state.falls - prev.falls)
        self._dist = dist
        success = self.goal.reached(state, self.world.field)
        if success:
            reward += 10.0
        truncated = not success and state.cycle >= self._max_cycles
        return self._obs(state), float(reward), success, truncated, self._info(state, success)

    def close(self) -> None:
        self.world.close()


def register_env() -> None:
    """Register `soccerdecide/GoBehindBall-v0` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="soccerdecide.humanoid.env:GoBehindBallEnv")
