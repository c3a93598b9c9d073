"""Goal differences: intervals and tests on known cases."""

import math

import pytest

from soccerdecide.experiments.gamestats import (
    goal_differences,
    mean_difference,
    paired_comparison,
    team_summary,
    verdict,
)


def test_a_known_case_gives_the_textbook_interval_and_p_values():
    # d = 1..5: mean 3, sd sqrt(2.5), t = 3 / (sd / sqrt 5) = 4.2426 with 4 df: p = 0.01324;
    # 95% interval 3 +- 2.7764 * 0.70711; exact Wilcoxon signed-rank: all 5 positive, p = 2 / 2^5
    d = mean_difference([1, 2, 3, 4, 5])
    assert d["mean"] == 3.0 and d["sd"] == pytest.approx(math.sqrt(2.5))
    assert d["t_p"] == pytest.approx(0.013236, abs=1e-5)
    assert d["ci"] == pytest.approx([3 - 2.776445 * 0.707107, 3 + 2.776445 * 0.707107], abs=1e-4)
    assert d["wilcoxon_p"] == pytest.approx(0.0625)
    assert (d["positive"], d["zero"], d["negative"]) == (5, 0, 0)
    assert verdict(d) == "better"


def test_paired_comparison_is_the_test_of_the_per_seed_differences():
    # team A's and team B's scores against the same opponent on the same five seeds
    a = [[3, 1], [2, 2], [1, 0], [4, 1], [0, 0]]  # goal differences 2, 0, 1, 3, 0
    b = [[1, 1], [0, 2], [1, 1], [2, 2], [0, 1]]  # goal differences 0, -2, 0, 0, -1
    d = paired_comparison(a, b)  # differences 2, 2, 1, 3, 1: mean 1.8
    assert d["mean"] == pytest.approx(1.8)
    from scipy.stats import ttest_rel

    assert d["t_p"] == pytest.approx(ttest_rel([2, 0, 1, 3, 0], [0, -2, 0, 0, -1]).pvalue)
    assert d["ci"][0] > 0 and verdict(d) == "better"
    assert paired_comparison(b, a)["ci"] == pytest.approx([-d["ci"][1], -d["ci"][0]])
    assert verdict(paired_comparison(b, a)) == "worse"


def test_an_interval_across_zero_shows_no_difference():
    d = mean_difference([1, -1, 2, -2, 0, 1, -1])
    assert d["ci"][0] < 0 < d["ci"][1]
    assert verdict(d) == "no difference shown"
    assert d["wilcoxon_p"] == pytest.approx(1.0)


def test_too_few_games_or_no_spread_leave_the_question_undecided():
    one = mean_difference([2])
    assert math.isnan(one["ci"][0]) and math.isnan(one["t_p"]) and verdict(one) == "undecided"
    same = mean_difference([0, 0, 0])
    assert math.isnan(same["ci"][0]) and same["wilcoxon_p"] == 1.0 and verdict(same) == "undecided"
    assert verdict(mean_difference([])) == "undecided"


def test_a_paired_comparison_needs_the_same_games():
    with pytest.raises(ValueError, match="the same games for both teams"):
        paired_comparison([[1, 0], [0, 0]], [[1, 0]])


def test_team_summary_counts_results_and_goals():
    s = team_summary([[2, 1], [0, 0], [1, 3], [4, 0]])
    assert (s["games"], s["wins"], s["draws"], s["losses"]) == (4, 2, 1, 1)
    assert (s["goals_for"], s["goals_against"]) == (7, 4)
    assert s["goal_difference"]["mean"] == pytest.approx(0.75)
    assert goal_differences([[2, 1], [0, 3]]).tolist() == [1, -3]
