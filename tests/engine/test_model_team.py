"""`model:PATH`: a team whose ball holder asks a trained model (seed B, section 3.4).

The model is learned here the way seed B's pipeline does it, at small size: situations of a logged
game where a player can kick the ball are labelled by the supervision scheme, C4.5 learns a tree
from their 35 attributes, and the tree plays.
"""

import json

import numpy as np
import pandas as pd
import pytest

import soccerdecide.engine.soccer2d  # noqa: F401  (registers the model:PATH team)
from soccerdecide.errors import ModelFileError
from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.c45.export import load_model, save_model
from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES, compute_attributes
from soccerdecide.soccer2d.team.scheme import decide
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

KICKABLE = 0.3 + 0.085 + 0.7  # default player type: player_size + ball_size + kickable_margin


@pytest.fixture(scope="module")
def tree_file(tmp_path_factory):
    folder = tmp_path_factory.mktemp("model")
    rows, labels = [], []
    for seed in (1, 2):
        rcg = folder / f"g{seed}.rcg"
        Match(make_team("scheme", "S"), make_team("base", "B"), seed=seed, rcg=rcg, kick_off_wait=2).run(1500)
        for show in read_rcg(rcg).shows:
            bx, by = show.ball[0], show.ball[1]
            for p in show.players:
                if p.state and (p.x - bx) ** 2 + (p.y - by) ** 2 <= KICKABLE ** 2 and not p.state & 0x8:
                    ego = EgoWorld.from_show(show, p.side, p.unum)
                    if ego.ball_known:
                        rows.append(compute_attributes(ego))
                        labels.append(str(int(decide(ego).action)))
    X = pd.DataFrame(np.array(rows), columns=list(ATTRIBUTE_NAMES))
    model = C45Classifier().fit(X, np.array(labels))
    path = folder / "tree.json"
    save_model(model, path, domain="soccer2d")
    return path, len(rows)


def test_the_tree_team_plays_and_consults_its_model(tree_file):
    path, n_examples = tree_file
    assert n_examples >= 100
    team = make_team(f"model:{path}", "tree")
    selector = team.action_selector
    asked: dict[tuple[int, int], tuple[np.ndarray, int]] = {}

    def recording(attributes, ego):
        assert ego.kickable  # only the ball holder asks
        action = selector(attributes, ego)
        asked[(ego.time, ego.unum)] = (np.array(attributes), action)
        return action

    team.action_selector = recording
    rcg = path.parent / "tree_game.rcg"
    result = Match(team, make_team("base", "B"), seed=7, rcg=rcg, kick_off_wait=2).run(1200)
    assert result.agent_errors == 0
    assert selector.engine.latency().decisions == len(asked) > 20
    # asked exactly in the play_on situations of the tree team (no goalie), as the replay finds them
    from soccerdecide.soccer2d.labels.replay import Replay

    situations = {(s.time, s.unum) for s in Replay.open(rcg).situations(sides=("l",))}
    # a player in the freeze after his own tackle (tackle_cycles = 10 from the cycle he sent it) cannot
    # act, so he is not asked even with the ball in reach (the base team tackles more since #18)
    last: dict[int, int] = {}
    for show in read_rcg(rcg).shows:
        for p in show.players:
            if p.side == "l" and len(p.counts) > 8:
                if p.unum in last and p.counts[8] > last[p.unum]:
                    situations -= {(show.time + d, p.unum) for d in range(-1, 9)}
                last[p.unum] = p.counts[8]
    assert len(set(asked) ^ situations) <= 0.03 * len(asked)
    # and the team played what the tree answers for those attributes
    model = load_model(path)
    X = pd.DataFrame(np.array([a for a, _ in asked.values()]), columns=list(ATTRIBUTE_NAMES))
    assert [int(p) for p in model.predict(X)] == [action for _, action in asked.values()]


def test_model_files_that_do_not_fit_are_one_line(tree_file, tmp_path):
    path, _ = tree_file
    doc = json.loads(path.read_text())
    doc["feature_names"][0] = "Speed"
    (tmp_path / "f.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="model features do not match the domain's"):
        make_team(f"model:{tmp_path / 'f.json'}")
    doc = json.loads(path.read_text())
    doc["label_names"][0] = "DANCE"
    (tmp_path / "l.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="label 'DANCE' is not a meta-level action"):
        make_team(f"model:{tmp_path / 'l.json'}")
    with pytest.raises(Exception, match="needs a model file: model:PATH"):
        make_team("model")


def test_the_tree_plays_on_the_real_server_protocol(tree_file, capsys):
    """`soccer2d play --policy model:PATH` against a peer replaying the real server's messages."""
    from soccerdecide.cli import main
    from tests.rcss.conftest import ReplayServer, recorded

    path, _ = tree_file
    server = ReplayServer(recorded("player_protocol_v19.txt"))
    server.start()
    try:
        rc = main(["soccer2d", "play", "--server", f"127.0.0.1:{server.port}", "--team", "PROBE",
                   "--policy", f"model:{path}", "--players", "1"])
    finally:
        server.close()
    assert rc == 2 and capsys.readouterr().err.strip().endswith("it has gone away")
    assert server.init_text == "(init PROBE (version 19))"
    assert sum(bool(c) for c in server.cycles) > 10  # the model team's agent acted in the cycles


def test_a_model_without_unknown_values_is_consulted_with_unseen_players_imputed(tree_file, tmp_path):
    """An MLP learned as the experiment learns it (unseen players at 150 m, angle 0) gets the same
    imputation when it plays; raw NaN inputs would all give its first class."""
    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.learn.baselines import MLPBaseline
    from soccerdecide.learn.kinds import save_model as save_any
    from soccerdecide.soccer2d.team.attributes import impute_unknowns

    rng = np.random.default_rng(3)
    X = rng.uniform(0, 60, size=(400, 35))
    X[:, :5] = rng.integers(0, 3, size=(400, 5))
    X[::3, 11] = np.nan  # the opponent goalie not seen
    y = np.where(np.isnan(X[:, 11]), 2, np.where(X[:, 5] > 30, 1, 0))  # unseen -> 13, else by distance
    Xi = impute_unknowns(X, ATTRIBUTE_NAMES)
    model = MLPBaseline(hidden_layer_sizes=(16,), max_iter=400, random_state=0).fit(Xi, y)
    path = tmp_path / "mlp.json"
    save_any("mlp", model, path, feature_names=list(ATTRIBUTE_NAMES), label_names=["1", "11", "13"],
             domain="soccer2d")
    sel = ModelSelector(path)
    assert sel.impute
    for row, row_i in zip(X[:60], Xi[:60], strict=True):
        assert sel(row, None) == sel(row_i, None)
    assert [sel(r, None) for r in X[:60:3]].count(13) >= 18  # the unseen-goalie rows get their class
    seen = ~np.isnan(X[:, 11])
    answers = {sel(r, None) for r in X[seen][:60]}
    assert len(answers) > 1  # a real model, not a constant
    assert not ModelSelector(tree_file[0]).impute  # C4.5 keeps its unknowns


def test_a_hold_is_kept_per_player(tmp_path):
    """`ModelSelector(path, Consistency(hold=2))`: each player's new action must win two consultations
    of that player in a row; another player's answers do not count for it."""
    from types import SimpleNamespace

    from soccerdecide.engine.consistency import Consistency
    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.learn.kinds import save_model as save_any

    rng = np.random.default_rng(0)
    X = rng.uniform(0, 60, size=(300, 35))
    y = (X[:, 5] > 30).astype(int)
    model = C45Classifier().fit(X, y)
    path = tmp_path / "t.json"
    save_any("c45", model, path, feature_names=list(ATTRIBUTE_NAMES), label_names=["1", "11"], domain="soccer2d")
    near, far = X[y == 0][0], X[y == 1][0]
    per_cycle = ModelSelector(path)
    assert (per_cycle(near, None), per_cycle(far, None)) == (1, 11)
    sel = ModelSelector(path, Consistency(hold=2))
    p7, p9 = SimpleNamespace(unum=7), SimpleNamespace(unum=9)
    assert sel(near, p7) == 1 and sel(far, p9) == 11  # first answers are taken at once, per player
    assert sel(far, p7) == 1  # one win for 11 is not enough for player 7
    assert sel(near, p9) == 11
    assert sel(far, p7) == 11  # the second win in a row
    assert sel(near, p7) == 11 and sel(far, p7) == 11  # a single flip back does not switch


def test_one_loaded_model_per_process_plays_the_same_games_as_a_fresh_load_each(tree_file, tmp_path):
    """`soccer2d_matches.selector_for`: the model file is read once per worker, each game gets a selector with
    no history (per-player filters, latencies), so game after game gives what a fresh load gives; and a
    logged game and its no-log twin (Table 4 plays without logs) end the same."""
    import shutil

    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.experiments import soccer2d_matches as M

    path = tmp_path / "tree.json"
    shutil.copy(tree_file[0], path)
    a, b = M.selector_for(path), M.selector_for(path)
    assert a is not b and a.engine is not b.engine and a._filters == {} == b._filters
    assert a.engine._decider is b.engine._decider  # the rebuilt tree itself is shared
    spec = M.GameSpec("tree", f"model:{path}", "base", seed=5, cycles=400, side="r", kick_off_wait=2)
    cached = [M.embedded_game(spec) for _ in range(2)]
    assert M.selector_for(path).engine.latencies_ns().size == 0  # no decisions carried over between games

    def fresh_load(p):
        return ModelSelector(p)

    real = M.selector_for
    M.selector_for = fresh_load
    try:
        fresh = M.embedded_game(spec)
    finally:
        M.selector_for = real
    assert cached == [fresh, fresh]
    logged = M.embedded_game(M.GameSpec(**{**spec.__dict__, "rcg": str(tmp_path / "g.rcg"),
                                           "rcl": str(tmp_path / "g.rcl")}))
    assert logged == fresh and (tmp_path / "g.rcg").stat().st_size > 0
    # a rewritten model file is read again
    before = M.selector_for(path).engine._decider
    shutil.copy(tree_file[0], tmp_path / "other.json")
    path.write_bytes((tmp_path / "other.json").read_bytes() + b"\n")
    assert M.selector_for(path).engine._decider is not before
