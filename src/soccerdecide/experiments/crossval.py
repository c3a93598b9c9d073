"""Stratified k-fold cross-validation and the learning curve, the same folds for every learner.

One task = one learner fitted on one training index set and scored on one test index set; tasks run
through `soccerdecide.parallel.ordered_map` (joblib), each a pure function of its inputs (learners are
seeded), so the accuracies are identical for any number of jobs. Fit times are wall-clock and vary.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from soccerdecide.experiments.learners import make_learner, model_size
from soccerdecide.parallel import ordered_map


@contextmanager
def quiet_convergence() -> Iterator[None]:
    """Silence scikit-learn's ConvergenceWarning (the MLP's epoch cap; its effect is in the scores)."""
    from sklearn.exceptions import ConvergenceWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        yield


@dataclass
class FitScore:
    """One learner on one split."""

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


def fit_and_score(kind: str, X: np.ndarray, y: np.ndarray, train: np.ndarray, test: np.ndarray, seed: int,
                  n_classes: int, split: int) -> FitScore:
    """Fit `kind` on rows `train`, report accuracy on `train` and `test` and the test predictions."""
    model = make_learner(kind, seed, n_classes)
    t0 = time.perf_counter()
    with quiet_convergence():
        model.fit(X[train], y[train])
    fit_s = time.perf_counter() - t0
    train_acc = float(np.mean(model.predict(X[train]) == y[train]))
    pred = np.asarray(model.predict(X[test])).astype(np.int64)
    return FitScore(kind, split, int(train.size), int(test.size), train_acc, float(np.mean(pred == y[test])),
                    fit_s, model_size(kind, model), test, pred)


def cross_validate(kinds: Sequence[str], X: np.ndarray, y: np.ndarray, folds: np.ndarray, *, seed: int,
                   n_classes: int, jobs: int = 1,
                   progress: Callable[[FitScore], None] | None = None) -> dict[str, list[FitScore]]:
    """kind -> one FitScore per fold (in fold order); `folds` is the fold number of every row."""
    k = int(folds.max()) + 1
    calls = []
    for kind in kinds:
        for f in range(k):
            calls.append((fit_and_score, (kind, X, y, np.flatnonzero(folds != f), np.flatnonzero(folds == f),
                                          seed, n_classes, f)))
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
