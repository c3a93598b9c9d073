"""Scores of a classifier that the majority class cannot fool, and the two chance baselines beside them.

Seed B scores its trees by the "classification ratio" (accuracy). On a label mix where one action is
most of the situations, accuracy mostly measures that share, so every report that scores a
classifier also gives the balanced accuracy (mean recall over the actions in the truth), the macro-F1
and, per action, precision, recall, F1 and support, plus the confusion matrix; and it scores two
chance baselines the same way: always the training set's most frequent action, and a random answer
drawn from the training set's class prior. All of it is scikit-learn's (`sklearn.metrics`,
`sklearn.dummy.DummyClassifier`); nothing here is a hand-written metric.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

BASELINES: tuple[str, ...] = ("majority", "prior")
BASELINE_TITLES = {"majority": "always the most frequent action", "prior": "random by the class prior"}


def scores(truth: Sequence[int], pred: Sequence[int], labels: Sequence[int]) -> dict[str, Any]:
    """Accuracy, balanced accuracy, macro-F1, per-label precision/recall/F1/support and the confusion matrix.

    `labels` fixes the rows and columns of the confusion matrix and the per-label entries (e.g. all 15
    actions). Balanced accuracy is the mean recall over the labels present in `truth`; macro-F1 the
    mean F1 over the labels present in `truth` or `pred` (scikit-learn's defaults). Empty input gives
    NaN scores and an all-zero matrix.
    """
    from sklearn.metrics import (
        accuracy_score,
        balanced_accuracy_score,
        confusion_matrix,
        f1_score,
        precision_recall_fscore_support,
    )

    t = np.asarray(truth, dtype=np.int64)
    p = np.asarray(pred, dtype=np.int64)
    if t.shape != p.shape:
        raise ValueError(f"truth and predictions differ in length ({t.size} vs {p.size})")
    labels = [int(v) for v in labels]
    n = int(t.size)
    if n == 0:
        nan = float("nan")
        return {"situations": 0, "accuracy": nan, "balanced_accuracy": nan, "macro_f1": nan, "per_class": {},
                "labels": labels, "confusion": [[0] * len(labels) for _ in labels]}
    with warnings.catch_warnings():  # "y_pred contains classes not in y_true" is expected and harmless
        warnings.simplefilter("ignore")
        balanced = float(balanced_accuracy_score(t, p))
        macro_f1 = float(f1_score(t, p, average="macro", zero_division=0))
        prec, rec, f1, support = precision_recall_fscore_support(t, p, labels=labels, zero_division=0)
    cm = confusion_matrix(t, p, labels=labels)
    per_class = {}
    for k, label in enumerate(labels):
        if support[k] or cm[:, k].sum():
            per_class[str(label)] = {"support": int(support[k]), "predicted": int(cm[:, k].sum()),
                                     "correct": int(cm[k, k]), "precision": float(prec[k]),
                                     "recall": float(rec[k]), "f1": float(f1[k])}
    return {"situations": n, "accuracy": float(accuracy_score(t, p)), "balanced_accuracy": balanced,
            "macro_f1": macro_f1, "per_class": per_class, "labels": labels, "confusion": cm.astype(int).tolist()}


def headline(s: dict[str, Any]) -> dict[str, float]:
    """The three single-number scores of a `scores` result."""
    return {k: s[k] for k in ("accuracy", "balanced_accuracy", "macro_f1")}


def baseline_predictions(y_train: Sequence[int], n: int, seed: int) -> dict[str, np.ndarray]:
    """What the two chance baselines answer for `n` situations, having seen the training labels."""
    from sklearn.dummy import DummyClassifier

    y = np.asarray(y_train, dtype=np.int64)
    if y.size == 0:
        raise ValueError("a chance baseline needs at least one training label")
    X_train, X_test = np.zeros((y.size, 1)), np.zeros((n, 1))
    return {"majority": DummyClassifier(strategy="most_frequent").fit(X_train, y).predict(X_test).astype(np.int64),
            "prior": DummyClassifier(strategy="stratified", random_state=seed).fit(X_train, y)
            .predict(X_test).astype(np.int64)}


def baseline_scores(y_train: Sequence[int], truth: Sequence[int], labels: Sequence[int],
                    seed: int) -> dict[str, dict[str, Any]]:
    """`scores` of the majority-class and class-prior random baselines on `truth`."""
    preds = baseline_predictions(y_train, len(truth), seed)
    return {name: scores(truth, pred, labels) for name, pred in preds.items()}


def classification_report_text(s: dict[str, Any], names: dict[int, str]) -> str:
    """scikit-learn's classification report of a `scores` result (rebuilt from its confusion matrix)."""
    from sklearn.metrics import classification_report

    labels = s["labels"]
    cm = np.asarray(s["confusion"], dtype=np.int64)
    truth, pred = [], []
    for i, a in enumerate(labels):
        for j, b in enumerate(labels):
            truth += [a] * int(cm[i, j])
            pred += [b] * int(cm[i, j])
    used = [a for k, a in enumerate(labels) if cm[k, :].sum() or cm[:, k].sum()]
    if not used:
        return "(no situations)"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return classification_report(truth, pred, labels=used, target_names=[names[a] for a in used], digits=3,
                                     zero_division=0)
