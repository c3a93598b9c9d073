"""Fresh noise-free traces from the real rcssserver 19, replayed in our physics at the printed precision.

Each test records its trace now (`rcss_trace.py`, inside `unshare --net`), then replays the same
commands in `Physics` and compares every value the server prints (%.6g) every cycle. The situations
are the ones the shared traces do not cover and that issue 24 names: dashes the player cannot pay
(server 19's two legs then push unequally and the body turns), backward dashes (exact zeros, no
residues), side dashes at several angles. Under CI a missing stack fails; elsewhere it skips.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from soccerdecide.soccer2d.server.commands import parse_command
from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.team.rcss.stack import namespace_prefix

SCRIPTS = {
    "exhausted_dash": {"options": ["server::stamina_max=300"], "start": [-10, 5],
                       "script": [["(dash 100)"]] * 30 + [[]] * 5},
    "back_and_side_dash": {"options": ["server::min_dash_power=-100"], "start": [0, -5],
                           "script": [["(dash -100)"]] * 4 + [["(dash 100 90)"]] * 3 + [["(dash 80 -45)"]] * 3
                           + [["(dash 100 180)"]] * 3 + [["(dash 50 135)"]] * 2 + [["(dash -60 30)"]] * 2
                           + [["(turn 40)"], ["(dash 100 -90)"], ["(dash 100 -170)"]] + [[]] * 4},
}


def g6(value: float) -> str:
    return format(value, ".6g")


def replay(header: dict, rows: list[dict]) -> int:
    sp = ServerParams(ball_rand=0.0, player_rand=0.0, kick_rand=0.0)
    sp.apply_options(header["server_options"])
    phys = Physics(sp, [default_player_type(sp)], noise=False)
    phys.two_legs = True
    phys.enabled[:] = False
    phys.enabled[0] = True
    phys.playmode = "play_on"
    phys.place_player(0, float(header["start"][0]), float(header["start"][1]), body_deg=0.0)
    phys.place_ball(30.0, -30.0)
    compared = 0
    for row in rows:
        got = {"x": phys.pos[0, 0], "y": phys.pos[0, 1], "vx": phys.vel[0, 0], "vy": phys.vel[0, 1],
               "body": math.degrees(phys.body[0]), "neck": 0.0,
               "stamina": phys.stamina[0], "effort": phys.effort[0], "recovery": phys.recovery[0],
               "capacity": phys.capacity[0]}
        for key, want in row["player"].items():
            assert g6(got[key]) == g6(want), (header["name"], row["t"], key, got[key], want, row["fullstate"])
            compared += 1
        for cmd in row.get("player_cmds", []):
            name, args = parse_command(cmd)
            getattr(phys, name)(0, *args)
        phys.reset_command_flags()
        phys.inc_objects()
        phys.update_stamina()
    return compared


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_fresh_real_trace_replayed_number_for_number(real_stack, tmp_path, name):
    spec = {"name": name, "rcssserver": str(real_stack.rcssserver), **SCRIPTS[name]}
    spec_path, out = tmp_path / "spec.json", tmp_path / f"{name}.jsonl"
    spec_path.write_text(json.dumps(spec))
    proc = subprocess.run(namespace_prefix() + [sys.executable, "-m", "tests.serverudp.rcss_trace", str(spec_path),
                                                str(out)], env=real_stack.env(), capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0 and out.is_file(), proc.stderr[-2000:]
    lines = out.read_text().splitlines()
    header, rows = json.loads(lines[0]), [json.loads(x) for x in lines[1:]]
    assert len(rows) >= len(SCRIPTS[name]["script"])
    assert replay(header, rows) >= 10 * len(SCRIPTS[name]["script"])


@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_stored_real_trace_replayed_number_for_number(name):
    """The same traces as recorded once (tests/serverudp/traces/, by the test above): no stack needed."""
    lines = (Path(__file__).parent / "traces" / f"{name}.jsonl").read_text().splitlines()
    header, rows = json.loads(lines[0]), [json.loads(x) for x in lines[1:]]
    assert replay(header, rows) >= 10 * len(SCRIPTS[name]["script"])
