"""Classifier scores on hand-made confusion matrices, and the two chance baselines."""

import numpy as np
import pytest

from soccerdecide.experiments.classmetrics import (
    baseline_predictions,
    baseline_scores,
    classification_report_text,
    scores,
)

LABELS = [1, 2, 3]


def _from_matrix(cm):
    """truth, predictions whose confusion matrix (rows truth, columns prediction, labels 1..3) is `cm`."""
    truth, pred = [], []
    for i, row in enumerate(cm):
        for j, n in enumerate(row):
            truth += [i + 1] * n
            pred += [j + 1] * n
    return truth, pred


def test_a_lopsided_matrix_where_accuracy_flatters_and_balanced_accuracy_does_not():
    # 90 of 100 situations are action 1: always answering 1 is 90% accurate, but recalls nothing else
    cm = [[90, 0, 0],
          [5, 0, 0],
          [5, 0, 0]]
    s = scores(*_from_matrix(cm), LABELS)
    assert s["accuracy"] == pytest.approx(0.90)
    assert s["balanced_accuracy"] == pytest.approx((1.0 + 0.0 + 0.0) / 3)
    # F1 of action 1: precision 0.9, recall 1 -> 2 * 0.9 / 1.9; actions 2 and 3: 0
    assert s["macro_f1"] == pytest.approx((2 * 0.9 / 1.9) / 3)
    assert s["confusion"] == cm
    assert s["per_class"]["1"] == {"support": 90, "predicted": 100, "correct": 90, "precision": pytest.approx(0.9),
                                   "recall": 1.0, "f1": pytest.approx(2 * 0.9 / 1.9)}
    assert s["per_class"]["2"]["recall"] == 0.0 and s["per_class"]["2"]["precision"] == 0.0


def test_a_hand_made_matrix_gives_the_hand_computed_scores():
    cm = [[8, 1, 1],
          [2, 6, 2],
          [0, 0, 5]]
    s = scores(*_from_matrix(cm), LABELS)
    assert s["situations"] == 25
    assert s["accuracy"] == pytest.approx(19 / 25)
    recall = [8 / 10, 6 / 10, 5 / 5]
    precision = [8 / 10, 6 / 7, 5 / 8]
    f1 = [2 * p * r / (p + r) for p, r in zip(precision, recall, strict=True)]
    assert s["balanced_accuracy"] == pytest.approx(np.mean(recall))
    assert s["macro_f1"] == pytest.approx(np.mean(f1))
    for k, label in enumerate(LABELS):
        d = s["per_class"][str(label)]
        assert (d["precision"], d["recall"], d["f1"]) == pytest.approx((precision[k], recall[k], f1[k]))


def test_an_answer_no_situation_has_counts_in_macro_f1_but_not_in_balanced_accuracy():
    # truth only 1 and 2; the classifier also answers 3 (never right)
    cm = [[4, 0, 1],
          [0, 5, 0],
          [0, 0, 0]]
    s = scores(*_from_matrix(cm), LABELS)
    assert s["balanced_accuracy"] == pytest.approx((4 / 5 + 1.0) / 2)  # over the actions in the truth
    f1_1, f1_2 = 2 * 1.0 * 0.8 / 1.8, 1.0
    assert s["macro_f1"] == pytest.approx((f1_1 + f1_2 + 0.0) / 3)  # over the truth's and the answers' actions
    assert s["per_class"]["3"] == {"support": 0, "predicted": 1, "correct": 0, "precision": 0.0, "recall": 0.0,
                                   "f1": 0.0}


def test_no_situations_give_nan_scores_and_an_empty_matrix():
    s = scores([], [], LABELS)
    assert s["situations"] == 0 and np.isnan(s["accuracy"]) and np.isnan(s["balanced_accuracy"])
    assert s["confusion"] == [[0, 0, 0]] * 3


def test_truth_and_predictions_of_different_lengths_are_refused():
    with pytest.raises(ValueError, match="differ in length"):
        scores([1, 2], [1], LABELS)


def test_the_majority_baseline_answers_the_training_sets_most_frequent_action():
    y_train = [1] * 7 + [2] * 2 + [3]
    truth = [2, 2, 1, 3, 1]
    pred = baseline_predictions(y_train, len(truth), seed=0)
    assert pred["majority"].tolist() == [1] * 5
    b = baseline_scores(y_train, truth, LABELS, seed=0)["majority"]
    assert b["accuracy"] == pytest.approx(2 / 5)
    assert b["balanced_accuracy"] == pytest.approx(1 / 3)  # one action of three recalled, fully


def test_the_prior_random_baseline_draws_by_the_training_shares_and_is_seeded():
    y_train = [1] * 70 + [2] * 20 + [3] * 10
    a = baseline_predictions(y_train, 20000, seed=3)["prior"]
    b = baseline_predictions(y_train, 20000, seed=3)["prior"]
    assert a.tolist() == b.tolist()  # the same seed, the same answers
    shares = np.bincount(a, minlength=4)[1:] / a.size
    assert shares == pytest.approx([0.7, 0.2, 0.1], abs=0.015)
    # expected accuracy of a prior-random answer: sum of truth share x answer share
    truth = [1] * 10000 + [2] * 10000
    acc = baseline_scores(y_train, truth, LABELS, seed=3)["prior"]["accuracy"]
    assert acc == pytest.approx(0.5 * 0.7 + 0.5 * 0.2, abs=0.015)


def test_a_baseline_needs_training_labels():
    with pytest.raises(ValueError, match="at least one training label"):
        baseline_predictions([], 3, seed=0)


def test_the_classification_report_is_scikit_learns_with_action_names():
    s = scores(*_from_matrix([[8, 1, 1], [2, 6, 2], [0, 0, 5]]), LABELS)
    text = classification_report_text(s, {1: "DRIBBLE", 2: "SHOOT", 3: "CLEAR_BALL"})
    assert "DRIBBLE" in text and "macro avg" in text and "accuracy" in text
    assert "0.760" in text  # the accuracy line
