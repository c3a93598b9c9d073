"""The player client against a UDP peer replaying the real server's recorded messages (loopback)."""

import time

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.commands import (
    BODY_COMMANDS,
    keep_one_body_command,
    parse_command,
    split_message,
)
from soccerdecide.soccer2d.team.rcss.client import ServerLost, UdpClient, player_init
from soccerdecide.soccer2d.team.rcss.player import ANSWER_DEADLINE_S, RemotePlayer
from soccerdecide.soccer2d.team.teams import make_team
from tests.rcss.conftest import recorded

BODY = set(BODY_COMMANDS)


def _factory(world):
    return make_team("simple", "PROBE").create_agents(world.side)[world.unum - 1]


def _play(server, **kw):
    client = UdpClient("127.0.0.1", server.port, **kw)
    player = RemotePlayer(client, "PROBE", _factory, version=19)
    player.connect()
    result = None
    while result is None:
        result = player.step()
    player.bye()
    return player, result


def _run_to_end(player, server):
    """Connect, play until the player stops, say bye, and let the server finish its record."""
    player.connect()
    result = None
    while result is None:
        result = player.step()
    player.bye()
    server.done.wait(5)
    return result


def test_init_and_one_well_formed_command_set_per_cycle(replay_server):
    # a generous think time: on a loaded machine a reply later than the window would be counted in
    # the next cycle and look like two command sets in one
    server = replay_server(recorded("player_protocol_v19.txt")[1:], think_s=0.25)  # the init reply comes first
    server.messages.insert(0, recorded("player_protocol_v19.txt")[0])
    player, result = _play(server, loss_timeout=0.6)
    server.done.wait(5)
    assert server.init_text == "(init PROBE (version 19))"
    assert "gone away" in result.reason  # the recording ends: the client notices the silence
    n_sense = sum(m.startswith("(sense_body") for m in server.messages)
    assert len(server.cycles) == n_sense and player.cycles == n_sense
    for cycle in server.cycles:
        commands = [c for text in cycle for c in (split_message(text) or [])]
        parsed = [parse_command(c) for c in commands]
        assert None not in parsed, cycle
        assert sum(p[0] in BODY for p in parsed) <= 1, cycle
    assert any(cycle for cycle in server.cycles)  # the agent did act
    assert server.to_well_known == []  # after init, everything goes to the player's own port
    assert player.client.stats.received["ServerError"] == 1
    assert player.client.stats.unparsed == 0


def test_server_loss_is_noticed_within_two_seconds(replay_server):
    server = replay_server(recorded("player_protocol_v19.txt"), silent_after=30)
    client = UdpClient("127.0.0.1", server.port, loss_timeout=2.0)
    player = RemotePlayer(client, "PROBE", _factory)
    player.connect()
    result = None
    last_message = time.monotonic()
    while result is None:
        before = client.stats.received.total()
        result = player.step()
        if client.stats.received.total() != before:
            last_message = time.monotonic()
    waited = time.monotonic() - last_message
    player.bye()
    assert 1.9 <= waited <= 2.6
    assert result.reason.endswith("for 2 s: it has gone away")


def test_no_server_at_all_is_a_clear_error():
    import socket

    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    client = UdpClient("127.0.0.1", port, loss_timeout=0.3)
    with pytest.raises(ServerLost, match=r"no answer to \(init T \(version 19\)\)|refused the connection"):
        client.wait_init(player_init("T"), attempts=1)


def test_init_message_syntax_and_bad_team_names():
    assert player_init("soccerdecide", 15, goalie=True) == "(init soccerdecide (version 15) (goalie))"
    with pytest.raises(SoccerdecideError, match="one word"):
        player_init("two words")


def test_synch_mode_acts_on_think_and_answers_done(replay_server):
    real = recorded("player_protocol_v19.txt")
    params = real[1].replace("(synch_mode 0)", "(synch_mode 1)")
    cycle = [m for m in real if m.startswith("(sense_body")][:1] + [m for m in real if m.startswith("(see")][:1]
    messages = [real[0], params] + (cycle + ["(think)"]) * 5
    server = replay_server(messages, wait_after="(think)", think_s=1.0)  # the window ends at (done)
    client = UdpClient("127.0.0.1", server.port, loss_timeout=0.5)
    player = RemotePlayer(client, "PROBE", _factory)
    _run_to_end(player, server)
    assert len(server.cycles) == 5 and player.cycles == 5
    for got in server.cycles:
        got = [text for text in got if text != "(synch_see)"]  # sent once, after the init
        # one datagram per think: the commands, then (done), as librcsc sends them; never the commands
        # in one datagram and the (done) in a later one that the server could read a cycle late
        assert len(got) == 1 and got[0].endswith("(done)") and got[0].count("(done)") == 1, got
        assert got[0] != "(done)"  # the simple team acts every cycle


class _TwoBodyCommands:
    """A careless agent: a turn, then a dash, in the same cycle."""

    def act(self, world, commands) -> None:
        commands.turn(10.0)
        commands.turn_neck(5.0)
        commands.dash(80.0)


def test_an_agent_that_queues_two_body_commands_sends_only_the_first_and_it_is_counted(replay_server):
    real = recorded("player_protocol_v19.txt")
    params = real[1].replace("(synch_mode 0)", "(synch_mode 1)")
    cycle = [m for m in real if m.startswith("(sense_body")][:1] + [m for m in real if m.startswith("(see")][:1]
    server = replay_server([real[0], params] + (cycle + ["(think)"]) * 3, wait_after="(think)", think_s=1.0)
    client = UdpClient("127.0.0.1", server.port, loss_timeout=0.5)
    player = RemotePlayer(client, "PROBE", lambda world: _TwoBodyCommands(), auto_view=False, auto_say=False)
    _run_to_end(player, server)
    answers = [[text for text in got if text != "(synch_see)"] for got in server.cycles]
    assert answers == [["(turn 10)(turn_neck 5)(done)"]] * 3
    assert player.extra_body_commands == 3 and player.report()["extra_body_commands"] == 3


def test_keep_one_body_command_keeps_the_first_and_everything_else():
    assert keep_one_body_command("(dash 100)(turn_neck 3)(kick 50 0)(say \"x\")(tackle 10 on)") == (
        "(dash 100)(turn_neck 3)(say \"x\")", 2)
    assert keep_one_body_command("(turn_neck 3)(change_view wide)") == ("(turn_neck 3)(change_view wide)", 0)
    assert keep_one_body_command("") == ("", 0)
    assert keep_one_body_command("(dash 100") == ("(dash 100", 0)  # unsplittable: the server answers it


class _SlowOnCycleTwo:
    """Turns by the cycle's number (so each command says which cycle it was decided for); slow on cycle 2."""

    def __init__(self, slow_s: float) -> None:
        self.slow_s = slow_s

    def act(self, world, commands) -> None:
        if world.time == 2:
            time.sleep(self.slow_s)
        commands.turn(float(world.time))


def test_a_think_answered_after_the_server_moved_on_is_dropped_not_sent_late(replay_server):
    # rcssserver waits about a second for (done), then moves on ("Someone missed a cycle"). Sent late,
    # the answer would be executed in the next cycle beside that cycle's own commands, and its (done)
    # would end the next cycle's wait, leaving every later answer a cycle late.
    server = replay_server(_numbered_cycles(7), wait_after="(think)", think_s=0.5)
    client = UdpClient("127.0.0.1", server.port, loss_timeout=1.5)
    # 0.8 s: within our answer deadline (1 s), past this server's wait: the look-ahead catches it
    player = RemotePlayer(client, "PROBE", lambda world: _SlowOnCycleTwo(slow_s=0.8),
                          auto_view=False, auto_say=False)
    _run_to_end(player, server)
    assert len(server.cycles) == 7
    assert server.cycles[1] == []  # cycle 2: the server gave up waiting
    for cycle, got in enumerate(server.cycles, start=1):
        commands = [parse_command(c) for text in got for c in (split_message(text) or [])]
        body = [c for c in commands if c[0] in BODY]
        assert len(body) <= 1, (cycle, got)
        # whatever the server received while waiting for cycle k was decided for cycle k
        assert all(c == ("turn", (float(cycle),)) for c in body), (cycle, got)
        assert sum(text.endswith("(done)") for text in got) == (1 if body else 0), (cycle, got)
    assert player.late_cycles >= 1
    assert sum(1 for got in server.cycles if got) >= 3  # it caught up and answered the later cycles


def _numbered_cycles(n: int) -> list[str]:
    import re

    real = recorded("player_protocol_v19.txt")
    params = real[1].replace("(synch_mode 0)", "(synch_mode 1)")
    sense = next(m for m in real if m.startswith("(sense_body"))
    see = next(m for m in real if m.startswith("(see"))
    messages = [real[0], params]
    for t in range(1, n + 1):
        messages += [re.sub(r"^\(sense_body \d+", f"(sense_body {t}", sense),
                     re.sub(r"^\(see \d+", f"(see {t}", see), "(think)"]
    return messages


@pytest.mark.parametrize("deadline", [ANSWER_DEADLINE_S, None])
def test_an_answer_ready_near_the_servers_deadline_is_dropped(replay_server, deadline):
    # rcssserver gives up 1.25 s after (think); an answer ready then may reach it just after it moved
    # on, unseen by the look-ahead (the next cycle's messages are not out yet), and land a cycle late.
    # So an answer not ready within ANSWER_DEADLINE_S (1 s) is dropped even though this server would
    # still wait (1.5 s); without a deadline (offline replays) it is sent.
    server = replay_server(_numbered_cycles(4), wait_after="(think)", think_s=1.5)
    client = UdpClient("127.0.0.1", server.port, loss_timeout=2.0)
    player = RemotePlayer(client, "PROBE", lambda world: _SlowOnCycleTwo(slow_s=1.1), auto_view=False,
                          auto_say=False, answer_deadline_s=deadline)
    _run_to_end(player, server)
    assert len(server.cycles) == 4
    if deadline is None:
        assert server.cycles[1] == ["(turn 2)(done)"] and player.late_cycles == 0
    else:
        assert server.cycles[1] == [] and player.late_cycles == 1
    assert [server.cycles[k] for k in (0, 2, 3)] == [["(synch_see)", "(turn 1)(done)"], ["(turn 3)(done)"],
                                                     ["(turn 4)(done)"]]
