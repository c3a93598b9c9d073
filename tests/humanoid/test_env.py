"""The Gymnasium env soccerdecide/GoBehindBall-v0."""

from __future__ import annotations

import math
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import soccerdecide.humanoid  # noqa: F401  (registers the env)
from soccerdecide.humanoid.env import ENV_ID, GoBehindBallEnv
from soccerdecide.humanoid.field import SIMSPARK_2012
from soccerdecide.humanoid.referee import BehindBallGoal

from .conftest import T1_ESTIMATED


def test_check_env_passes():
    env = GoBehindBallEnv()
    check_env(env, skip_render_check=True)
    env.close()
    env = GoBehindBallEnv(render_mode="rgb_array")
    check_env(env)  # the render check too
    env.close()


def test_rgb_array_render_shows_the_scene():
    env = GoBehindBallEnv(render_mode="rgb_array")
    env.reset(seed=0, options={"ball": (5.0, 0.0), "robot": (0.0, 0.0, 0.0)})
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    fld = env.world.field
    h, w = img.shape[:2]
    assert (w, h) == (round(2 * (fld.half_length + fld.border) * 20), round(2 * (fld.half_width + fld.border) * 20))
    colours = {tuple(c) for c in img.reshape(-1, 3)}
    assert {(255, 140, 0), (30, 60, 200), (235, 235, 235)} <= colours  # ball, robot, lines
    assert GoBehindBallEnv().render() is None
    with pytest.raises(ValueError, match="render_mode must be None or one of"):
        GoBehindBallEnv(render_mode="human")


@pytest.mark.parametrize("order", ["soccerdecide first", "gymnasium first"])
def test_import_soccerdecide_registers_the_env_with_its_time_limit(order):
    import subprocess
    import sys

    imports = "import soccerdecide; import gymnasium as gym" if order == "soccerdecide first" else \
        "import gymnasium as gym; import soccerdecide"
    code = f"{imports}; e = gym.make('{ENV_ID}'); print(e.spec.max_episode_steps)"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert out.strip() == "6000"  # the 120 s timeout in 20 ms cycles


def test_registered_and_spaces():
    env = gym.make(ENV_ID)
    assert env.action_space == gym.spaces.Discrete(6)
    assert env.observation_space.shape == (8,) and env.observation_space.dtype == np.float32
    obs, info = env.reset(seed=4)
    assert env.observation_space.contains(obs) and info["cycle"] == 0
    env.close()
    # The module:id form works without importing the package first.
    gym.make(f"soccerdecide.humanoid:{ENV_ID}").close()


def test_reset_is_deterministic_and_options_place_the_scene():
    env = GoBehindBallEnv(profile=T1_ESTIMATED)  # noise-free sightings (the calibrated t1 has 0.16 %)
    a, _ = env.reset(seed=9)
    b, _ = env.reset(seed=9)
    assert np.array_equal(a, b)
    obs, _ = env.reset(seed=0, options={"ball": (5.0, 0.0), "robot": (0.0, 0.0, 0.0)})
    assert obs[0] == pytest.approx(5.0) and obs[1] == pytest.approx(0.0)
    assert obs[6] == pytest.approx(0.0) and obs[7] == pytest.approx(15.0)


def test_success_terminates_with_bonus():
    env = GoBehindBallEnv()
    goal = BehindBallGoal()
    tx, ty = goal.target((5.0, 2.0), SIMSPARK_2012)
    heading = math.atan2(0.0 - ty, 15.0 - tx)
    env.reset(seed=0, options={"ball": (5.0, 2.0), "robot": (tx, ty, heading)})
    _, reward, terminated, truncated, info = env.step(1)
    assert terminated and not truncated and info["success"] and reward > 9.0


def test_timeout_truncates():
    env = GoBehindBallEnv(timeout_s=0.1)
    env.reset(seed=0, options={"ball": (5.0, 0.0), "robot": (0.0, 0.0, math.pi)})
    results = [env.step(1) for _ in range(5)]
    assert [r[3] for r in results] == [False] * 4 + [True]
    assert not any(r[2] for r in results)


def test_walking_to_the_target_is_rewarded():
    env = GoBehindBallEnv()
    env.reset(seed=0, options={"ball": (5.0, 0.0), "robot": (0.0, 0.0, 0.0)})
    forward = sum(env.step(0)[1] for _ in range(100))
    env.reset(seed=0, options={"ball": (5.0, 0.0), "robot": (0.0, 0.0, 0.0)})
    backward = sum(env.step(5)[1] for _ in range(100))
    assert forward > 0 > backward
    with pytest.raises(ValueError):
        env.step(6)


@pytest.mark.parametrize("imports", ["import soccerdecide.humanoid.env, gymnasium as gym",
                                     "import soccerdecide, gymnasium as gym",
                                     "import gymnasium as gym, soccerdecide",
                                     "import gymnasium as gym; import soccerdecide.humanoid.env"])
def test_the_env_is_registered_whatever_is_imported_first(imports):
    # `import soccerdecide.humanoid.env` alone used to fail: Gymnasium's import hook re-imported env.py
    code = f"{imports}; print('soccerdecide/GoBehindBall-v0' in gym.registry)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "True", out.stderr[-500:]
