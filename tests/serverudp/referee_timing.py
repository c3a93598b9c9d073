"""Record when, and with which time, a server says a play mode change: one player takes a kick-off.

`python -m tests.serverudp.referee_timing OUT.json [SERVER_ARGV...]` (inside `unshare --net` for the
real server; `test_referee_timing.py` records ours in-process): starts the server (synch mode, coach
mode with the referees, logs off), connects one v18 player (team `PROBE`) and moves him next to the
ball, connects the trainer, which calls the kick-off (`(change_mode kick_off_l)`), answers every `(think)` with `(done)` and, on the first think of
`kick_off_l`, with `(kick 20 0)(done)`, and records every message he gets until a few cycles after
the kick: its kind, its time and, for the referee, what he said (`sense_body 5`, `see 5`,
`hear referee 5 kick_off_l`, `think`, ...). The kick makes the free-kick referee change to play_on
at once, while the cycle's commands are arriving (`FreeKickRef::kickTaken`); rcssserver says it then,
stamped with that cycle's time, before the next sense_body (stored: traces/referee_timing.json).

Written for issue 24: our server stamped every referee message with the time after the step, so
HELIOS heard that play went on (and that each set play began) one cycle later than it did.
"""

from __future__ import annotations

import json
import re
import select
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

OPTIONS = ["server::synch_mode=true", "server::coach=true", "server::coach_w_referee=true",
           "server::game_logging=false", "server::text_logging=false", "server::half_time=30",
           "server::nr_extra_halfs=0", "server::penalty_shoot_outs=false"]
_TIMED = re.compile(r"^\((sense_body|see|hear) (\d+) ?(\S*)")
AFTER_KICK = 4  # cycles recorded after the kick


def event(text: str) -> str | None:
    """One message as `kind time [referee message]`, None for what is not recorded (params, types)."""
    if text == "(think)":
        return "think"
    m = _TIMED.match(text)
    if m is None:
        return None
    kind, t, who = m.groups()
    if kind == "hear":
        if who != "referee":
            return None
        return f"hear referee {t} {text.split('referee', 1)[1].strip(' )')}"
    return f"{kind} {t}"


def _connect(port: int, init: str) -> tuple[socket.socket, tuple]:
    """A client socket and its server address (the server may still be starting)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(1.0)
    for _ in range(30):
        s.sendto(init.encode() + b"\x00", ("127.0.0.1", port))
        try:
            return s, s.recvfrom(65536)[1]
        except TimeoutError:
            continue
    raise TimeoutError(f"no server answered on port {port}")


def record(port: int = 6000, trainer_port: int = 6001, timeout: float = 30.0) -> list[str]:
    """Play the scene against a server listening on `port`; the player's messages as events."""
    player, addr = _connect(port, "(init PROBE (version 18))")
    player.sendto(b"(move -0.4 0)\x00", addr)
    trainer, taddr = _connect(trainer_port, "(init (version 18))")
    trainer.sendto(b"(change_mode kick_off_l)\x00", taddr)
    events: list[str] = []
    mode, kicked_at, last_time = "", None, 0
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([player, trainer], [], [], 1.0)
        if trainer in ready and trainer.recvfrom(65536)[0].startswith(b"(think)"):
            trainer.sendto(b"(done)\x00", taddr)
        if player not in ready:
            continue
        text = player.recvfrom(65536)[0].split(b"\x00", 1)[0].decode()
        ev = event(text)
        if ev is None:
            continue
        if ev.startswith(("sense_body", "see")):
            last_time = int(ev.split()[1])
        if ev.startswith("hear referee"):
            mode = ev.split()[3]
        if kicked_at is not None or mode == "kick_off_l":
            events.append(ev)
        if ev == "think":
            if kicked_at is None and mode == "kick_off_l":
                player.sendto(b"(kick 20 0)(done)\x00", addr)
                kicked_at = last_time
            else:
                player.sendto(b"(done)\x00", addr)
        if kicked_at is not None and last_time >= kicked_at + AFTER_KICK:
            break
    player.sendto(b"(bye)\x00", addr)
    player.close()
    trainer.close()
    if kicked_at is None:
        raise RuntimeError("the kick-off never came")
    return events


def main(argv: list[str]) -> int:
    out, server = Path(argv[0]), argv[1:]
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    with tempfile.TemporaryDirectory() as conf:
        env = dict(find_stack().env(), RCSS_CONF_DIR=conf)  # the stack's lib/ links (`RealStack.env`)
        proc = subprocess.Popen([*server, *OPTIONS], env=env, cwd=conf, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        try:
            events = record()
        finally:
            proc.terminate()
            proc.wait(10)
    out.write_text(json.dumps({"server": Path(server[0]).name, "options": OPTIONS, "events": events}, indent=1)
                   + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
