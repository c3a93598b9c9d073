"""Gymnasium environment `soccerdecide/GoBehindBall-v0`: walk behind the ball, facing the goal.

Actions: `Discrete(6)`, the skills of seed A's Table 1 (one per 20 ms cycle). Observations: the 8
features of seed A's Figure 3 from the robot's world model (float32 `Box`, clipped to its bounds).
Reward: 10 x the decrease in distance (m) to the point behind the ball, -0.01 per cycle, -1 per fall,
+10 on success. `terminated` on success (`referee.BehindBallGoal`, ground truth); `truncated` at
the timeout (registered as `max_episode_steps` too). `reset(seed=..., options={"ball": (x, y),
"robot": (x, y, theta)})` places the scene. `render_mode="rgb_array"` gives a top view of the
field (green pitch, white lines, the ball, the robot with its heading, the target behind the
ball) as an (H, W, 3) uint8 array, drawn with numpy alone.

`import soccerdecide` registers the env (see `soccerdecide._gym_hook`: at once if Gymnasium is
already imported, else when it is), so `gym.make(ENV_ID)` needs no other import.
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

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, world: str | HumanoidWorld = "kinematic", profile: str = "t1", field: str = "simspark",
                 timeout_s: float = DEFAULT_TIMEOUT_S, goal: BehindBallGoal = DEFAULT_GOAL,
                 render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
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

    def render(self) -> np.ndarray | None:
        """The top view as an RGB array (render_mode "rgb_array"); None without a render mode."""
        if self.render_mode is None:
            return None
        if self._state is None:
            raise RuntimeError("reset() the environment before render()")
        return top_view(self._state, self.world.field, self.goal.target(self._state.ball, self.world.field))

    def close(self) -> None:
        self.world.close()


PIXELS_PER_M = 20


def top_view(state: State, fld, target: tuple[float, float], scale: int = PIXELS_PER_M) -> np.ndarray:
    """Field, ball, robot and target drawn into an (H, W, 3) uint8 image (x to the right, y up)."""
    xr, yr = fld.half_length + fld.border, fld.half_width + fld.border
    w, h = int(round(2 * xr * scale)), int(round(2 * yr * scale))
    img = np.empty((h, w, 3), dtype=np.uint8)
    img[:] = (34, 110, 34)
    cols = (np.arange(w) + 0.5) / scale - xr  # x of each pixel column
    rows = yr - (np.arange(h) + 0.5) / scale  # y of each pixel row
    X, Y = np.meshgrid(cols, rows)
    line = 0.06
    on_lines = ((np.abs(np.abs(X) - fld.half_length) < line) & (np.abs(Y) <= fld.half_width + line)) | (
        (np.abs(np.abs(Y) - fld.half_width) < line) & (np.abs(X) <= fld.half_length + line)) | (
        (np.abs(X) < line) & (np.abs(Y) <= fld.half_width))
    img[on_lines] = (235, 235, 235)
    goal = (np.abs(np.abs(X) - fld.half_length - 0.3) < 0.3) & (np.abs(Y) <= fld.goal_width / 2)
    img[goal] = (200, 200, 60)

    def disc(x: float, y: float, r: float, color: tuple[int, int, int]) -> None:
        img[(X - x) ** 2 + (Y - y) ** 2 <= r * r] = color

    tx, ty = target
    cross = ((np.abs(X - tx) < 0.05) | (np.abs(Y - ty) < 0.05)) & (np.abs(X - tx) < 0.3) & (np.abs(Y - ty) < 0.3)
    img[cross] = (255, 255, 0)
    bx, by = state.ball
    disc(bx, by, 0.15, (255, 140, 0))
    rx, ry, th = state.robot.x, state.robot.y, state.robot.theta
    disc(rx, ry, 0.3, (200, 30, 30) if state.fallen else (30, 60, 200))
    for k in np.linspace(0.0, 0.55, 12):
        disc(rx + k * math.cos(th), ry + k * math.sin(th), 0.06, (255, 255, 255))
    return img


MAX_EPISODE_STEPS = int(round(DEFAULT_TIMEOUT_S / 0.02))  # the default timeout, in 20 ms cycles


def register_env() -> None:
    """Register `soccerdecide/GoBehindBall-v0` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="soccerdecide.humanoid.env:GoBehindBallEnv",
                     max_episode_steps=MAX_EPISODE_STEPS)


register_env()  # so that `import soccerdecide.humanoid.env` alone (Gymnasium not yet imported) registers too
