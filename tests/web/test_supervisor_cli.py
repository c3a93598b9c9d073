"""`soccerdecide supervisor`: every bad start is one clear line (exit 2) before anything is served."""

from __future__ import annotations

import socket

import numpy as np
import pytest

from soccerdecide.cli import main
from soccerdecide.data import Dataset, Feature, Schema, make_provenance
from soccerdecide.data.io import write_dataset

from ..shared_paths import SHARED

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


def run(argv, capsys) -> tuple[int, str]:
    code = main(["supervisor", *argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # one line
    return code, err[0]


def test_log_not_found(capsys, tmp_path):
    assert run([str(tmp_path / "nope.rcg")], capsys) == (2, f"soccerdecide: error: log '{tmp_path / 'nope.rcg'}' "
                                                            "not found")


def test_not_a_log(capsys, tmp_path):
    bad = tmp_path / "x.rcg"
    bad.write_text("SERVER LOG\n")
    code, line = run([str(bad), "--folder", str(tmp_path)], capsys)
    assert code == 2 and line == (f"soccerdecide: error: {bad}, row 1: not a text game log: first line is "
                                  "'SERVER LOG', expected ULG4, ULG5 or ULG6")


def test_examples_file_of_another_kind(capsys, tmp_path):
    other = tmp_path / "other.csv"
    schema = Schema(features=(Feature("speed", "m/s"),), label="y", classes=("0", "1"))
    write_dataset(Dataset(np.zeros((1, 1)), np.array([0]), schema, {}, make_provenance("test")), other)
    code, line = run([str(LOG), "--examples", str(other)], capsys)
    assert code == 2 and line == (f"soccerdecide: error: {other}: not a seed B examples file: missing MyPlayerType "
                                  "(expected the 35 attributes)")


def test_unknown_examples_file_type(capsys, tmp_path):
    code, line = run([str(LOG), "--examples", str(tmp_path / "ex.txt")], capsys)
    assert code == 2 and line == (f"soccerdecide: error: examples file '{tmp_path / 'ex.txt'}': unknown file type "
                                  "'.txt' (known: .csv, .parquet, .arff, .names, .data, .dat)")


def test_examples_folder_missing(capsys, tmp_path):
    code, line = run([str(LOG), "--examples", str(tmp_path / "no" / "ex.csv")], capsys)
    assert code == 2 and line == (f"soccerdecide: error: examples file '{tmp_path / 'no' / 'ex.csv'}': folder "
                                  f"'{tmp_path / 'no'}' does not exist")


def test_folder_keeps_the_examples_inside(capsys, tmp_path):
    code, line = run([str(LOG), "--folder", str(tmp_path), "--examples", "../ex.csv"], capsys)
    assert code == 2 and line == ("soccerdecide: error: file name '../ex.csv' leaves the data folder ('..' is not "
                                  "allowed)")
    f = tmp_path / "file"
    f.write_text("x")
    assert run([str(LOG), "--folder", str(f)], capsys) == (2, f"soccerdecide: error: --folder '{f}' is a file, "
                                                              "not a folder")


def test_port_in_use(capsys, tmp_path):
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        code, line = run([str(LOG), "--folder", str(tmp_path), "--port", str(port)], capsys)
    assert code == 2 and line == (f"soccerdecide: error: cannot listen on 127.0.0.1:{port} (Address already in "
                                  "use): choose another --port or stop the program using it")
    assert not any(tmp_path.iterdir())  # nothing written


@pytest.mark.parametrize("port", ["0", "70000"])
def test_bad_port(capsys, tmp_path, port):
    assert run([str(LOG), "--folder", str(tmp_path), "--port", port], capsys) == (
        2, f"soccerdecide: error: --port must be 1-65535 (got {port})")


def test_a_log_without_situations_says_there_is_nothing_to_label(capsys, tmp_path):
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team

    rcg = tmp_path / "short.rcg"
    Match(make_team("base", "A"), make_team("base", "B"), seed=0, rcg=rcg, kick_off_wait=2).run(3)
    code, line = run([str(rcg), "--folder", str(tmp_path)], capsys)
    assert code == 2 and line == (f"soccerdecide: error: {rcg}: nothing to label: no field player can kick the ball "
                                  "(play_on, both sides); try --all-modes or --side both")
    assert not list(tmp_path.glob("*.examples.*"))  # nothing written
