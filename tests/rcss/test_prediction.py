"""The world model's copy of the server's step (`rcss/prediction.py`) against the embedded physics,
which reproduces rcssserver 19's noise-free traces number for number (tests/soccer2d)."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.server.playmodes import PLAY_ON
from soccerdecide.soccer2d.team.rcss.prediction import (
    SelfState,
    SentCommands,
    kick_accel,
    step_ball,
    step_self,
)

SP = ServerParams()
PT = default_player_type(SP)


def physics_step(vx, vy, body, command):
    phys = Physics(SP, [PT], noise=False)
    phys.playmode = PLAY_ON
    phys.place_player(0, -10.0, 5.0, body)
    phys.vel[0] = (vx, vy)
    phys.reset_command_flags()
    name, args = command
    getattr(phys, name)(0, *args)
    phys.inc_objects()
    return phys


@settings(max_examples=60, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-179, 179),
       st.sampled_from(["turn", "dash", "dash_dir"]), st.floats(-180, 180), st.floats(0, 100))
def test_one_step_of_turn_and_dash_equals_the_server(vx, vy, body, kind, moment, power):
    if kind == "turn":
        command, sent = ("turn", (moment,)), SentCommands(body=("turn", (moment,)))
    elif kind == "dash":
        command, sent = ("dash", (power,)), SentCommands(body=("dash", (power,)))
    else:
        d = float(round(moment))
        command, sent = ("dash", (power, d)), SentCommands(body=("dash", (power, d)))
    phys = physics_step(vx, vy, body, command)
    me = SelfState(-10.0, 5.0, vx, vy, body, 0.0, float(SP.stamina_max), 1.0)
    got = step_self(me, sent, PT, SP)
    assert math.isclose(got.x, phys.pos[0, 0], abs_tol=1e-9) and math.isclose(got.y, phys.pos[0, 1], abs_tol=1e-9)
    assert np.allclose((got.vx, got.vy), phys.vel[0], atol=1e-9)
    assert abs((got.body - math.degrees(phys.body[0]) + 180) % 360 - 180) < 1e-6


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 0.69), st.floats(-179, 179), st.floats(-100, 100), st.floats(-180, 180))
def test_kick_acceleration_equals_the_server(dist, angle, power, direction):
    phys = Physics(SP, [PT], noise=False)
    phys.playmode = PLAY_ON
    phys.place_player(0, 0.0, 0.0, 30.0)
    r = PT.player_size + float(SP.ball_size) + dist
    bx, by = r * math.cos(math.radians(angle)), r * math.sin(math.radians(angle))
    phys.place_ball(bx, by)
    phys.reset_command_flags()
    phys.kick(0, power, direction)
    me = SelfState(0.0, 0.0, 0.0, 0.0, 30.0, 0.0, 8000.0, 1.0)
    ax, ay = kick_accel(power, direction, me, bx, by, PT, SP)
    accel = phys.ball_accel.copy()
    mag = math.hypot(*accel)
    if mag > SP.ball_accel_max:
        accel *= SP.ball_accel_max / mag
    assert np.allclose((ax, ay), accel, atol=1e-9)
    x, y, vx, vy = step_ball(bx, by, 0.0, 0.0, ax, ay, SP)
    phys.inc_objects()
    if math.hypot(x, y) > PT.player_size + float(SP.ball_size):  # else it hits the kicker (a collision)
        assert np.allclose((x, y), phys.ball_pos, atol=1e-9)


def test_sent_commands_as_the_server_executes_them():
    s = SentCommands.from_text('(turn_neck 30)(dash 100 20)(turn 40)(change_view narrow high)(say "b1")')
    assert s.body == ("dash", (100.0, 20.0)) and s.neck == 30.0 and s.view == "narrow"
    assert SentCommands.from_text("(bogus)(dash 50)") == SentCommands()  # the server drops the rest
    assert SentCommands.from_text("") == SentCommands()
