"""Record a noise-free trace from the real rcssserver 19: one player, scripted commands, exact states.

`python -m tests.serverudp.rcss_trace SPEC.json OUT.jsonl` (inside `unshare --net`; the test starts it
so): brings loopback up, starts the server (synch mode, noise off, `server::fullstate_l=true`, the
spec's extra options), connects a v19 player and the trainer, moves the player to the spec's start,
changes to play_on, then each cycle sends the spec's commands and records the player's `fullstate`
(position, velocity, body, neck, stamina, effort, recovery, capacity). Written for issue 24's fixes
(exhausted dash, backward and side dashes); the replay is test_real_traces.py.
"""

from __future__ import annotations

import json
import os
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

NOISE_OFF = ["server::synch_mode=true", "server::auto_mode=false", "server::coach=true",
             "server::fullstate_l=true", "server::ball_rand=0", "server::player_rand=0", "server::kick_rand=0",
             "server::wind_none=true", "server::wind_force=0", "server::wind_rand=0", "server::game_logging=false",
             "server::text_logging=false", "server::team_actuator_noise=false"]
_FS_PLAYER = re.compile(r"\(\(p l 1(?: g)? \d+\) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+) .*?\(stamina ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+)\)")


def _sock() -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(5.0)
    return s


def _send(s: socket.socket, addr, text: str) -> None:
    s.sendto(text.encode() + b"\x00", addr)


def _recv(s: socket.socket) -> tuple[str, tuple]:
    data, addr = s.recvfrom(8192)
    return data.split(b"\x00", 1)[0].decode(), addr


def record(spec: dict, out: Path) -> None:
    from soccerdecide.soccer2d.team.rcss.netns_game import loopback_up

    loopback_up()
    env = dict(os.environ)
    env["RCSS_CONF_DIR"] = str(out.parent)
    server = subprocess.Popen([spec["rcssserver"], *NOISE_OFF, *spec.get("options", [])], env=env,
                              cwd=str(out.parent), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.0)
        player, trainer = _sock(), _sock()
        _send(player, ("127.0.0.1", 6000), "(init PROBE (version 19))")
        _, p_addr = _recv(player)
        _send(trainer, ("127.0.0.1", 6001), "(init (version 19))")
        _, t_addr = _recv(trainer)
        x, y = spec["start"]
        _send(player, p_addr, f"(move {x} {y})")
        _send(trainer, t_addr, "(move (ball) 30 -30)")
        _send(trainer, t_addr, "(change_mode play_on)")
        rows = []
        script = spec["script"]
        t0 = None
        while len(rows) <= len(script):
            text, _ = _recv(player)
            if text.startswith("(fullstate "):
                t = int(text.split()[1])
                m = _FS_PLAYER.search(text)
                if m and "(pmode play_on)" in text:
                    if t0 is None:
                        t0 = t
                    vals = [float(v) for v in m.groups()]
                    rows.append({"t": t - t0, "player": dict(zip(
                        ("x", "y", "vx", "vy", "body", "neck", "stamina", "effort", "recovery", "capacity"),
                        vals, strict=True)), "fullstate": text})
            elif text == "(think)":
                k = len(rows) - 1
                if 0 <= k < len(script) and t0 is not None:
                    for cmd in script[k]:
                        _send(player, p_addr, cmd)
                    rows[-1]["player_cmds"] = list(script[k])
                _send(player, p_addr, "(done)")
        header = {"type": "header", "name": spec["name"], "server_options": NOISE_OFF + spec.get("options", []),
                  "start": spec["start"], "recorded_with": "tests/serverudp/rcss_trace.py (rcssserver 19)"}
        tmp = out.with_suffix(".tmp")
        tmp.write_text("\n".join(json.dumps(r) for r in [header, *rows]) + "\n")
        tmp.replace(out)
    finally:
        server.terminate()
        server.wait(10)


if __name__ == "__main__":
    record(json.loads(Path(sys.argv[1]).read_text()), Path(sys.argv[2]))
