"""Each meta-level action in a controlled set-up, over seeded repetitions with noise on."""

from __future__ import annotations

import math

import pytest

from soccerdecide.soccer2d.team.actions import Action, execute
from soccerdecide.soccer2d.team.regions import HALF_WIDTH

from .setups import ball_distance_to, kickable_by, run_until, setup

REPS = 20


def rate(trial, reps: int = REPS) -> float:
    """Success rate over seeds 0..reps-1 (printed, shown with `pytest -s`, quoted in docs/team2d.md)."""
    r = sum(bool(trial(seed)) for seed in range(reps)) / reps
    print(f"success rate {trial.__qualname__.split('.')[0]}: {r:.0%} of {reps}")
    return r


def test_shoot_from_16_m_into_an_empty_goal_scores_at_least_90_percent() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.SHOOT, seed, {9: (36.0, 3.0, 0.0)}, ball=(36.6, 3.0))
        run_until(m, lambda m: m.score[0] > 0 or m.playmode != "play_on", 40)
        return m.score[0] == 1
    assert rate(trial) >= 0.9


@pytest.mark.parametrize("action", [Action.FORWARD_PASS, Action.DIRECT_PASS_ATTACK])
def test_direct_pass_to_a_free_teammate_15_m_away_is_received(action: Action) -> None:
    def trial(seed: int) -> bool:
        m = setup(action, seed, {5: (0.0, 0.0, 0.0), 9: (15.0, 0.0, 180.0)}, ball=(0.6, 0.0))
        return run_until(m, lambda m: kickable_by(m, 9), 60)
    assert rate(trial) >= 0.85


def test_clear_ball_sends_the_ball_at_least_30_m_from_our_goal() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.CLEAR_BALL, seed, {2: (-40.0, 5.0, 0.0)}, {8: (-36.0, 3.0, 180.0)}, ball=(-39.4, 5.0))
        run_until(m, lambda m: m.playmode != "play_on", 60)
        return ball_distance_to(m, -52.5, 0.0) >= 30.0
    assert rate(trial) == 1.0


def test_dribble_keeps_possession_over_10_m_without_opponents() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.DRIBBLE, seed, {6: (0.0, 0.0, 0.0)}, ball=(0.6, 0.0))
        for _ in range(60):
            m.cycle()
            gap = math.hypot(*(m.phys.ball_pos - m.phys.pos[6]))
            if gap > 5.0 or m.playmode != "play_on":
                return False
            if m.phys.pos[6, 0] >= 10.0 and kickable_by(m, 6):
                return True
        return False
    assert rate(trial) >= 0.9


def test_turn_to_opponent_goal_keeps_the_ball_kickable() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.TURN_TO_OPPONENT_GOAL, seed, {6: (0.0, 0.0, 180.0)}, ball=(-0.6, 0.2))
        for _ in range(8):
            m.cycle()
            if not kickable_by(m, 6):
                return False
        return abs(math.degrees(m.phys.body[6])) <= 15.0
    assert rate(trial) == 1.0


def test_outplay_opponent_gets_past_him_and_wins_the_ball_back() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.OUTPLAY_OPPONENT, seed, {6: (0.0, 0.0, 0.0)}, {5: (4.0, 0.0, 180.0)}, ball=(0.6, 0.0))
        return run_until(m, lambda m: kickable_by(m, 6) and m.phys.pos[6, 0] > 5.0 and not kickable_by(m, 16), 50)
    assert rate(trial) >= 0.8


def test_through_pass_is_received_behind_the_defensive_line() -> None:
    line = {2: (28.0, -10.0, 180.0), 3: (28.0, 12.0, 180.0), 0: (50.0, 0.0, 180.0)}

    def trial(seed: int) -> bool:
        m = setup(Action.THROUGH_PASS, seed, {6: (10.0, 0.0, 0.0), 9: (24.0, 2.0, 0.0)}, line, ball=(10.6, 0.0))
        return run_until(m, lambda m: kickable_by(m, 9) and m.phys.pos[9, 0] > 28.0, 60)
    assert rate(trial) >= 0.8


def test_leading_pass_is_received_ahead_of_the_receiver() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.LEADING_PASS, seed, {6: (0.0, 0.0, 0.0), 9: (14.0, 10.0, 0.0)}, {4: (14.0, 16.0, 180.0)},
                  ball=(0.6, 0.0))
        return run_until(m, lambda m: kickable_by(m, 9) and m.phys.pos[9, 0] > 16.0, 60)
    assert rate(trial) >= 0.8


def test_direct_pass_buildup_reaches_the_free_midfielder() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.DIRECT_PASS_BUILDUP, seed, {2: (-30.0, 0.0, 0.0), 6: (-15.0, 6.0, 180.0),
                                                     9: (-10.0, -4.0, 180.0)}, ball=(-29.4, 0.0))
        return run_until(m, lambda m: kickable_by(m, 6), 60)
    assert rate(trial) >= 0.85


def test_back_pass_goes_to_the_teammate_behind() -> None:
    def trial(seed: int) -> bool:
        # the team-mate stands at his strategic position behind, at 140 deg: seen when the head turns
        m = setup(Action.BACK_PASS, seed, {6: (10.0, 0.0, 0.0), 5: (-6.5, -14.0, 0.0)}, {4: (13.0, 0.0, 180.0)},
                  ball=(10.6, 0.0))
        return run_until(m, lambda m: kickable_by(m, 5), 60)
    assert rate(trial) >= 0.85


def test_cross_from_the_wing_reaches_the_penalty_area() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.CROSS, seed, {8: (40.0, -28.0, 0.0), 9: (42.0, 2.0, 180.0)}, ball=(40.6, -28.0))
        return run_until(m, lambda m: kickable_by(m, 9) and m.phys.ball_pos[0] > 36.0
                         and abs(m.phys.ball_pos[1]) < 20.16, 60)
    assert rate(trial) >= 0.8


def test_hold_ball_keeps_it_away_from_the_opponent() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.HOLD_BALL, seed, {6: (0.0, 0.0, 0.0)}, {5: (1.8, 0.5, 180.0)}, ball=(0.6, 0.0))
        for _ in range(20):
            m.cycle()
            if not kickable_by(m, 6) or kickable_by(m, 16):
                return False
        return True
    assert rate(trial) >= 0.9


def test_switch_wing_plays_the_ball_to_the_far_side() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.SWITCH_WING, seed, {6: (0.0, -20.0, 0.0), 7: (8.0, 18.0, 180.0)},
                  {4: (3.0, -18.0, 180.0), 5: (2.0, -23.0, 180.0)}, ball=(0.6, -20.0))
        return run_until(m, lambda m: kickable_by(m, 7), 60)
    assert rate(trial) >= 0.85


def test_kick_out_plays_the_ball_over_the_touch_line() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.KICK_OUT, seed, {2: (-30.0, -25.0, 0.0)}, {8: (-28.5, -25.0, 180.0)}, ball=(-29.4, -25.0))
        run_until(m, lambda m: m.playmode != "play_on", 40)
        return m.playmode == "kick_in_r" and abs(m.phys.ball_pos[1]) >= HALF_WIDTH - 0.1
    assert rate(trial) == 1.0


def test_execute_rejects_an_unknown_action_number() -> None:
    with pytest.raises(ValueError, match="meta-level action must be 1..15, got 16"):
        execute(16, None, None)  # type: ignore[arg-type]


def test_goalie_catches_a_shot_in_his_penalty_area() -> None:
    def trial(seed: int) -> bool:
        m = setup(Action.CLEAR_BALL, seed, {0: (-51.0, 0.0, 0.0)}, {9: (-38.0, 1.0, 180.0)}, ball=(-38.6, 1.0))
        m.phys.ball_vel[:] = (-2.2, 0.1)
        run_until(m, lambda m: m.playmode != "play_on", 30)
        return m.playmode == "free_kick_l" and m.phys.ball_catcher == 0
    assert rate(trial, 10) >= 0.9
