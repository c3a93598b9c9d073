"""Referee transitions on scripted situations (ball out on each line, goals, half time, full time)."""

from __future__ import annotations

import pytest

from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams

from .helpers import IdleTeam


def playing(half_time_s: int = 300) -> Match:
    m = Match(IdleTeam("L"), IdleTeam("R"), seed=1, noise=False, kick_off_wait=1,
              server_params=ServerParams(half_time=half_time_s))
    m.cycle()  # before_kick_off -> kick_off_l
    assert m.playmode == "kick_off_l"
    m.ref.change_play_mode("play_on")
    return m


def roll(m: Match, x: float, y: float, vx: float, vy: float, toucher: int | None) -> None:
    m.phys.place_ball(x, y, vx, vy)
    m.ref.last_touched = -1 if toucher is None else toucher
    m.ref.prev_ball = (x, y)
    m.cycle()


@pytest.mark.parametrize(("x", "y", "vx", "vy", "toucher", "mode", "ball"), [
    (10.0, -33.9, 0.0, -0.5, 3, "kick_in_r", (10.5 * 0 + 10.0, -34.0)),   # top touch line, left touched
    (-20.0, 33.9, 0.0, 0.5, 14, "kick_in_l", (-20.0, 34.0)),            # bottom touch line, right touched
    (-52.4, 20.0, -0.5, 0.0, 2, "corner_kick_r", (-51.5, 33.0)),        # own goal line by left: corner
    (-52.4, -20.0, -0.5, 0.0, 13, "goal_kick_l", (-47.0, -9.16)),       # by right: goal kick
    (52.4, 15.0, 0.5, 0.0, 12, "corner_kick_l", (51.5, 33.0)),
    (52.4, -15.0, 0.5, 0.0, 4, "goal_kick_r", (47.0, -9.16)),
])
def test_ball_out_of_play(x, y, vx, vy, toucher, mode, ball) -> None:
    m = playing()
    roll(m, x, y, vx, vy, toucher)
    assert m.playmode == mode
    assert tuple(m.phys.ball_pos) == pytest.approx(ball)
    assert tuple(m.phys.ball_vel) == (0.0, 0.0)


def test_goal_then_kick_off_after_51_stopped_cycles() -> None:
    m = playing()
    roll(m, 52.4, 0.0, 0.6, 0.0, 9)
    assert m.playmode == "goal_l" and m.score == (1, 0)
    t = m.time
    stopped = 0
    while m.playmode == "goal_l":
        m.cycle()
        stopped += 1
        assert m.time in (t, t + 1)
    assert stopped == 51 and m.playmode == "kick_off_r" and m.time == t + 1
    # everyone back in his own half, the left team outside the centre circle
    assert (m.phys.pos[:11, 0] <= 0).all() and (m.phys.pos[11:, 0] >= 0).all()
    d = (m.phys.pos[:11] ** 2).sum(axis=1) ** 0.5
    assert (d >= 9.15).all()
    assert ("goal_l_1" in [msg for _, _, msg in m.referee_log])


def test_goal_for_right_team() -> None:
    m = playing()
    roll(m, -52.4, 3.0, -0.7, 0.1, 20)
    assert m.playmode == "goal_r" and m.score == (0, 1)


def test_shot_wide_of_post_is_no_goal() -> None:
    m = playing()
    roll(m, 52.4, 7.5, 0.6, 0.0, 9)
    assert m.playmode == "goal_kick_r" and m.score == (0, 0)


def test_set_play_first_kick_starts_play_on_and_opponents_cleared() -> None:
    m = playing()
    roll(m, 0.0, -33.9, 0.0, -0.5, 3)  # -> kick_in_r at (0, -34)
    assert m.playmode == "kick_in_r"
    m.phys.place_player(2, 1.0, -33.0)  # a left player too close to the ball
    m.cycle()
    d = ((m.phys.pos[2] - m.phys.ball_pos) ** 2).sum() ** 0.5
    assert d >= 9.15
    m.phys.place_player(14, 0.5, -34.0)
    m.phys.kick(14, 50.0, 0.0)
    assert m.playmode == "play_on"


def test_drop_ball_when_nobody_takes_the_kick_in() -> None:
    m = playing()
    roll(m, 0.0, 33.9, 0.0, 0.5, 3)
    assert m.playmode == "kick_in_r"
    for _ in range(99):
        m.cycle()
    assert m.playmode == "kick_in_r"
    m.cycle()
    assert m.playmode == "play_on"
    assert ("drop_ball" in [msg for _, _, msg in m.referee_log])


def test_goalie_catch_inside_and_outside_penalty_area() -> None:
    m = playing()
    m.phys.place_player(0, -48.0, 0.0, body_deg=0.0)
    m.phys.place_ball(-47.2, 0.0)
    assert m.phys.catch(0, 0.0) == "caught"
    assert m.playmode == "free_kick_l" and m.phys.ball_catcher == 0
    m2 = playing()
    m2.phys.place_player(0, -30.0, 0.0, body_deg=0.0)
    m2.phys.place_ball(-29.2, 0.0)
    m2.phys.catch(0, 0.0)
    assert m2.playmode == "catch_fault_l"


def test_half_time_and_full_time() -> None:
    m = playing(half_time_s=5)  # 50 cycles per half
    seen = []
    while not m.over:
        m.cycle()
        seen.append((m.time, m.playmode))
    assert (50, "kick_off_r") in seen
    assert seen[-1] == (100, "time_over")
    assert [e for e in m.referee_log if e[2] in ("half_time", "before_kick_off", "kick_off_r", "time_up")] == [
        (50, 0, "half_time"), (50, 0, "before_kick_off"), (50, 0, "kick_off_r"), (100, 0, "time_up")]


def test_ball_stuck_is_dropped() -> None:
    m = playing()
    m.phys.place_ball(20.0, 10.0)
    for _ in range(100):  # the first cycle notes the new ball position, then 100 cycles of no motion
        m.cycle()
        assert m.playmode == "play_on"
    m.cycle()
    assert [e for e in m.referee_log if e[2] == "drop_ball"] == [(m.time, 0, "drop_ball")]


def test_offside_then_free_kick_for_the_defenders() -> None:
    m = playing()
    phys = m.phys
    for k in range(11, 22):
        phys.place_player(k, -10.0 - k, 20.0)
    phys.place_player(11, 50.0, 0.0)   # their goalie
    phys.place_player(12, 30.0, 5.0)   # their last defender: the offside line is x = 30
    phys.place_player(9, 40.0, -6.0)   # our attacker beyond it
    phys.place_player(8, 35.0, 10.0)   # another attacker beyond it, who will not play the ball
    phys.place_player(3, 0.0, 0.0, body_deg=0.0)
    phys.place_ball(0.5, 0.0)
    phys.kick(3, 100.0, 0.0)
    assert [c[0] for c in m.ref.offside_candidates] == [8, 9]
    m.cycle()
    phys.place_ball(40.5, -6.0)
    phys.kick(9, 50.0, 0.0)
    assert m.playmode == "offside_l"
    assert tuple(phys.ball_pos) == pytest.approx((30.0, -6.0))
    for _ in range(31):
        m.cycle()
    assert m.playmode == "free_kick_r"
    assert (phys.pos[:11, 0] <= 30.0 + 1e-9).all()  # the offside team put back behind the line


def test_no_offside_in_own_half_or_behind_the_ball() -> None:
    m = playing()
    phys = m.phys
    for k in range(11, 22):
        phys.place_player(k, 40.0 + (k - 11) * 0.5, 30.0 - (k - 11) * 3)
    phys.place_player(9, 20.0, 0.0)    # beyond the ball, but not beyond the second-last opponent
    phys.place_player(3, 0.0, 0.0, body_deg=0.0)
    phys.place_ball(0.5, 0.0)
    phys.kick(3, 100.0, 0.0)
    assert m.ref.offside_candidates == []


def _two_kick(m: Match, first: tuple[int, float], second: tuple[int, float]) -> None:
    """Two players kick the ball in the same cycle (the first, then the second, each `(player, power)`,
    straight at the top touch line), then the ball rolls out."""
    m.phys.place_ball(10.0, -33.0)
    m.phys.place_player(1, 10.0, -32.3, body_deg=-90.0)   # left 2, below the ball
    m.phys.place_player(13, 10.6, -32.5, body_deg=-90.0)  # right 3, beside him
    m.ref.prev_ball = (10.0, -33.0)
    for i, power in (first, second):
        assert m.phys.kick(i, power, 0.0) == "kick"
    while m.playmode == "play_on" and m.time < 200:
        m.cycle()


@pytest.mark.parametrize("order", ["strong first", "strong last"])
def test_of_two_kicks_in_one_cycle_the_stronger_is_the_last_touch(order) -> None:
    # rcssserver's TouchRef::kickTaken: within one cycle the touch with the larger acceleration is the
    # last touch, whichever came first (the server reads its clients in arrival order). The strong
    # kick is right 3's: the ball goes out off him, a kick-in for the left. Ours took the last
    # processed touch, so that the order the commands came in decided who got the kick-in.
    m = playing()
    strong, weak = (13, 100.0), (1, 5.0)
    _two_kick(m, *((strong, weak) if order == "strong first" else (weak, strong)))
    assert m.playmode == "kick_in_l"


def test_a_collision_in_the_cycle_of_a_kick_does_not_take_the_last_touch() -> None:
    # TouchRef::ballTouched: a collision counts with acceleration 0, after any kick of the same cycle
    m = playing()
    m.phys.place_ball(10.0, -33.0)
    m.ref.prev_ball = (10.0, -33.0)
    m.phys.last_kick_accel = 1.0
    m.ref.touch_ref.kick_taken(13)  # right 3 kicked (the referee is told so, with his acceleration) ...
    m.ref.touch_ref.ball_touched(1)  # ... then left 2 is bumped by the ball in the same cycle
    assert m.ref.last_touched == 13
    m.cycle()
    m.ref.touch_ref.ball_touched(1)  # the next cycle, a touch of any strength is the last touch
    assert m.ref.last_touched == 1
