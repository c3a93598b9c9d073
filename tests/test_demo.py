"""`make demo`'s job runs end to end and leaves its files."""

from soccerdecide.cli import main
from soccerdecide.data.io import read_dataset


def test_demo_runs_and_writes_its_outputs(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert f"demo output in {tmp_path.resolve()}" in out
    crit = read_dataset(tmp_path / "figure3_critical.parquet")
    assert crit.n_rows == 6 and crit.class_histogram()["TURN_LEFT"] == 3
    assert read_dataset(tmp_path / "figure3.data").n_rows == 19
    assert (tmp_path / "figure3.arff").read_text().count("\n") > 19
