"""`soccerdecide humanoid run`, `train c45`, `train mlp`: real runs and one-line errors."""

import csv

import pytest

from soccerdecide.cli import main
from soccerdecide.engine.humanoid import load_humanoid_engine


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    from soccerdecide.humanoid.collect import CollectConfig, collect

    path = tmp_path_factory.mktemp("cli") / "rows.parquet"
    collect(CollectConfig(rows=2500, seed=4), path)
    return path


def test_run_an_operator_prints_its_table_rows_and_writes_the_trials(tmp_path, capsys):
    out_csv = tmp_path / "t.csv"
    assert main(["humanoid", "run", "--operator", "expert", "--placements", "2", "--seed", "3",
                 "--csv", str(out_csv)]) == 0
    text = capsys.readouterr().out
    assert text.startswith("expert (simulated): 2 placements (seed 3), kinematic world, field simspark\n")
    assert "| Examiner | Time total (s) | Angle (deg) | Time dis (s) | Success |" in text
    assert "| Examiner | Action changes | Falls |" in text and "Thresholds: reached the ball" in text
    with open(out_csv) as fh:
        trials = list(csv.DictReader(fh))
    assert [t["trial"] for t in trials] == ["0", "1"] and {t["controller"] for t in trials} == {"expert"}


@pytest.mark.parametrize("kind", ["c45", "mlp"])
def test_train_baselines_write_engine_files_and_run_them(kind, rows, tmp_path, capsys):
    model = tmp_path / f"{kind}.json"
    extra = ["--max-iter", "30"] if kind == "mlp" else []
    assert main(["train", kind, str(rows), "-o", str(model), "--domain", "humanoid", *extra]) == 0
    out = capsys.readouterr().out
    assert f"wrote {model}" in out and "training accuracy: " in out
    assert load_humanoid_engine(model).kind == kind
    assert main(["humanoid", "run", "--model", str(model), "--placements", "1", "--timeout", "10"]) == 0
    text = capsys.readouterr().out
    label = {"c45": "C4.5 engine", "mlp": "MLP engine"}[kind]
    assert text.startswith(f"{label}: 1 placement (seed 0)") and "decision latency: median " in text


def test_run_an_engine_with_a_hold_and_a_period(rows, tmp_path, capsys):
    model = tmp_path / "c45.json"
    assert main(["train", "c45", str(rows), "-o", str(model), "--domain", "humanoid"]) == 0
    capsys.readouterr()
    assert main(["humanoid", "run", "--model", str(model), "--placements", "1", "--timeout", "10", "--hold", "3",
                 "--period", "5"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("C4.5 engine (hold 3, period 5): 1 placement (seed 0)")
    decisions = int(text.split(" over ")[1].split()[0])
    assert decisions <= 10 * 50 // 5 + 1  # one consultation every 5 cycles, at most
    assert main(["humanoid", "run", "--model", str(model), "--placements", "1", "--hold", "0"]) == 2
    assert capsys.readouterr().err == "soccerdecide: error: engine hold must be a whole number >= 1 (got 0)\n"
    assert main(["humanoid", "run", "--model", str(model), "--placements", "1", "--timeout", "10", "--hold", "2",
                 "--period", "25", "--confirm", "5"]) == 0
    assert capsys.readouterr().out.startswith("C4.5 engine (hold 2, period 25, confirm 5): 1 placement (seed 0)")
    assert main(["humanoid", "run", "--model", str(model), "--placements", "1", "--period", "5", "--confirm", "6"]) == 2
    assert capsys.readouterr().err == ("soccerdecide: error: engine confirm must be a whole number from 1 to the "
                                       "period (5) (got 6)\n")


@pytest.mark.parametrize("argv, message", [
    (["--operator", "expert", "--hold", "3"], "--hold, --period and --confirm apply to an engine (--model), not to --operator"),
    (["--model", "missing.json"], "missing.json: no such model file"),
    (["--operator", "nobody"], "unknown operator 'nobody' (expected one of: expert, footballer, regular, naive)"),
    (["--operator", "expert", "--placements", "0"], "--placements must be at least 1 (got 0)"),
    (["--operator", "expert", "--reach-radius", "0"], "trial threshold reach_radius must be a positive number (got 0.0)"),
])
def test_run_errors_are_one_line(argv, message, capsys):
    assert main(["humanoid", "run", *argv]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {message}\n"


def test_train_mlp_refuses_bad_layers(rows, tmp_path, capsys):
    assert main(["train", "mlp", str(rows), "-o", str(tmp_path / "m.json"), "--hidden", "64,x"]) == 2
    assert capsys.readouterr().err.endswith("error: --hidden must be comma-separated integers (got '64,x')\n")


def test_train_refuses_a_dataset_of_another_domain_in_one_line(rows, tmp_path, capsys):
    model = tmp_path / "t.json"
    assert main(["train", "c45", str(rows), "-o", str(model), "--domain", "soccer2d"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"soccerdecide: error: {rows}: its ") and err.count("\n") == 1
    assert "features are not the soccer2d domain's 35 (position 0: " in err
    assert err.endswith(", expected 'MyPlayerType'); leave out --domain or give a soccer2d dataset\n")
    assert not model.exists()


@pytest.mark.parametrize("argv, message", [
    (["--candidates", "3"], "--candidates: '3' is not HOLDxPERIOD or HOLDxPERIODcCONFIRM (e.g. 3x1, 2x10 or 2x25c5)"),
    (["--candidates", "0x5"], "engine hold must be a whole number >= 1 (got 0)"),
    (["--extensions", "polar"],
     "unknown extension 'polar' (expected any of: ego, skill, ego+skill, ego-only, ego-frame, rows-every, "
     "rows-every-ego)"),
    (["--validation-trials", "0"], "--validation-trials must be at least 1 (got 0)"),
    (["--rows-every", "4,x"], "--rows-every: 'x' is not a whole number >= 1 (e.g. 2,4,8)"),
    (["--rows-every", "0"], "--rows-every: '0' is not a whole number >= 1 (e.g. 2,4,8)"),
    (["--rows-every", "-2"], "--rows-every: '-2' is not a whole number >= 1 (e.g. 2,4,8)"),
    (["--rows-every", ","], "--rows-every needs at least one N (e.g. 2,4,8)"),
    (["--rows-candidates", "2-25"], "--rows-candidates: '2-25' is not HOLDxPERIOD or HOLDxPERIODcCONFIRM (e.g. 3x1, 2x10 or 2x25c5)"),
    (["--rows-candidates", "2x25cx"], "--rows-candidates: '2x25cx' is not HOLDxPERIOD or HOLDxPERIODcCONFIRM (e.g. 3x1, 2x10 or 2x25c5)"),
    (["--rows-candidates", "2x25c30"], "engine confirm must be a whole number from 1 to the period (25) (got 30)"),
    (["--rows-candidates", "2x0"], "engine period must be a whole number >= 1 (got 0)"),
])
def test_experiment_option_errors_are_one_line(argv, message, tmp_path, capsys):
    assert main(["humanoid", "experiment", "--rows", "100", "--out", str(tmp_path / "o"), "--no-progress", *argv]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {message}\n"


def test_rows_every_options_reach_the_config():
    from soccerdecide.cli import build_parser
    from soccerdecide.cli.experiment_cmd import experiment_config

    args = build_parser().parse_args(["humanoid", "experiment", "--rows-every", "8, 4", "--rows-candidates", "2x25,3x25",
                                      "--extensions", "rows-every"])
    cfg = experiment_config(args)
    assert cfg.rows_every == (8, 4) and cfg.rows_candidates == ((2, 25), (3, 25)) and cfg.extensions == ("rows-every",)
    confirm = experiment_config(build_parser().parse_args(["humanoid", "experiment", "--rows-candidates", "2x25c5,3x25"]))
    assert confirm.rows_candidates == ((2, 25, 5), (3, 25))
    default = experiment_config(build_parser().parse_args(["humanoid", "experiment"]))
    assert default.rows_every == (2, 4, 8) and default.extensions == ("rows-every", "rows-every-ego")
    assert default.rows_candidates == ((2, 10), (2, 15), (3, 15), (2, 25), (3, 25), (2, 50))
