"""DecisionEngine: refuses models that do not fit the domain, answers one decision per call."""

import json

import numpy as np
import pytest
from sklearn.datasets import load_iris

from soccerdecide.engine import DecisionEngine
from soccerdecide.errors import ModelFileError
from soccerdecide.learn.baselines import MLPBaseline
from soccerdecide.modelfile import write_model_file

FEATURES = ["sepal_length", "sepal_width", "petal_length", "petal_width"]
LABELS = ["setosa", "versicolor", "virginica"]


@pytest.fixture(scope="module")
def iris_model():
    X, y = load_iris(return_X_y=True)
    return X, MLPBaseline(max_iter=300).fit(X, y)


@pytest.fixture
def model_file(tmp_path, iris_model):
    _, model = iris_model
    return write_model_file(tmp_path / "mlp.json", "mlp", model.to_payload(), kind_version=1,
                            feature_names=FEATURES, label_names=LABELS, domain="flowers")


def test_decisions_match_the_model_and_latency_is_measured(model_file, iris_model):
    X, model = iris_model
    engine = DecisionEngine.load(model_file, feature_names=FEATURES, label_names=LABELS, domain="flowers")
    codes = [engine.decide(x) for x in X]
    assert codes == model.predict(X).tolist()
    assert engine.decide_name(X[0]) == LABELS[model.predict(X[:1])[0]]
    lat = engine.latency()
    assert lat.decisions == len(X) + 1 and 0 < lat.median_us <= lat.p99_us <= lat.max_us


def test_mismatched_feature_names(model_file):
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(model_file, feature_names=["a", "sepal_width", "petal_length", "petal_width"])
    assert str(exc.value) == (f"{model_file}: model features do not match the domain's "
                              "(position 0: 'sepal_length' vs 'a')")


def test_mismatched_labels_and_wrong_domain(model_file):
    with pytest.raises(ModelFileError, match="model labels do not match the domain's \\(lengths 3 vs 2\\)"):
        DecisionEngine.load(model_file, label_names=LABELS[:2] )
    with pytest.raises(ModelFileError, match="model is for the 'flowers' domain, not 'humanoid'"):
        DecisionEngine.load(model_file, domain="humanoid")


def test_corrupt_and_newer_files(model_file, tmp_path):
    text = model_file.read_text()
    (tmp_path / "cut.json").write_text(text[: len(text) // 2])
    with pytest.raises(ModelFileError, match="cut.json: not a valid model file"):
        DecisionEngine.load(tmp_path / "cut.json")
    doc = json.loads(text)
    doc["kind_version"] = 99
    (tmp_path / "new.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="'mlp' model version 99 is newer than this soccerdecide supports"):
        DecisionEngine.load(tmp_path / "new.json")
    doc["kind_version"] = 1
    doc["kind"] = "svm"
    (tmp_path / "svm.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="unknown model kind 'svm'"):
        DecisionEngine.load(tmp_path / "svm.json")


def test_engine_never_unpickles(tmp_path):
    import pickle

    (tmp_path / "p.json").write_bytes(pickle.dumps({"format": "soccerdecide-model"}))
    with pytest.raises(ModelFileError, match="p.json: cannot read model file|not a valid model file"):
        DecisionEngine.load(tmp_path / "p.json")


def test_class_codes_map_when_training_saw_a_subset_of_labels(tmp_path):
    X, y = load_iris(return_X_y=True)
    keep = y > 0  # only versicolor (1) and virginica (2) in training
    model = MLPBaseline(max_iter=300).fit(X[keep], y[keep])
    path = write_model_file(tmp_path / "sub.json", "mlp", model.to_payload(), kind_version=1,
                            feature_names=FEATURES, label_names=LABELS)
    engine = DecisionEngine.load(path, label_names=LABELS)
    assert set(engine.decide(x) for x in X[keep]) <= {1, 2}
    assert np.mean([engine.decide(x) == t for x, t in zip(X[keep], y[keep], strict=True)]) > 0.8
