"""`make demo`'s job runs end to end (at a smaller size here) and says where the report is."""

import pytest

from soccerdecide.experiments import demo
from soccerdecide.humanoid.trials import TrialThresholds


@pytest.mark.slow
def test_demo_runs_both_reduced_experiments_and_points_at_the_reports(tmp_path, capsys):
    seed_b = {"games": 1, "cycles": 1500, "sizes": (150, 300), "draws": 2, "test_cycles": 400, "match_games": 1,
              "match_cycles": 300, "kick_off_wait": 2, "compare": False}
    seed_a = {"consistency_candidates": ((1, 1), (2, 10)), "extensions": ("ego",), "search": False,
              "thresholds": TrialThresholds(timeout_s=40.0)}
    assert demo.run_demo(tmp_path, rows=4000, trials=2, folds=3, jobs=1, seed_b=seed_b, validation_trials=2,
                         seed_a=seed_a) == 0
    out = capsys.readouterr().out
    # each run is announced by the command that does the same from the shell
    assert (f"$ soccerdecide humanoid experiment --rows 4000 --alpha 10 --trials 2 --validation-trials 2 --folds 3 "
            f"--candidates 1x1,2x10 --extensions ego --no-search --timeout 40 --seed 0 --world kinematic --jobs 1 "
            f"--out {tmp_path / 'experiment'}\n") in out
    assert (f"$ soccerdecide soccer2d experiment --games 1 --cycles 1500 --sizes 150,300 --draws 2 --test-cycles 400 "
            f"--match-games 1 --match-cycles 300 --kick-off-wait 2 --no-compare --seed 0 --jobs 1 --no-progress "
            f"--out {tmp_path / 'soccer2d'}\n") in out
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



def test_the_command_the_demo_shows_runs_what_the_demo_runs(tmp_path):
    """Parsing the shown command with the CLI gives the very config the demo hands the experiment."""
    from soccerdecide.cli import build_parser
    from soccerdecide.cli.experiment_cmd import experiment_config as humanoid_config
    from soccerdecide.cli.soccer2d_experiment_cmd import experiment_config as soccer2d_config

    overrides = {"seed_a": {"consistency_candidates": ((1, 1), (2, 10)), "extensions": ("ego",), "search": False,
                            "thresholds": TrialThresholds(timeout_s=40.0, reach_radius=0.4)},
                 "seed_b": {**demo.DEMO_SEED_B, "kick_off_wait": 2, "compare": False, "gzip_logs": False,
                            "match_logs": True, "opponents": ("base",)}}
    for settings in ({}, overrides):
        run_a, run_b = demo.demo_runs(tmp_path, **settings)
        args_a, args_b = build_parser().parse_args(run_a.command), build_parser().parse_args(run_b.command)
        assert humanoid_config(args_a) == run_a.config and args_a.out == str(run_a.folder)
        assert soccer2d_config(args_b) == run_b.config and args_b.out == str(run_b.folder)
        assert (not args_a.no_progress, not args_b.no_progress) == (run_a.show_progress, run_b.show_progress)
    default_a, default_b = demo.demo_runs("demo-out")
    assert " ".join(default_a.command) == ("humanoid experiment --rows 20000 --alpha 10 --trials 12 "
                                           "--validation-trials 10 --folds 10 --seed 0 --world kinematic --jobs 2 "
                                           "--out demo-out/experiment")
    assert " ".join(default_b.command) == ("soccer2d experiment --games 1 --cycles 3000 --sizes 250,500,750 "
                                           "--draws 2 --test-games 1 --test-cycles 1500 --match-games 3 "
                                           "--match-cycles 1000 --seed 0 --jobs 2 --no-progress "
                                           "--out demo-out/soccer2d")
