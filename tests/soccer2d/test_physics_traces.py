"""Replay the real rcssserver 19.0.0 noise-free traces and compare every printed number (%.6g)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.server.physics import Physics

from ..shared_paths import SHARED

TRACES = SHARED / "rcss2d" / "physics"


def g6(value: float) -> str:
    return format(value, ".6g")


def _setup(header: dict) -> Physics:
    sp = ServerParams(ball_rand=0.0, player_rand=0.0, kick_rand=0.0)
    phys = Physics(sp, [default_player_type(sp)], noise=False)
    phys.enabled[:] = False
    phys.enabled[0] = True
    phys.playmode = "play_on"
    for cmd in header["setup_before_kick_off"]["player"]:
        x, y = map(float, re.findall(r"-?[\d.]+", cmd))
        phys.place_player(0, x, y)
    for cmd in header["setup_before_kick_off"]["trainer"]:
        if cmd.startswith("(move (ball)"):
            x, y = map(float, re.findall(r"-?[\d.]+", cmd)[:2])
            phys.place_ball(x, y)
    return phys


def _apply(phys: Physics, row: dict) -> None:
    for cmd in row["trainer_cmds"]:
        nums = [float(v) for v in re.findall(r"-?[\d.]+", cmd)]
        x, y = nums[0], nums[1]
        vx, vy = (nums[3], nums[4]) if len(nums) >= 5 else (0.0, 0.0)
        phys.place_ball(x, y, vx, vy)
    for cmd in row["player_cmds"]:
        name, *args = cmd.strip("()").split()
        getattr(phys, name)(0, *map(float, args))


def _observed(phys: Physics) -> dict:
    b, p = phys.ball_pos, phys.pos[0]
    return {
        "ball": {"x": b[0], "y": b[1], "vx": phys.ball_vel[0], "vy": phys.ball_vel[1]},
        "player": {"x": p[0], "y": p[1], "vx": phys.vel[0, 0], "vy": phys.vel[0, 1],
                   "body": np.degrees(phys.body[0]), "neck": np.degrees(phys.neck[0]),
                   "stamina": phys.stamina[0], "effort": phys.effort[0], "recovery": phys.recovery[0],
                   "capacity": phys.capacity[0]},
    }


@pytest.mark.parametrize("name", ["ball_roll_2_1", "dash_100", "kick_d04_100_0"])
def test_real_trace_reproduced_number_for_number(name: str) -> None:
    lines = (TRACES / f"{name}.jsonl").read_text().splitlines()
    header, rows = json.loads(lines[0]), [json.loads(x) for x in lines[1:]]
    phys = _setup(header)
    compared = 0
    for row in rows:
        got = _observed(phys)
        for group in ("ball", "player"):
            for key, want in row[group].items():
                assert g6(got[group][key]) == g6(want), (name, row["t"], group, key, got[group][key], want)
                compared += 1
        _apply(phys, row)
        phys.reset_command_flags()
        phys.inc_objects()
        phys.update_stamina()
    assert compared > 300
