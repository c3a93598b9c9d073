"""The `rows-every-ego` extension end to end at reduced sizes: it runs, is reported under its own name
with the `ego` inputs and its own N (absent when not requested: tests/experiments/test_humanoid_experiment.py,
whose run does not request it)."""

import json

import pytest

from soccerdecide.experiments.humanoid_experiment import ExperimentConfig, run_experiment
from soccerdecide.humanoid.trials import TrialThresholds

TINY = {"rows": 3000, "alpha": 10, "trials": 2, "folds": 3, "curve_points": 2, "plot_placements": 1,
        "validation_trials": 2, "consistency_candidates": ((3, 10),), "rows_every": (2, 4),
        "rows_candidates": ((2, 10), (2, 25)), "search": False, "thresholds": TrialThresholds(timeout_s=20.0)}


@pytest.mark.slow
def test_rows_every_ego_runs_under_its_own_name(tmp_path):
    res = run_experiment(ExperimentConfig(**TINY, extensions=("rows-every-ego",)), tmp_path / "ego", show_progress=False)
    r = json.loads((res.out / "results.json").read_text())
    names = [c["name"] for c in r["controllers"]]
    assert "frbcs_engine_rows_ego" in names and "frbcs_engine_rows" not in names
    assert "frbcs_engine_rows_ego_per_cycle" not in names  # like rows-every: the chosen engine only
    every = r["rows_every_ego"]
    assert r["rows_every"] is None and every["chosen"] in (2, 4) and set(every["scores"]) == {"2", "4"}
    config = next(c["engine_config"] for c in r["controllers"] if c["name"] == "frbcs_engine_rows_ego")
    suffix = "nd" if every["chosen"] == 2 else "th"
    assert config["features"] == "ego" and config["training_rows"] == f"critical + every {every['chosen']}{suffix} row"
    assert [(v["hold"], v["period"]) for v in r["validation"]["frbcs_engine_rows_ego"]] == [(2, 10), (2, 25)]
    assert set(r["cv_by_episode"]) == {"frbcs", "mlp", "c45", "frbcs_rows_ego"}
    assert r["final_models"]["frbcs_rows_ego"]["kind"] == "frbcs"
    assert {"frbcs_engine", "frbcs_engine_rows_ego"} <= set(r["goal"])
    text = res.report.read_text()
    title = f"FRBCS engine + ego inputs, critical + every {every['chosen']}{suffix} row (extension)"
    assert text.count(f"| {title} (hold ") == 3  # Table 4, Table 5 and the goal-check table
    assert "| FRBCS (proposed) + ego inputs, critical + every " in text  # Table 2
    assert "(extension `rows-every-ego`): the FRBCS on the `ego` inputs" in text

