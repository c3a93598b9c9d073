"""A real game in which our clients lost the server is flagged, and the strength bench drops it.

The two player reports are real: `lost-server.base-report.json` from a full game against HELIOS-base
under heavy load (at cycle 2772 the server sent nothing for 2 s, all 11 of our players stopped as
designed and HELIOS scored into an empty field, 0-22), `full-game.base-report.json` from a game
played to its end.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

from soccerdecide.soccer2d.team.rcss.gamestats import GameStats, SideStats
from soccerdecide.soccer2d.team.rcss.realgame import ClientReport, RealGame

DATA = Path(__file__).parent / "data"
BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_realgame.py"


def _game(report: str | None, score: tuple[int, int], exit_code: int = 0) -> RealGame:
    players = {}
    if report is not None:
        players = {int(k): v for k, v in json.loads((DATA / report).read_text())["players"].items()}
    ours = ClientReport("base", "ours", "l", 11, 60.0, [exit_code], players)
    helios = ClientReport("HELIOS", "helios", "r", 11, 30.0, [0] * 11)
    stats = GameStats(SideStats("base", possession=300), SideStats("HELIOS", possession=700, shots=20), score, 6000, 5000)
    return RealGame(ours, helios, Path("g.rcg"), Path("g.rcl"), stats, 300.0, [], None)


def _bench():
    spec = importlib.util.spec_from_file_location("bench_realgame", BENCH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_game_whose_players_lost_the_server_is_flagged_with_the_reason() -> None:
    lost = _game("lost-server.base-report.json", (0, 22)).lost_server()
    assert lost is not None
    assert lost.startswith("11 of 11 players of base stopped before the end (player 1 after 2772 cycles:")
    assert "it has gone away" in lost


def test_a_game_played_to_the_end_is_not_flagged() -> None:
    assert _game("full-game.base-report.json", (0, 8)).lost_server() is None


def test_a_crashed_client_or_a_missing_report_is_flagged() -> None:
    assert _game("full-game.base-report.json", (0, 8), exit_code=1).lost_server() == "base's process exited with 1"
    assert _game(None, (0, 8)).lost_server() == "base wrote no player report"


def test_the_runners_sigterm_after_a_game_played_to_its_end_is_not_a_lost_server() -> None:
    # under load our process sometimes takes longer than the runner's 5 s to leave after time_over
    assert _game("full-game.base-report.json", (0, 3), exit_code=-15).lost_server() is None
    assert _game("lost-server.base-report.json", (0, 22), exit_code=-15).lost_server() is not None


def test_the_bench_drops_the_game_from_the_statistics_and_names_it_in_the_table() -> None:
    bench = _bench()
    games = [_game("full-game.base-report.json", (0, 8)), _game("lost-server.base-report.json", (0, 22)),
             _game("full-game.base-report.json", (0, 6))]
    row = bench._row("base vs HELIOS", games)
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[1] == "2"  # two valid games
    assert cells[2].startswith("0-8 0-6 (game 1 (0-22) dropped: 11 of 11 players of base stopped")
    assert cells[4].startswith("7.00")  # goals against: the mean of the valid games only
    only_lost = bench._row("base vs HELIOS", games[1:2])
    assert "| 0 | no valid game (game 0 (0-22) dropped:" in only_lost
    assert only_lost.count("|") == row.count("|")  # the table keeps its columns


def test_the_paired_note_gives_the_differences_over_the_pairs_both_played_to_the_end() -> None:
    bench = _bench()
    full, lost = "full-game.base-report.json", "lost-server.base-report.json"
    games = [_game(full, (0, 5)), _game(full, (1, 7)), _game(full, (0, 9)), _game(lost, (0, 22))]
    control = [_game(full, (0, 8)), _game(full, (0, 6)), _game(full, (0, 9)), _game(full, (0, 4))]
    note = bench._paired_note("calib", "base", games, control)
    assert note.startswith("Paired control: base vs HELIOS on the same seeds, played alternately with calib: "
                           "0-8 0-6 0-9 0-4; ")
    # the fourth pair is dropped (calib's game lost the server); the tie counts in the t-test, not the sign test
    assert "goal differences calib - base +3, +0, +0 (mean +1.00;" in note
    assert "sign test 1 up, 0 down, p = 1.000" in note
    assert "paired t = 1.00, p = 0.42" in note


def test_a_relative_pythonpath_is_made_absolute_for_the_players(tmp_path, monkeypatch):
    import os

    from soccerdecide.soccer2d.team.rcss.realgame import absolute_pythonpath

    monkeypatch.chdir(tmp_path)
    env = {"PYTHONPATH": os.pathsep.join(["src", "", "/abs/lib"])}
    absolute_pythonpath(env)
    assert env["PYTHONPATH"].split(os.pathsep) == [str(tmp_path / "src"), "/abs/lib"]
    untouched = {"HOME": "/root"}
    absolute_pythonpath(untouched)
    assert untouched == {"HOME": "/root"}
