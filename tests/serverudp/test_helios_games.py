"""HELIOS-base, and our own team, play short synch-mode games in our server (`soccer2d server`).

The game runs as a real-server game does (`realgame.play_game`, inside `unshare --net`), with our
server in place of rcssserver (`embedded_stack`). Each game asserts what a team developer needs:
all 22 players connected to the end, the server sent no `(error ...)` and nobody missed a cycle,
the teams' outputs hold no error, the game advanced to its last cycle with the ball played, and the
logs (.rcg with its result line, .rcl with every player's commands) were written.
"""

from __future__ import annotations

import re
import sys

import pytest

from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.team.rcss.realgame import RealGame, ServerOptions, helios, ours, play_game, program

pytestmark = pytest.mark.slow
CYCLES = 300
_ERROR = re.compile(r"error|exception|segmentation|abort", re.I)


def check_game(game: RealGame, out_dir, name: str) -> None:
    print(game.summary())
    assert game.cycles == CYCLES
    assert game.left.connected == 11 and game.right.connected == 11
    last = read_rcg(game.rcg).shows[-1]
    assert last.time == CYCLES
    assert sum(1 for p in last.players if p.state) == 22  # nobody left before the end
    server_out = (out_dir / f"{name}.server.out").read_text()
    assert "Game over:" in server_out and " 0 error replies" in server_out, server_out[-400:]
    assert game.missed_cycles == 0
    for label in (game.left.team, game.right.team):
        out = out_dir / f"{name}.{label}.out"
        text = out.read_text(errors="replace") if out.is_file() else ""
        bad = [line for line in text.splitlines() if _ERROR.search(line)]
        assert not bad, bad[:5]
    st = game.stats
    # the ball is in play for a good part of the game; fouls (30 stopped cycles each) and the free kicks
    # after them legitimately take the rest (147 of 300 in one game with the foul referee)
    assert st.play_on_cycles > CYCLES // 3
    assert st.left.kicks + st.right.kicks > 0
    assert st.left.players_in_rcl == 11 and st.right.players_in_rcl == 11
    assert game.result_line and f"{game.left.team}_{game.score[0]}-vs-{game.right.team}_{game.score[1]}" \
        in game.result_line


def test_helios_plays_helios_in_our_server(real_stack, tmp_path):
    stack = embedded_stack(real_stack, tmp_path)
    out = tmp_path / "game"
    game = play_game(helios("HELIOS_A"), helios("HELIOS_B"), out_dir=out, name="hh",
                     options=ServerOptions(cycles=CYCLES), stack=stack)
    check_game(game, out, "hh")


def test_our_team_plays_helios_in_our_server(real_stack, tmp_path):
    stack = embedded_stack(real_stack, tmp_path)
    out = tmp_path / "game"
    game = play_game(ours("base", "ours"), helios(), out_dir=out, name="oh",
                     options=ServerOptions(cycles=CYCLES), stack=stack)
    check_game(game, out, "oh")
    for unum, p in game.left.players.items():
        assert not p["errors"] and not p["warnings"], (unum, p["errors"], p["warnings"])
        assert p["unparsed"] == 0, p["unparsed_examples"]
        assert p["result"] and "time_over" in p["result"], (unum, p["result"])


# a trainer that stages one kick-in: eye on (it then takes part in synch mode), at cycle 20 the ball on
# the touch line at x = 30 and kick_in_l; every (think) answered with (done)
_TRAINER = r"""
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); s.settimeout(5.0)
s.sendto(b"(init (version 19))\0", ("127.0.0.1", 6001)); _, addr = s.recvfrom(65536)
s.sendto(b"(eye on)\0", addr)
now, staged = -1, False
while True:
    try:
        msg = s.recvfrom(65536)[0].split(b"\0", 1)[0].decode()
    except TimeoutError:
        break
    if msg.startswith("(see_global "):
        now = int(msg.split()[1].rstrip(")"))
    elif msg.startswith(("(ok ", "(error")):
        print(msg, flush=True)
    elif msg == "(think)":
        if now >= 20 and not staged:
            s.sendto(b"(move (ball) 30 34 0 0 0)\0", addr); s.sendto(b"(change_mode kick_in_l)\0", addr)
            staged = True
            print("staged at", now, flush=True)
        s.sendto(b"(done)\0", addr)
"""


def test_a_trainer_started_after_both_teams_stages_a_kick_in(real_stack, tmp_path):
    stack = embedded_stack(real_stack, tmp_path)
    out = tmp_path / "game"
    trainer = program("trainer", [sys.executable, "-c", _TRAINER], players=0)
    game = play_game(helios("HELIOS_A"), helios("HELIOS_B"), out_dir=out, name="ht", stack=stack, trainer=trainer,
                     options=ServerOptions(cycles=CYCLES, extra={"server::coach": True,
                                                                 "server::coach_w_referee": True}))
    assert game.left.connected == 11 and game.right.connected == 11
    said = (out / "ht.trainer.out").read_text()
    assert "staged at" in said and "(ok move)" in said and "(ok change_mode)" in said and "(error" not in said
    log = read_rcg(game.rcg)
    staged = [t for t, m in log.playmodes if m == "kick_in_l" and t >= 20]
    assert staged, log.playmodes
    first = next(s for s in log.shows if s.time == staged[0])
    assert (round(first.ball[0], 2), round(first.ball[1], 2)) == (30.0, 34.0)
    assert read_rcg(game.rcg).shows[-1].time == CYCLES  # the trainer did not hold the game up
