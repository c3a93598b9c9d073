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


@pytest.mark.parametrize("n_classes", [2, 3])
def test_probabilities_of_far_away_inputs_are_finite_without_overflow(n_classes):
    """Rows far outside the training data give output scores of +-thousands: the probabilities are
    exact 0/1 where they saturate, sum to 1, equal scikit-learn's, and no exp overflows (warnings
    are errors here)."""
    import warnings

    from sklearn.datasets import make_blobs

    X, y = make_blobs(n_samples=300, centers=n_classes, n_features=2, random_state=0)
    model = MLPBaseline(max_iter=300, random_state=0).fit(X, y)
    far = np.vstack([X[:20] * 1e4, -X[:20] * 1e4, X[:20] * 1e7])
    assert np.abs(model._scores((far - model._mean) / model._scale)).max() > 800  # exp(800) overflows
    with warnings.catch_warnings(), np.errstate(over="raise", invalid="raise", divide="raise"):
        warnings.simplefilter("error")
        proba = model.predict_proba(far)
    assert np.isfinite(proba).all() and ((proba >= 0) & (proba <= 1)).all()
    assert np.allclose(proba.sum(axis=1), 1.0)
    assert np.allclose(proba, model.mlp_.predict_proba(model.scaler_.transform(far)))
    assert model.predict(far).tolist() == [model.classes_[model.decide_one(x)] for x in far]
