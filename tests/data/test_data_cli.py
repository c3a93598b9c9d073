"""`soccerdecide data info|critical|convert` from the command line."""

import subprocess
import sys

import numpy as np

from soccerdecide.cli import main
from soccerdecide.data import Dataset
from soccerdecide.data.io import read_dataset, write_dataset
from tests.data.conftest import seed_a_schema


def _episodes_dataset():
    labels = np.array([0] * 30 + [1] * 5 + [0] * 30 + [2] * 5)
    n = labels.size
    return Dataset(np.random.default_rng(0).uniform(0, 1, (n, 3)).round(3) * [1, 1, 0], labels, seed_a_schema(),
                   {"episode": np.repeat([0, 1], n // 2), "time_s": np.arange(n) * 0.02,
                    "operator": np.array(["expert"] * n, dtype=object)})


def test_info_prints_rows_histogram_and_provenance(tmp_path, capsys):
    write_dataset(_episodes_dataset(), tmp_path / "d.parquet")
    assert main(["data", "info", str(tmp_path / "d.parquet")]) == 0
    out = capsys.readouterr().out
    assert "70 rows, 3 features, label 'current_skill' with 3 classes" in out
    assert "FORWARD_WALK" in out and "85.7%" in out
    assert "provenance:" in out


def test_critical_writes_the_selection_and_reports_histograms(tmp_path, capsys):
    write_dataset(_episodes_dataset(), tmp_path / "d.csv")
    assert main(["data", "critical", str(tmp_path / "d.csv"), "--alpha", "3", "-o", str(tmp_path / "c.parquet")]) == 0
    out = capsys.readouterr().out
    assert "2 label changes; kept 12 of 70 rows (alpha=3)" in out
    assert read_dataset(tmp_path / "c.parquet").class_histogram() == {"FORWARD_WALK": 6, "TURN_LEFT": 3,
                                                                      "TURN_RIGHT": 3}


def test_critical_with_alpha_zero_is_a_clear_error(tmp_path, capsys):
    write_dataset(_episodes_dataset(), tmp_path / "d.csv")
    assert main(["data", "critical", str(tmp_path / "d.csv"), "--alpha", "0", "-o", str(tmp_path / "c.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"soccerdecide: error: {tmp_path / 'd.csv'}: alpha=0 selects no rows (2 label changes); nothing written"


def test_convert_by_extension(tmp_path):
    write_dataset(_episodes_dataset(), tmp_path / "d.parquet")
    for ext in (".csv", ".arff", ".names"):
        assert main(["data", "convert", str(tmp_path / "d.parquet"), str(tmp_path / f"o{ext}")]) == 0
    assert read_dataset(tmp_path / "o.data").equals(read_dataset(tmp_path / "d.parquet"))


def test_bad_file_is_one_line_on_stderr(tmp_path):
    (tmp_path / "bad.csv").write_text("a,b,c\n1,x,0\n")
    out = subprocess.run([sys.executable, "-m", "soccerdecide", "data", "info", str(tmp_path / "bad.csv")],
                         capture_output=True, text=True)
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [
        f"soccerdecide: error: {tmp_path / 'bad.csv'}, row 2, column 'b': 'x' is not a number"]
