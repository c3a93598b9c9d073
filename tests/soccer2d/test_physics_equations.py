"""Physics against values computed by hand from the server's equations (noise off)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.server.physics import (
    BALL_COLLIDE,
    KICK_FAULT,
    PLAYER_COLLIDE,
    Physics,
    dash_dir_rate,
)


def make(noise: bool = False, seed: int = 0) -> Physics:
    sp = ServerParams()
    phys = Physics(sp, [default_player_type(sp)], noise=noise, rng=np.random.default_rng(seed))
    phys.enabled[:] = False
    phys.enabled[:2] = True
    phys.playmode = "play_on"
    phys.place_player(0, 0.0, 0.0, body_deg=0.0)
    phys.place_player(1, 30.0, 30.0, body_deg=0.0)
    phys.place_ball(20.0, -20.0)
    return phys


def step(phys: Physics) -> None:
    phys.reset_command_flags()
    phys.inc_objects()
    phys.update_stamina()


def test_ball_decay_sequence_is_geometric() -> None:
    phys = make()
    phys.place_ball(0.0, 0.0, 1.5, 0.0)
    x = 0.0
    for k in range(1, 21):
        step(phys)
        x += 1.5 * 0.94 ** (k - 1)
        assert phys.ball_vel[0] == pytest.approx(1.5 * 0.94 ** k, rel=1e-12)
        assert phys.ball_pos[0] == pytest.approx(x, rel=1e-12)


@pytest.mark.parametrize(("dist", "angle", "expected"), [
    (0.4, 0.0, 2.7 * (1 - 0.25 * 0.015 / 0.7)),          # 2.685536: just in front
    (0.8, 45.0, 2.7 * (1 - 0.0625 - 0.25 * 0.415 / 0.7)),  # 2.131071
    (1.0, 90.0, 2.7 * (1 - 0.125 - 0.25 * 0.615 / 0.7)),   # 1.769464: at the side
    (0.6, 180.0, 2.7 * (1 - 0.25 - 0.25 * 0.215 / 0.7)),   # 1.817679: behind
])
def test_kick_effective_power(dist: float, angle: float, expected: float) -> None:
    phys = make()
    a = math.radians(angle)
    phys.place_ball(dist * math.cos(a), dist * math.sin(a))
    assert phys.kick(0, 100.0, 0.0) == "kick"
    assert math.hypot(*phys.ball_accel) == pytest.approx(expected, rel=1e-12)
    assert phys.ball_accel[1] == pytest.approx(0.0, abs=1e-12)  # direction = body + kick dir


def test_kick_out_of_reach_is_a_fault_and_not_counted() -> None:
    phys = make()
    phys.place_ball(1.1, 0.0)  # kickable area 0.3 + 0.085 + 0.7 = 1.085
    assert phys.kick(0, 100.0, 0.0) == "fault"
    assert phys.state[0] & KICK_FAULT
    assert phys.counts[0, 0] == 0 and not phys.ball_accel.any()


def test_ball_speed_cap() -> None:
    phys = make()
    phys.place_ball(0.5, 0.0, 2.5, 0.0)
    phys.kick(0, 100.0, 0.0)
    step(phys)
    assert phys.ball_vel[0] == pytest.approx(3.0 * 0.94)  # capped at ball_speed_max, then decayed


@pytest.mark.parametrize(("effort", "stamina", "direction", "accel"), [
    (1.0, 8000.0, 0.0, 0.6),                 # 100 * 0.006
    (0.8, 8000.0, 0.0, 0.48),                # effort scales
    (1.0, 30.0, 0.0, 0.48),                  # stamina 30 + extra 50 -> power 80 (one-body dash, Match's default)
    (1.0, 8000.0, 90.0, 0.6 * 0.4),          # side_dash_rate 0.4
    (1.0, 8000.0, 180.0, 0.6 * 0.7),         # back_dash_rate 0.7
])
def test_dash_acceleration(effort: float, stamina: float, direction: float, accel: float) -> None:
    phys = make()
    phys.effort[0] = effort
    phys.stamina[0] = stamina
    phys.dash(0, 100.0, direction)
    assert math.hypot(*phys.accel[0]) == pytest.approx(accel, rel=1e-12)
    th = math.atan2(phys.accel[0, 1], phys.accel[0, 0])
    assert math.degrees(th) == pytest.approx(direction if direction <= 180 else direction - 360)
    assert phys.stamina[0] == pytest.approx(max(0.0, stamina - 100.0))


def test_exhausted_dash_turns_the_body_by_the_legs_difference() -> None:
    """Server 19's unequal legs (`two_legs`, the UDP server's physics): an unpaid dash splits the stamina
    40 (left leg) and 80 * 50 / 90 (right leg), the legs push with power 80 and 88.9, and the body turns by
    omega = (v_left - v_right) / (2 size)."""
    phys = make()
    phys.two_legs = True
    phys.stamina[0] = 30.0
    phys.dash(0, 100.0)
    assert math.hypot(*phys.accel[0]) == pytest.approx(0.006 * (80.0 + 2 * 80.0 * 50.0 / 90.0) / 2, rel=1e-12)
    left, right = 0.006 * 80.0, 0.006 * 2 * 80.0 * 50.0 / 90.0
    assert phys.body_next[0] == pytest.approx((left - right) / 0.6, rel=1e-12)
    assert phys.stamina[0] == 0.0
    paid = make()
    paid.two_legs = True
    paid.dash(0, 100.0)
    assert paid.body_next[0] == 0.0  # a paid dash: equal legs, no turn


def test_dash_dir_rate_interpolates() -> None:
    assert dash_dir_rate(45.0, 0.4, 0.7) == pytest.approx(0.4 + 0.6 * 0.5)
    assert dash_dir_rate(135.0, 0.4, 0.7) == pytest.approx(0.7 - 0.3 * 0.5)


def test_turn_with_inertia_at_speed() -> None:
    phys = make()
    phys.vel[0] = (0.5, 0.0)
    phys.turn(0, 90.0)
    step(phys)
    assert math.degrees(phys.body[0]) == pytest.approx(90.0 / (1.0 + 5.0 * 0.5))  # 25.714


def test_player_speed_cap_and_decay() -> None:
    phys = make()
    phys.vel[0] = (1.0, 0.0)
    phys.dash(0, 100.0)
    step(phys)
    assert phys.vel[0, 0] == pytest.approx(1.05 * 0.4)
    assert phys.pos[0, 0] == pytest.approx(1.05)


def test_player_collision_separates_and_bounces() -> None:
    phys = make()
    phys.place_player(1, 0.4, 0.0)
    phys.vel[0] = (0.2, 0.0)
    phys.vel[1] = (-0.2, 0.0)
    phys.collisions()
    d = math.hypot(*(phys.pos[0] - phys.pos[1]))
    assert d >= 0.6  # player_size * 2
    assert phys.pos[0, 0] == pytest.approx(0.2 - 0.3, abs=1e-6)  # midpoint 0.2, half distance 0.3
    assert phys.vel[0, 0] == pytest.approx(-0.02) and phys.vel[1, 0] == pytest.approx(0.02)
    assert phys.state[0] & PLAYER_COLLIDE


def test_ball_collision_in_play_on() -> None:
    phys = make()
    phys.place_ball(0.2, 0.0, -1.0, 0.0)
    phys.collisions()
    assert math.hypot(*(phys.ball_pos - phys.pos[0])) >= 0.385 - 1e-9
    assert phys.ball_vel[0] == pytest.approx(0.1)
    assert phys.state[0] & BALL_COLLIDE


def test_stamina_recovery_and_capacity() -> None:
    phys = make()
    phys.stamina[0] = 2000.0  # below recover_dec_thr * stamina_max = 2400 and effort_dec_thr 2400
    step(phys)
    assert phys.recovery[0] == pytest.approx(1.0 - 0.002)
    assert phys.effort[0] == pytest.approx(1.0 - 0.005)
    assert phys.stamina[0] == pytest.approx(2000.0 + 0.998 * 45.0)
    assert phys.capacity[0] == pytest.approx(130600.0 - 0.998 * 45.0)


def test_goalie_catch_moves_goalie_to_ball() -> None:
    phys = make()
    phys.goalie[0] = True
    phys.place_ball(1.0, 0.0)
    assert phys.catch(0, 0.0) == "caught"
    assert math.hypot(*(phys.ball_pos - phys.pos[0])) == pytest.approx(0.385)
    assert phys.catch_ban[0] == 5


def test_catch_by_field_player_is_a_fault() -> None:
    phys = make()
    phys.goalie[0] = False
    phys.place_ball(1.0, 0.0)
    assert phys.catch(0, 0.0) == "fault"


def test_noise_is_seeded_and_off_means_exact() -> None:
    runs = []
    for seed in (5, 5, 6):
        phys = make(noise=True, seed=seed)
        phys.place_ball(0.0, 0.0, 2.0, 0.0)
        for _ in range(10):
            step(phys)
        runs.append(phys.ball_pos.copy())
    assert np.array_equal(runs[0], runs[1]) and not np.array_equal(runs[0], runs[2])
    exact = make(noise=False)
    exact.place_ball(0.0, 0.0, 2.0, 0.0)
    for _ in range(10):
        step(exact)
    assert exact.ball_pos[0] == pytest.approx(2.0 * (1 - 0.94 ** 10) / 0.06) and exact.ball_pos[1] == 0.0
    assert not np.array_equal(runs[0], exact.ball_pos)


def test_goal_post_bounces_ball() -> None:
    phys = make()
    # straight at the near post of the right goal (52.44, 7.07): the ball must not pass through it
    phys.place_ball(51.0, 7.07, 1.5, 0.0)
    step(phys)
    assert phys.ball_pos[0] < 52.44 and phys.ball_vel[0] < 0


def test_trainer_position_only_move_keeps_velocity_and_body() -> None:
    """`(move (player T U) x y)` keeps velocity and body (`Stadium::movePlayer`); with a body and a
    velocity both are set."""
    phys = make()
    phys.place_player(0, 0.0, 0.0, body_deg=30.0)
    phys.vel[0] = (0.5, -0.2)
    phys.trainer_move(0, 10.0, 5.0)
    assert tuple(phys.pos[0]) == (10.0, 5.0) and tuple(phys.vel[0]) == (0.5, -0.2)
    assert math.degrees(phys.body[0]) == pytest.approx(30.0) and phys.body_next[0] == phys.body[0]
    phys.trainer_move(0, 1.0, 2.0, 90.0, (0.0, 0.1))
    assert tuple(phys.vel[0]) == (0.0, 0.1) and math.degrees(phys.body_next[0]) == pytest.approx(90.0)
