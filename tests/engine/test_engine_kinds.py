"""DecisionEngine on FRBCS, C4.5 and MLP model files: same answers as the learner, one-line refusals."""

import json

import numpy as np
import pytest
from sklearn.datasets import load_iris

from soccerdecide.engine import DecisionEngine
from soccerdecide.engine.registry import LOADERS, SUPPORTED_KIND_VERSIONS
from soccerdecide.errors import ModelFileError
from soccerdecide.learn.kinds import KINDS, make_learner, save_model

FEATURES = ["sepal_length", "sepal_width", "petal_length", "petal_width"]
LABELS = ["setosa", "versicolor", "virginica"]


@pytest.fixture(scope="module")
def iris():
    return load_iris(return_X_y=True)


@pytest.fixture(scope="module")
def fitted(iris):
    X, y = iris
    return {k: make_learner(k, 0, 3).fit(X, y) for k in KINDS}


@pytest.fixture
def files(tmp_path, fitted):
    return {k: save_model(k, m, tmp_path / f"{k}.json", feature_names=FEATURES, label_names=LABELS, domain="flowers")
            for k, m in fitted.items()}


def test_every_kind_has_a_loader_and_a_supported_version():
    from soccerdecide.learn.baselines import KIND_VERSION as MLP
    from soccerdecide.learn.c45.export import KIND_VERSION as C45
    from soccerdecide.learn.fuzzy.export import KIND_VERSION as FRBCS

    assert set(KINDS) <= set(LOADERS)
    assert SUPPORTED_KIND_VERSIONS == {"mlp": MLP, "c45": C45, "frbcs": FRBCS}


@pytest.mark.parametrize("kind", KINDS)
def test_engine_decisions_equal_the_learners_predictions(kind, files, fitted, iris):
    X, _ = iris
    engine = DecisionEngine.load(files[kind], feature_names=FEATURES, label_names=LABELS, domain="flowers")
    assert engine.kind == kind
    codes = np.array([engine.decide(x) for x in X])
    assert codes.tolist() == fitted[kind].predict(X).tolist()
    lat = engine.latency()
    assert lat.decisions == len(X) and 0 < lat.median_us <= lat.p99_us
    assert engine.latencies_ns().shape == (len(X),)


@pytest.mark.parametrize("kind", KINDS)
def test_mismatched_feature_names_one_line(kind, files):
    wrong = ["sepal_length", "sepal_width", "petal_len", "petal_width"]
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(files[kind], feature_names=wrong, label_names=LABELS)
    assert str(exc.value) == (f"{files[kind]}: model features do not match the domain's "
                              "(position 2: 'petal_length' vs 'petal_len')")


@pytest.mark.parametrize("kind", KINDS)
def test_wrong_domain_and_labels_one_line(kind, files):
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(files[kind], domain="humanoid")
    assert str(exc.value) == f"{files[kind]}: model is for the 'flowers' domain, not 'humanoid'"
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(files[kind], label_names=["FORWARD_WALK", "TURN_LEFT", "TURN_RIGHT"])
    assert str(exc.value) == (f"{files[kind]}: model labels do not match the domain's "
                              "(position 0: 'setosa' vs 'FORWARD_WALK')")


@pytest.mark.parametrize("kind", KINDS)
def test_corrupt_and_newer_files_one_line(kind, files, tmp_path):
    text = files[kind].read_text()
    cut = tmp_path / f"cut_{kind}.json"
    cut.write_text(text[: len(text) // 3])
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(cut)
    assert str(exc.value).startswith(f"{cut}: not a valid model file (JSON error at line ")
    assert "\n" not in str(exc.value)
    doc = json.loads(text)
    doc["kind_version"] = 7
    newer = tmp_path / f"new_{kind}.json"
    newer.write_text(json.dumps(doc))
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(newer)
    assert str(exc.value) == (f"{newer}: '{kind}' model version 7 is newer than this soccerdecide supports (1); "
                              "upgrade to read it")
    doc["kind_version"] = 1
    doc["format_version"] = 2
    newer.write_text(json.dumps(doc))
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(newer)
    assert str(exc.value) == f"{newer}: written by a newer soccerdecide (format_version 2 > 1); upgrade to read it"


@pytest.mark.parametrize("kind", KINDS)
def test_broken_payload_is_refused_in_one_line(kind, files, tmp_path):
    doc = json.loads(files[kind].read_text())
    doc["model"] = {"nothing": True}
    broken = tmp_path / f"broken_{kind}.json"
    broken.write_text(json.dumps(doc))
    with pytest.raises(ModelFileError) as exc:
        DecisionEngine.load(broken)
    msg = str(exc.value)
    assert msg.startswith(f"{broken}: ") and "\n" not in msg
