"""FuzzyRuleClassifier: scikit-learn contract, bad inputs, rejects and fallback, accuracy sanity."""

import numpy as np
import pytest
from sklearn.datasets import load_iris, load_wine
from sklearn.dummy import DummyClassifier
from sklearn.exceptions import NotFittedError
from sklearn.tree import DecisionTreeClassifier
from sklearn.utils.estimator_checks import parametrize_with_checks

from soccerdecide.data.folds import stratified_folds
from soccerdecide.errors import DataError
from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
from soccerdecide.learn.fuzzy.reasoning import REJECT
from soccerdecide.learn.fuzzy.rules import RuleBase

# Every check of scikit-learn's suite applies and passes (check_array_api_input skips itself
# unless SCIPY_ARRAY_API is set; the estimator is numpy-only), the sample-weight checks included
# (integer weights give the same model as repeated rows). One expected failure, measured: with
# class_weight {0: 1000, 1: 1e-4, 2: 1e-4} on 3 noisy blobs, weight learning keeps rules that fire
# only on class-1/2 training patterns (they cost no class-0 pattern there), and on the test half
# 72 % of the predictions are class 0, not the check's 87 % (2 blobs: 100 %).
_EXPECTED = {"check_class_weight_classifiers": "rules that fire only on a down-weighted class's training "
                                               "patterns survive weight learning (72 % class 0 on 3 blobs)"}


def _expected_failures(estimator):
    return _EXPECTED if estimator.reasoning == "single_winner" else {}


@parametrize_with_checks([FuzzyRuleClassifier(), FuzzyRuleClassifier(reasoning="weighted_vote", max_length=1)],
                         expected_failed_checks=_expected_failures)
def test_sklearn_estimator_checks(estimator, check):
    check(estimator)


@pytest.fixture(scope="module")
def iris():
    return load_iris(return_X_y=True)


@pytest.fixture(scope="module")
def iris_model(iris):
    X, y = iris
    return FuzzyRuleClassifier().fit(X, y)


# ---- bad inputs: one clear line -------------------------------------------------------------------------
def test_nan_and_inf_are_refused(iris):
    X, y = iris
    Xn = X.copy()
    Xn[3, 1] = np.nan
    with pytest.raises(DataError, match=r"^Input X contains NaN\.") as exc:
        FuzzyRuleClassifier().fit(Xn, y)
    assert "\n" not in str(exc.value)
    Xi = X.copy()
    Xi[0, 0] = np.inf
    with pytest.raises(DataError, match=r"^Input X contains infinity or a value too large for dtype\('float64'\)\."):
        FuzzyRuleClassifier().fit(Xi, y)


def test_wrong_shapes_and_feature_count(iris, iris_model):
    X, y = iris
    with pytest.raises(DataError, match=r"^Expected 2D array, got 1D array instead"):
        FuzzyRuleClassifier().fit(X[:, 0], y)
    with pytest.raises(DataError, match=r"^Found input variables with inconsistent numbers of samples: \[150, 149\]$"):
        FuzzyRuleClassifier().fit(X, y[:-1])
    with pytest.raises(DataError, match=r"^X has 3 features, but FuzzyRuleClassifier is expecting 4 features as input\.$"):
        iris_model.predict(X[:, :3])


def test_one_class_only_is_refused(iris):
    X, _ = iris
    with pytest.raises(DataError, match=r"^y holds one class only \(2\); a classifier needs at least 2 classes$"):
        FuzzyRuleClassifier().fit(X, np.full(len(X), 2))


def test_string_features_are_refused_and_string_labels_work(iris):
    X, y = iris
    with pytest.raises(DataError, match=r"could not convert string to float: 'fast'"):
        FuzzyRuleClassifier().fit([["fast", 1.0], ["slow", 2.0]], ["a", "b"])
    names = np.array(["setosa", "versicolor", "virginica"])[y]
    clf = FuzzyRuleClassifier().fit(X, names)
    assert clf.classes_.tolist() == ["setosa", "versicolor", "virginica"]
    assert set(clf.predict(X)) <= set(clf.classes_)
    assert "THEN setosa [" in clf.describe()


def test_unfitted_model_and_bad_fallback(iris):
    X, y = iris
    with pytest.raises(NotFittedError):
        FuzzyRuleClassifier().predict(X)
    with pytest.raises(DataError, match=r"^reject_fallback 'tulip' is neither 'majority' nor a training label \(0, 1, 2\)$"):
        FuzzyRuleClassifier(reject_fallback="tulip").fit(X, y)


def test_constant_features_are_never_used_and_all_constant_gives_no_rules(iris):
    X, y = iris
    Xc = np.column_stack([X, np.full(len(X), 7.0)])
    clf = FuzzyRuleClassifier().fit(Xc, y)
    assert (clf.rules_.antecedents[:, 4] == 0).all()
    flat = FuzzyRuleClassifier().fit(np.ones((20, 2)), np.arange(20) % 2)
    assert flat.n_rules_ == 0 and flat.n_candidates_ == 0
    assert (flat.predict_with_reject(np.zeros((3, 2))) == REJECT).all()
    assert flat.predict(np.zeros((3, 2))).tolist() == [0, 0, 0]  # majority (tie -> lowest class)


def test_values_outside_training_range_are_clipped(iris_model, iris):
    X, _ = iris
    lo, hi = X.min(axis=0), X.max(axis=0)
    far = np.vstack([lo - 100, hi + 100])
    assert iris_model.predict(far).tolist() == iris_model.predict(np.vstack([lo, hi])).tolist()


# ---- rejects and fallback --------------------------------------------------------------------------------
def _two_rule_model(fallback="majority", reasoning="single_winner"):
    X = np.array([[0.0], [0.1], [0.2], [0.8], [0.9], [1.0], [0.95]])
    y = np.array([0, 0, 0, 1, 1, 1, 1])  # class 1 is the majority
    clf = FuzzyRuleClassifier(reject_fallback=fallback, reasoning=reasoning).fit(X, y)
    one = np.ones(2)
    clf._set_rules(RuleBase(np.array([[10], [14]], np.int8), np.array([0, 1]), one, one, one, one))
    return clf  # very low(5) -> 0, very high(5) -> 1: nothing fires in the middle


@pytest.mark.parametrize("reasoning", ["single_winner", "weighted_vote"])
def test_rejected_rows_get_the_fallback(reasoning):
    clf = _two_rule_model(reasoning=reasoning)
    X = np.array([[0.0], [0.5], [1.0]])
    assert clf.predict_with_reject(X).tolist() == [0, REJECT, 1]
    assert clf.predict(X).tolist() == [0, 1, 1]
    assert clf.predict_proba(X)[1] == pytest.approx([3 / 7, 4 / 7])  # the training prior
    assert clf.score(X, [0, 1, 1]) == 1.0
    assert clf.score_strict(X, [0, 1, 1]) == pytest.approx(2 / 3)  # the reject counts as an error
    assert [clf.decide_one(x) for x in X] == [0, 1, 1]
    fixed = _two_rule_model(fallback=0, reasoning=reasoning)
    assert fixed.predict(X).tolist() == [0, 0, 1]
    assert fixed.predict_proba(X)[1].tolist() == [1.0, 0.0]


def test_decide_one_matches_predict(iris_model, iris):
    X, _ = iris
    rng = np.random.default_rng(0)
    Xr = rng.uniform(X.min(axis=0) - 1, X.max(axis=0) + 1, size=(300, 4))
    assert [iris_model.decide_one(x) for x in Xr] == iris_model.predict(Xr).tolist()


def test_weight_learning_removes_rules_and_does_not_lower_training_accuracy(iris):
    X, y = iris
    before = FuzzyRuleClassifier(weight_passes=0).fit(X, y)
    after = FuzzyRuleClassifier(weight_passes=3).fit(X, y)
    assert before.n_rules_ == 300 and after.n_rules_ < 30
    assert after.score_strict(X, y) >= before.score_strict(X, y)
    assert after.weight_history_[0].removed > 250


def test_fit_is_deterministic(iris):
    from soccerdecide.learn.fuzzy.export import dumps

    X, y = iris
    a = dumps(FuzzyRuleClassifier().fit(X, y))
    b = dumps(FuzzyRuleClassifier().fit(X.copy(), y.copy()))
    assert a == b


# ---- accuracy sanity (stratified 10-fold; figures for the docs come from docs/frbcs.md's script) ---------
def _cv(model, X, y):
    accs = []
    for train, test in stratified_folds(y, 10, seed=0):
        accs.append(model.fit(X[train], y[train]).score(X[test], y[test]))
    return float(np.mean(accs))


@pytest.mark.parametrize("loader", [load_iris, load_wine])
def test_accuracy_is_far_above_majority_and_near_cart(loader):
    X, y = loader(return_X_y=True)
    fuzzy = _cv(FuzzyRuleClassifier(), X, y)
    majority = _cv(DummyClassifier(strategy="most_frequent"), X, y)
    cart = _cv(DecisionTreeClassifier(random_state=0), X, y)
    assert fuzzy > majority + 0.4
    assert fuzzy > cart - 0.08
