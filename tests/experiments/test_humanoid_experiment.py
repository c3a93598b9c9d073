"""The reduced experiment end to end: report structure, every controller on every placement, the same
numbers for the same seed, and parallel = serial."""

import csv
import json
import re

import pytest

from soccerdecide.engine.humanoid import load_humanoid_engine
from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments.humanoid_experiment import ExperimentConfig, run_experiment
from soccerdecide.humanoid.trials import TrialThresholds

SMALL = {"rows": 4000, "alpha": 10, "trials": 3, "folds": 3, "curve_points": 2, "plot_placements": 1,
         "validation_trials": 2, "consistency_candidates": ((1, 1), (3, 10)), "extensions": ("ego", "rows-every"),
         "rows_every": (2, 4), "rows_candidates": ((2, 10), (1, 25), (2, 10, 5)), "search": False, "thresholds": TrialThresholds(timeout_s=30.0)}
ENGINES = ("frbcs_engine", "frbcs_engine_per_cycle", "mlp_engine", "mlp_engine_per_cycle", "c45_engine",
           "c45_engine_per_cycle", "frbcs_engine_ego", "frbcs_engine_rows")
CONTROLLER_ORDER = (*ENGINES, "expert", "footballer", "regular", "naive")
TIMING = re.compile(r"\d+(\.\d+)? (s|us)\b")


def _comparable(text: str, out) -> str:
    """The report without wall-clock values and the output folder's name."""
    text = re.sub(r"with \d+ job\(s\)", "with <n> job(s)", text.replace(str(out), "<out>"))
    return TIMING.sub("<t>", text)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    a = tmp_path_factory.mktemp("serial")
    b = tmp_path_factory.mktemp("parallel")
    ra = run_experiment(ExperimentConfig(**SMALL, jobs=1), a, show_progress=False)
    rb = run_experiment(ExperimentConfig(**SMALL, jobs=2), b, show_progress=False)
    return ra, rb


@pytest.mark.slow
def test_report_has_the_papers_tables_and_every_file(runs):
    res, _ = runs
    text = res.report.read_text()
    for heading in ("## Data", "## Table 2: 3-fold cross-validation, two protocols", "## Table 4", "## Table 5",
                    "## Engine options chosen on validation placements", "## The goal: drive as well as the person",
                    "## Does the engine beat the operator it learned from?", "## Decision latency"):
        assert heading in text
    assert text.count("Thresholds: reached the ball = robot-ball distance <= 0.5 m") == 2  # under Tables 4 and 5
    for row in ("| FRBCS (proposed) |", "| MLP (2 layers) |", "| C4.5 |", "| FRBCS (proposed) + ego inputs (extension) |",
                "| FRBCS engine (hold ", "| FRBCS engine, per cycle |", "| C4.5 engine (hold ", "| MLP engine (hold ",
                "| FRBCS engine + ego inputs (extension) (hold ",
                "| FRBCS (proposed), critical + every ", "| FRBCS engine, critical + every ", "| expert (simulated) |", "| footballer (simulated) |",
                "| regular person (simulated) |", "| naive turn-then-walk |", "| Expert Sys. | 40.1 |"):
        assert row in text
    assert re.search(r"^(Yes|No|Partly): in this run the FRBCS engine", text, re.M)
    assert re.search(r"^\*\*(Met|Not met)\*\* by the seed-faithful FRBCS engine", text, re.M)
    absent = [name for name, _, after in res.results["critical"]["histogram"] if after == 0]
    assert ("Skills absent from the critical rows" in text) == bool(absent)
    assert all(name in text.split("Skills absent")[-1].splitlines()[0] for name in absent)
    for name in ("trials.csv", "cv.csv", "cv_by_episode.csv", "validation.csv", "learning_curve.csv", "results.json",
                 "trajectories.png", "metrics.png", "confusion.png", "learning_curve.png"):
        assert (res.out / name).stat().st_size > 0
    for kind in ("frbcs", "c45", "mlp", "frbcs_ego", "frbcs_rows"):
        assert load_humanoid_engine(res.out / "models" / f"{kind}.json").kind == kind.split("_")[0]


@pytest.mark.slow
def test_every_controller_ran_every_placement(runs):
    res, _ = runs
    with open(res.out / "trials.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["controller"], int(r["trial"])) for r in rows] == [(c, i) for c in CONTROLLER_ORDER for i in range(3)]
    by_trial = {}
    for r in rows:  # the same placement for every controller
        by_trial.setdefault(r["trial"], set()).add((r["seed"], r["ball_x"], r["ball_y"], r["robot_x"], r["robot_theta"]))
    assert all(len(v) == 1 for v in by_trial.values())
    results = json.loads((res.out / "results.json").read_text())
    assert [c["name"] for c in results["controllers"]] == list(CONTROLLER_ORDER)
    assert all(c["trials"] == 3 for c in results["controllers"])
    assert set(results["latency"]) == set(ENGINES)
    with open(res.out / "cv.csv") as fh:
        cv = list(csv.DictReader(fh))
    assert len(cv) == 9 and {r["learner"] for r in cv} == {"frbcs", "mlp", "c45"}
    with open(res.out / "cv_by_episode.csv") as fh:
        cv = list(csv.DictReader(fh))
    assert len(cv) == 15 and {r["learner"] for r in cv} == {"frbcs", "mlp", "c45", "frbcs_ego", "frbcs_rows"}


@pytest.mark.slow
def test_results_json_keeps_its_contract(runs):
    res, _ = runs
    r = json.loads((res.out / "results.json").read_text())
    fold_keys = {"train_acc", "test_acc", "test_std", "fit_s", "size", "folds"}
    assert set(r["cv"]) == {"frbcs", "mlp", "c45"} and all(fold_keys <= set(v) for v in r["cv"].values())
    assert set(r["cv_by_episode"]) == {"frbcs", "mlp", "c45", "frbcs_ego", "frbcs_rows"}
    for v in r["cv_by_episode"].values():  # the same shape, plus held-out all rows and recall per class
        assert fold_keys <= set(v) and {"all_rows_acc", "recall", "recall_all_rows"} <= set(v)
        assert len(v["recall"]) == 6 and len(v["folds"]) == 3
    for c in r["controllers"]:
        assert {"name", "successes", "trials", "time_total", "action_changes", "falls"} <= set(c)
        assert ("engine_config" in c) == (c["name"] in ENGINES)
    configs = {c["name"]: c["engine_config"] for c in r["controllers"] if "engine_config" in c}
    assert all({"hold", "period", "features", "training_rows"} <= set(v) <= {"hold", "period", "confirm", "features",
                                                                            "training_rows"} for v in configs.values())
    assert all(v.get("confirm", v["period"]) < v["period"] for v in configs.values() if "confirm" in v)
    assert configs["frbcs_engine_per_cycle"] == {"hold": 1, "period": 1, "features": "seed", "training_rows": "critical"}
    assert configs["frbcs_engine_ego"]["features"] == "ego"
    # the rows-every extension: N chosen on the training episodes, its own rows and candidates
    every = r["rows_every"]
    assert every["chosen"] in (2, 4) and set(every["scores"]) == {"2", "4"} and every["inner_folds"] == 3
    assert configs["frbcs_engine_rows"] == {**configs["frbcs_engine_rows"], "features": "seed",
                                           "training_rows": f"critical + every {every['chosen']}"
                                                            f"{'nd' if every['chosen'] == 2 else 'th'} row"}
    assert [(row["hold"], row["period"], row["confirm"]) for row in r["validation"]["frbcs_engine_rows"]] == [
        (2, 10, 10), (1, 25, 25), (2, 10, 5)]
    assert r["final_models"]["frbcs_rows"]["kind"] == "frbcs"
    # rows-every-ego was not requested: absent (no choice of N, no model, no engine)
    assert r["rows_every_ego"] is None and "frbcs_rows_ego" not in r["final_models"]
    assert not any("rows_ego" in c["name"] for c in r["controllers"]) and "rows-every-ego" not in res.report.read_text()
    assert r["cv_by_episode"]["frbcs_rows"]["folds"][0]["n_train"] > r["cv_by_episode"]["frbcs"]["folds"][0]["n_train"]
    chosen = [row for row in r["validation"]["frbcs_engine"] if row["chosen"]]
    assert len(chosen) == 1 and (chosen[0]["hold"], chosen[0]["period"]) == (configs["frbcs_engine"]["hold"],
                                                                            configs["frbcs_engine"]["period"])
    assert set(r["goal"]) == set(ENGINES) and isinstance(r["goal"]["frbcs_engine"]["met"], bool)


@pytest.mark.slow
def test_no_test_placement_is_a_validation_placement(runs):
    from soccerdecide.humanoid.trials import trial_placements

    test = {s for s, _ in trial_placements(200, 0)}
    validation = {s for s, _ in trial_placements(200, 0, namespace="validation")}
    assert not test & validation


@pytest.mark.slow
def test_same_seed_same_numbers_for_any_number_of_jobs(runs):
    a, b = runs
    for name in ("trials.csv", "cv.csv", "learning_curve.csv"):
        assert (a.out / name).read_bytes() == (b.out / name).read_bytes(), name
    for name in ("cv_by_episode.csv", "validation.csv"):
        assert (a.out / name).read_bytes() == (b.out / name).read_bytes(), name
    for kind in ("frbcs", "c45", "mlp", "frbcs_ego", "frbcs_rows"):
        assert (a.out / "models" / f"{kind}.json").read_bytes() == (b.out / "models" / f"{kind}.json").read_bytes()
    assert _comparable(a.report.read_text(), a.out) == _comparable(b.report.read_text(), b.out)


def test_bad_configuration_is_one_line(tmp_path):
    with pytest.raises(SoccerdecideError, match=r"^--alpha must be at least 1 \(got 0\)$"):
        run_experiment(ExperimentConfig(rows=10, alpha=0), tmp_path, show_progress=False)
    with pytest.raises(SoccerdecideError, match=r"^--operator must be one of expert, footballer, regular \(got 'naive'\)$"):
        run_experiment(ExperimentConfig(rows=10, operator="naive"), tmp_path, show_progress=False)


def test_a_dataset_that_is_not_humanoid_is_refused(tmp_path, capsys):
    from soccerdecide.cli import main

    data = tmp_path / "iris.csv"
    data.write_text("a,b,label\n1,2,x\n3,4,y\n")
    assert main(["humanoid", "experiment", "--data", str(data), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    assert capsys.readouterr().err == (f"soccerdecide: error: {data}: not a humanoid dataset (features a, b..., "
                                       "expected distance_to_ball, theta_to_ball, ball_x...)\n")
