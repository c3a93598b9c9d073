"""Table 4's `helios` pairing: the tree team and its teacher against HELIOS-base on the real server.

One short game per team (a real game costs half a minute or more to start and play) through the experiment's own machinery (`game_calls`, the registered
`rcssserver` runner, `summarise`): same seeds and sides for both teams, real scores, a paired
comparison and the teacher check computed from them.
"""

from __future__ import annotations

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments.soccer2d_matches import GameSpec, game_calls, pairing, summarise
from soccerdecide.experiments.soccer2d_realserver import real_server_cycles, real_server_game

pytestmark = pytest.mark.slow


def test_the_helios_pairing_plays_real_games_and_is_summarised(real_stack, helios_tree, tmp_path):
    assert pairing("helios").runner == "rcssserver"
    policies = {"tree": f"model:{helios_tree}", "scheme": "scheme"}
    parallel, serial = game_calls(["helios"], [11], 200, policies, None, str(tmp_path), False)
    assert parallel == [] and len(serial) == 2  # a real server's games run one at a time
    games = [fn(*args) for fn, args in serial]
    assert [(g["team"], g["side"], g["seed"]) for g in games] == [("tree", "l", 11), ("scheme", "l", 11)]
    for g in games:
        assert g["runner"] == "rcssserver" and g["cycles"] == 200 and g["agent_errors"] == 0
        assert min(g["score"]) >= 0
        assert (tmp_path / g["rcg"]).is_file()  # the game's real server log is kept where asked
    table = summarise(["helios"], games, "scheme")
    p = table["pairings"][0]
    assert p["teams"]["tree"]["games"] == 1 and p["paired"]["scheme"]["n"] == 1
    assert table["teacher"]["checks"][0]["what"] == "tree - scheme vs helios"


def test_the_real_server_runner_refuses_other_opponents_and_rounds_cycles():
    assert [real_server_cycles(c) for c in (1, 20, 201, 6000)] == [20, 20, 220, 6000]
    with pytest.raises(SoccerdecideError, match="plays HELIOS-base only, not 'base'"):
        real_server_game(GameSpec("tree", "scheme", "base", 0, 100, "l"))


def test_a_rerun_skips_the_real_games_already_played(real_stack, tmp_path):
    """The full-size helios pairing is hours of real games: each one is kept on disk as it ends
    (`soccer2d_played`), and a re-run into the same folder plays none of them again."""
    from soccerdecide.experiments.soccer2d_played import PLAYED_FILE, PlayedGames, play_resumable

    _, serial = game_calls(["helios"], [11], 200, {"tree": "model:t.json", "scheme": "scheme"}, None,
                           str(tmp_path), False)
    scheme = [c for c in serial if c[1][-1].team == "scheme"]
    first = list(play_resumable(scheme, PlayedGames(tmp_path / PLAYED_FILE)))
    assert first[0]["runner"] == "rcssserver" and first[0]["agent_errors"] == 0

    def no_server(*args):
        raise AssertionError("a finished game was played again")

    skipped = []
    again = list(play_resumable([(no_server, args) for _, args in scheme], PlayedGames(tmp_path / PLAYED_FILE),
                                skipped.append))
    assert again == first and len(skipped) == 1


def test_the_seedb_lanes_tree_team_plays_the_helios_pairing(real_stack, tmp_path, monkeypatch):
    """The extension's team plays only its teacher by default (`EXTENSION_OPPONENTS`); registered for the
    helios pairing it plays there too (its lane columns computed from the real server's ego view)."""
    from soccerdecide.experiments import soccer2d_matches as M
    from soccerdecide.learn.c45.classifier import C45Classifier
    from soccerdecide.learn.kinds import save_model
    from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES
    from soccerdecide.soccer2d.team.lanes import GROUPS

    extra = list(GROUPS["free"])
    rng = np.random.default_rng(0)
    X = rng.normal(size=(80, 35 + len(extra)))
    y = np.where(X[:, 35] > 0, 0, 2)  # DRIBBLE or DIRECT_PASS_ATTACK by the first mate's freedom
    model = tmp_path / "lanes.json"
    save_model("c45", C45Classifier(classes=list(range(15))).fit(X, y), model,
               feature_names=[*ATTRIBUTE_NAMES, *extra], label_names=[str(a) for a in range(1, 16)],
               domain="soccer2d", tree="pruned")
    policies = {"tree": "model:t.json", "scheme": "scheme", "tree_lanes": f"model:{model}"}
    _, serial = game_calls(["helios"], [11], 200, policies, None, str(tmp_path), False)
    assert [args[-1].team for _, args in serial] == ["tree", "scheme"]
    monkeypatch.setitem(M.EXTENSION_OPPONENTS, "tree_lanes", ("scheme", "helios"))
    _, serial = game_calls(["helios"], [11], 200, policies, None, str(tmp_path), False)
    assert [args[-1].team for _, args in serial] == ["tree", "scheme", "tree_lanes"]
    fn, args = serial[-1]
    g = fn(*args)
    assert (g["team"], g["runner"], g["cycles"], g["agent_errors"]) == ("tree_lanes", "rcssserver", 200, 0)
