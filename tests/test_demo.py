"""`make demo`'s job runs end to end (at a smaller size here) and says where the report is."""

import pytest

from soccerdecide.experiments import demo


@pytest.mark.slow
def test_demo_runs_the_reduced_experiment_and_points_at_the_report(tmp_path, capsys):
    assert demo.run_demo(tmp_path, rows=4000, trials=2, folds=3, jobs=1) == 0
    out = capsys.readouterr().out
    report = tmp_path / "experiment" / "report.md"
    assert f"the report is {report.resolve()}" in out
    assert "Table 2 (cross-validation):" in out and "| FRBCS engine |" in out
    text = report.read_text()
    assert "## Table 4" in text and "## Table 5" in text
    for name in ("frbcs", "c45", "mlp"):
        assert (tmp_path / "experiment" / "models" / f"{name}.json").is_file()

