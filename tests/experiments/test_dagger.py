"""DAgger rounds (`soccerdecide humanoid dagger`): round bookkeeping, determinism per seed, the
results.json interface, correction files read back as training rows, bad input."""

import json

import numpy as np
import pytest

from soccerdecide.cli import main
from soccerdecide.data.io import read_dataset
from soccerdecide.data.recorder import RowRecorder
from soccerdecide.data.schema import Provenance
from soccerdecide.engine.humanoid import load_humanoid_engine
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.experiments.dagger import DaggerConfig, dagger_episode_seed, parse_mixing, run_dagger
from soccerdecide.humanoid.collect import episode_seed
from soccerdecide.humanoid.corrections import correction_schema, read_training_rows

SMALL = {"learner": "c45", "rounds": 2, "episodes": 2, "initial_episodes": 3, "trials": 3, "timeout_s": 20.0,
         "alpha": 10, "hold": 1}
ROUND_KEYS = ("round", "rows", "trials", "successes", "time_total", "action_changes", "falls")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("SOURCE_DATE_EPOCH", "1700000000")
    try:
        a = run_dagger(DaggerConfig(**SMALL, seed=3), tmp_path_factory.mktemp("a"))
        b = run_dagger(DaggerConfig(**SMALL, seed=3), tmp_path_factory.mktemp("b"))
        c = run_dagger(DaggerConfig(**SMALL, seed=4), tmp_path_factory.mktemp("c"))
    finally:
        mp.undo()
    return a, b, c


def test_results_json_has_one_entry_per_round_with_the_interface_keys(runs):
    a, _, _ = runs
    doc = json.loads((a.out / "results.json").read_text())
    assert [r["round"] for r in doc["rounds"]] == [0, 1, 2]
    for r in doc["rounds"]:
        for key in ROUND_KEYS:
            assert key in r, key
        assert r["trials"] == 3 and 0 <= r["successes"] <= 3
    assert doc["operator"]["trials"] == 3
    assert doc["rounds"][0]["rows"] < doc["rounds"][1]["rows"] < doc["rounds"][2]["rows"]
    for name in ("dataset.parquet", "dagger.md", "dagger.png", "trials.csv", "models/round0.json",
                 "models/round1.json", "models/round2.json"):
        assert (a.out / name).is_file(), name
    assert "| round 2 |" in (a.out / "dagger.md").read_text()


def test_rows_of_round_r_come_only_from_round_r_episodes(runs):
    a, _, _ = runs
    ds = read_dataset(a.out / "dataset.parquet")
    rnd, ep = np.asarray(ds.meta["round"]), np.asarray(ds.meta["episode"])
    entries = a.results["rounds"]
    for entry in entries:
        r = entry["round"]
        # the episodes holding round r's rows are exactly the episodes run in round r, and no other round's
        assert set(ep[rnd == r].tolist()) == set(entry["episode_ids"])
        assert not set(ep[rnd != r].tolist()) & set(entry["episode_ids"])
        assert entry["rows"] == int(np.sum(rnd <= r))
        assert entry["new_rows"] == int(np.sum(rnd == r))
    assert set(np.asarray(ds.meta["source"]).tolist()) == {"operator"}
    # round 0: the operator drove, no engine proposal
    r0 = rnd == 0
    assert set(np.asarray(ds.meta["engine_skill"])[r0].tolist()) == {-1}
    assert set(np.asarray(ds.meta["driver"])[r0].tolist()) == {"operator"}
    # round r >= 1: the proposals are what round r-1's engine (hold 1) decides on those very rows
    for r in (1, 2):
        engine = load_humanoid_engine(a.out / "models" / f"round{r - 1}.json")
        rows = np.flatnonzero(rnd == r)
        assert rows.size
        proposals = np.asarray(ds.meta["engine_skill"])[rows]
        decided = np.array([engine.decide(ds.X[i]) for i in rows])
        assert np.array_equal(proposals, decided)
        assert set(np.asarray(ds.meta["driver"])[rows].tolist()) == {"engine"}  # mixing 1: the engine drives


def test_episode_seeds_never_reuse_the_operator_or_test_lists():
    from soccerdecide.humanoid.trials import trial_seed

    dagger = {dagger_episode_seed(0, r, i) for r in (1, 2, 3) for i in range(50)}
    assert len(dagger) == 150
    assert not dagger & {episode_seed(0, i) for i in range(200)}
    assert not dagger & {trial_seed(0, i) for i in range(200)}


def test_same_seed_gives_the_same_bytes_another_seed_other_numbers(runs):
    a, b, c = runs
    for name in ("results.json", "dataset.parquet", "trials.csv", "dagger.md", "models/round2.json"):
        assert (a.out / name).read_bytes() == (b.out / name).read_bytes(), name
    assert (a.out / "results.json").read_bytes() != (c.out / "results.json").read_bytes()
    assert json.loads((a.out / "timings.json").read_text())["total"] > 0


def _write_corrections(path, rounds, sources=None):
    schema = correction_schema()
    rng = np.random.default_rng(0)
    with RowRecorder(path, schema, Provenance(source="test")) as rec:
        for i, r in enumerate(rounds):
            x = [float(rng.uniform(0, 5)), float(rng.uniform(-180, 180)), 0.0, 0.0, -1.0, 0.0, 10.0, 16.0]
            rec.append(x, i % 6, {"episode": i // 20, "cycle": i % 20, "time_s": 0.02 * (i % 20),
                                  "operator": "ann", "world": "kinematic", "round": r,
                                  "source": (sources or {}).get(i, "correction"), "engine_skill": (i + 1) % 6,
                                  "driver": "operator"})
    return path


def test_a_correction_file_is_read_back_as_training_rows(tmp_path):
    path = _write_corrections(tmp_path / "c.csv", [1] * 40)
    ds = read_training_rows(path)
    assert ds.n_rows == 40
    assert set(ds.meta["source"].tolist()) == {"correction"}
    assert ds.meta["engine_skill"].tolist()[:3] == [1, 2, 3]
    assert ds.y.tolist()[:3] == [0, 1, 2]


def test_a_plain_collection_gets_round_0_and_the_default_source(tmp_path):
    from soccerdecide.humanoid.collect import CollectConfig, collect

    out = tmp_path / "d.csv"
    collect(CollectConfig(rows=300, seed=1), out)
    ds = read_training_rows(out, default_source="correction")
    assert ds.n_rows == 300
    assert set(ds.meta["round"].tolist()) == {0} and set(ds.meta["engine_skill"].tolist()) == {-1}
    assert set(ds.meta["source"].tolist()) == {"correction"}


def test_a_bad_source_names_the_file_and_row(tmp_path):
    path = _write_corrections(tmp_path / "bad.csv", [1] * 5, sources={3: "robot"})
    with pytest.raises(DataError, match=r"bad\.csv.*row 4.*'source'.*robot"):
        read_training_rows(path)


def test_corrections_supply_the_rounds_of_a_run(tmp_path):
    base = tmp_path / "base.csv"
    from soccerdecide.humanoid.collect import CollectConfig, collect

    collect(CollectConfig(rows=3000, seed=2), base)
    corr = _write_corrections(tmp_path / "c.csv", [1] * 40 + [2] * 40)
    res = run_dagger(DaggerConfig(learner="c45", trials=2, timeout_s=10.0, data=str(base), corrections=(str(corr),)),
                     tmp_path / "out")
    assert [r["round"] for r in res.results["rounds"]] == [0, 1, 2]
    assert [r["source"] for r in res.results["rounds"]] == ["round 0", "corrections", "corrections"]
    ds = read_dataset(tmp_path / "out" / "dataset.parquet")
    src, rnd = np.asarray(ds.meta["source"]), np.asarray(ds.meta["round"])
    assert set(src[rnd == 0].tolist()) == {"operator"} and int(np.sum(rnd == 0)) == 3000
    assert set(src[rnd > 0].tolist()) == {"correction"} and int(np.sum(rnd == 1)) == 40


@pytest.mark.parametrize("text, expected", [("1", (1.0,)), ("0.5,0.75,1", (0.5, 0.75, 1.0))])
def test_mixing_schedules(text, expected):
    assert parse_mixing(text) == expected


def test_mixing_decay_is_one_minus_beta():
    m = parse_mixing("decay:0.5")
    assert m[:3] == (0.5, 0.75, 0.875)


@pytest.mark.parametrize("kw, message", [
    ({"learner": "svm"}, "--learner"), ({"episodes": 0}, "--episodes"), ({"mixing": (1.5,)}, "--mixing"),
    ({"operator": "naive"}, "--operator"), ({"hold": 0}, "hold"), ({"placements": "test"}, "--placements")])
def test_bad_settings_fail_with_one_line(kw, message):
    with pytest.raises(SoccerdecideError, match=message):
        DaggerConfig(**kw).check()


def test_bad_mixing_text_from_the_cli(tmp_path, capsys):
    assert main(["humanoid", "dagger", "--mixing", "lots", "--out", str(tmp_path / "o")]) == 2
    assert "--mixing 'lots'" in capsys.readouterr().err


def test_a_missing_correction_file_fails_before_anything_runs(tmp_path, capsys):
    code = main(["humanoid", "dagger", "--corrections", str(tmp_path / "nope.csv"), "--out", str(tmp_path / "o")])
    assert code == 2
    err = capsys.readouterr().err
    assert "nope.csv" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o" / "dataset.parquet").exists()
