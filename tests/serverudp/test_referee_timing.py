"""When the referee's play mode messages arrive, and with which time: ours against rcssserver 19.

The scene (`referee_timing.py`): the trainer calls a kick-off, the one player kicks at the first
think of `kick_off_l`. rcssserver says `(hear 0 referee kick_off_l)` (the trainer's change, cycle 0)
and, the kick making the free-kick referee change to play_on at once, `(hear 1 referee play_on)`
between the kick's cycle and the next sense_body (stored: traces/referee_timing.json). Ours said
`(hear 1 referee kick_off_l)` and `(hear 2 referee play_on)`: every message stamped with the time
after the step, so HELIOS (librcsc `GameMode::update` with the message's time) began each set play,
and play on, one cycle late. The slow test records the real server again.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from soccerdecide.cli.soccer2d_server_cmd import parse_options
from soccerdecide.soccer2d.server.udp.server import UdpServer
from soccerdecide.soccer2d.team.rcss.stack import namespace_prefix
from tests.serverudp.referee_timing import OPTIONS, record

STORED = Path(__file__).parent / "traces" / "referee_timing.json"


def _ours() -> list[str]:
    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0", *OPTIONS])
    server = UdpServer(sp, pp, seed=3, out=lambda _: None)
    thread = threading.Thread(target=server.run, kwargs={"max_wall_seconds": 30.0}, daemon=True)
    thread.start()
    try:
        return record(server.player_port, server.trainer_port)
    finally:
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_play_mode_messages_come_when_and_with_the_time_rcssserver_gives_them():
    real = json.loads(STORED.read_text())["events"]
    assert real[0] == "hear referee 0 kick_off_l" and "hear referee 1 play_on" in real  # the stored trace
    assert _ours() == real


@pytest.mark.slow
def test_fresh_real_referee_timing_is_the_stored_one(real_stack, tmp_path):
    out = tmp_path / "referee_timing.json"
    proc = subprocess.run(namespace_prefix() + [sys.executable, "-m", "tests.serverudp.referee_timing", str(out),
                                                str(real_stack.rcssserver)],
                          env=real_stack.env(), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert json.loads(out.read_text())["events"] == json.loads(STORED.read_text())["events"]
