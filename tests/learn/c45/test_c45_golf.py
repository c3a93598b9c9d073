"""Quinlan's golf/weather data: the known Release 8 tree, discrete and mixed attributes, subsets."""

import shutil
from pathlib import Path

import numpy as np
import pandas as pd

from soccerdecide.cli import main
from soccerdecide.learn.c45 import C45Classifier

DATA = Path(__file__).parent / "data"

GOLF_TREE = """\
outlook = overcast: Play (4.0)
outlook = sunny:
|   humidity <= 75 : Play (2.0)
|   humidity > 75 : Don't Play (3.0)
outlook = rain:
|   windy = true: Don't Play (2.0)
|   windy = false: Play (3.0)
"""


def golf_frame() -> tuple[pd.DataFrame, list[str]]:
    rows = [line.split(", ") for line in (DATA / "golf.data").read_text().splitlines()]
    X = pd.DataFrame({
        "outlook": pd.Categorical([r[0] for r in rows], categories=["sunny", "overcast", "rain"]),
        "temperature": [float(r[1]) for r in rows],
        "humidity": [float(r[2]) for r in rows],
        "windy": pd.Categorical([r[3] for r in rows], categories=["true", "false"]),
    })
    return X, [r[4] for r in rows]


def test_golf_grows_the_known_tree():
    X, y = golf_frame()
    model = C45Classifier(classes=["Play", "Don't Play"]).fit(X, y)
    assert model.export_text("unpruned") == GOLF_TREE
    # pruning keeps it (no "Simplified Decision Tree" in the C program's run) and the leaves show
    # predicted errors
    assert not model.pruning_changed_
    assert model.export_text("pruned").splitlines()[0] == "outlook = overcast: Play (4.0/1.2)"
    assert (model.predict(X) == np.asarray(y)).all()


def test_golf_via_cli_prints_tree_and_evaluation(tmp_path, capsys):
    for ext in ("names", "data"):
        shutil.copy(DATA / f"golf.{ext}", tmp_path)
    assert main(["c45", "-f", str(tmp_path / "golf"), "--date", "D"]) == 0
    out = capsys.readouterr().out
    assert "\nDecision Tree:\n\n" + GOLF_TREE + "\n\nTree saved\n" in out
    assert "Simplified" not in out
    assert "\t   8    0( 0.0%)      8    0( 0.0%)    (38.5%)   <<\n" in out


def test_string_columns_are_discrete_and_declared_values_give_empty_branches():
    X, y = golf_frame()
    X = X.assign(outlook=X["outlook"].astype(str), windy=X["windy"].astype(str))
    model = C45Classifier(classes=["Play", "Don't Play"],
                          categories={"outlook": ["sunny", "overcast", "rain", "fog"], "windy": ["true", "false"]})
    model.fit(X, y)
    text = model.export_text("unpruned")
    # the declared but unseen value is an empty leaf with the parent's majority class, printed (0.0)
    assert text.splitlines()[:2] == ["outlook = overcast: Play (4.0)", "outlook = fog: Play (0.0)"]
    # an unseen value at predict time goes down every branch (weights by branch sizes)
    q = X.iloc[:1].assign(outlook="snow")
    proba = model.predict_proba(q, tree="unpruned")[0]
    assert proba.sum() == 1.0 and 0 < proba[0] < 1


def test_numeric_array_with_declared_discrete_column():
    X, y = golf_frame()
    A = np.column_stack([X["outlook"].cat.codes * 10.0, X["temperature"], X["humidity"], X["windy"].cat.codes])
    model = C45Classifier(discrete_features=[0, 3], classes=["Play", "Don't Play"]).fit(A, y)
    text = model.export_text("unpruned", feature_names=["outlook", "temperature", "humidity", "windy"])
    assert text.splitlines()[0] == "outlook = 10: Play (4.0)"
    assert "|   humidity <= 75 : Play (2.0)" in text
    assert (model.predict(A) == np.asarray(y)).all()
    assert [model.decide_one(row) for row in A] == list(model.predict(A))


def test_subset_tests_group_values(tmp_path, capsys):
    for ext in ("names", "data"):
        shutil.copy(DATA / f"golf.{ext}", tmp_path)
    assert main(["c45", "-f", str(tmp_path / "golf"), "-s", "--date", "D"]) == 0
    out = capsys.readouterr().out
    assert "\tTests on discrete attribute groups\n" in out
    tree = out.split("Decision Tree:\n\n")[1].split("\n\n")[0]
    assert tree.splitlines()[:2] == ["outlook = overcast: Play (4.0)", "outlook in {sunny,rain}:"]
