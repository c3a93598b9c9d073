"""Every real server message parses; parameters match the server's defaults; garbage never crashes."""

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.soccer2d.server.params import PlayerParams, ServerParams
from soccerdecide.soccer2d.team.rcss.messages import (
    GlobalView,
    Hear,
    InitReply,
    Params,
    See,
    SenseBody,
    ServerError,
    Unparsed,
    parse_message,
)
from tests.rcss.conftest import PROTOCOL, recorded

CONF = PROTOCOL.parent / "server_default_conf"
PHYSICS = PROTOCOL.parent / "physics"


@pytest.mark.parametrize("name", ["player_protocol_v19.txt", "player_protocol_v15.txt", "trainer_protocol.txt"])
def test_every_recorded_message_parses(name):
    messages = [parse_message(m) for m in recorded(name)]
    assert [m for m in messages if isinstance(m, Unparsed)] == []
    assert sum(isinstance(m, Params) and m.kind == "player_type" for m in messages) == 18


def test_every_message_of_the_physics_traces_parses():
    n = 0
    for path in PHYSICS.glob("*.jsonl"):
        for line in path.read_text().splitlines()[1:]:
            for text in json.loads(line).get("raw", {}).values():
                assert not isinstance(parse_message(text), Unparsed), text
                n += 1
    assert n > 300


# Parameters the recording run set on its command line (the trainer needs coach mode; logs went to
# "."), and player::random_seed, which the server draws at start when the file says -1.
RECORDING_OVERRIDES = {"coach", "game_log_dir", "text_log_dir", "keepaway_logging"}


def _equal(a, b) -> bool:
    if isinstance(b, bool):
        return bool(a) == b
    if isinstance(b, int | float) and isinstance(a, int | float):
        return abs(a - b) <= 1e-9 * max(1.0, abs(b))
    return str(a) == str(b)


@pytest.mark.parametrize("name", ["player_protocol_v19.txt", "player_protocol_v15.txt"])
def test_server_and_player_params_equal_the_default_conf_files(name):
    msgs = [parse_message(m) for m in recorded(name)]
    server = next(m for m in msgs if isinstance(m, Params) and m.kind == "server_param").values
    player = next(m for m in msgs if isinstance(m, Params) and m.kind == "player_param").values
    sp = dict(ServerParams.from_file(CONF / "server.conf").items())
    pp = dict(PlayerParams.from_file(CONF / "player.conf").items())
    assert set(server) <= set(sp) and len(server) >= 180
    assert {k for k, v in server.items() if not _equal(v, sp[k])} == RECORDING_OVERRIDES
    assert {k for k, v in player.items() if not _equal(v, pp[k])} == {"random_seed"}
    assert pp["random_seed"] == -1


def test_fields_of_the_main_messages():
    v19 = [parse_message(m) for m in recorded("player_protocol_v19.txt")]
    init = v19[0]
    assert init == InitReply("l", 1, "before_kick_off")
    sb = next(m for m in v19 if isinstance(m, SenseBody))
    assert (sb.time, sb.view_quality, sb.view_width, sb.stamina, sb.capacity) == (0, "high", "normal", 8000, 130600)
    assert sb.counts["change_focus"] == 0 and sb.counts["dash"] == 0
    see = next(m for m in v19 if isinstance(m, See))
    centre = next(o for o in see.objects if o.name == ("f", "c"))
    assert (centre.kind, centre.distance, centre.direction) == ("flag", 0.5, 0.0)
    hears = [m for m in v19 if isinstance(m, Hear)]
    assert Hear(0, "self", "hello") in hears and Hear(0, "referee", "play_on") in hears
    assert ServerError("illegal_command_form") in v19
    v15 = [parse_message(m) for m in recorded("player_protocol_v15.txt")]
    assert "change_focus" not in next(m for m in v15 if isinstance(m, SenseBody)).counts


def test_trainer_look_is_a_global_view():
    msgs = [parse_message(m) for m in recorded("trainer_protocol.txt")]
    look = next(m for m in msgs if isinstance(m, GlobalView) and m.kind == "look")
    ball = next(o for o in look.objects if o.kind == "ball")
    player = next(o for o in look.objects if o.kind == "player")
    assert (ball.x, ball.y) == (10.0, 5.0)
    assert (player.team, player.unum, player.x, player.body, player.neck) == ("PROBE", 1, -0.5, 3.0, 20.0)


def test_fullstate_with_kicking_flag():
    text = ("(fullstate 3 (pmode play_on) (vmode high normal) (score 0 0) ((b) -6.9 0 2.5 0) "
            "((p l 1 g 0) -10 0 0 0 0 0 (stamina 7945 1 1 130555) k))")
    fs = parse_message(text)
    assert isinstance(fs, GlobalView) and fs.playmode == "play_on"
    p = next(o for o in fs.objects if o.kind == "player")
    assert p.goalie and p.stamina == (7945, 1, 1, 130555)


@settings(max_examples=400, deadline=None)
@given(st.text(alphabet=st.sampled_from(list('()"abc 0123456789.-_\\x\n')), max_size=80) | st.text(max_size=60))
def test_garbage_never_crashes_the_parser(text):
    msg = parse_message(text)
    assert msg is not None


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(recorded("player_protocol_v19.txt")), st.integers(0, 400), st.text(max_size=5))
def test_damaged_real_messages_never_crash(message, cut, junk):
    parse_message(message[:cut] + junk + message[cut:])
