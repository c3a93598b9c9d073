"""A hostile or broken server cannot crash or bloat the 2D client (issue 20).

Real messages of a recorded game (player 7 of our base team against HELIOS-base) are damaged token by
token: numbers replaced by huge, negative, non-finite or nested values. Every damaged message either
parses to a record with sane values or comes back as `Unparsed`; the world model takes the stream
without raising; a `player_type` can only fill the slots the server's `player_types` allows.
"""

from __future__ import annotations

import math
import re
import socket
from functools import cache
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.soccer2d.team.rcss.client import UdpClient
from soccerdecide.soccer2d.team.rcss.messages import (
    GlobalView,
    InitReply,
    See,
    SenseBody,
    Unparsed,
    parse_message,
)
from soccerdecide.soccer2d.team.rcss.session import read_session
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld

SESSION = Path(__file__).parent / "data" / "base_vs_helios_player7.session.gz"
ATOM = re.compile(r'[^\s()"]+')
JUNK = ["-1", "0", "12", "300000000", "-99999999999999999999", "nan", "inf", "-inf", "1e400", "1e300",
        "()", "(x)", "((x))", "abc", '"q"', "1.5", "l", "r", "goalie"]


@cache
def received() -> tuple[str, ...]:
    return tuple(text for kind, text in read_session(SESSION) if kind == "r")


def _damage(text: str, picks: list[tuple[float, int]]) -> str:
    for where, junk in picks:
        atoms = list(ATOM.finditer(text))
        if not atoms:
            break
        m = atoms[int(where * len(atoms)) % len(atoms)]
        text = text[:m.start()] + JUNK[junk] + text[m.end():]
    return text


def _finite(record) -> bool:
    values = [v for v in vars(record).values() if isinstance(v, float)]
    return all(math.isfinite(v) for v in values)


damage = st.lists(st.tuples(st.floats(0, 1, exclude_max=True), st.integers(0, len(JUNK) - 1)), min_size=1,
                  max_size=3)


@settings(max_examples=400, deadline=None)
@given(st.integers(0, 10**6), damage)
def test_a_damaged_real_message_parses_to_sane_values_or_unparsed(which, picks):
    text = _damage(received()[which % len(received())], picks)
    msg = parse_message(text)  # never raises
    if isinstance(msg, Unparsed):
        return
    if isinstance(msg, InitReply) and msg.side is not None:
        assert msg.side in ("l", "r") and 1 <= msg.unum <= 11
    if isinstance(msg, SenseBody):
        assert _finite(msg) and msg.view_width in ("narrow", "normal", "wide")
    if isinstance(msg, See):
        for obj in msg.objects:
            assert _finite(obj) and (obj.unum is None or 1 <= obj.unum <= 11)
    if isinstance(msg, GlobalView):
        for obj in msg.objects:
            assert _finite(obj) and (obj.unum is None or 1 <= obj.unum <= 11)


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 10**6), st.lists(st.tuples(st.integers(0, 19), damage), min_size=1, max_size=6))
def test_the_world_model_takes_a_damaged_stream_without_raising(start, damaged):
    texts = received()
    first = 3 + start % (len(texts) - 30)
    stream = list(texts[:3]) + list(texts[first:first + 20])  # init, params, then 20 messages of play
    for k, picks in damaged:
        stream[3 + k] = _damage(stream[3 + k], picks)
    world = RemoteWorld("base")
    for text in stream:
        world.update(parse_message(text))
        world.team_view()
        world.world_model()
    assert len(world.player_types) <= 18


def test_player_types_only_fill_the_slots_the_server_allows():
    world = RemoteWorld("base")
    for text in received()[:30]:
        world.update(parse_message(text))
    n = len(world.player_types)
    assert n == 18  # the server's player_types
    before = list(world.player_types)
    for tid in ("300000000", "-1", "18", "inf", "1e400"):
        world.update(parse_message(f"(player_type (id {tid})(player_speed_max 9)(player_decay 0.1))"))
    assert world.player_types == before  # nothing grown, nothing overwritten


def test_datagrams_from_another_sender_are_dropped_after_init():
    server = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    server.bind(("127.0.0.1", 0))
    stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    stranger.bind(("127.0.0.1", 0))
    client = UdpClient("127.0.0.1", server.getsockname()[1], loss_timeout=2.0)
    try:
        client.send("(init PROBE (version 19))")
        _, client_addr = server.recvfrom(8192)
        own = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # the server's port for this client
        own.bind(("127.0.0.1", 0))
        own.sendto(b"(init l 7 before_kick_off)\x00", client_addr)
        assert isinstance(client.receive(1.0), InitReply)
        assert client.peer == own.getsockname()
        stranger.sendto(b"(hear 1 referee goal_l_1)\x00", client_addr)
        own.sendto(b"(sense_body 1 (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) (head_angle 0))"
                   b"\x00", client_addr)
        got = [client.receive(1.0), client.receive(1.0)]
        assert [type(m).__name__ for m in got if m is not None] == ["SenseBody"]
        assert client.stats.foreign == 1 and client.stats.received["Hear"] == 0
        own.close()
    finally:
        client.close()
        server.close()
        stranger.close()
