"""k-fold cross-validation (row-level or episode-grouped folds) and the learning curve, the same folds
for every learner.

One task = one learner fitted on one training index set and scored on one test index set; tasks run
through `soccerdecide.parallel.ordered_map` (joblib), each a pure function of its inputs (learners are
seeded), so the accuracies are identical for any number of jobs. Fit times are wall-clock and vary.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from soccerdecide.learn.kinds import make_learner, model_size, quiet_convergence
from soccerdecide.parallel import ordered_map


@dataclass
class FitScore:
    """One learner on one split. `kind` is the learner's name in the tables (e.g. "frbcs", "frbcs_ego")."""

    kind: str
    split: int  # fold number (CV) or curve point
    n_train: int
    n_test: int
    train_acc: float
    test_acc: float
    fit_s: float
    size: int
    test_index: np.ndarray
    test_pred: np.ndarray
    params: dict[str, Any] = field(default_factory=dict)
    search_s: float = 0.0  # wall time of the settings search inside this fold
    all_acc: float = float("nan")  # accuracy on every row of the test fold's episodes (grouped folds)
    all_index: np.ndarray | None = None
    all_pred: np.ndarray | None = None


def learner_kind(name: str) -> str:
    """The estimator kind of a learner name: "frbcs_ego" -> "frbcs"."""
    return name.split("_", 1)[0]


def fit_and_score(name: str, X: np.ndarray, y: np.ndarray, train: np.ndarray, test: np.ndarray, seed: int,
                  n_classes: int, split: int, groups: np.ndarray | None = None, search: bool = False,
                  X_all: np.ndarray | None = None, y_all: np.ndarray | None = None,
                  all_test: np.ndarray | None = None) -> FitScore:
    """Fit learner `name` on rows `train` (settings chosen on `train` alone when `search`), report accuracy
    on `train` and `test`, the test predictions, and, given `X_all`/`all_test`, the accuracy on those
    rows of the full dataset (every row of the test episodes)."""
    from soccerdecide.experiments.search import choose_settings

    kind = learner_kind(name)
    params: dict[str, Any] = {}
    t_search = time.perf_counter()
    if search:
        params, _ = choose_settings(kind, X[train], y[train], groups[train] if groups is not None
                                    else np.zeros(train.size), seed, n_classes)
    search_s = time.perf_counter() - t_search
    model = make_learner(kind, seed, n_classes, params)
    t0 = time.perf_counter()
    with quiet_convergence():
        model.fit(X[train], y[train])
    fit_s = time.perf_counter() - t0
    train_acc = float(np.mean(model.predict(X[train]) == y[train]))
    pred = np.asarray(model.predict(X[test])).astype(np.int64)
    out = FitScore(name, split, int(train.size), int(test.size), train_acc, float(np.mean(pred == y[test])),
                   fit_s, model_size(kind, model), test, pred, params, search_s=search_s)
    if X_all is not None and all_test is not None and y_all is not None and all_test.size:
        all_pred = np.asarray(model.predict(X_all[all_test])).astype(np.int64)
        out.all_acc, out.all_index, out.all_pred = float(np.mean(all_pred == y_all[all_test])), all_test, all_pred
    return out


def cross_validate(kinds: Sequence[str], X: np.ndarray, y: np.ndarray, folds: np.ndarray, *, seed: int,
                   n_classes: int, jobs: int = 1, progress: Callable[[FitScore], None] | None = None,
                   groups: np.ndarray | None = None, search: bool = False, X_all: np.ndarray | None = None,
                   y_all: np.ndarray | None = None, all_folds: np.ndarray | None = None) -> dict[str, list[FitScore]]:
    """learner name -> one FitScore per fold (in fold order); `folds` is the fold number of every row.

    `search`: each fold's settings are chosen on its training rows only (`experiments.search`,
    inner split by `groups`). `all_folds`: the fold of every row of the full dataset (`X_all`, `y_all`;
    -1 for rows of episodes in no fold), to score every row of each test fold's episodes.
    """
    k = int(folds.max()) + 1
    calls = []
    for kind in kinds:
        for f in range(k):
            all_test = None if all_folds is None else np.flatnonzero(all_folds == f)
            calls.append((fit_and_score, (kind, X, y, np.flatnonzero(folds != f), np.flatnonzero(folds == f),
                                          seed, n_classes, f, groups, search, X_all, y_all, all_test)))
    out: dict[str, list[FitScore]] = {kind: [] for kind in kinds}
    for res in ordered_map(jobs, calls):
        out[res.kind].append(res)
        if progress is not None:
            progress(res)
    return out


def out_of_fold_predictions(scores: Sequence[FitScore], n_rows: int) -> np.ndarray:
    """Every row's prediction by the fold model that did not train on it."""
    pred = np.full(n_rows, -1, dtype=np.int64)
    for s in scores:
        pred[s.test_index] = s.test_pred
    return pred


def confusion(y: np.ndarray, pred: np.ndarray, n_classes: int) -> np.ndarray:
    """Counts (true class, predicted class)."""
    m = np.zeros((n_classes, n_classes), dtype=np.int64)
    np.add.at(m, (y, pred), 1)
    return m


def recall_per_class(y: np.ndarray, pred: np.ndarray, n_classes: int) -> list[float]:
    """Per class: the fraction of its rows predicted as it (NaN for a class with no rows)."""
    m = confusion(y, pred, n_classes)
    totals = m.sum(axis=1)
    return [float(m[c, c] / totals[c]) if totals[c] else float("nan") for c in range(n_classes)]


def learning_curve(kinds: Sequence[str], X: np.ndarray, y: np.ndarray, source_row: np.ndarray,
                   folds: np.ndarray, sizes: Sequence[int], *, seed: int, n_classes: int, jobs: int = 1,
                   progress: Callable[[FitScore], None] | None = None) -> dict[str, list[FitScore]]:
    """Accuracy vs rows collected: fold 0 is the fixed test set; for each size n, train on the other
    folds' rows that come from the first n collected rows (`source_row` = row number in the collection).
    """
    test = np.flatnonzero(folds == 0)
    calls = []
    for kind in kinds:
        for i, n in enumerate(sizes):
            train = np.flatnonzero((folds != 0) & (source_row < n))
            if np.unique(y[train]).size < 2:
                continue
            calls.append((fit_and_score, (kind, X, y, train, test, seed, n_classes, i)))
    out: dict[str, list[FitScore]] = {kind: [] for kind in kinds}
    for res in ordered_map(jobs, calls):
        out[res.kind].append(res)
        if progress is not None:
            progress(res)
    return out
