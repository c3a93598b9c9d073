"""C45Classifier as a scikit-learn estimator: unknown values, mixed data, the fast path, checks."""

import numpy as np
import pandas as pd
import pytest
from sklearn.datasets import make_classification
from sklearn.utils.estimator_checks import parametrize_with_checks

from soccerdecide.errors import DataError
from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.c45.kernels import best_cuts
from soccerdecide.learn.c45.split import eval_continuous_batch


@parametrize_with_checks([C45Classifier(), C45Classifier(subset=True, min_objs=1)])
def test_sklearn_compatible(estimator, check):
    # Every check applies and passes except check_array_api_input, which sklearn itself skips
    # unless SCIPY_ARRAY_API is set (a tree over float64 numpy arrays has no array-API path).
    check(estimator)


def unknown_frame(values):
    return pd.DataFrame({"a": pd.Categorical(values, categories=["x", "y"])})


def test_unknown_value_at_fit_is_split_into_fractional_cases():
    model = C45Classifier().fit(unknown_frame(["x", "x", "y", "y", None]), ["A", "A", "B", "B", "A"])
    # the unknown case (class A) goes half to each branch: 2 + 0.5 cases at each leaf
    assert model.export_text("unpruned") == "a = x: A (2.5)\na = y: B (2.5/0.5)\n"
    assert model.tree_unpruned_.root.items == 5.0


def test_unknown_value_at_predict_goes_down_every_branch():
    model = C45Classifier().fit(unknown_frame(["x", "x", "y", "y", None]), ["A", "A", "B", "B", "A"])
    proba = model.predict_proba(unknown_frame([None, "x", "y"]), tree="unpruned")
    # weights 2.5/5 per branch: 0.5·(2.5 A)/2.5 + 0.5·(0.5 A, 2 B)/2.5
    np.testing.assert_allclose(proba, [[0.6, 0.4], [1.0, 0.0], [0.2, 0.8]])
    assert model.predict(unknown_frame([None]), tree="unpruned").tolist() == ["A"]


def test_continuous_unknowns_in_mixed_data():
    rng = np.random.default_rng(0)
    n = 300
    X = pd.DataFrame({"d": rng.normal(size=n), "c": rng.choice(["red", "green", "blue"], size=n)})
    y = np.where((X["d"] > 0) ^ (X["c"] == "red"), "yes", "no")
    X.loc[rng.choice(n, 30, replace=False), "d"] = np.nan
    X.loc[rng.choice(n, 20, replace=False), "c"] = None
    model = C45Classifier().fit(X, y)
    items = [node.items for node in model.tree_unpruned_.root.iter_nodes() if node.is_leaf]
    assert any(v != int(v) for v in items)  # fractional case counts at leaves
    assert sum(node.items for node in model.tree_unpruned_.root.branches) == pytest.approx(n)
    assert model.score(X, y) > 0.85
    proba = model.predict_proba(X)
    np.testing.assert_allclose(proba.sum(axis=1), 1.0)
    assert (model.classes_[np.argmax(proba, axis=1)] == model.predict(X)).all()
    text = model.export_text()
    assert "c = red:" in text and "d <= " in text and "d > " in text


def test_nan_label_is_one_clear_error():
    with pytest.raises(DataError) as info:
        C45Classifier().fit(np.zeros((4, 1)), np.array([0.0, 1.0, np.nan, np.nan]))
    assert str(info.value) == "label y is NaN/None at row 2 (and 1 more rows): every case needs a class"
    with pytest.raises(DataError, match="label y is NaN/None at row 1: every case needs a class"):
        C45Classifier().fit(pd.DataFrame({"a": [1.0, 2.0]}), ["a", None])


def test_undeclared_category_at_fit_is_an_error():
    with pytest.raises(DataError) as info:
        C45Classifier(categories={"c": ["a", "b"]}).fit(pd.DataFrame({"c": ["a", "b", "z"]}), [0, 1, 1])
    assert str(info.value) == "row 2, column 'c': value 'z' is not among the declared values ['a', 'b']"


def test_decide_one_matches_predict():
    X, y = make_classification(n_samples=3000, n_features=6, n_informative=4, n_classes=3, random_state=2)
    model = C45Classifier().fit(X, y)
    pred = model.predict(X[:500])
    assert [model.decide_one(row) for row in X[:500]] == pred.tolist()
    row = X[0].copy()
    row[model.tree_.root.attribute] = np.nan  # unknown at the root: falls back to fractional routing
    assert model.decide_one(row) == model.predict(row[None, :])[0]


def test_compiled_cut_scan_equals_numpy_reference():
    rng = np.random.default_rng(5)
    for trial in range(20):
        k = int(rng.integers(5, 200))
        b, C = 3, int(rng.integers(2, 5))
        sv = np.round(rng.normal(size=(b, k)), int(rng.integers(0, 3)))
        sv[rng.random((b, k)) < 0.1] = np.nan
        sv = np.sort(sv, axis=1)  # NaN last
        sy = rng.integers(0, C, size=(b, k))
        sw = np.where(rng.random((b, k)) < 0.2, rng.random((b, k)), 1.0)
        items = float(sw.sum(axis=1).max())
        ref = eval_continuous_batch(sv, sy, sw, C, items, 2.0)
        ok, gain, info, bar = best_cuts(sv, sy, sw, C, items, 2.0)
        for a in range(b):
            assert ok[a] == (ref[a] is not None), trial
            if ok[a]:
                assert gain[a] == pytest.approx(ref[a].gain, abs=1e-6)
                assert info[a] == pytest.approx(ref[a].info, abs=1e-6)
                assert bar[a] == ref[a].bar


def test_deep_trees_break_out_subtrees():
    X, y = make_classification(n_samples=4000, n_features=4, n_informative=4, n_redundant=0, n_classes=4,
                               random_state=1)
    names = [f"a_rather_long_feature_name_number_{j}" for j in range(4)]
    model = C45Classifier().fit(pd.DataFrame(X, columns=names), y)
    text = model.export_text("unpruned")
    assert ":[S1]" in text and "\n\nSubtree [S1]\n\n" in text
    main_part = text.split("\n\nSubtree [S1]")[0]
    assert max(len(line) for line in main_part.splitlines()) <= 80 + 20
    # every referenced subtree is printed exactly once
    refs = [int(s.split("]")[0]) for s in text.split(":[S")[1:]]
    assert sorted(refs) == list(range(1, len(refs) + 1))
    for r in refs:
        assert text.count(f"Subtree [S{r}]\n") == 1


def test_fit_is_deterministic_and_order_independent():
    X, y = make_classification(n_samples=2000, n_features=5, n_informative=3, n_classes=3, random_state=4)
    X = np.round(X, 1)  # many ties
    a = C45Classifier().fit(X, y).export_text("unpruned")
    b = C45Classifier().fit(X, y).export_text("unpruned")
    perm = np.random.default_rng(0).permutation(len(y))
    c = C45Classifier().fit(X[perm], y[perm]).export_text("unpruned")
    assert a == b == c


def test_plot_draws_the_tree(tmp_path):
    X, y = make_classification(n_samples=300, n_features=3, n_informative=2, n_redundant=0, random_state=0)
    model = C45Classifier().fit(X, y)
    ax = model.plot()
    texts = [t.get_text() for t in ax.texts]
    assert model.attributes_[model.tree_.root.attribute].name in texts
    ax.figure.savefig(tmp_path / "tree.png")
    assert (tmp_path / "tree.png").stat().st_size > 1000
