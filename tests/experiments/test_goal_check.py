"""Issue 16's goal check: the time criterion is the time to the goal state, which every trial has."""
from __future__ import annotations

import math

from soccerdecide.experiments.humanoid_experiment import GOAL_TIME_RATIO, choose_consistency, goal_check
from soccerdecide.humanoid.placements import Placement
from soccerdecide.humanoid.trials import TrialMetrics, TrialResult


def _trial(i: int, end_time: float, time_total: float, changes: int = 5, falls: int = 0) -> TrialResult:
    m = TrialMetrics(success=True, time_dis=end_time / 2, angle=10.0, time_total=time_total,
                     action_changes=changes, falls=falls, end_time=end_time, cycles=int(end_time * 50))
    return TrialResult("x", i, i, Placement(ball=(0.0, 0.0), robot=(1.0, 1.0, 0.0)), m)


def test_a_fast_time_total_on_few_trials_does_not_pass_a_slow_engine() -> None:
    # the operator lines up on every trial; the engine lines up quickly on half of them and, on the other
    # half, reaches the goal state late without ever lining up (time total missing there)
    operator = [_trial(i, 20.0, 18.0) for i in range(10)]
    engine = [_trial(i, 20.0, 18.0) if i % 2 == 0 else _trial(i, 40.0, math.nan) for i in range(10)]
    g = goal_check(engine, operator)
    assert g["time_ratio"] == 1.0 and g["time_n"] == 5      # seed A's time total alone would pass it
    assert math.isclose(g["end_time_ratio"], 1.5)
    assert not g["time_ok"] and not g["met"] and g["criteria_met"] == 3


def test_an_engine_as_fast_to_the_goal_state_passes_the_time_criterion() -> None:
    operator = [_trial(i, 20.0, 18.0, changes=10, falls=1) for i in range(10)]
    engine = [_trial(i, 20.0 * GOAL_TIME_RATIO * 0.99, math.nan) for i in range(10)]
    g = goal_check(engine, operator)
    assert g["time_n"] == 0 and math.isnan(g["time_ratio"])
    assert g["time_ok"] and g["met"]


def test_the_validation_rule_counts_the_time_to_the_goal_state() -> None:
    operator = [_trial(i, 20.0, 18.0, changes=10, falls=1) for i in range(10)]
    slow = [_trial(i, 30.0, 18.0) for i in range(10)]       # lined up as fast, goal state late
    fast = [_trial(i, 21.0, math.nan) for i in range(10)]
    (hold, period, confirm), rows = choose_consistency({(2, 25): slow, (3, 25): fast}, operator)
    assert (hold, period, confirm) == (3, 25, 25)
    assert [r["criteria_met"] for r in rows] == [3, 4]
