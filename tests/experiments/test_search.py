"""The baselines' settings search: whole episodes, training rows only, deterministic."""

import numpy as np

from soccerdecide.experiments.crossval import fit_and_score
from soccerdecide.experiments.search import GRIDS, choose_settings, inner_split


def _episodes(n_eps=30, seed=0):
    rng = np.random.default_rng(seed)
    groups = np.repeat(np.arange(n_eps), rng.integers(20, 80, n_eps))
    X = rng.normal(size=(groups.size, 3))
    y = (X[:, 0] + 0.5 * X[:, 1] > 0).astype(np.int64) + (X[:, 2] > 1).astype(np.int64)
    return X, y, groups


def test_inner_split_keeps_episodes_whole_and_caps_the_training_part():
    _, _, groups = _episodes()
    tr, va = inner_split(groups, seed=0, max_rows=400)
    assert not set(groups[tr]) & set(groups[va])
    assert tr.size <= 400 and va.size > 0
    a, b = inner_split(groups, seed=0, max_rows=400)
    assert (a == tr).all() and (b == va).all()


def test_choose_settings_returns_a_grid_candidate_scored_on_validation():
    X, y, groups = _episodes()
    params, scores = choose_settings("c45", X, y, groups, seed=0, n_classes=3)
    assert params in GRIDS["c45"] and len(scores) == len(GRIDS["c45"])
    assert params == GRIDS["c45"][int(np.argmax(scores))]
    assert choose_settings("frbcs", X, y, groups, 0, 3) == ({}, [])  # seed A's method: not searched


def test_a_fold_chooses_on_its_training_rows_only():
    X, y, groups = _episodes()
    train = np.flatnonzero(groups < 20)
    test = np.flatnonzero(groups >= 20)
    a = fit_and_score("c45", X, y, train, test, 0, 3, 0, groups, True)
    y2 = y.copy()
    y2[test] = 0  # whatever the test rows say, the chosen settings do not move
    b = fit_and_score("c45", X, y2, train, test, 0, 3, 0, groups, True)
    assert a.params == b.params and a.params in GRIDS["c45"]
