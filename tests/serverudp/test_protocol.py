"""The embedded server's UDP protocol, checked with raw sockets on loopback (no external program).

The server runs in a thread on ephemeral ports (`server::port=0`), so these tests need no network
namespace; the games with HELIOS-base are in test_helios_games.py.
"""

from __future__ import annotations

import math
import socket
import threading
import time
from collections import Counter

import pytest

from soccerdecide.cli.soccer2d_server_cmd import parse_options
from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.udp.server import UdpServer
from soccerdecide.soccer2d.team.rcss.landmarks import landmark
from soccerdecide.soccer2d.team.rcss.messages import (
    InitReply,
    Params,
    See,
    SenseBody,
    ServerError,
    Unparsed,
    parse_message,
)
from soccerdecide.soccer2d.team.rcss.world import localise


class Raw:
    """A bare UDP client: sends to the main port, then to the port the init reply came from."""

    def __init__(self, port: int) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(3.0)
        self.dest = ("127.0.0.1", port)

    def send(self, text: str) -> None:
        self.sock.sendto(text.encode() + b"\x00", self.dest)

    def recv(self) -> tuple[str, tuple[str, int]]:
        data, addr = self.sock.recvfrom(8192)
        return data.rstrip(b"\x00").decode(), addr

    def until(self, prefix: str, limit: int = 400) -> str:
        for _ in range(limit):
            text, _ = self.recv()
            if text.startswith(prefix):
                return text
        raise AssertionError(f"no {prefix} message")

    def init(self, text: str) -> tuple[str, list[str]]:
        self.send(text)
        reply, addr = self.recv()
        self.dest = addr
        rest = []
        if reply.startswith("(init") or reply.startswith("(reconnect"):
            for _ in range(20):
                rest.append(self.recv()[0])
        return reply, rest

    def close(self) -> None:
        self.sock.close()


def start_server(*options: str, max_seconds: float = 20.0) -> tuple[UdpServer, threading.Thread, list[str]]:
    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::synch_mode=true", "server::game_logging=false",
                            "server::text_logging=false", "server::game_over_wait=1", *options])
    lines: list[str] = []
    server = UdpServer(sp, pp, seed=3, out=lines.append)
    thread = threading.Thread(target=server.run, kwargs={"max_wall_seconds": max_seconds}, daemon=True)
    thread.start()
    return server, thread, lines


def test_init_handshake_gives_side_unum_params_and_types_from_a_private_port():
    server, thread, lines = start_server()
    c = Raw(server.player_port)
    try:
        reply, rest = c.init("(init TEAMA (version 18) (goalie))")
        assert reply == "(init l 1 before_kick_off)"
        assert c.dest[1] != server.player_port  # every client gets its own port
        parsed = [parse_message(m) for m in rest]
        assert isinstance(parse_message(reply), InitReply)
        assert [p.kind for p in parsed[:2]] == ["server_param", "player_param"]
        assert all(isinstance(p, Params) and p.kind == "player_type" for p in parsed[2:20])
        assert parsed[0].values["synch_mode"] == 1 and parsed[0].values["ball_decay"] == 0.94
        assert parsed[2].values["team_far_length"] == pytest.approx(125.096)
        assert any(line == "A new (v18) player (TEAMA 1) connected." for line in lines)
    finally:
        c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_second_team_plays_right_and_a_third_team_is_refused():
    server, thread, _ = start_server()
    a, b, x = Raw(server.player_port), Raw(server.player_port), Raw(server.player_port)
    try:
        assert a.init("(init AA (version 18))")[0] == "(init l 1 before_kick_off)"
        assert b.init("(init BB (version 15))")[0] == "(init r 1 before_kick_off)"
        reply, _ = x.init("(init CC (version 18))")
        assert isinstance(parse_message(reply), ServerError)
        assert reply == "(error no_more_team_or_player_or_goalie)"
    finally:
        for c in (a, b, x):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_synch_cycle_sense_body_see_and_an_illegal_command():
    server, thread, _ = start_server()
    c = Raw(server.player_port)
    try:
        c.init("(init SOLO (version 18))")
        c.until("(think)")
        c.send("(move -10 5)(turn_neck 30)(done)")
        sb = parse_message(c.until("(sense_body"))
        assert isinstance(sb, SenseBody) and sb.time == 0
        see = None
        for _ in range(6):  # normal width: a see every second cycle
            text = c.until("(")
            if text.startswith("(think)"):
                c.send("(done)")
            elif text.startswith("(see"):
                see = parse_message(text)
                break
        assert isinstance(see, See), "no see within three cycles"
        flags = [(landmark(o.name, "l"), o.distance, o.direction) for o in see.objects
                 if o.kind in ("flag", "goal") and not o.close and landmark(o.name, "l") is not None]
        x, y, face = localise(flags)
        assert math.hypot(x + 10.0, y - 5.0) < 0.3  # the see places the player where it moved
        assert abs(((face - 30.0) + 180.0) % 360.0 - 180.0) < 2.0  # body 0 + neck 30
        c.send("(dash 50)(fly 3)(done)")
        text = c.until("(error")
        assert text == "(error illegal_command_form)"
        assert not isinstance(parse_message(text), Unparsed)
    finally:
        c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_bad_options_are_one_line_errors():
    with pytest.raises(SoccerdecideError, match="server::NAME=VALUE"):
        parse_options(["synch_mode=true"])
    with pytest.raises(SoccerdecideError, match="unknown server parameter 'no_such'"):
        parse_options(["server::no_such=1"])
    with pytest.raises(SoccerdecideError, match="synch_mode"):
        parse_options(["server::synch_mode=maybe"])


def test_monitor_gets_params_then_shows_with_playmode_and_teams():
    server, thread, _ = start_server()
    mon = Raw(server.player_port)
    try:
        mon.send("(dispinit version 5)")
        first, addr = mon.recv()
        assert first.startswith("(server_param ") and addr[1] != server.player_port
        show = mon.until("(show ")
        assert show.startswith("(show 0 (pm 1) (tm null null 0 0) ((b) 0 0 0 0) ((l 1) 0 0 ")
        assert show.count("((l ") == 11 and show.count("((r ") == 11
        mon.dest = addr
        mon.send("(dispstart)")
        assert mon.until("(ok ") == "(ok start)"
        assert mon.until("(show 1 ").startswith("(show 1 (pm 4) ")  # kick_off_l, the clock runs
    finally:
        mon.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_real_time_mode_steps_on_the_clock_without_waiting_for_done():
    server, thread, _ = start_server("server::synch_mode=false", "server::simulator_step=20",
                                     "server::kick_off_wait=3", "server::connect_wait=3")
    c = Raw(server.player_port)
    try:
        reply, rest = c.init("(init CLOCK (version 18))")
        assert parse_message(rest[0]).values["synch_mode"] == 0
        times = []
        while len(times) < 8:
            text = c.until("(")
            assert not text.startswith("(think)")  # nobody is waited for
            if text.startswith("(sense_body"):
                times.append(parse_message(text).time)
        assert times[-1] > times[0]  # the clock ran (kick-off after connect_wait) with no (done) sent
    finally:
        c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_first_see_and_sense_body_are_the_real_servers_bytes():
    """The real rcssserver 19's messages to a v19 player at (-0.5, 0), body 0 (shared protocol record)."""
    import numpy as np

    from soccerdecide.soccer2d.server.udp.body import sense_body_message
    from soccerdecide.soccer2d.server.udp.vision import see_message
    from tests.shared_paths import SHARED

    real = (SHARED / "rcss2d" / "protocol" / "player_protocol_v19.txt").read_text().splitlines()
    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::game_logging=false", "server::text_logging=false"])
    server = UdpServer(sp, pp, out=lambda line: None)
    try:
        phys = server.phys
        phys.enabled[0] = True
        assert sense_body_message(phys, 0, 0, 19, 0) == next(m for m in real if m.startswith("(sense_body 0 "))
        phys.pos[0] = (-0.5, 0.0)
        see = see_message(phys, 0, 0, ("PROBE", ""), np.random.default_rng(0))
        assert see == next(m for m in real if m.startswith("(see 0 "))
    finally:
        server.close()


def test_fullstate_and_see_global_are_the_real_servers_bytes():
    """Cycle 3 of the shared real dash trace: the player at (-8.56, 0) after two dashes."""
    import json

    from soccerdecide.soccer2d.server.udp.body import fullstate_message
    from tests.shared_paths import SHARED

    row = json.loads((SHARED / "rcss2d" / "physics" / "dash_100.jsonl").read_text().splitlines()[3])
    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::game_logging=false", "server::text_logging=false"])
    server = UdpServer(sp, pp, out=lambda line: None)
    try:
        phys, p = server.phys, row["player"]
        phys.enabled[0], phys.goalie[0] = True, False
        phys.pos[0], phys.vel[0] = (p["x"], p["y"]), (p["vx"], p["vy"])
        phys.stamina[0], phys.capacity[0] = p["stamina"], p["capacity"]
        phys.counts[0, 1], phys.counts[0, 4] = 2, 1  # dash, move
        phys.place_ball(30.0, -30.0)
        phys.playmode = "play_on"
        server.match.names = ("TRACE", "")
        assert fullstate_message(phys, 0, 3, (0, 0), 19) == row["raw"]["fullstate"]
        assert server._global_view("see_global").replace("see_global 0", "see_global 3") == row["raw"]["see_global"]
    finally:
        server.close()


def test_trainer_needs_coach_mode_then_moves_and_looks():
    server, thread, _ = start_server()
    t = Raw(server.trainer_port)
    try:
        assert t.init("(init (version 19))")[0] == "(error connected_offline_coach_without_coach_mode)"
    finally:
        t.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)
    assert server.match.ref.referees  # the referees judge a normal game
    server, thread, _ = start_server("server::coach=true")
    assert server.match.ref.referees == ()  # rcssserver's coach mode: no referee (the trainer decides)
    t, c = Raw(server.trainer_port), Raw(server.player_port)
    try:
        reply, rest = t.init("(init (version 19))")
        assert reply == "(init ok)" and rest[0].startswith("(server_param ")
        c.init("(init PROBE (version 19))")
        t.send("(move (ball) 10 5 0 1.5 -0.5)")  # x y angle vx vy, as rcssserver's trainer
        assert t.until("(ok") == "(ok move)"
        t.send("(move (ball) 10 5 1.5 -0.5)")  # four numbers: rcssserver refuses them
        assert t.until("(error") == "(error illegal_command_form)"
        t.send("(move (ball) 10 5)")
        assert t.until("(ok") == "(ok move)"
        t.send("(move (player PROBE 1) -3 4)")
        assert t.until("(ok") == "(ok move)"
        t.send("(look)")
        look = t.until("(ok look")
        assert "((b) 10 5 0 0)" in look and '((p "PROBE" 1) -3 4 ' in look
        t.send("(team_names)")
        assert t.until("(ok team") == "(ok team_names (team l PROBE))"
        t.send("(no_such_command)")
        assert t.until("(error") == "(error illegal_command_form)"
    finally:
        t.close()
        c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_the_trainer_moving_the_ball_takes_it_from_a_goalie_who_holds_it():
    # rcssserver's Coach::parse_move clears the ball catcher before it moves the ball: otherwise the
    # next step puts the ball back in front of the goalie (a kick-in staged after a catch became a
    # ball at the goalie's feet, and once a goal when the referee then cleared him past his line)
    server, thread, _ = start_server("server::coach=true")
    t, c = Raw(server.trainer_port), Raw(server.player_port)
    try:
        t.init("(init (version 19))")
        c.init("(init PROBE (version 19))")
        t.send("(move (player PROBE 1) -40 0)")
        assert t.until("(ok") == "(ok move)"
        server.phys.ball_catcher = 0  # PROBE 1 holds the ball (the server waits for his (done))
        t.send("(move (ball) 30 34)")
        assert t.until("(ok") == "(ok move)"
        assert server.phys.ball_catcher == -1
    finally:
        t.close()
        c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_online_coach_changes_a_player_type_and_the_players_are_told():
    server, thread, _ = start_server()
    coach, mate, opp = Raw(server.olcoach_port), Raw(server.player_port), Raw(server.player_port)
    try:
        assert coach.init("(init NOTEAM (version 18))")[0] == "(error no_such_team_or_already_have_coach)"
        mate.init("(init AA (version 18))")
        opp.init("(init BB (version 18))")
        reply, rest = coach.init("(init AA (version 18))")
        assert reply == "(init l ok)" and rest[0].startswith("(server_param ")
        coach.send("(change_player_type 1 3)")
        assert coach.until("(ok change") == "(ok change_player_type 1 3)"
        assert mate.until("(change_player_type") == "(change_player_type 1 3)"
        assert opp.until("(change_player_type") == "(change_player_type 1)"
        assert int(server.phys.type_id[0]) == 3
        coach.send("(change_player_type 2 99)")
        assert coach.until("(error") == "(error out_of_range_player_type)"
    finally:
        for c in (coach, mate, opp):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_init_by_protocol_version_synch_see_and_parameters_as_rcssserver():
    """A v18 client (HELIOS-base) is told `(ok synch_see)` after its init (librcsc runs its synch-see
    timing only then) and gets no v19 parameters (the see-noise rates); a v19 client gets them; a
    v15 client gets neither those nor the v16-v17 ones, and no synch see."""
    server, thread, _ = start_server()
    v18, v19, v15 = Raw(server.player_port), Raw(server.player_port), Raw(server.player_port)
    try:
        got = {}
        for c, version in ((v18, 18), (v19, 19), (v15, 15)):
            _, rest = c.init(f"(init T{version} (version {version}))" if version != 15 else "(init T15 (version 15))")
            got[version] = ([parse_message(m) for m in rest], c.recv()[0])
            if version == 19:
                break  # a third team is refused; the v15 client joins the v19 client's team below
        _, rest = v15.init("(init T19 (version 15))")
        got[15] = ([parse_message(m) for m in rest], v15.recv()[0])
        for version, (parsed, after) in got.items():
            sp, ptype = parsed[0].values, parsed[3].values
            assert ("dist_noise_rate" in sp) == (version >= 19) == ("dist_noise_rate" in ptype), version
            assert ("max_catch_angle" in sp) == (version >= 17), version
            assert ("illegal_defense_width" in sp) == (version >= 16), version
            assert ("unum_far_length" in ptype) == (version >= 18), version
            assert (after == "(ok synch_see)") == (version >= 18), (version, after)
    finally:
        for c in (v18, v19, v15):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_first_kick_off_assigns_heterogeneous_types_as_rcssserver():
    """`Team::assignPlayerTypes` at the first kick-off: the goalie first, each player the lowest type
    not yet used (`pt_max` 1), so goalie 0, then 1, 2, ...; a type the coach chose is kept; team
    mates hear the new type, opponents only the number."""
    server, thread, lines = start_server("server::coach=true")
    t = Raw(server.trainer_port)
    a1, a2, a3, b1 = (Raw(server.player_port) for _ in range(4))
    try:
        a1.init("(init AA (version 18))")
        a2.init("(init AA (version 18) (goalie))")
        a3.init("(init AA (version 18))")
        b1.init("(init BB (version 18))")
        t.init("(init (version 19))")
        t.send("(change_player_type AA 3 1)")  # before the kick-off: kept (and counted)
        assert t.until("(ok change") == "(ok change_player_type AA 3 1)"
        t.send("(start)")
        assert t.until("(ok start") == "(ok start)"
        assert [int(v) for v in server.phys.type_id[:3]] == [2, 0, 1] and int(server.phys.type_id[11]) == 0
        assert a3.until("(change_player_type 1") == "(change_player_type 1 2)"
        assert b1.until("(change_player_type 1") == "(change_player_type 1)"
        assert "rcssserver changes (player AA 1) to type 2" in lines
        assert not any("(player AA 2)" in line or "(player BB 1)" in line for line in lines if "changes" in line)
    finally:
        for c in (t, a1, a2, a3, b1):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_a_sent_off_player_cannot_reconnect_and_the_log_keeps_his_card():
    """`Stadium::reconnectPlayer` refuses a red-carded player; the game log shows a disabled player's
    state as rcssserver keeps it (`Player::disable` / `discard`: the cards and DISCARD, not 0)."""
    from soccerdecide.soccer2d.server.logs.writer import show_line_from_physics

    server, thread, _ = start_server()
    a, b, again, other = (Raw(server.player_port) for _ in range(4))
    try:
        a.init("(init AA (version 18))")
        b.init("(init AA (version 18))")
        a.until("(think)")
        server.phys.red_card(1)
        b.send("(bye)")
        server.phys.state[0] |= 0x40000  # a yellow card for AA 1, who then leaves
        a.send("(bye)")
        for _ in range(300):  # the server reads the byes in its own thread
            if not (server.players[0].alive or server.players[1].alive):
                break
            time.sleep(0.01)
        again.send("(reconnect AA 2)")
        assert again.recv()[0] == "(error red_carded_player)"
        other.send("(reconnect ZZ 1)")
        assert other.recv()[0] == "(error no_such_team_or_player)"
        line = show_line_from_physics(0, server.phys, 6)
        assert " ((l 2) 0 0x80100 " in line  # RED_CARD | DISCARD
        assert " ((l 1) 0 0x40000 " in line  # disconnected: the yellow card kept
        assert " ((l 3) 0 0 " in line  # never connected
    finally:
        for c in (a, b, again, other):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_hearing_one_mate_in_full_per_cycle_the_attended_one_first_the_others_partially():
    """rcssserver's `AudioSenderPlayerv8` (`udp.audio.Hearing`): with hear_max 1 a listener hears one
    teammate's say in full per cycle and the others' only as `(hear T our N)`; the one he attends to
    (`(attentionto our N)`: HELIOS-base attends to the ball holder) is that one; an opponent's say is
    heard in full too (its own capacity); out of `audio_cut_dist` nothing; his own say first."""
    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::game_logging=false", "server::text_logging=false"])
    server = UdpServer(sp, pp, seed=3, out=lambda line: None)
    phys, hearing = server.phys, server.hearing
    ears = {"l": [True, True], "r": [True, True]}
    for i, (x, y) in {0: (-10, 0), 1: (-12, 3), 2: (-14, -3), 3: (45, 0), 11: (10, 0)}.items():
        phys.enabled[i] = True
        phys.pos[i] = (x, y)
    everyone = [0, 1, 2, 3, 11]
    hearing.attend(0, 2)
    full_from: list[int] = []
    for k in range(20):
        for speaker, text in ((1, f"two{k}"), (2, f"three{k}"), (11, f"opp{k}"), (3, f"far{k}"), (0, f"me{k}")):
            hearing.said(speaker, text, everyone, lambda i: ears)
        hearing.refill()
        heard = hearing.deliver(0, k, ears)
        assert heard[0] == f'(hear {k} self "me{k}")'
        assert f'(hear {k} -143 our 3 "three{k}")' in heard and f"(hear {k} our 2)" in heard
        assert f'(hear {k} 0 opp "opp{k}")' in heard
        assert not any(f"far{k}" in m or "our 4" in m for m in heard)  # 55 m away: not heard
        assert len(heard) == 4
        heard = hearing.deliver(1, k, ears)  # no attention: one of the two mates in full, at random
        full = [m for m in heard if " our " in m and '"' in m]
        assert len(full) == 1 and len([m for m in heard if m.startswith(f"(hear {k} our ")]) == 1
        full_from.append(0 if '"me' in full[0] else 2)
        for i in everyone[2:]:
            hearing.deliver(i, k, ears)
    assert set(full_from) == {0, 2}  # both heard in full some cycles
    hearing.attend(0, -1)
    ears_partial_only = {"l": [False, True], "r": [True, True]}
    hearing.said(1, "x", everyone, lambda i: ears)
    hearing.refill()
    assert hearing.deliver(0, 30, ears_partial_only) == []  # capacity left, complete ear off: nothing


def test_a_new_player_hears_no_partial_messages_until_he_asks():
    """rcssserver's ears start complete-on, partial-off (`AudioSenderPlayerv8`): beyond the hearing
    capacity a mate's say is not heard at all (HELIOS-base received no `(hear T our N)` in a recorded
    real game; ours used to send ~1 a cycle); `(ear (on our partial))` turns the short form on, and
    `(ear (off))` (no team) turns both sides off."""
    from soccerdecide.soccer2d.server.udp.clients import PlayerClient

    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::game_logging=false", "server::text_logging=false"])
    server = UdpServer(sp, pp, seed=3, out=lambda line: None)
    phys, hearing = server.phys, server.hearing
    for i, (x, y) in {0: (-10, 0), 1: (-12, 3), 2: (-14, -3)}.items():
        phys.enabled[i] = True
        phys.pos[i] = (x, y)
    listener = PlayerClient(sock=None, addr=("127.0.0.1", 0), version=19, index=0, side="l")
    assert listener.ear == {"l": [True, False], "r": [True, False]}
    hearing.said(1, "two", [0, 1, 2], lambda i: listener.ear)
    hearing.said(2, "three", [0, 1, 2], lambda i: listener.ear)
    heard = hearing.deliver(0, 5, listener.ear)
    assert len(heard) == 1 and '"t' in heard[0] and not any(m.startswith("(hear 5 our ") for m in heard)
    assert server._ear(listener, "(on our partial)")
    hearing.refill()
    hearing.said(1, "two", [0, 1, 2], lambda i: listener.ear)
    hearing.said(2, "three", [0, 1, 2], lambda i: listener.ear)
    heard = hearing.deliver(0, 6, listener.ear)
    assert len(heard) == 2 and sum(m.startswith("(hear 6 our ") for m in heard) == 1
    assert server._ear(listener, "(off)") and listener.ear == {"l": [False, False], "r": [False, False]}
    assert not server._ear(listener, "(on nobody)")


def test_attentionto_is_kept_shown_in_sense_body_and_checked():
    """`(attentionto our N)` is the target sense_body names (`(focus (target l 2) (count 1))`);
    `(attentionto off)` clears it; a malformed one is an illegal command."""
    server, thread, _ = start_server()
    a1, a2 = Raw(server.player_port), Raw(server.player_port)
    try:
        a1.init("(init AA (version 18))")
        a2.init("(init AA (version 18))")
        a1.send("(attentionto our 2)")
        body = a1.until("(sense_body")
        for _ in range(5):
            if "(focus (target l 2) (count 1))" in body:
                break
            body = a1.until("(sense_body")
        assert "(focus (target l 2) (count 1))" in body and server.hearing.focus[0] == 1
        a1.send("(attentionto off)")
        for _ in range(5):
            body = a1.until("(sense_body")
            if "(focus (target none) (count 2))" in body:
                break
        assert "(focus (target none) (count 2))" in body and server.hearing.focus[0] == -1
        a1.send("(attentionto our x)")
        assert a1.until("(error") == "(error illegal_command_form)"
    finally:
        for c in (a1, a2):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_online_coach_substitutions_follow_rcssserver_rules():
    """`OnlineCoach::change_player_type`: at most `pt_max` (1) of a type on the field, the default
    type too (`allow_mult_default_type` is false), re-asking the same type for the same player is
    fine, a number nobody plays is `no_such_player`; all refusals are warnings, as the real server's;
    after the first kick-off, at most `subs_max` (3) substitutions and each type once more in all."""
    server, thread, _ = start_server()
    coach, a1, a2, b1 = (Raw(server.olcoach_port), Raw(server.player_port), Raw(server.player_port),
                         Raw(server.player_port))
    try:
        a1.init("(init AA (version 18))")
        a2.init("(init AA (version 18))")
        b1.init("(init BB (version 18))")
        coach.init("(init AA (version 18))")

        def ask(unum: int, type_id: int) -> str:
            coach.send(f"(change_player_type {unum} {type_id})")
            for _ in range(400):
                text = coach.recv()[0]
                if text.startswith(("(ok change_player_type", "(warning", "(error")):
                    return text
            raise AssertionError("no answer")

        assert ask(1, 3) == "(ok change_player_type 1 3)"
        assert ask(2, 3) == "(warning max_of_that_type_on_field)"
        assert ask(1, 3) == "(ok change_player_type 1 3)"
        assert ask(5, 4) == "(warning no_such_player)"
        assert ask(2, 0) == "(ok change_player_type 2 0)"
        assert ask(1, 0) == "(warning max_of_that_type_on_field)"
        assert ask(1, 99) == "(error out_of_range_player_type)"
        # after the first kick-off (the clock past 0, not in play_on): three substitutions, types used up
        server.match.ref.time = 10
        server._type_used["l"] = Counter({3: 1, 0: 1})
        assert ask(1, 3) == "(warning no_left_of_that_type)"
        assert ask(1, 5) == "(ok change_player_type 1 5)"
        assert ask(2, 6) == "(ok change_player_type 2 6)"
        assert ask(1, 7) == "(ok change_player_type 1 7)"
        assert ask(2, 8) == "(warning no_subs_left)"
        server.match.ref.change_play_mode("play_on")
        assert ask(2, 8) == "(warning cannot_sub_while_playon)"
    finally:
        for c in (coach, a1, a2, b1):
            c.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_extra_time_and_penalties_asked_for_are_said_not_played():
    """rcssserver 19's defaults ask for two extra halves and penalty shoot-outs on a draw; this server
    plays neither and says so in one line at start (the clients are told 0 / false); with them off, no
    such line."""
    for options, noted in (((), True), (("server::nr_extra_halfs=0", "server::penalty_shoot_outs=false"), False)):
        server, thread, lines = start_server(*options)
        try:
            for _ in range(100):
                if any(line.startswith("Waiting for players") for line in lines):
                    break
                time.sleep(0.05)
            assert any(line.startswith("Note: extra halves and penalty shoot-outs are not played") for line in lines) \
                is noted
            assert server.sp_sent.nr_extra_halfs == 0 and not server.sp_sent.penalty_shoot_outs
        finally:
            server.match.ref.change_play_mode("time_over")
            thread.join(5)


def test_the_game_log_names_each_players_attention_target():
    """rcssserver's .rcg writes `(f SIDE UNUM)` for a player attending to another (`(attentionto our
    3)`): ours too, read back by our reader; with no attention the show line is the fast path's."""
    from soccerdecide.soccer2d.server.logs.lines import format_show
    from soccerdecide.soccer2d.server.logs.reader import parse_show
    from soccerdecide.soccer2d.server.logs.writer import show_from_physics, show_line_from_physics

    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::game_logging=false", "server::text_logging=false"])
    server = UdpServer(sp, pp, seed=3, out=lambda line: None)
    phys = server.phys
    plain = show_line_from_physics(7, phys, 6)
    assert plain == format_show(show_from_physics(7, phys, 6), 6) and " (f " not in plain
    server.hearing.attend(1, 2)  # l 2 attends to l 3
    server.hearing.attend(12, 0)  # r 2 attends to l 1
    line = show_line_from_physics(7, phys, 6)
    assert "(s 8000 1 1 130600) (f l 3) (c" in line.split("((l 2)")[1].split("((l 3)")[0]
    show = parse_show(line)
    assert [p.focus for p in show.players][:3] == [None, ("l", 3), None] and show.players[12].focus == ("l", 1)
    server.hearing.attend(1, -1)
    server.hearing.attend(12, -1)
    assert show_line_from_physics(7, phys, 6) == plain


def test_a_server_stopped_by_an_exception_keeps_its_logs(tmp_path):
    """Ctrl-C or a bug mid-game: rcssserver writes its logs on SIGINT; ours closes them under their names
    with the cycles played, and the exception says where they are."""
    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::synch_mode=false", f"server::game_log_dir={tmp_path}",
                            f"server::text_log_dir={tmp_path}", "server::game_log_fixed=true",
                            "server::text_log_fixed=true", "server::game_log_compression=0",
                            "server::text_log_compression=0"])
    server = UdpServer(sp, pp, seed=3, out=lambda line: None)
    cycle, calls = server.cycle, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 5:
            raise KeyboardInterrupt
        return cycle(*args, **kwargs)

    server.cycle = interrupted
    with pytest.raises(KeyboardInterrupt) as err:
        server.run(max_wall_seconds=20)
    logs = sorted(p.name for p in tmp_path.iterdir())
    assert len(logs) == 2 and not any(name.startswith(".tmp") for name in logs), logs
    rcg = next(p for p in tmp_path.iterdir() if p.suffix == ".rcg")
    lines = rcg.read_text().splitlines()  # what was logged: no player came, so the header only
    assert lines[0] == "ULG6" and lines[1].startswith("(server_param ") and lines[2].startswith("(player_param ")
    assert len([line for line in lines if line.startswith("(player_type ")]) == 18
    assert str(rcg) in err.value.__notes__[0]


def test_the_trainer_and_the_online_coaches_are_in_the_rcl_as_rcssserver_logs_them(tmp_path):
    # rcssserver's Logger::writeCoachLog / writeOnlineCoachLog: every message received, init included
    from soccerdecide.soccer2d.server.logs.rcl import read_rcl

    server, thread, _ = start_server("server::coach=true", "server::text_logging=true",
                                     f"server::text_log_dir={tmp_path}", "server::text_log_compression=0",
                                     "server::text_log_fixed=true", "server::text_log_fixed_name=probe")
    t, coach, mate = Raw(server.trainer_port), Raw(server.olcoach_port), Raw(server.player_port)
    try:
        t.init("(init (version 19))")
        mate.init("(init AA (version 18))")
        coach.init("(init AA (version 18))")
        t.send("(move (ball) 10 5)")
        assert t.until("(ok") == "(ok move)"
        coach.send("(change_player_type 1 3)")
        assert coach.until("(ok change") == "(ok change_player_type 1 3)"
        t.send("(change_mode time_over)")
        thread.join(10)
    finally:
        for c in (t, coach, mate):
            c.close()
    rcl = read_rcl(next(tmp_path.glob("*.rcl")))
    coaches = [(e.team, e.text) for e in rcl if e.kind == "coach"]  # team None: the trainer
    assert coaches == [(None, "(init (version 19))"), ("AA", "(init AA (version 18))"), (None, "(move (ball) 10 5)"),
                       ("AA", "(change_player_type 1 3)"), (None, "(change_mode time_over)")]
