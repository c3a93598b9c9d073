"""Ball messages between team-mates, the game statistics, and the stack's set-up (no server needed)."""

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss import stack as stack_mod
from soccerdecide.soccer2d.team.rcss.comm import ALPHABET, decode_ball, encode_ball
from soccerdecide.soccer2d.team.rcss.gamestats import game_stats, illegal_groups
from soccerdecide.soccer2d.team.rcss.messages import InitReply, parse_message
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld
from tests.shared_paths import SHARED

SAY_ALPHABET = set(ALPHABET) | set("().+-*/?<>_ ")


@settings(max_examples=200, deadline=None)
@given(st.floats(-57.5, 57.5), st.floats(-39, 39), st.floats(-3, 3), st.floats(-3, 3))
def test_ball_message_round_trip_within_its_quantisation(x, y, vx, vy):
    msg = encode_ball(x, y, vx, vy)
    assert len(msg) <= 10 and set(msg) <= SAY_ALPHABET  # the server's say limits (v19)
    dx, dy, dvx, dvy = decode_ball(msg)
    assert abs(dx - x) <= 0.051 and abs(dy - y) <= 0.051 and abs(dvx - vx) <= 0.026 and abs(dvy - vy) <= 0.026


@pytest.mark.parametrize("text", ["", "b", "bzzzzzz", "x123456", "b12345", "b1234567", "b12?456", '"b!23456"'])
def test_other_messages_are_not_ball_messages(text):
    assert decode_ball(text) is None


def test_a_heard_ball_is_taken_when_my_own_sight_is_older():
    w = RemoteWorld("T")
    w.update(InitReply("l", 5, "play_on"))
    w.update(parse_message(f'(hear 10 -30 our 7 "{encode_ball(10.0, -5.0, 1.0, 0.0)}")'))
    assert w.ball_count == 1 and math.isclose(w.ball_pos[0], 11.0, abs_tol=0.06)  # advanced one step
    assert math.isclose(w.ball_vel[0], 0.94, abs_tol=0.06)
    w.update(parse_message(f'(hear 10 -30 opp 7 "{encode_ball(-20.0, 0.0, 0.0, 0.0)}")'))
    assert w.ball_pos[0] > 0  # an opponent's message is not taken
    w.ball_count = 0
    w.update(parse_message(f'(hear 11 -30 our 8 "{encode_ball(-20.0, 0.0, 0.0, 0.0)}")'))
    assert w.ball_pos[0] > 0  # my fresh sight wins


HELIOS = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


def test_game_stats_of_the_real_helios_log():
    s = game_stats(HELIOS, HELIOS.with_name("helios_vs_helios_ulg6_first500.rcl.gz"))
    assert (s.left.team, s.right.team) == ("HELIOS_A", "HELIOS_B")
    assert s.cycles == 500 and 300 < s.play_on_cycles < 500
    for side in (s.left, s.right):
        assert side.illegal == 0, side.illegal_examples  # the real champion sends only legal commands
        assert side.max_body_per_step == 1 and side.players_in_rcl == 11
        assert side.kicks > 10 and side.passes > 3 and side.possession > 30
        assert 0.2 < side.turn_share < 0.6 and side.near_ball > side.possession
    assert math.isclose(sum(s.possession_share), 1.0)


def test_illegal_commands_are_found():
    bounds = {"dash": [(-100.0, 100.0), (-180.0, 180.0)], "turn": [(-180.0, 180.0)]}
    assert illegal_groups("(dash 100)(turn_neck 3)(done)", bounds) == []
    assert illegal_groups("(init T (version 19))", bounds) == []
    assert illegal_groups("(dash 100)(turn 400)", bounds) == ["(turn 400)"]
    assert illegal_groups("(dash nan)", bounds) == ["(dash nan)"]
    assert illegal_groups("(fly 3)", bounds) == ["(fly 3)"]
    assert illegal_groups("(dash 100", bounds) == ["(dash 100"]


def test_a_copied_stack_with_flattened_links_gets_a_library_folder(tmp_path, monkeypatch):
    lib = tmp_path / "real" / "lib"
    lib.mkdir(parents=True)
    (lib / "librcsc.so.19.0.0").write_bytes(b"\x7fELF" + b"\0" * 300)
    (lib / "librcsc.so.19").write_text("librcsc.so.19.0.0")  # what a plain copy leaves of a link
    (tmp_path / "real" / "bin").mkdir()
    (tmp_path / "real" / "bin" / "rcssserver").write_text("#!/bin/sh\n")
    monkeypatch.setenv(stack_mod.ENV_VAR, str(tmp_path / "real"))
    st = stack_mod.find_stack()
    env = st.env({"PATH": "/bin"})
    fixed = env["LD_LIBRARY_PATH"].split(os.pathsep)[0]
    assert os.path.realpath(os.path.join(fixed, "librcsc.so.19")) == str((lib / "librcsc.so.19.0.0").resolve())
    monkeypatch.setenv(stack_mod.ENV_VAR, str(tmp_path / "nothing"))
    with pytest.raises(SoccerdecideError) as err:
        stack_mod.find_stack()
    assert "\n" not in str(err.value) and "unshare --net --map-root-user" in str(err.value)


def test_the_namespace_command_for_root_and_for_others(monkeypatch):
    monkeypatch.setattr(os, "geteuid", lambda: 0)
    assert stack_mod.namespace_prefix()[1:] == ["--net"]
    monkeypatch.setattr(os, "geteuid", lambda: 1000)
    assert stack_mod.namespace_prefix()[1:] == ["--net", "--map-root-user"]


def test_world_view_cache_tells_the_confidence():
    w = RemoteWorld("T")
    w.update(InitReply("l", 5, "play_on"))
    view = w.team_view()
    assert view.cache["ball_count"] >= 1000 and (view.cache["counts"] >= 1000).all()
    assert np.isnan(view.cache["last_ball"]).all()


def test_a_step_with_two_body_commands_is_found_and_shown(tmp_path):
    import gzip

    rcl = HELIOS.with_name("helios_vs_helios_ulg6_first500.rcl.gz")
    with gzip.open(rcl, "rt") as f:
        lines = f.read().splitlines(keepends=True)
    late = "200,0\tRecv HELIOS_A_5: (dash 55)(done)\n"  # a second answer in step 200, as a late one lands
    at = next(i for i, line in enumerate(lines) if line.startswith("200,0\tRecv HELIOS_A_5: "))
    (tmp_path / "x.rcl").write_text("".join(lines[: at + 1] + [late] + lines[at + 1:]))
    s = game_stats(HELIOS, tmp_path / "x.rcl")
    assert s.left.max_body_per_step == 2 and s.left.extra_body_examples == ["200,0 HELIOS_A_5: (dash 55)(done)"]
    assert s.right.max_body_per_step == 1 and s.right.extra_body_examples == []


def test_the_half_time_clock_set_back_is_two_steps_not_one(tmp_path):
    # seen on rcssserver 19: a goal at 149, its kick-off at 150,0; the next step is 151,0 and
    # callHalfTime sets it back to 150,0, so two steps carry the label 150,0, with referee lines between
    import gzip

    rcl = HELIOS.with_name("helios_vs_helios_ulg6_first500.rcl.gz")
    with gzip.open(rcl, "rt") as f:
        lines = f.read().splitlines(keepends=True)
    at = max(i for i, line in enumerate(lines) if line.startswith("200,0\tRecv "))
    again = ["201,0\t(referee half_time)\n", "201,0\t(referee before_kick_off)\n",
             "200,0\tRecv HELIOS_A_5: (move -10 5)(done)\n"]
    (tmp_path / "x.rcl").write_text("".join(lines[: at + 1] + again + lines[at + 1:]))
    s = game_stats(HELIOS, tmp_path / "x.rcl")
    assert s.left.max_body_per_step == 1 and s.left.extra_body_examples == []


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 21), st.floats(-53, 52.9), st.floats(-34.6, 34.6))
def test_player_records_round_trip_within_their_cell(slot, x, y):
    from soccerdecide.soccer2d.team.rcss.comm import decode_player, encode_player

    text = encode_player(slot, x, y)
    assert len(text) == 3 and set(text) <= SAY_ALPHABET
    s, dx, dy = decode_player(text)
    assert s == slot and abs(dx - x) <= 0.51 and abs(dy - y) <= 0.35


@pytest.mark.parametrize("text", ["", "p", "p12", "p1234", "B123456", "Bzzzzzz123", "q123456789", "p??????"])
def test_damaged_team_messages_decode_to_nothing(text):
    from soccerdecide.soccer2d.team.rcss.comm import decode_message

    ball, players = decode_message(text)
    assert ball is None and players == []


def _world(unum, time=20):
    w = RemoteWorld("T")
    w.update(InitReply("l", unum, "play_on"))
    w.time = time
    return w


def test_the_holder_learns_where_an_opponent_behind_him_is():
    """TeamTalk: the sender of the cycle tells the players near the ball he sees; the holder, who
    listens to him, takes the place of an opponent he has not seen for a while."""
    from soccerdecide.soccer2d.team.rcss.comm import TeamTalk, decode_message, round_robin_sender

    sender = _world(round_robin_sender(20))
    me = sender.me
    sender.pos[me] = (0.0, 10.0)
    sender.ball_pos[:] = (-10.0, 0.0)
    sender.ball_count = 3  # he did not see the ball this cycle: he is the round-robin sender only
    sender.pos[14] = (-14.0, 2.0)  # opponent 4, seen this cycle
    sender.count[14] = 0
    sender.pos[4] = (-30.0, 0.0)  # team-mate 5, seen this cycle, farther from the ball
    sender.count[4] = 0
    said = TeamTalk().message(sender)
    assert said is not None and len(said) <= 10 and said.startswith("p")
    _, players = decode_message(said)
    assert [p[0] for p in players] == [14, 4]  # the opponent near the ball first
    holder = _world(7, 21)
    holder.pos[6] = (-10.5, 0.0)
    holder.ball_pos[:] = (-10.0, 0.0)
    assert TeamTalk().attention(holder) == round_robin_sender(21)  # the holder listens to the sender
    holder.update(parse_message(f'(hear 21 40 our {sender.unum} "{said}")'))
    assert holder.count[14] == 1 and math.hypot(holder.pos[14, 0] + 14.0, holder.pos[14, 1] - 2.0) < 0.6
    fresh = _world(7, 21)
    fresh.pos[14] = (-20.0, 5.0)
    fresh.count[14] = 0  # seen this cycle: his own sight wins
    fresh.update(parse_message(f'(hear 21 40 our {sender.unum} "{said}")'))
    assert tuple(fresh.pos[14]) == (-20.0, 5.0)


def test_the_ball_speaker_adds_one_player_and_others_listen_to_him():
    from soccerdecide.soccer2d.team.rcss.comm import TeamTalk, decode_message

    w = _world(3, 23)  # not the sender of cycle 23 (unum 5)
    w.pos[2] = (-9.0, 0.0)
    w.ball_pos[:] = (-10.0, 0.0)
    w.ball_vel[:] = (1.0, 0.0)
    w.ball_count = 0
    w.pos[16] = (-12.0, 3.0)
    w.count[16] = 0
    said = TeamTalk().message(w)
    assert said.startswith("B") and len(said) == 10
    ball, players = decode_message(said)
    assert abs(ball[0] + 10.0) < 0.06 and players[0][0] == 16
    other = _world(9, 23)
    other.pos[8] = (10.0, 0.0)
    other.pos[2] = (-9.0, 0.0)
    other.count[2] = 2
    other.ball_pos[:] = (-10.0, 0.0)
    assert TeamTalk().attention(other) == 3  # the team-mate nearest the ball
