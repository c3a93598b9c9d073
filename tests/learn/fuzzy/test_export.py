"""Rules in words, JSON model files (round trip, validation, determinism), plot, CLI and engine."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from sklearn.datasets import load_iris

from soccerdecide.cli import main
from soccerdecide.engine import DecisionEngine
from soccerdecide.errors import ModelFileError
from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
from soccerdecide.learn.fuzzy.export import (
    describe_rules,
    dumps,
    load_model,
    loads,
    plot_partitions,
    save_model,
)
from soccerdecide.learn.fuzzy.rules import RuleBase

FEATURES = ["sepal_length", "sepal_width", "petal_length", "petal_width"]
LABELS = ["setosa", "versicolor", "virginica"]
ROOT = Path(__file__).resolve().parents[3]
SAMPLE = str(ROOT / "src/soccerdecide/data/samples/seedA_figure3.csv")


@pytest.fixture(scope="module")
def fitted():
    X, y = load_iris(return_X_y=True)
    return X, FuzzyRuleClassifier().fit(X, y)


def test_describe_reads_in_words():
    X = np.array([[0.0, 0.0], [1.0, 1.0], [0.1, 0.9]])
    clf = FuzzyRuleClassifier().fit(X, [0, 1, 1])
    clf._set_rules(RuleBase(np.array([[5, 14]], np.int8), np.array([1]), np.array([0.73]), np.array([0.8125]),
                            np.array([0.0123]), np.array([0.01])))
    text = describe_rules(clf, ["distance_to_ball", "theta_to_ball"], ["FORWARD_WALK", "TURN_LEFT"])
    assert text.splitlines() == [
        "1 rules, single winner reasoning, rejected patterns -> TURN_LEFT",
        "R1 IF distance_to_ball is high (3) AND theta_to_ball is very high (5) THEN TURN_LEFT "
        "[w=0.73, support=0.0123, confidence=0.8125]",
    ]


def test_json_round_trip_keeps_decisions_names_and_bytes(tmp_path, fitted):
    X, clf = fitted
    path = save_model(clf, tmp_path / "iris.json", feature_names=FEATURES, class_names=LABELS)
    back = load_model(path)
    assert back.predict(X).tolist() == clf.predict(X).tolist()
    assert back.predict_proba(X).tolist() == clf.predict_proba(X).tolist()
    assert back.describe() == clf.describe(FEATURES, LABELS)
    assert dumps(back) == path.read_text()
    doc = json.loads(path.read_text())
    assert doc["kind"] == "frbcs" and doc["feature_names"] == FEATURES and doc["label_names"] == LABELS


def _broken(tmp_path, fitted, edit):
    _, clf = fitted
    doc = json.loads(dumps(clf, feature_names=FEATURES, class_names=LABELS))
    edit(doc)
    p = tmp_path / "broken.json"
    p.write_text(json.dumps(doc))
    return p


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["model"]["rules"][0].update({"if": [[0, 15]]}),
     r"broken.json: model.rules\[0\].if: condition \[0, 15\] is not \[attribute 0..3, set 1..14\] on a distinct attribute$"),
    (lambda d: d["model"]["rules"][1].update({"then": 7}), r"model.rules\[1\].then: class index 7 out of range 0..2$"),
    (lambda d: d["model"]["rules"][0].update({"weight": -1.0}), r"model.rules\[0\].weight: must be positive$"),
    (lambda d: d["model"]["rules"][0].pop("support"), r"model.rules\[0\]: missing field 'support'$"),
    (lambda d: d["model"]["normalisation"].update({"min": [0, 0]}),
     r"model.normalisation: min and max must be equal-length lists of numbers$"),
    (lambda d: d["model"]["params"].update({"reasoning": "majority_vote"}), r"model.params: FuzzyRuleClassifier: parameter reasoning must be one of 'single_winner', 'weighted_vote', got 'majority_vote'$"),
    (lambda d: d.update({"kind_version": 2}), r"'frbcs' model version 2 is newer than this soccerdecide supports \(1\)"),
    (lambda d: d.update({"kind": "c45"}), r"holds a 'c45' model, expected 'frbcs'$"),
])
def test_broken_or_newer_files_fail_with_one_line(tmp_path, fitted, edit, message):
    p = _broken(tmp_path, fitted, edit)
    with pytest.raises(ModelFileError, match=message) as exc:
        load_model(p)
    assert "\n" not in str(exc.value)


def test_truncated_file_fails_with_one_line(fitted):
    _, clf = fitted
    with pytest.raises(ModelFileError, match=r"^m.json: not a valid model file \(JSON error at line"):
        loads(dumps(clf)[:200], "m.json")


def test_plot_is_written(tmp_path, fitted):
    _, clf = fitted
    out = plot_partitions(clf, tmp_path / "p.png", FEATURES, LABELS)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000


def test_engine_loads_a_frbcs_model(tmp_path, fitted):
    X, clf = fitted
    path = save_model(clf, tmp_path / "iris.json", feature_names=FEATURES, class_names=LABELS, domain="flowers")
    engine = DecisionEngine.load(path, feature_names=FEATURES, label_names=LABELS, domain="flowers")
    assert [engine.decide(x) for x in X] == clf.predict(X).tolist()


# ---- CLI ------------------------------------------------------------------------------------------------
def test_cli_train_then_rules(tmp_path, capsys):
    model = tmp_path / "m.json"
    png = tmp_path / "m.png"
    assert main(["train", "frbcs", SAMPLE, "-o", str(model), "--passes", "2", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "19 rows, 8 features, 6 classes" in out and f"wrote {model}" in out
    assert png.exists()
    doc = json.loads(model.read_text())
    assert doc["feature_names"][0] == "distance_to_ball" and doc["label_names"][1] == "TURN_LEFT"
    assert doc["model"]["params"]["weight_passes"] == 2
    assert main(["rules", str(model)]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0].endswith("single winner reasoning, rejected patterns -> TURN_LEFT")
    assert all(" THEN " in ln and "[w=" in ln for ln in text.splitlines()[1:])
    assert main(["rules", str(model), "--class", "TURN_LEFT"]) == 0
    only = capsys.readouterr().out.splitlines()[1:]
    assert only and all("THEN TURN_LEFT [" in ln for ln in only)


def test_cli_same_data_same_bytes(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["train", "frbcs", SAMPLE, "-o", str(a)]) == 0
    assert main(["train", "frbcs", SAMPLE, "-o", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("argv, message", [
    (["train", "frbcs", "nope.csv", "-o", "x.json"], "soccerdecide: error: nope.csv: no such file"),
    (["train", "frbcs", "s.csv", "-o", "x.json", "--reject-fallback", "JUMP"],
     "soccerdecide: error: --reject-fallback 'JUMP' is not 'majority' or one of the classes (FORWARD_WALK, "
     "TURN_LEFT, TURN_RIGHT, LEFT_WALK, RIGHT_WALK, BACKWARD_WALK)"),
    (["rules", "missing.json"], "soccerdecide: error: missing.json: no such model file"),
])
def test_cli_errors_are_one_line(tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    shutil.copy(SAMPLE, tmp_path / "s.csv")
    shutil.copy(SAMPLE.replace(".csv", ".schema.json"), tmp_path / "s.schema.json")
    assert main(argv) == 2
    assert capsys.readouterr().err.strip() == message
