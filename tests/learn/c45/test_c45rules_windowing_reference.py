"""c45rules, windowing (-t) and soft thresholds (-p) print what Quinlan's Release 8 programs print.

The reference runs are in shared/c45/ (`c4.5rules -f STEM -u` after `c4.5 -f STEM -u`; wine's
rules followed `c4.5 -f wine -u -t 5`, so they process its 5 windowed trees and a composite rule
set; `c4.5 -f iris -u -p`). Each STEM.test is a copy of STEM.data. Only the date line may differ.
"""

import shutil

import pytest

from soccerdecide.cli import main
from tests.shared_paths import SHARED

REF = SHARED / "c45"


def _stage(tmp_path, stem):
    for ext in ("names", "data"):
        shutil.copy(REF / f"{stem}.{ext}", tmp_path / f"{stem}.{ext}")
    shutil.copy(REF / f"{stem}.data", tmp_path / f"{stem}.test")


def _run(capsys, *argv) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def _same_but_date(ours: str, reference: str, title: str) -> None:
    a, b = ours.split("\n"), reference.split("\n")
    assert a[1].startswith(title + "\t") and b[1].startswith(title + "\t")
    assert a[:1] + a[2:] == b[:1] + b[2:]


@pytest.mark.parametrize("stem", ["golf", "iris"])
def test_c45rules_equals_the_reference_run(tmp_path, capsys, monkeypatch, stem):
    monkeypatch.chdir(tmp_path)
    _stage(tmp_path, stem)
    c45_out = _run(capsys, "c45", "-f", stem, "-u")
    if stem == "golf":
        _same_but_date(c45_out, (REF / "golf.c45.out").read_text(), "C4.5 [release 8] decision tree generator")
    assert (tmp_path / f"{stem}.unpruned").exists() and (tmp_path / f"{stem}.tree").exists()
    _same_but_date(_run(capsys, "c45rules", "-f", stem, "-u"), (REF / f"{stem}.rules.out").read_text(),
                   "C4.5 [release 8] rule generator")


def test_windowing_and_the_rules_of_its_five_trees_equal_the_reference_runs(tmp_path, capsys, monkeypatch):
    # R8 draws the windows with glibc's random(): the trials, their cycles and trees match the C
    # program's only if the draws and the case order left by its in-place sorts are the same.
    monkeypatch.chdir(tmp_path)
    _stage(tmp_path, "wine")
    _same_but_date(_run(capsys, "c45", "-f", "wine", "-u", "-t", "5"), (REF / "wine_t5.c45.out").read_text(),
                   "C4.5 [release 8] decision tree generator")
    _same_but_date(_run(capsys, "c45rules", "-f", "wine", "-u"), (REF / "wine.rules.out").read_text(),
                   "C4.5 [release 8] rule generator")


def test_soft_thresholds_equal_the_reference_run(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _stage(tmp_path, "iris")
    _same_but_date(_run(capsys, "c45", "-f", "iris", "-u", "-p"), (REF / "iris_p.c45.out").read_text(),
                   "C4.5 [release 8] decision tree generator")


def test_c45rules_without_a_c45_run_says_what_to_run(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _stage(tmp_path, "golf")
    assert main(["c45rules", "-f", "golf"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ("soccerdecide: error: golf.unpruned: cannot open file (not found): run `soccerdecide c45 -f golf` "
                   "first (c4.5rules reads the trees c4.5 saved)")


def test_c45rules_refuses_trees_grown_from_another_names_file(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _stage(tmp_path, "golf")
    assert main(["c45", "-f", "golf"]) == 0
    (tmp_path / "golf.names").write_text((REF / "golf.names").read_text().replace("windy: true, false.",
                                                                                 "windy: false, true."))
    capsys.readouterr()
    assert main(["c45rules", "-f", "golf"]) == 2
    assert "the trees were grown from other attributes or classes than golf.names" in capsys.readouterr().err


@pytest.mark.parametrize("argv, message", [
    (["-t", "0"], "-t must be in [1, 10000], got 0"),
    (["-w", "-3"], "-w must be in [1, 1000000], got -3"),
])
def test_bad_windowing_options_are_one_line(tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    _stage(tmp_path, "golf")
    assert main(["c45", "-f", "golf", *argv]) == 2
    assert capsys.readouterr().err.strip() == f"soccerdecide: error: {message}"


def test_to_rules_gives_the_reference_rules_and_predicts_with_them():
    import numpy as np

    from soccerdecide.data.c45names import read_cases, read_names
    from soccerdecide.learn.c45 import C45Classifier
    from soccerdecide.learn.c45.report import cases_frame

    names = read_names(REF / "iris.names")
    cases = read_cases(REF / "iris.data", names)
    X = cases_frame(names, cases)
    y = np.asarray(names.class_names, dtype=object)[cases.y]
    model = C45Classifier(classes=names.class_names).fit(X, y)
    rules = model.to_rules(X, y)
    reference = (REF / "iris.rules.out").read_text()
    printed = reference.split("Final rules from tree 0:\n")[1].split("\n\nEvaluation on training data")[0]
    assert rules.text() == printed
    assert len(rules) == 4 and rules.default_class == "setosa"
    assert rules.score(X, y) == 1 - 4 / 150  # "Tested 150, errors 4 (2.7%)"


@pytest.mark.slow
def test_large_rule_sets_use_the_random_searches_and_are_repeatable(tmp_path, capsys, monkeypatch):
    # more than 10 rules per class: R8 sifts them by greedy search from random starts (-a: annealing)
    import numpy as np
    from sklearn.datasets import make_classification

    from soccerdecide.data import Dataset, Feature, Schema
    from soccerdecide.data.io import write_dataset

    monkeypatch.chdir(tmp_path)
    X, y = make_classification(n_samples=800, n_features=5, n_informative=4, n_redundant=0, n_classes=3,
                               flip_y=0.15, random_state=4)
    schema = Schema(tuple(Feature(f"x{i}") for i in range(5)), "class", ("a", "b", "c"), name="big")
    write_dataset(Dataset(np.round(X, 3), y, schema), tmp_path / "big.names")
    shutil.copy(tmp_path / "big.data", tmp_path / "big.test")
    assert main(["c45", "-f", "big", "-m", "1"]) == 0
    capsys.readouterr()
    runs = {}
    for extra in ([], ["-a"], ["-c", "10", "-r", "2", "-F", "5"]):
        first = _run(capsys, "c45rules", "-f", "big", "-u", "--date", "D", *extra)
        assert _run(capsys, "c45rules", "-f", "big", "-u", "--date", "D", *extra) == first  # same draws, same rules
        runs[tuple(extra)] = first
        tested = [ln for ln in first.splitlines() if ln.startswith("Tested 800")]
        errors = int(tested[0].split("errors ")[1].split(" ")[0])
        assert errors < 800 * 0.5  # far better than one class for all
    assert "\tSimulated annealing for selecting rules\n" in runs[("-a",)]
    assert "\tSignificance test in rule pruning, threshold 5%\n" in runs[("-c", "10", "-r", "2", "-F", "5")]
    assert runs[()] != runs[("-c", "10", "-r", "2", "-F", "5")]
    # the search really had more than 10 rules for a class to choose from
    from soccerdecide.data.c45names import read_cases, read_names
    from soccerdecide.learn.c45.report import cases_matrix, tree_attributes
    from soccerdecide.learn.c45.rules import RuleBuilder
    from soccerdecide.learn.c45.treefile import load_trees

    names = read_names(tmp_path / "big.names")
    cases = read_cases(tmp_path / "big.data", names)
    attrs = tree_attributes(names)
    b = RuleBuilder(cases_matrix(cases), cases.y, attrs, list(names.class_names))
    rules = b.form_rules(load_trees(tmp_path / "big.unpruned", attrs, names.class_names)[0])
    assert max(sum(r.rhs == c for r in rules) for c in range(3)) > 10
