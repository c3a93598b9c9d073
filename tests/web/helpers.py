"""Shared helpers of the Trainer tests: a session in a temp data folder, an expert driving it."""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

from soccerdecide.humanoid.episode import DEFAULT_GOAL, run_episode
from soccerdecide.humanoid.field import get_field
from soccerdecide.humanoid.kinematic import KinematicWorld
from soccerdecide.humanoid.operators import get_operator_profile, make_controller, plan_skill
from soccerdecide.humanoid.profile import load_profile
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import Pose, State
from soccerdecide.web.session import TrainerConfig, TrainerSession, trial_placement, trial_placement_seed


def make_session(data_dir: Path, **kw) -> TrainerSession:
    data_dir.mkdir(parents=True, exist_ok=True)
    factory = kw.pop("world_factory", None)
    cfg = TrainerConfig(data_dir=data_dir, **kw)
    return TrainerSession(cfg) if factory is None else TrainerSession(cfg, world_factory=factory)


def falling_world_factory(name: str, profile: str, field: str) -> KinematicWorld:
    """A kinematic world whose robot falls often while walking (60 falls/min at full speed)."""
    prof = dataclasses.replace(load_profile(profile), base_rate_per_min=60.0, get_up_s=0.5)
    return KinematicWorld(profile=prof, field=field)


def files_under(root: Path) -> set[str]:
    out = set()
    for dirpath, _dirs, files in os.walk(root):
        for f in files:
            out.add(os.path.relpath(os.path.join(dirpath, f), root))
    return out


def quick_trial_index(seed: int, candidates: int = 60, field: str = "simspark") -> tuple[int, float]:
    """The trial of the list `seed` that the simulated expert finishes fastest (index, seconds)."""
    fld = get_field(field)
    world = KinematicWorld(field=fld)
    best = (-1, math.inf)
    for i in range(candidates):
        p = trial_placement(seed, i, fld)
        res = run_episode(world, make_controller("expert"), trial_placement_seed(seed, i),
                          ball=p.ball, robot=p.robot, timeout_s=60.0)
        if res.success and res.time_s < best[1]:
            best = (i, res.time_s)
    return best


EXPERT = get_operator_profile("expert")


def state_from_snapshot(snap: dict) -> State:
    """A humanoid State rebuilt from the page's `state` message (ground truth and world model)."""
    return State(cycle=snap["cycle"], time_s=snap["time_s"], robot=Pose(*snap["robot"]), ball=tuple(snap["ball"]),
                 fallen=snap["fallen"], falls=snap["falls"],
                 skill=None if snap["executed"] is None else Skill[snap["executed"]],
                 believed=Pose(*snap["believed"]), seen_ball=tuple(snap["seen_ball"]),
                 ball_seen=snap["ball_seen"], ball_seen_cycle=-1)


def expert_choice(snap: dict, current: Skill | None, field: str = "simspark") -> Skill:
    """What the simulated expert's planner would press now (no reaction delay, no mistakes)."""
    return plan_skill(state_from_snapshot(snap), get_field(field), DEFAULT_GOAL, EXPERT, current)

#: The base URL of TestClient requests: a loopback Host, as a browser on this machine sends it (the
#: apps refuse TestClient's default `testserver` host like any foreign Host header).
LOCAL = "http://127.0.0.1:8000"


def as_the_page_sends(message: dict, state: dict) -> dict:
    """A supervisor command as the page sends it: label/accept name the situation shown (`position`),
    undo the one whose label it reverts (`undo_situation`), unless the message names one itself."""
    if "situation" in message or message.get("type") not in ("label", "accept", "undo"):
        return message
    key = "undo_situation" if message["type"] == "undo" else "position"
    return {**message, "situation": state[key]}

#: The Trainer's WebSocket as TestClient must name it (its default host is `testserver` too).
LOCAL_WS = "ws://127.0.0.1:8000/ws"
