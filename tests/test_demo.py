"""`make demo`'s job runs end to end (at a smaller size here) and says where the report is."""

import pytest

from soccerdecide.experiments import demo


@pytest.mark.slow
def test_demo_runs_both_reduced_experiments_and_points_at_the_reports(tmp_path, capsys):
    seed_b = ("--games", "1", "--cycles", "1500", "--sizes", "150,300", "--draws", "2", "--test-cycles", "400",
              "--match-games", "1", "--match-cycles", "300", "--kick-off-wait", "2", "--no-compare")
    seed_a = ("--candidates", "1x1,2x10", "--extensions", "ego", "--no-search", "--timeout", "40")
    assert demo.run_demo(tmp_path, rows=4000, trials=2, folds=3, jobs=1, seed_b=seed_b, validation_trials=2,
                         seed_a=seed_a) == 0
    out = capsys.readouterr().out
    report = tmp_path / "experiment" / "report.md"
    report_b = tmp_path / "soccer2d" / "report.md"
    assert f"the reports are {report.resolve()} (seed A) and {report_b.resolve()} (seed B)" in out
    assert "Table 3 (classification of the test games' situations, beside two chance baselines):" in out
    assert "**Reduced run:** 1 game(s) per pairing" in out  # the demo's Table 4 says it decides nothing
    assert "## Table 4" in report_b.read_text()
    assert "Table 2 (cross-validation; grouped by episode" in out and "| FRBCS engine (hold " in out
    assert "| FRBCS engine, per cycle |" in out and "Goal: **" in out
    text = report.read_text()
    assert "## Table 4" in text and "## Table 5" in text
    for name in ("frbcs", "c45", "mlp", "frbcs_ego"):
        assert (tmp_path / "experiment" / "models" / f"{name}.json").is_file()

