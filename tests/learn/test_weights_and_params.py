"""Case weights, class weights, importances and parameter constraints of both learners."""

import numpy as np
import pandas as pd
import pytest
from sklearn.datasets import load_iris, make_classification
from sklearn.ensemble import AdaBoostClassifier
from sklearn.model_selection import cross_val_score

from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.constraints import InvalidParameterError
from soccerdecide.learn.fuzzy import FuzzyRuleClassifier


@pytest.fixture(scope="module")
def noisy():
    return make_classification(n_samples=400, n_features=5, n_informative=3, flip_y=0.1, random_state=3)


def test_c45_integer_weights_equal_repeated_rows(noisy):
    X, y = noisy
    w = np.random.default_rng(0).integers(0, 4, size=len(y))
    weighted = C45Classifier().fit(X, y, sample_weight=w)
    repeated = C45Classifier().fit(np.repeat(X, w, axis=0), np.repeat(y, w))
    assert weighted.export_text() == repeated.export_text()
    assert weighted.export_text("unpruned") == repeated.export_text("unpruned")


def test_c45_fractional_weights_show_in_the_printed_counts():
    X = pd.DataFrame({"a": pd.Categorical(["x", "x", "y", "y"])})
    model = C45Classifier(min_objs=1).fit(X, ["A", "A", "B", "B"], sample_weight=[0.5, 1.0, 2.0, 0.75])
    assert model.export_text("unpruned") == "a = x: A (1.5)\na = y: B (2.8)\n"
    # weights summing to 1 (AdaBoost's) are relative: rescaled to average 1, the same tree as unweighted
    relative = C45Classifier().fit(X, ["A", "A", "B", "B"], sample_weight=[0.25] * 4)
    assert relative.export_text("unpruned") == C45Classifier().fit(X, ["A", "A", "B", "B"]).export_text("unpruned")


def test_c45_class_weight_balanced_moves_the_tree_toward_the_rare_class():
    X, y = make_classification(n_samples=600, n_features=4, weights=[0.92], flip_y=0.05, random_state=1)
    plain = C45Classifier().fit(X, y)
    balanced = C45Classifier(class_weight="balanced").fit(X, y)
    rare = y == 1
    assert (balanced.predict(X)[rare] == 1).mean() > (plain.predict(X)[rare] == 1).mean()
    same = C45Classifier().fit(X, y, sample_weight=np.where(rare, 0.5 * len(y) / rare.sum(),
                                                            0.5 * len(y) / (~rare).sum()))
    assert same.export_text() == balanced.export_text()


def test_c45_importances_depth_and_leaves():
    X, y = load_iris(return_X_y=True)
    model = C45Classifier().fit(X, y)
    imp = model.feature_importances_
    assert imp.shape == (4,) and imp.sum() == pytest.approx(1.0)
    assert imp[[0, 1]].sum() < 0.05 and imp[3] > imp[2] > 0  # iris: the petal widths and lengths decide
    assert model.get_depth() == model.tree_.root.depth() and model.get_depth() >= 2
    assert model.get_n_leaves() == sum(1 for n in model.tree_.root.iter_nodes() if n.is_leaf)
    assert model.get_n_leaves("unpruned") >= model.get_n_leaves("pruned")
    leaf = C45Classifier().fit(np.zeros((6, 2)), [0, 1, 0, 1, 0, 1])
    assert leaf.get_depth() == 0 and leaf.get_n_leaves() == 1 and not leaf.feature_importances_.any()


def test_c45_importances_survive_the_model_file(tmp_path):
    X, y = load_iris(return_X_y=True)
    model = C45Classifier().fit(X, y)
    from soccerdecide.learn.c45 import load_model

    np.testing.assert_array_equal(load_model(model.save(tmp_path / "m.json")).feature_importances_,
                                  model.feature_importances_)


@pytest.mark.parametrize("make", [lambda: C45Classifier(min_objs=1), lambda: FuzzyRuleClassifier(max_length=1)])
def test_adaboost_with_both_learners(make):
    X, y = load_iris(return_X_y=True)
    scores = cross_val_score(AdaBoostClassifier(make(), n_estimators=5, random_state=0), X, y, cv=3)
    assert scores.mean() > 0.85


def test_frbcs_integer_weights_equal_repeated_rows():
    X, y = load_iris(return_X_y=True)
    w = np.random.default_rng(1).integers(0, 3, size=len(y))
    weighted = FuzzyRuleClassifier().fit(X, y, sample_weight=w)
    repeated = FuzzyRuleClassifier().fit(np.repeat(X, w, axis=0), np.repeat(y, w))
    assert weighted.describe() == repeated.describe()


def test_frbcs_weights_enter_support_and_confidence():
    X, y = load_iris(return_X_y=True)
    heavy = np.where(y == 2, 10.0, 1.0)
    plain = FuzzyRuleClassifier(weight_passes=0).fit(X, y)
    weighted = FuzzyRuleClassifier(weight_passes=0).fit(X, y, sample_weight=heavy)
    top = lambda m: m.rules_.support[m.rules_.consequents == 2].max()  # noqa: E731
    assert top(weighted) > top(plain)  # the class's share of the total weight grew
    via_class = FuzzyRuleClassifier(weight_passes=0, class_weight={2: 10.0}).fit(X, y)
    assert via_class.describe() == weighted.describe()
    np.testing.assert_allclose(weighted.class_counts_, [50, 50, 500])


@pytest.mark.parametrize("bad, message", [
    ([1.0, 2.0], r"sample_weight has shape \(2,\), expected \(150,\)"),
    (np.r_[np.ones(149), -1.0], "sample_weight is negative at row 149"),
    (np.r_[np.ones(149), np.nan], "sample_weight is not finite at row 149"),
    (np.zeros(150), "sample weights are all zero"),
])
@pytest.mark.parametrize("make", [C45Classifier, FuzzyRuleClassifier])
def test_bad_sample_weight_is_one_line(make, bad, message):
    X, y = load_iris(return_X_y=True)
    with pytest.raises(DataError, match=message):
        make().fit(X, y, sample_weight=bad)


@pytest.mark.parametrize("model, message", [
    (C45Classifier(min_objs=0), r"^C45Classifier: parameter min_objs must be an int in \[1, inf\), got 0$"),
    (C45Classifier(cf=1.5), r"^C45Classifier: parameter cf must be a number in \[1e-05, 1\], got 1.5$"),
    (C45Classifier(prune="yes"), r"^C45Classifier: parameter prune must be a bool, got 'yes'$"),
    (C45Classifier(class_weight="even"), r"^C45Classifier: parameter class_weight must be None or one of "
                                         r"'balanced' or a dict \{label: weight\}, got 'even'$"),
    (FuzzyRuleClassifier(max_length=4), r"^FuzzyRuleClassifier: parameter max_length must be an int in \[1, 3\]"),
    (FuzzyRuleClassifier(criterion="gini"), r"parameter criterion must be one of 'e', 'support'"),
])
def test_parameter_constraints_are_one_line_and_raised_at_fit(model, message):
    X, y = load_iris(return_X_y=True)
    with pytest.raises(InvalidParameterError, match=message) as info:
        model.fit(X, y)
    assert isinstance(info.value, SoccerdecideError) and isinstance(info.value, ValueError)
    assert "\n" not in str(info.value)


def test_class_weight_naming_an_unknown_class_is_refused():
    X, y = load_iris(return_X_y=True)
    with pytest.raises(DataError, match=r"class_weight names class 7, which is not among the classes \[0, 1, 2\]"):
        C45Classifier(class_weight={7: 2.0}).fit(X, y)
