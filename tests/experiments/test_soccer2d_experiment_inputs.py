"""`soccerdecide soccer2d experiment`: bad inputs are one line; an examples file from another labeller
runs the whole evaluation. The file stands in for one labelled by a person in the supervisor: every
situation of a logged game labelled "human" with a choice other than the scheme's (the base team's
own rule), written by the same `write_examples` the supervisor uses."""

import json

import pytest

from soccerdecide.cli import main
from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig, run_experiment
from soccerdecide.soccer2d.labels.examples import write_examples
from soccerdecide.soccer2d.labels.labelling import example_of
from soccerdecide.soccer2d.labels.replay import Replay
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.base import base_selector

SAMPLE = "src/soccerdecide/data/samples/seedA_figure3.csv"


def _error(capsys, argv) -> str:
    assert main(["soccer2d", "experiment", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    return err


@pytest.fixture(scope="module")
def human_examples(tmp_path_factory):
    folder = tmp_path_factory.mktemp("human")
    rcg, rcl = folder / "g.rcg", folder / "g.rcl"
    Match(make_team("scheme", "S"), make_team("base", "B"), seed=4, rcg=rcg, rcl=rcl, kick_off_wait=2).run(1200)
    replay = Replay.open(rcg)
    examples = [example_of(replay, s, base_selector(s.attributes, s.ego), "human") for s in replay.situations()]
    path = folder / "supervised.parquet"
    write_examples(examples, path)
    return path, len(examples)


@pytest.mark.parametrize("argv, message", [
    (["--sizes", "0,500"], "--sizes must be positive numbers of examples (got 0)"),
    (["--sizes", "-5"], "--sizes must be positive numbers of examples (got -5)"),
    (["--sizes", "500,lots"], "--sizes must be comma-separated whole numbers (got '500,lots')"),
    (["--sizes", "500,500"], "--sizes must not repeat a size"),
    (["--draws", "0"], "--draws must be at least 1 (got 0)"),
    (["--games", "0"], "--games must be at least 1 (got 0)"),
    (["--test-cycles", "0"], "--test-cycles must be at least 1 (got 0)"),
    (["--draws", "2", "--test-draws", "3"], "--test-draws (3) cannot exceed --draws (2)"),
    (["--match-games", "0"], "--match-games must be at least 1 (got 0)"),
    (["--opponents", "base,helios2003"],
     "unknown opponent 'helios2003' for Table 4 (choose from base, scheme, helios)"),
    (["--opponents", "base,base"], "--opponents must not repeat an opponent"),
    (["--opponents", ","], "--opponents needs at least one opponent"),
    (["--attributes", "seedb,lanes"], "--attributes: unknown attribute set 'lanes' (choose from seedb, seedb+lanes)"),
    (["--attributes", "seedb+lanes"], "--attributes must include seedb (seed B's 35 attributes: Tables 1-4)"),
    (["--attributes", "seedb,seedb"], "--attributes must not repeat an attribute set"),
])
def test_bad_options_are_one_line(capsys, tmp_path, argv, message):
    err = _error(capsys, [*argv, "--out", str(tmp_path / "out"), "--no-progress"])
    assert err == f"soccerdecide: error: {message}"
    assert not (tmp_path / "out").exists()  # checked before anything is played or written


def test_an_examples_file_of_another_kind_is_one_line(capsys, tmp_path):
    err = _error(capsys, ["--examples", SAMPLE, "--out", str(tmp_path), "--no-progress"])
    assert err == (f"soccerdecide: error: {SAMPLE}: not a seed B examples file: missing MyPlayerType "
                   "(expected the 35 attributes)")


def test_a_bad_examples_file_is_one_line_before_any_folder_or_progress_bar(capsys, tmp_path):
    # with the progress bars on (the default), the error is still the only line on stderr
    assert main(["soccer2d", "experiment", "--examples", str(tmp_path / "nope.csv"),
                 "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {tmp_path / 'nope.csv'}: no such file\n"
    assert not (tmp_path / "out").exists()


def test_an_output_folder_that_cannot_be_made_is_one_line(capsys, tmp_path, human_examples):
    path, _ = human_examples
    (tmp_path / "taken").write_text("a file, not a folder")
    err = _error(capsys, ["--examples", str(path), "--sizes", "100", "--out", str(tmp_path / "taken"),
                          "--no-progress"])
    assert err == f"soccerdecide: error: {tmp_path / 'taken'}: cannot create the output folder (File exists)"


def test_too_few_examples_say_how_many_and_how_to_get_more(capsys, tmp_path, human_examples):
    path, n = human_examples
    err = _error(capsys, ["--examples", str(path), "--sizes", "100,100000", "--out", str(tmp_path), "--no-progress"])
    assert err == (f"soccerdecide: error: {path} holds {n} examples, fewer than the largest training set (100000): "
                   "label more logs into it (soccerdecide soccer2d label --append) or choose smaller --sizes")


@pytest.mark.slow
def test_too_few_examples_from_games_name_the_games_to_play(capsys, tmp_path):
    err = _error(capsys, ["--games", "1", "--cycles", "200", "--kick-off-wait", "2", "--sizes", "100000",
                          "--out", str(tmp_path), "--no-progress"])
    n = len(__import__("soccerdecide.soccer2d.labels.examples", fromlist=["x"]).read_examples(tmp_path / "examples.csv"))
    games = -(-100000 // n)
    assert err == (f"soccerdecide: error: the 1 training game(s) gave {n} examples, fewer than the largest training "
                   f"set (100000): play more games (--games {games} or more; about {n} examples per game of 200 "
                   "cycles here) or choose smaller --sizes")


@pytest.mark.slow
def test_a_hand_labelled_examples_file_runs_the_whole_evaluation(tmp_path, human_examples, capsys):
    path, n = human_examples
    assert n >= 200
    out = tmp_path / "out"
    rc = main(["soccer2d", "experiment", "--examples", str(path), "--sizes", "100,200", "--draws", "2",
               "--test-cycles", "300", "--match-games", "1", "--match-cycles", "200", "--kick-off-wait", "2",
               "--no-compare", "--out", str(out), "--no-progress"])
    assert rc == 0
    printed = capsys.readouterr().out
    for part in ("Actions in the labelled sets:", "Table 1 (training sets):", "Table 2 (error rates",
                 "Table 3 (classification of the test games' situations", "Figure 6 (every draw's trees",
                 "Table 4 (games that decide", "**Reduced run:** 1 game(s) per pairing",
                 f"report: {(out / 'report.md').resolve()}"):
        assert part in printed
    # a human's labels: no team of ours is the teacher, so there is no teacher check
    assert "there is no teacher team to compare the tree team with here" in printed
    # the seedb+lanes extension needs the training games' replays: said, not run
    assert "Extension beyond seed B: `seedb+lanes`" in (out / "report.md").read_text()
    res = json.loads((out / "results.json").read_text())
    assert res["data"] == {**res["data"], "source": str(path), "examples": n, "labellers": ["human"]}
    assert res["training_games"] == [] and res["comparison"] == {}
    assert res["extensions"]["seedb+lanes"]["ran"] is False
    assert all(m["team"] != "tree_lanes" for m in res["table4"]["games"])
    assert not (out / "examples.csv").exists()  # the given file is the data
    text = (out / "report.md").read_text()
    assert f"{n} examples read from `{path}`" in text and "labelled by human" in text
    assert "(not run: --no-compare)" in text
    assert "**Note:** the training examples were labelled by human, not (only) by the scheme" in text


def test_reduced_configuration_is_valid_and_small():
    cfg = Soccer2dExperimentConfig.reduced()
    cfg.check()
    assert max(cfg.sizes) <= 400 and cfg.games == 1 and cfg.cycles <= 1500


def test_run_rejects_a_bad_configuration_before_writing(tmp_path):
    from soccerdecide.errors import SoccerdecideError

    with pytest.raises(SoccerdecideError, match=r"^--label-sides must be 'both' or 'scheme' \(got 'left'\)$"):
        run_experiment(Soccer2dExperimentConfig(label_sides="left"), tmp_path / "x", show_progress=False)
    assert not (tmp_path / "x").exists()


def test_a_training_set_of_one_action_still_gives_every_learner_an_answer():
    import numpy as np

    from soccerdecide.experiments.soccer2d_experiment import fit_and_score_learner, tree_categories
    from soccerdecide.soccer2d.labels.examples import SCHEMA
    from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES

    rng = np.random.default_rng(1)
    X = rng.uniform(0.0, 3.0, size=(40, 35)).round()
    X[:, 5:] = rng.uniform(-50.0, 50.0, size=(40, 30))
    y = np.zeros(40, dtype=np.int64)  # every example says DRIBBLE
    discrete, cats = tree_categories(SCHEMA)
    X[:, 1] = 5.0  # a region
    for kind in ("c45", "frbcs", "mlp"):
        r = fit_and_score_learner(kind, 20, X, y, np.arange(20), X[20:], list(ATTRIBUTE_NAMES), 0, discrete, cats)
        assert r["pred"].tolist() == [1] * 20, kind
