"""Our `soccerdecide c45` output equals the original C4.5 Release 8 program's, character for character.

The reference runs (`c4.5 -f STEM -u`, STEM.test a copy of STEM.data) are in ./data, copied from the
shared reference outputs; only the date in the header line may differ.
"""

import shutil
from pathlib import Path

import pytest

from soccerdecide.cli import main

DATA = Path(__file__).parent / "data"
DATE = "Sun Dec 13 15:40:07 2026"


def run_cli(tmp_path: Path, stem: str, *options: str, capsys) -> str:
    for ext in ("names", "data"):
        shutil.copy(DATA / f"{stem}.{ext}", tmp_path / f"{stem}.{ext}")
    shutil.copy(DATA / f"{stem}.data", tmp_path / f"{stem}.test")
    rc = main(["c45", "-f", str(tmp_path / stem), *options])
    assert rc == 0
    return capsys.readouterr().out


def without_date(text: str) -> list[str]:
    lines = text.split("\n")
    assert lines[1].startswith("C4.5 [release 8] decision tree generator\t")
    return lines[:1] + lines[2:]


@pytest.mark.parametrize("stem", ["iris", "wine"])
def test_output_equals_reference_run(tmp_path, capsys, stem, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shutil.copy(DATA / f"{stem}.names", tmp_path)
    shutil.copy(DATA / f"{stem}.data", tmp_path)
    shutil.copy(DATA / f"{stem}.data", tmp_path / f"{stem}.test")
    assert main(["c45", "-f", stem, "-u"]) == 0
    ours = capsys.readouterr().out
    reference = (DATA / f"{stem}_r8_output.txt").read_text()
    assert without_date(ours) == without_date(reference)


def test_date_option_fixes_the_header(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for ext in ("names", "data"):
        shutil.copy(DATA / f"iris.{ext}", tmp_path)
    shutil.copy(DATA / "iris.data", tmp_path / "iris.test")
    assert main(["c45", "-f", "iris", "-u", "--date", DATE]) == 0
    assert capsys.readouterr().out == (DATA / "iris_r8_output.txt").read_text()


def test_options_are_echoed_in_command_line_order(tmp_path, capsys):
    out = run_cli(tmp_path, "golf", "-m", "3", "-c", "10", "-u", "--date", DATE, capsys=capsys)
    head = out.split("\nRead ")[0]
    assert head.endswith(
        "    Options:\n"
        f"\tFile stem <{tmp_path / 'golf'}>\n"
        "\tSensible test requires 2 branches with >=3 cases\n"
        "\tPruning confidence level 10%\n"
        "\tTrees evaluated on unseen cases\n")


def test_model_option_writes_a_loadable_model(tmp_path, capsys):
    from soccerdecide.learn.c45 import load_model

    model_path = tmp_path / "golf.json"
    out = run_cli(tmp_path, "golf", "-o", str(model_path), "--date", DATE, capsys=capsys)
    model = load_model(model_path)
    assert model.export_text("unpruned") in out


def test_missing_names_file_is_one_line(tmp_path, capsys):
    assert main(["c45", "-f", str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"soccerdecide: error: {tmp_path / 'nothing.names'}: cannot open file (not found)"


def test_ignored_and_collected_attributes(tmp_path, capsys):
    (tmp_path / "t.names").write_text("yes, no.\nid: ignore.\nsize: continuous.\ncolour: discrete 4.\n")
    rows = [f"{i},{s},{c},{k}" for i, (s, c, k) in enumerate(
        [(1, "red", "yes"), (2, "red", "yes"), (3, "blue", "yes"), (8, "blue", "no"), (9, "red", "no"),
         (10, "blue", "no"), (2.5, "?", "yes"), (9.5, "green", "no")])]
    (tmp_path / "t.data").write_text("\n".join(rows) + "\n")
    assert main(["c45", "-f", str(tmp_path / "t"), "-m", "1", "--date", DATE]) == 0
    out = capsys.readouterr().out
    assert f"\nRead 8 cases (3 attributes) from {tmp_path / 't'}.data\n" in out
    assert "\nDecision Tree:\n\nsize <= 3 : yes (4.0)\nsize > 3 : no (4.0)\n" in out
    assert "id" not in out.split("Decision Tree:")[1]


def test_bad_data_row_through_the_cli(tmp_path, capsys):
    (tmp_path / "t.names").write_text("yes, no.\nsize: small, big.\n")
    (tmp_path / "t.data").write_text("small,yes\nhuge,no\n")
    assert main(["c45", "-f", str(tmp_path / "t")]) == 2
    assert capsys.readouterr().err.strip() == (
        f"soccerdecide: error: {tmp_path / 't.data'}: line 2: value 'huge' of attribute 'size' is not declared "
        "in t.names (declared: small, big)")


@pytest.mark.parametrize(("stem", "options"), [("golf", ()), ("wine", ("-m", "3", "-c", "10")), ("iris", ("-p",)),
                                               ("wine", ("-t", "3"))])
def test_saved_tree_is_the_model_file_the_estimator_saves(tmp_path, capsys, stem, options):
    """The command grows its trees without the estimator; STEM.tree and -o are still its model file."""
    import numpy as np

    from soccerdecide.data.c45names import read_cases, read_names
    from soccerdecide.learn.c45 import C45Classifier, load_model
    from soccerdecide.learn.c45.report import cases_frame

    run_cli(tmp_path, stem, *options, "-o", str(tmp_path / "o.json"), "--date", DATE, capsys=capsys)
    saved = (tmp_path / f"{stem}.tree").read_bytes()
    assert (tmp_path / "o.json").read_bytes() == saved
    if "-t" in options or "-p" in options:  # windowing picks, -p softens: the file still loads and predicts
        names = read_names(tmp_path / f"{stem}.names")
        cases = read_cases(tmp_path / f"{stem}.data", names)
        predicted = load_model(tmp_path / f"{stem}.tree").predict(cases_frame(names, cases))
        assert (predicted == np.asarray(names.class_names, dtype=object)[cases.y]).mean() > 0.8
        return
    names = read_names(tmp_path / f"{stem}.names")
    cases = read_cases(tmp_path / f"{stem}.data", names)
    m = dict(zip(options[::2], options[1::2], strict=True))
    model = C45Classifier(min_objs=int(m.get("-m", 2)), cf=float(np.float32(m.get("-c", 25))) / 100.0,
                          classes=list(names.class_names))
    model.fit(cases_frame(names, cases), np.asarray(names.class_names, dtype=object)[cases.y])
    model.save(tmp_path / "estimator.json")
    assert (tmp_path / "estimator.json").read_bytes() == saved
