"""The team's plan on a player's own world against the plan on the server's true world (`rcss.plan_replay`).

`data/base_vs_helios_player7.session.gz` is player 7 of our base team in a real game against HELIOS-base
with the server's fullstate on and ignored for playing (the session `test_world_replay` replays).
"""

import gzip
from pathlib import Path

import pytest

from soccerdecide.soccer2d.team.rcss.plan_replay import replay_plan, summarise
from soccerdecide.soccer2d.team.rcss.session import replay_pairs, replay_world

SESSION = Path(__file__).parent / "data" / "base_vs_helios_player7.session.gz"


def test_the_wary_plan_is_nearer_the_truth_than_the_base_plan():
    base, wary = summarise(replay_plan(SESSION, "base")), summarise(replay_plan(SESSION, "wary"))
    assert base["cycles"] == wary["cycles"] >= 100
    # the base plan believes the opponents slower to the ball than they are, and so misses defending
    assert base["opp_first_bias"] > 1.0 and base["defending_missed"] > 0.10
    assert abs(wary["opp_first_bias"]) < 0.5 * base["opp_first_bias"]
    assert wary["defending_agree"] > base["defending_agree"] + 0.03
    assert wary["defending_missed"] < base["defending_missed"]
    assert wary["opp_control_agree"] == base["opp_control_agree"]  # who has the ball now: not the bonus's business


def test_the_rows_are_play_on_cycles_with_truth_and_their_pairs_are_truth_first():
    rows = replay_plan(SESSION, "base")
    pairs = {m.time for m, t, _ in replay_pairs(SESSION) if t.playmode == "play_on"}
    assert {r.time for r in rows} <= pairs and len(rows) >= 0.8 * len(pairs)
    times = [r.time for r in rows]
    assert times == sorted(times) and len(set(times)) == len(times)
    assert all(0.0 <= r.opp_first[0] <= 30.0 and 0.0 <= r.our_first[1] <= 30.0 for r in rows)
    # the true plan's own side of each pair is the base plan on the true world, whatever the team replayed
    assert [r.defending[0] for r in rows] == [r.defending[0] for r in replay_plan(SESSION, "wary")]


def test_replay_world_still_compares_every_cycle_with_truth():
    assert len(replay_world(SESSION)) == sum(1 for _ in replay_pairs(SESSION))


def test_a_session_without_fullstate_has_nothing_to_summarise(tmp_path):
    path = tmp_path / "nofs.session.gz"
    with gzip.open(SESSION, "rt") as f, gzip.open(path, "wt") as out:
        out.writelines(line for line in f if "(fullstate" not in line)
    assert replay_plan(path) == []
    with pytest.raises(ValueError, match="no play_on cycle with fullstate"):
        summarise([])


def test_a_team_without_a_plan_is_refused():
    with pytest.raises(ValueError, match="team 'simple' has no plan to replay"):
        replay_plan(SESSION, "simple")
