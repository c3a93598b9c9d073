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
