"""The seed B examples file (attributes + action + provenance) and the scheme labeller, also from the CLI."""

from __future__ import annotations

import numpy as np
import pytest

from soccerdecide.cli import main as cli_main
from soccerdecide.data import Dataset
from soccerdecide.data.io import write_dataset
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.soccer2d.labels.examples import SCHEMA, Example, read_examples, to_dataset, write_examples
from soccerdecide.soccer2d.labels.labelling import label_logs, label_with_scheme
from soccerdecide.soccer2d.labels.replay import Replay
from soccerdecide.soccer2d.team.actions import Action
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES
from soccerdecide.soccer2d.team.scheme import decide
from tests.shared_paths import SHARED

REAL = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


def _examples(n: int = 4) -> list[Example]:
    rng = np.random.default_rng(0)
    out = []
    for k in range(n):
        a = rng.normal(size=35) * 10
        a[:5] = [1, 3, 0, 1, 2]  # discrete codes
        a[12] = np.nan  # the opponent goalie not seen
        out.append(Example(a, Action(k % 15 + 1), "g.rcg", 100 + k, k % 2, "lr"[k % 2], k + 2, "human"))
    return out


@pytest.mark.parametrize("ext", [".csv", ".parquet"])
def test_examples_round_trip_with_provenance(tmp_path, ext) -> None:
    ex = _examples()
    path = write_examples(ex, tmp_path / f"ex{ext}")
    back = read_examples(path)
    assert [e.key for e in back] == [e.key for e in ex]
    assert [e.action for e in back] == [e.action for e in ex]
    assert [e.labeller for e in back] == ["human"] * 4
    np.testing.assert_array_equal(np.array([e.attributes for e in back]), np.array([e.attributes for e in ex]))


def test_examples_file_columns_are_the_35_attributes_then_action_then_provenance(tmp_path) -> None:
    path = write_examples(_examples(1), tmp_path / "ex.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header == [*ATTRIBUTE_NAMES, "action", "log", "cycle", "stoppage", "side", "unum", "labeller"]
    row = path.read_text().splitlines()[1].split(",")
    assert row[0] == "defender" and row[35] == "1"  # discrete values by name, the action by number


def test_a_file_of_another_kind_is_refused_in_one_line(tmp_path) -> None:
    ds = to_dataset(_examples(2))
    other = Dataset(ds.X[:, 1:], ds.y, type(SCHEMA)(features=SCHEMA.features[1:], label="action",
                                                     classes=SCHEMA.classes, bookkeeping=SCHEMA.bookkeeping,
                                                     allow_nan=True), ds.meta, ds.provenance)
    path = write_dataset(other, tmp_path / "other.csv")
    with pytest.raises(DataError, match="other.csv: not a seed B examples file: missing MyPlayerType"):
        read_examples(path)


def test_scheme_labels_are_the_schemes_decisions_on_the_real_log() -> None:
    replay = Replay.open(REAL)
    situations = list(replay.situations())
    examples = label_with_scheme(replay, situations)
    assert len(examples) == len(situations) > 50
    for s, e in zip(situations, examples, strict=True):
        assert e.action == decide(s.ego).action
        assert e.key == (REAL.name, s.time, s.stoppage, s.side, s.unum)
        assert e.labeller == "scheme"
    assert len({e.action for e in examples}) >= 4


def test_label_logs_unknown_labeller() -> None:
    with pytest.raises(SoccerdecideError, match="unknown labeller 'coin'"):
        label_logs([REAL], "coin")


def test_cli_label_writes_the_examples_file(tmp_path, capsys) -> None:
    out = tmp_path / "ex.csv"
    assert cli_main(["soccer2d", "label", str(REAL), "--by", "scheme", "--side", "l", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    examples = read_examples(out)
    assert printed.startswith(f"{len(examples)} examples from 1 log(s), labelled by scheme -> {out}")
    assert examples and {e.side for e in examples} == {"l"}
    assert "DRIBBLE" in printed


def test_cli_label_missing_log_is_one_line(tmp_path, capsys) -> None:
    code = cli_main(["soccer2d", "label", str(tmp_path / "nope.rcg"), "-o", str(tmp_path / "ex.csv")])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope.rcg" in err[0]
    assert not (tmp_path / "ex.csv").exists()


def test_an_examples_csv_without_its_sidecar_is_one_line_naming_the_sidecar(tmp_path) -> None:
    path = write_examples(_examples(2), tmp_path / "ex.csv")
    (tmp_path / "ex.schema.json").unlink()
    with pytest.raises(DataError) as err:
        read_examples(path)
    assert str(err.value) == (f"{path}: no schema sidecar ex.schema.json beside it (an examples CSV is read "
                              "with its .schema.json: copy both files)")


def test_cli_label_same_log_same_bytes_with_source_date_epoch(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    files = []
    for name in ("a.parquet", "b.parquet"):
        assert cli_main(["soccer2d", "label", str(REAL), "--side", "r", "-o", str(tmp_path / name)]) == 0
        files.append((tmp_path / name).read_bytes())
    assert files[0] == files[1]
    from soccerdecide.soccer2d.labels.examples import read_examples_dataset

    assert read_examples_dataset(tmp_path / "a.parquet").provenance.created_at == "2023-11-14T22:13:20+00:00"


def test_cli_label_keeps_hand_labels_refuses_or_appends(tmp_path, capsys) -> None:
    out = tmp_path / "ex.csv"
    human = [Example(e.attributes, Action.SHOOT, e.log, e.cycle, e.stoppage, e.side, e.unum, "human")
             for e in label_with_scheme(Replay.open(REAL), list(Replay.open(REAL).situations(sides=("l",))))[:3]]
    write_examples(human, out)
    # labelling into a file with a person's labels is refused before any work ...
    assert cli_main(["soccer2d", "label", str(REAL), "-o", str(out)]) == 2
    assert capsys.readouterr().err == (f"soccerdecide: error: {out} already holds 3 examples, some labelled by "
                                       "human: --append adds to them, --overwrite replaces the file\n")
    assert [e.labeller for e in read_examples(out)] == ["human"] * 3
    # ... --append keeps them (and their labels) and adds the other situations
    assert cli_main(["soccer2d", "label", str(REAL), "--append", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    back = read_examples(out)
    n = len(Replay.open(REAL).situation_refs())
    assert len(back) == n and [(e.key, e.action) for e in back[:3]] == [(e.key, e.action) for e in human]
    assert f"  appended {n - 3} to the 3 already there (3 situation(s) already labelled kept their label)" in printed
    # the same labeller again replaces its own file; --overwrite replaces anything
    assert cli_main(["soccer2d", "label", str(REAL), "--side", "r", "--overwrite", "-o", str(out)]) == 0
    assert {e.side for e in read_examples(out)} == {"r"}
    assert cli_main(["soccer2d", "label", str(REAL), "--side", "l", "-o", str(out)]) == 0
    assert {e.side for e in read_examples(out)} == {"l"}


@pytest.mark.parametrize("learner", ["frbcs", "mlp"])
def test_train_on_examples_with_unknowns_is_one_line_for_learners_without_them(tmp_path, capsys, learner) -> None:
    out = tmp_path / "ex.csv"
    assert cli_main(["soccer2d", "label", str(REAL), "-o", str(out)]) == 0
    capsys.readouterr()
    assert cli_main(["train", learner, str(out), "-o", str(tmp_path / "m.json")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"soccerdecide: error: {out}, column '") and err.count("\n") == 1
    assert err.endswith(f": {learner} takes none; C4.5 (train c45) takes unknown values; for seed B examples give "
                        "--domain soccer2d to fill unseen players as the model:PATH team does\n")
    assert not (tmp_path / "m.json").exists()
    # with the domain named, unseen players are filled as the model:PATH team fills them, and it plays
    assert cli_main(["train", learner, str(out), "-o", str(tmp_path / "m.json"), "--domain", "soccer2d"]) == 0
    printed = capsys.readouterr().out
    assert "unknown value(s) (players not seen: distance 150 m, angle 0)" in printed
    import soccerdecide.engine.soccer2d  # noqa: F401  (registers the model:PATH team)
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team

    team = make_team(f"model:{tmp_path / 'm.json'}", "learned")
    assert Match(team, make_team("base", "B"), seed=1, kick_off_wait=2).run(300).agent_errors == 0
    assert team.action_selector.engine.latency().decisions > 0
    assert cli_main(["train", "c45", str(out), "-o", str(tmp_path / "t.json"), "--domain", "soccer2d"]) == 0
