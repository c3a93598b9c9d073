"""Seed A's critical rows: windows of alpha rows around label changes, never across episodes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.data import Dataset
from soccerdecide.data.critical import critical_mask, select_critical
from tests.data.conftest import seed_a_schema


def rows(mask):
    return np.flatnonzero(mask).tolist()


def test_single_change_keeps_alpha_each_side():
    labels = [0, 0, 0, 0, 0, 1, 1, 1, 1, 1]
    assert rows(critical_mask(np.array(labels), np.zeros(10), 2)) == [3, 4, 5, 6]


def test_windows_stop_at_episode_boundaries():
    labels = np.array([0, 0, 1, 1, 1, 0, 0, 2, 2])
    episodes = np.array([0, 0, 0, 0, 0, 1, 1, 1, 1])
    # change at 2 (episode 0) and at 7 (episode 1); 4->5 is an episode boundary, not a change
    assert rows(critical_mask(labels, episodes, 3)) == [0, 1, 2, 3, 4, 5, 6, 7, 8]
    assert rows(critical_mask(labels, episodes, 1)) == [1, 2, 6, 7]


def test_label_difference_across_episodes_is_not_a_change():
    labels = np.array([0, 0, 0, 1, 1, 1])
    episodes = np.array([0, 0, 0, 1, 1, 1])
    assert rows(critical_mask(labels, episodes, 2)) == []


def test_alpha_larger_than_a_run_overlaps_and_clips():
    labels = np.array([0, 1, 0, 0, 0, 0])
    # changes at 1 and 2; alpha 4 covers the whole 6-row episode, clipped at both ends
    assert rows(critical_mask(labels, np.zeros(6), 4)) == [0, 1, 2, 3, 4, 5]


def test_alpha_zero_keeps_nothing_and_negative_alpha_fails():
    labels = np.array([0, 1, 0, 1])
    assert rows(critical_mask(labels, np.zeros(4), 0)) == []
    with pytest.raises(ValueError, match="alpha must be >= 0, got -1"):
        critical_mask(labels, np.zeros(4), -1)


def test_report_has_histograms_before_and_after():
    labels = np.array([0] * 20 + [1] * 3 + [0] * 20)
    n = labels.size
    ds = Dataset(np.zeros((n, 3)), labels, seed_a_schema(),
                 {"episode": np.zeros(n, dtype=int), "time_s": np.zeros(n), "operator": np.array(["a"] * n)})
    out, report = select_critical(ds, 2)
    assert report.changes == 2
    assert report.histogram_before == {"FORWARD_WALK": 40, "TURN_LEFT": 3, "TURN_RIGHT": 0}
    assert report.histogram_after == {"FORWARD_WALK": 4, "TURN_LEFT": 3, "TURN_RIGHT": 0}
    assert out.n_rows == 7 and report.rows_after == 7
    assert "critical rows, alpha=2" in out.provenance.extra["derivations"]


@settings(max_examples=200, deadline=None)
@given(labels=st.lists(st.integers(0, 2), min_size=0, max_size=60),
       cuts=st.lists(st.integers(0, 60), max_size=5), alpha=st.integers(0, 8))
def test_property_mask_matches_definition(labels, cuts, alpha):
    labels = np.array(labels, dtype=int)
    n = labels.size
    episodes = np.zeros(n, dtype=int)
    for c in sorted(cuts):
        episodes[c:] += 1
    mask = critical_mask(labels, episodes, alpha)
    expected = np.zeros(n, dtype=bool)
    for i in range(1, n):
        if labels[i] != labels[i - 1] and episodes[i] == episodes[i - 1]:
            for j in range(i - alpha, i + alpha):
                if 0 <= j < n and episodes[j] == episodes[i]:
                    expected[j] = True
    assert np.array_equal(mask, expected)
    # every kept row is within alpha of a change in its own episode, so the count is bounded
    changes = int(np.sum((labels[1:] != labels[:-1]) & (episodes[1:] == episodes[:-1]))) if n > 1 else 0
    assert mask.sum() <= 2 * alpha * changes
