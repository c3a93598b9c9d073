"""Any text an agent sends is handled like the server would: never an exception."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.soccer2d.server.commands import CommandExecutor, CommandStats, parse_command, split_message
from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.server.physics import Physics

NAMES = st.sampled_from(["dash", "turn", "kick", "turn_neck", "catch", "move", "tackle", "change_view",
                         "say", "fly", "", "dash dash"])
ARGS = st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                          st.sampled_from(["wide", "x", "(", ")", '"', "1e400", "nan"])), max_size=3)
TEXT = st.one_of(st.text(max_size=40),
                 st.lists(st.tuples(NAMES, ARGS).map(lambda t: f"({t[0]} {' '.join(t[1])})"),
                          max_size=4).map("".join))


@settings(max_examples=300, deadline=None)
@given(TEXT)
def test_any_message_is_executed_or_counted(text: str) -> None:
    sp = ServerParams()
    phys = Physics(sp, [default_player_type(sp)], noise=True, rng=np.random.default_rng(0))
    phys.playmode = "play_on"
    stats = CommandStats()
    CommandExecutor(phys, stats).execute_text(3, "l", text)
    assert np.isfinite(phys.pos).all() and np.isfinite(phys.accel).all() and np.isfinite(phys.ball_accel).all()
    assert np.isfinite(phys.body_next).all() and np.isfinite(phys.neck_next).all()
    assert sum(stats.bad.values()) <= 2 * sum(stats.total.values())  # e.g. out of range and not allowed


def test_parse_examples() -> None:
    assert split_message("(dash 100)(turn_neck 30)") == ["(dash 100)", "(turn_neck 30)"]
    assert split_message("(dash 100") is None and split_message("dash") is None
    assert parse_command("(dash 100 -90)") == ("dash", (100.0, -90.0))
    assert parse_command("(kick 100)") is None and parse_command("(fly)") is None
    assert parse_command("(change_view wide)") == ("change_view", ("wide",))
