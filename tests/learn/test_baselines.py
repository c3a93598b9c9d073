"""The MLP baseline: a scikit-learn estimator whose model file is numbers only."""

import numpy as np
import pytest
from sklearn.datasets import load_iris
from sklearn.utils.estimator_checks import check_estimator

from soccerdecide.errors import ModelFileError
from soccerdecide.learn.baselines import MLPBaseline


def test_passes_scikit_learn_estimator_checks():
    check_estimator(MLPBaseline())


def test_learns_iris_and_payload_reproduces_predictions():
    X, y = load_iris(return_X_y=True)
    model = MLPBaseline(max_iter=500).fit(X, y)
    assert model.score(X, y) > 0.9
    again = MLPBaseline.from_payload(model.to_payload())
    assert np.array_equal(again.predict(X), model.predict(X))
    assert np.allclose(again.predict_proba(X), model.predict_proba(X))
    assert [model.classes_[model.decide_one(x)] for x in X] == model.predict(X).tolist()


def test_same_seed_same_weights():
    X, y = load_iris(return_X_y=True)
    a = MLPBaseline(max_iter=100, random_state=3).fit(X, y).to_payload()
    b = MLPBaseline(max_iter=100, random_state=3).fit(X, y).to_payload()
    assert a == b


def test_broken_payload_is_one_line():
    X, y = load_iris(return_X_y=True)
    payload = MLPBaseline(max_iter=50).fit(X, y).to_payload()
    payload["layers"][1]["W"] = [[1.0]]
    with pytest.raises(ModelFileError, match="m.json: broken MLP model \\(layer 1 has shape"):
        MLPBaseline.from_payload(payload, "m.json")
    del payload["mean"]
    with pytest.raises(ModelFileError, match="m.json: broken MLP model \\(KeyError"):
        MLPBaseline.from_payload(payload, "m.json")
