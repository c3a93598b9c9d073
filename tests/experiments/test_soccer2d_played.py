"""Table 4's serial (real-server) games are kept on disk as they end, and a re-run skips them
(`soccer2d_played`): resume after a crash, a changed tree plays again, bad files are one line."""

from __future__ import annotations

import json

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments import soccer2d_matches as M
from soccerdecide.experiments.soccer2d_played import PLAYED_FILE, PlayedGames, game_key, play_resumable

CALLS_LOG = "calls.txt"


def counting_game(spec: M.GameSpec) -> dict:
    """A stand-in serial runner: writes every game it plays to a file beside the model (seed 13 crashes)."""
    from pathlib import Path

    folder = Path(spec.policy[len("model:"):]).parent if spec.policy.startswith("model:") else Path(spec.rcg).parent.parent
    with open(folder / CALLS_LOG, "a") as fh:
        fh.write(f"{spec.team} {spec.seed}\n")
    if spec.seed == 13 and (folder / "crash").exists():
        raise RuntimeError("the server went away")
    return {"score": [spec.seed % 3, 1], "cycles": spec.cycles}


@pytest.fixture
def serial_pairing(tmp_path):
    M.register_runner("counting", f"{__name__}:counting_game", parallel=False)
    M.register_pairing(M.Pairing("counted", runner="counting", teams=("tree", "scheme")))
    model = tmp_path / "tree.json"
    model.write_text('{"a tree": 1}')
    yield {"tree": f"model:{model}", "scheme": "scheme"}, tmp_path
    M.PAIRINGS.pop("counted")
    M.RUNNERS.pop("counting")


def _calls(policies, folder, seeds=(11, 12, 13, 14)):
    parallel, serial = M.game_calls(["counted"], list(seeds), 100, policies, None, str(folder / "logs"), False)
    assert parallel == []
    return serial


def _played(folder) -> list[str]:
    return (folder / CALLS_LOG).read_text().split("\n")[:-1]


def test_a_rerun_skips_the_finished_games_and_gives_the_same_rows(serial_pairing):
    policies, folder = serial_pairing
    store_path = folder / PLAYED_FILE
    first = list(play_resumable(_calls(policies, folder), PlayedGames(store_path)))
    assert len(_played(folder)) == 8 and len(store_path.read_text().splitlines()) == 8
    skipped = []
    second = list(play_resumable(_calls(policies, folder), PlayedGames(store_path), skipped.append))
    assert len(_played(folder)) == 8  # nothing played again
    assert second == first and len(skipped) == 8
    summary = json.dumps(M.summarise(["counted"], second, teacher="scheme"))  # NaN as text: comparable
    assert summary == json.dumps(M.summarise(["counted"], first, teacher="scheme"))


def test_a_crash_keeps_the_games_before_it_and_the_rerun_plays_only_the_rest(serial_pairing):
    policies, folder = serial_pairing
    (folder / "crash").touch()
    store_path = folder / PLAYED_FILE
    rows = []
    with pytest.raises(RuntimeError, match="server went away"):
        for r in play_resumable(_calls(policies, folder), PlayedGames(store_path)):
            rows.append(r)
    assert [(r["team"], r["seed"]) for r in rows] == [("tree", 11), ("tree", 12)]
    assert len(PlayedGames(store_path).rows) == 2  # on disk before the crash
    (folder / "crash").unlink()
    (folder / CALLS_LOG).unlink()
    again = list(play_resumable(_calls(policies, folder), PlayedGames(store_path)))
    assert _played(folder) == ["tree 13", "tree 14", "scheme 11", "scheme 12", "scheme 13", "scheme 14"]
    assert again[:2] == rows and [r["seed"] for r in again] == [11, 12, 13, 14] * 2


def test_a_changed_tree_or_game_length_is_played_again(serial_pairing):
    policies, folder = serial_pairing
    store = PlayedGames(folder / PLAYED_FILE)
    calls = _calls(policies, folder, seeds=(11,))
    list(play_resumable(calls, store))
    key = game_key(*[calls[0][1][i] for i in (0, 2, 3, 4)])
    assert "model:sha256:" in key and str(folder) not in key  # the tree by its bytes, not its path
    (folder / "tree.json").write_text('{"another tree": 2}')
    list(play_resumable(calls, PlayedGames(folder / PLAYED_FILE)))
    parallel, longer = M.game_calls(["counted"], [11], 200, policies, None, str(folder / "logs"), False)
    list(play_resumable(longer, PlayedGames(folder / PLAYED_FILE)))
    assert _played(folder) == ["tree 11", "scheme 11", "tree 11", "tree 11", "scheme 11"]


def test_a_line_cut_short_by_a_crash_is_played_again_and_other_bad_lines_are_one_error(serial_pairing):
    policies, folder = serial_pairing
    store_path = folder / PLAYED_FILE
    list(play_resumable(_calls(policies, folder, seeds=(11,)), PlayedGames(store_path)))
    text = store_path.read_text()
    store_path.write_text(text + text.splitlines()[0][:25])  # the last line, half written
    assert len(PlayedGames(store_path).rows) == 2
    list(play_resumable(_calls(policies, folder, seeds=(11, 12)), PlayedGames(store_path)))
    lines = store_path.read_text().splitlines()
    assert [json.loads(line)["game"]["seed"] for line in lines if line.endswith("}")] == [11, 11, 12, 12]
    store_path.write_text("not json\n" + text)
    with pytest.raises(SoccerdecideError, match=rf"^{store_path}: line 1 is not a finished game"):
        PlayedGames(store_path)
