"""Stratified k-fold splits with a seed, identical for every learner that uses the same seed."""

from __future__ import annotations

import numpy as np
from sklearn.model_selection import StratifiedKFold

from soccerdecide.errors import DataError


def fold_ids(y: np.ndarray, n_splits: int = 10, seed: int = 0) -> np.ndarray:
    """Fold number (0..n_splits-1) of every row; stratified by label, shuffled with `seed`."""
    y = np.asarray(y)
    if n_splits < 2:
        raise DataError(f"n_splits must be >= 2, got {n_splits}")
    counts = np.unique(y, return_counts=True)[1]
    if y.shape[0] < n_splits:
        raise DataError(f"{y.shape[0]} rows cannot make {n_splits} folds")
    if counts.max() < n_splits:
        raise DataError(f"no class has {n_splits} rows; cannot stratify into {n_splits} folds")
    ids = np.empty(y.shape[0], dtype=np.int64)
    splitter = StratifiedKFold(n_splits=n_splits, shuffle=True, random_state=seed)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # classes smaller than n_splits are allowed
        for k, (_, test) in enumerate(splitter.split(np.zeros(y.shape[0]), y)):
            ids[test] = k
    return ids


def stratified_folds(y: np.ndarray, n_splits: int = 10, seed: int = 0) -> list[tuple[np.ndarray, np.ndarray]]:
    """(train_index, test_index) pairs; the same y, n_splits and seed give the same folds."""
    ids = fold_ids(y, n_splits, seed)
    return [(np.flatnonzero(ids != k), np.flatnonzero(ids == k)) for k in range(n_splits)]


def group_fold_ids(y: np.ndarray, groups: np.ndarray, n_splits: int = 10, seed: int = 0) -> np.ndarray:
    """Fold number of every row with whole groups (e.g. episodes) per fold, stratified where possible.

    scikit-learn's `StratifiedGroupKFold` (shuffled with `seed`): no group has rows in two folds, and
    the class proportions of the folds are kept as close to the whole's as whole groups allow. The
    same y, groups, n_splits and seed give the same folds.
    """
    from sklearn.model_selection import StratifiedGroupKFold

    y = np.asarray(y)
    groups = np.asarray(groups)
    if n_splits < 2:
        raise DataError(f"n_splits must be >= 2, got {n_splits}")
    if groups.shape[0] != y.shape[0]:
        raise DataError(f"{groups.shape[0]} group labels for {y.shape[0]} rows")
    n_groups = np.unique(groups).size
    if n_groups < n_splits:
        raise DataError(f"{n_groups} episode(s) cannot make {n_splits} episode-grouped folds; collect more episodes "
                        "or use fewer folds")
    ids = np.empty(y.shape[0], dtype=np.int64)
    splitter = StratifiedGroupKFold(n_splits=n_splits, shuffle=True, random_state=seed)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # classes smaller than n_splits are allowed
        for k, (_, test) in enumerate(splitter.split(np.zeros(y.shape[0]), y, groups)):
            ids[test] = k
    return ids
