"""JSON model files: same model, same bytes; a reloaded tree predicts identically; bad files fail clearly."""

import json

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.datasets import make_classification

from soccerdecide.errors import ModelFileError
from soccerdecide.learn.c45 import C45Classifier, load_model


def mixed_data(n=600, seed=0):
    rng = np.random.default_rng(seed)
    X = pd.DataFrame({"speed": rng.normal(size=n), "zone": rng.choice(["left", "mid", "right"], size=n),
                      "dist": rng.uniform(0, 10, size=n)})
    y = np.where((X["speed"] > 0) & (X["zone"] != "mid") | (X["dist"] > 7), "kick", "pass")
    X.loc[rng.choice(n, 40, replace=False), "speed"] = np.nan
    X.loc[rng.choice(n, 25, replace=False), "zone"] = None
    return X, y


def test_same_fit_same_bytes(tmp_path):
    X, y = mixed_data()
    C45Classifier().fit(X, y).save(tmp_path / "a.json")
    C45Classifier().fit(X, y).save(tmp_path / "b.json")
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()
    doc = json.loads((tmp_path / "a.json").read_text())
    assert doc["kind"] == "c45" and doc["kind_version"] == 1
    assert doc["feature_names"] == ["speed", "zone", "dist"] and doc["label_names"] == ["kick", "pass"]


def test_reloaded_dataframe_model_predicts_identically(tmp_path):
    X, y = mixed_data()
    model = C45Classifier().fit(X, y)
    model.save(tmp_path / "m.json")
    again = load_model(tmp_path / "m.json")
    Xt, _ = mixed_data(300, seed=1)
    Xt.loc[0, "zone"] = "unseen"
    np.testing.assert_array_equal(again.predict(Xt), model.predict(Xt))
    np.testing.assert_array_equal(again.predict_proba(Xt), model.predict_proba(Xt))
    np.testing.assert_array_equal(again.predict(Xt, tree="unpruned"), model.predict(Xt, tree="unpruned"))
    assert again.export_text() == model.export_text()
    assert again.export_text("unpruned") == model.export_text("unpruned")
    assert again.predict(Xt).dtype == model.predict(Xt).dtype



def test_a_chosen_tree_is_exported_without_touching_the_fitted_model(tmp_path):
    """The seed B experiment writes a pruned and an unpruned model file from one fit: the file predicts with
    the chosen tree, the model keeps its parameters and its own predictions."""
    from soccerdecide.learn.c45.export import save_model

    X, y = mixed_data(n=400, seed=3)
    flip = np.random.default_rng(0).random(len(y)) < 0.2  # label noise, so that pruning changes the tree
    y = np.where(flip, np.where(y == "kick", "pass", "kick"), y)
    model = C45Classifier().fit(X, y)
    assert (model.predict(X, tree="pruned") != model.predict(X, tree="unpruned")).any()
    before = (model.get_params(), model.predict(X).tolist())
    for tree in ("pruned", "unpruned"):
        save_model(model, tmp_path / f"{tree}.json", tree=tree)
        again = load_model(tmp_path / f"{tree}.json")
        assert again.predict(X).tolist() == model.predict(X, tree=tree).tolist()
    assert (model.get_params(), model.predict(X).tolist()) == before
    save_model(model, tmp_path / "default.json")
    assert (tmp_path / "default.json").read_bytes() == (tmp_path / "pruned.json").read_bytes()
    with pytest.raises(ValueError, match="tree must be 'default', 'pruned' or 'unpruned'"):
        save_model(model, tmp_path / "x.json", tree="best")

def test_reloaded_array_model_with_discrete_column(tmp_path):
    X, y = make_classification(n_samples=800, n_features=4, n_informative=3, n_redundant=0, random_state=3)
    X[:, 2] = np.round(np.abs(X[:, 2]))  # a discrete column with a few integer values
    model = C45Classifier(discrete_features=[2]).fit(X, y)
    model.save(tmp_path / "m.json")
    again = C45Classifier.load(tmp_path / "m.json")
    np.testing.assert_array_equal(again.predict(X), model.predict(X))
    assert [again.decide_one(r) for r in X[:100]] == model.predict(X[:100]).tolist()


def broken(tmp_path, edit):
    X, y = mixed_data(200)
    C45Classifier().fit(X, y).save(tmp_path / "m.json")
    doc = json.loads((tmp_path / "m.json").read_text())
    edit(doc)
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    return tmp_path / "bad.json"


@pytest.mark.parametrize(("edit", "message"), [
    (lambda d: d["model"]["pruned_tree"][0].update(kind="wedge"),
     "pruned_tree node 0: unknown kind 'wedge' (expected one of ['discrete', 'leaf', 'subset', 'threshold'])"),
    (lambda d: d["model"]["pruned_tree"][0].update(branches=[0, 1]), "pruned_tree node 0: 'branches' must list later node positions"),
    (lambda d: d["model"]["unpruned_tree"][-1].update(dist=[1.0]), "must be a list of 2 numbers >= 0"),
    (lambda d: d["model"].pop("classes"), "model field 'classes' is missing or of the wrong type"),
    (lambda d: d.update(kind_version=7), "'c45' model version 7 is newer than this soccerdecide supports (1)"),
    (lambda d: d.update(kind="frbcs"), "holds a 'frbcs' model, expected 'c45'"),
])
def test_broken_model_files_fail_with_one_line(tmp_path, edit, message):
    path = broken(tmp_path, edit)
    with pytest.raises(ModelFileError) as info:
        load_model(path)
    assert str(info.value).startswith(str(path)) and message in str(info.value)
    assert "\n" not in str(info.value)


def test_decision_engine_runs_a_c45_model_file(tmp_path):
    from soccerdecide.engine.engine import DecisionEngine

    X, y = make_classification(n_samples=2000, n_features=5, n_informative=3, n_classes=3, random_state=7)
    labels = np.array(["dribble", "pass", "shoot"])[y]
    model = C45Classifier().fit(X, labels)
    model.save(tmp_path / "m.json", domain="soccer2d")
    engine = DecisionEngine.load(tmp_path / "m.json", domain="soccer2d")
    assert engine.kind == "c45" and engine.label_names == ["dribble", "pass", "shoot"]
    names = [engine.decide_name(row) for row in X[:300]]
    assert names == model.predict(X[:300]).tolist()
    assert engine.latency().decisions == 300


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(5, 120), n_classes=st.integers(2, 4),
       unknown=st.floats(0.0, 0.3))
def test_property_reloaded_model_and_fast_path_agree(tmp_path_factory, seed, n, n_classes, unknown):
    rng = np.random.default_rng(seed)
    X = np.round(rng.normal(size=(n, 3)), 1)
    X[:, 2] = rng.integers(0, 3, size=n)
    X[rng.random((n, 3)) < unknown] = np.nan
    y = rng.integers(0, n_classes, size=n)
    model = C45Classifier(discrete_features=[2]).fit(X, y)
    path = tmp_path_factory.mktemp("m") / "m.json"
    model.save(path)
    again = load_model(path)
    Xq = np.round(rng.normal(size=(50, 3)), 1)
    Xq[:, 2] = rng.integers(0, 4, size=50)  # code 3 was never seen: goes down every branch
    Xq[rng.random((50, 3)) < 0.2] = np.nan
    np.testing.assert_array_equal(again.predict_proba(Xq), model.predict_proba(Xq))
    assert [model.decide_one(r) for r in Xq] == model.predict(Xq).tolist()
    assert again.export_text("unpruned") == model.export_text("unpruned")
    np.testing.assert_allclose(model.predict_proba(Xq).sum(axis=1), 1.0, rtol=1e-6)
