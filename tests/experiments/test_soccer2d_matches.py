"""Table 4's plumbing: pairings on shared seeds, runners that plug in (one that must run serially, as a
real server would), the teacher check, and seeds that never replay a training game."""

from __future__ import annotations

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments import soccer2d_matches as M
from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig, game_seeds


def fake_game(spec: M.GameSpec) -> dict:
    """A stand-in runner: the tree wins seeds divisible by 3, the scheme team draws everything."""
    if spec.team == "tree":
        return {"score": [2, 0] if spec.seed % 3 == 0 else [0, 1], "cycles": spec.cycles}
    return {"score": [1, 1], "cycles": spec.cycles}


@pytest.fixture
def fake_pairing():
    real = M.PAIRINGS.get("helios")  # the registered real-server pairing comes back afterwards
    M.register_runner("fake", f"{__name__}:fake_game", parallel=False)
    M.register_pairing(M.Pairing("helios", runner="fake", teams=("tree", "scheme")))
    yield "helios"
    M.PAIRINGS.pop("helios")
    if real is not None:
        M.PAIRINGS["helios"] = real
    M.RUNNERS.pop("fake")


def _play(calls):
    from soccerdecide.parallel import ordered_map

    return list(ordered_map(1, calls))


def test_every_team_of_a_pairing_plays_the_same_seeds_and_sides():
    policies = {"tree": "model:/x/tree.json", "scheme": "scheme"}
    parallel, serial = M.game_calls(["base", "scheme"], [11, 12, 13, 14], 6000, policies, None, None, True)
    assert serial == []
    specs = [args[-1] for _, args in parallel]
    # by default the teacher does not play base: the tree against base, the tree against its teacher
    assert [(s.opponent, s.team) for s in specs[::4]] == [("base", "tree"), ("scheme", "tree")]
    assert len(specs) == 8
    for team_specs in (specs[0:4], specs[4:8]):
        assert [s.seed for s in team_specs] == [11, 12, 13, 14]
        assert [s.side for s in team_specs] == ["l", "r", "l", "r"]
    assert specs[0].policy == "model:/x/tree.json" and specs[4].opponent == "scheme"
    assert all(s.rcg is None for s in specs)  # no logs unless asked


def test_logs_are_named_by_opponent_team_and_game_when_asked(tmp_path):
    policies = {"tree": "model:t.json", "scheme": "scheme"}
    parallel, _ = M.game_calls(["base"], [5], 100, policies, 2, str(tmp_path), True)
    spec = parallel[0][1][-1]
    assert spec.rcg == str(tmp_path / "match_base_tree_00.rcg.gz") and spec.rcl.endswith("match_base_tree_00.rcl.gz")


def test_a_plugged_in_runner_runs_serially_and_is_summarised_with_the_others(fake_pairing):
    policies = {"tree": "model:t.json", "scheme": "scheme"}
    seeds = [3, 4, 6, 9, 12, 10]
    parallel, serial = M.game_calls([fake_pairing], seeds, 6000, policies, None, None, True)
    assert parallel == [] and len(serial) == 12  # a runner that must not run in parallel
    games = _play(serial)
    assert {g["runner"] for g in games} == {"fake"}
    out = M.summarise([fake_pairing], games, teacher="scheme")
    p = out["pairings"][0]
    assert p["runner"] == "fake" and p["seeds"] == seeds
    tree = p["teams"]["tree"]
    assert (tree["wins"], tree["losses"], tree["goals_for"], tree["goals_against"]) == (4, 2, 8, 2)
    assert tree["goal_difference"]["mean"] == pytest.approx(1.0)
    d = p["paired"]["scheme"]  # the scheme team draws every game: the same differences
    assert d["mean"] == pytest.approx(1.0) and (d["positive"], d["negative"]) == (4, 2)
    check = out["teacher"]
    assert check["teacher"] == "scheme" and [c["kind"] for c in check["checks"]] == ["paired"]
    assert check["met"] is True and check["worst_low"] == pytest.approx(d["ci"][0])


def test_the_teacher_check_fails_when_the_tree_is_worse_head_to_head():
    games = [{"pairing": "scheme", "team": "tree", "game": k, "seed": 100 + k, "side": "lr"[k % 2],
              "score": [0, 2] if k % 2 else [0, 1]} for k in range(10)]
    out = M.summarise(["scheme"], games, teacher="scheme")
    check = out["teacher"]
    assert [c["kind"] for c in check["checks"]] == ["head-to-head"]
    assert check["checks"][0]["verdict"] == "worse" and check["met"] is False


def test_no_teacher_means_no_check():
    games = [{"pairing": "scheme", "team": "tree", "game": k, "seed": k, "side": "l", "score": [1, 0]} for k in range(3)]
    assert M.summarise(["scheme"], games, teacher=None)["teacher"] == {"teacher": None, "checks": [], "met": None}


def test_an_extension_team_plays_its_teacher_head_to_head_with_its_own_teacher_check():
    policies = {"tree": "model:t.json", "scheme": "scheme", "tree_lanes": "model:l.json"}
    parallel, _ = M.game_calls(["base", "scheme"], [1, 2, 3, 4], 100, policies, None, None, True)
    specs = [args[-1] for _, args in parallel]
    # the extension joins the tree's pairings against its teacher only (EXTENSION_OPPONENTS), not base
    assert [(s.opponent, s.team) for s in specs[::4]] == [("base", "tree"), ("scheme", "tree"),
                                                          ("scheme", "tree_lanes")]
    # the faithful games are the same calls as without the extension
    without, _ = M.game_calls(["base", "scheme"], [1, 2, 3, 4], 100, {"tree": "model:t.json", "scheme": "scheme"},
                              None, None, True)
    assert parallel[:8] == without
    score = {"tree": [0, 1], "scheme": [1, 1]}
    games = [{"pairing": s.opponent, "team": s.team, "game": k % 4, "seed": s.seed, "side": s.side,
              "score": [2, 1 + k % 2] if s.team == "tree_lanes" else
              ([0, 1 + k % 2] if s.team == "tree" else score[s.team])} for k, s in enumerate(specs)]
    out = M.summarise(["base", "scheme"], games, teacher="scheme")
    base, h2h = out["pairings"]
    assert list(base["teams"]) == ["tree"] and "paired_extension" not in base and base["paired"] == {}
    assert list(h2h["teams"]) == ["tree", "tree_lanes"]
    assert h2h["paired_extension"]["tree_lanes"]["tree"]["mean"] == pytest.approx(2.0)
    assert out["teacher"]["met"] is False  # the faithful tree loses 0:1 or 0:2 where its teacher draws
    ext = out["teacher_extension"]["tree_lanes"]
    assert [c["what"] for c in ext["checks"]] == ["tree_lanes vs scheme"]
    assert [c["kind"] for c in ext["checks"]] == ["head-to-head"]
    assert ext["checks"][0]["mean"] == pytest.approx(0.5) and ext["met"] is not False
    # the extension's pairings are configurable: registered to join base too, it plays there as well
    M.EXTENSION_OPPONENTS["tree_lanes"] = ("base", "scheme")
    try:
        wide, _ = M.game_calls(["base"], [1, 2], 100, policies, None, None, True)
    finally:
        M.EXTENSION_OPPONENTS["tree_lanes"] = ("scheme",)
    assert [args[-1].team for _, args in wide] == ["tree", "tree", "tree_lanes", "tree_lanes"]
    # without the extension's games, the summary has no extension keys (the seed-faithful layout)
    plain = M.summarise(["base"], [g for g in games if g["team"] != "tree_lanes" and g["pairing"] == "base"], "scheme")
    assert "teacher_extension" not in plain and "paired_extension" not in plain["pairings"][0]


def test_a_pairing_whose_teams_played_different_seeds_is_refused():
    games = [{"pairing": "helios", "team": "tree", "game": 0, "seed": 1, "side": "l", "score": [1, 0]},
             {"pairing": "helios", "team": "scheme", "game": 0, "seed": 2, "side": "l", "score": [1, 0]}]
    with pytest.raises(SoccerdecideError, match="did not play the same seeds and sides"):
        M.summarise(["helios"], games, teacher="scheme")


def test_unknown_opponents_runners_and_targets_are_one_line():
    with pytest.raises(SoccerdecideError, match=r"^unknown opponent 'x' for Table 4 \(choose from base, scheme, helios\)$"):
        M.pairing("x")
    with pytest.raises(SoccerdecideError, match="must be 'module:function'"):
        M.register_runner("bad", "no_colon_here")
    M.register_pairing(M.Pairing("ghost", runner="nowhere"))
    try:
        with pytest.raises(SoccerdecideError, match="needs runner 'nowhere', which is not registered"):
            M.game_calls(["ghost"], [1], 10, {"tree": "model:t", "scheme": "scheme"}, None, None, True)
    finally:
        M.PAIRINGS.pop("ghost")


def test_the_embedded_runner_reports_our_goals_first_on_either_side():
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team

    for side in ("l", "r"):
        spec = M.GameSpec("scheme", "scheme", "base", seed=7, cycles=300, side=side, kick_off_wait=2)
        got = M.play_pairing_game("embedded", M.RUNNERS["embedded"].target, "base", 0, spec)
        teams = [make_team("scheme", "scheme"), make_team("base", "base")]
        left, right = teams if side == "l" else teams[::-1]
        score = Match(left, right, seed=7, kick_off_wait=2).run(300).score
        assert got["score"] == (list(score) if side == "l" else list(score[::-1]))
        assert got["side"] == side and got["agent_errors"] == 0


def test_test_and_match_seeds_never_equal_a_training_seed(monkeypatch):
    from soccerdecide.experiments import soccer2d_experiment as E

    real = E.derive_seed

    def colliding(master, phase, *index):  # every first candidate of a test or match game collides
        if phase in ("test", "match") and len(index) == 1:
            return real(master, "train", 0)
        return real(master, phase, *index)

    monkeypatch.setattr(E, "derive_seed", colliding)
    cfg = Soccer2dExperimentConfig(games=3, test_games=2, match_games=4)
    seeds = game_seeds(cfg)
    assert len(seeds["train"]) == 3 and len(seeds["test"]) == 2 and len(seeds["match"]) == 4
    assert not set(seeds["train"]) & (set(seeds["test"]) | set(seeds["match"]))


def test_the_default_seeds_are_the_derived_ones_and_disjoint():
    from soccerdecide.experiments.soccer2d_experiment import derive_seed

    seeds = game_seeds(Soccer2dExperimentConfig())
    assert seeds["match"] == [derive_seed(0, "match", k) for k in range(20)]
    assert seeds["test"] == [derive_seed(0, "test", 0)]
    assert not set(seeds["train"]) & (set(seeds["test"]) | set(seeds["match"]))
    assert game_seeds(Soccer2dExperimentConfig(examples="x.csv"))["train"] == []
