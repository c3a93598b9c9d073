"""Our teams on the real rcssserver 19 against HELIOS-base and against each other (short synch games).

Each game asserts what a user of the team cares about: all 11 players stay connected to the end,
the server never answers `(error ...)` or `(warning ...)`, the server's .rcl holds no command it
would reject or bound, no player sends two body commands in one step, and the team plays: its
share of turns among its body commands is not above HELIOS's in the same game (the bug was 93 %
turns around a still ball), it dashes, it goes for the ball, and against an equal team it has the
ball a fair share of the time.
"""

from __future__ import annotations

import sys
import time

import pytest

from soccerdecide.soccer2d.team.rcss.realgame import (
    RealGame,
    RealGameError,
    ServerOptions,
    helios,
    ours,
    play_game,
    program,
)

pytestmark = pytest.mark.slow
CYCLES = 300




def check_our_side(game: RealGame, side: str, cycles: int = CYCLES) -> None:
    rep = game.left if side == "l" else game.right
    st = game.stats.side(side)
    assert rep.connected == 11
    assert len(rep.players) == 11, rep.players.keys()
    for unum, p in rep.players.items():
        assert p["result"] and "time_over" in p["result"], (unum, p["result"], p.get("error"))
        assert not p["errors"] and not p["warnings"], (unum, p["errors"], p["warnings"])
        assert p["unparsed"] == 0, p["unparsed_examples"]
        # every think answered: in time, or dropped as too late after the server moved on (a loaded machine)
        assert p["cycles"] + p["late_cycles"] >= cycles - 5
    assert st.players_in_rcl == 11
    assert st.illegal == 0, st.illegal_examples
    # on failure: the rcl lines, and per player (late answers dropped, extra body commands dropped)
    assert st.max_body_per_step <= 1, (st.extra_body_examples, game.missed_cycles,
                                       {u: (p["late_cycles"], p.get("extra_body_commands")) for u, p in rep.players.items()})
    assert st.dash_share > 0.4, dict(st.body_commands)


def check_against_helios(game: RealGame) -> None:
    """Our team (left, named `ours`) plays HELIOS-base, not dithers."""
    print(game.summary())
    assert game.cycles == CYCLES
    check_our_side(game, "l")
    ours_st, theirs = game.stats.left, game.stats.right
    assert game.right.connected == 11
    assert ours_st.turn_share <= theirs.turn_share, (ours_st.body_commands, theirs.body_commands)
    # it goes for the ball: a player within 3 m of it in at least 2 % of the play_on cycles. Measured
    # 12-42 % in 18 local 300-cycle games of scheme, base and formation (2026-12-18), HELIOS about 60 %;
    # one CI game had 3.5 % (scheme, 0-1, HELIOS 97 % of the ball), so 5 % was a bound a fair game can
    # miss. How much of the ball it gets against HELIOS in 300 cycles varies from none to a quarter;
    # against an equal team see test_ours_against_ours.
    assert ours_st.near_ball >= 0.02 * game.stats.play_on_cycles, (
        f"near the ball in {ours_st.near_ball} of {game.stats.play_on_cycles} play_on cycles; {game.summary()}")
    assert game.result_line and f"ours_{game.score[0]}-vs-HELIOS_{game.score[1]}" in game.result_line


@pytest.mark.parametrize("policy", ["scheme", "model", "formation"])  # base: test_world_vs_fullstate.py plays it
def test_our_team_plays_helios_on_the_real_server(real_stack, tmp_path, policy, request):
    spec = request.getfixturevalue("helios_tree") if policy == "model" else None
    team = ours(f"model:{spec}" if spec else policy, "ours")
    check_against_helios(play_game(team, helios(), out_dir=tmp_path, options=ServerOptions(cycles=CYCLES)))


def test_ours_against_ours_on_the_real_server(real_stack, tmp_path):
    game = play_game(ours("base", "base"), ours("scheme", "scheme"), out_dir=tmp_path,
                     options=ServerOptions(cycles=CYCLES))
    print(game.summary())
    for side in "lr":
        check_our_side(game, side)
    share = game.stats.possession_share
    # both teams get the ball: in 300 unseeded cycles the smaller share was 39 %, 26 % and 13 % in three runs
    # (one long spell after the kick-off decides it), so the bound is what every such game must reach
    assert min(share) >= 0.05, share
    assert game.stats.left.kicks + game.stats.right.kicks >= 10


def test_a_client_that_never_connects_is_one_line(real_stack, tmp_path):
    with pytest.raises(RealGameError) as err:
        play_game(program("nobody", ["true"]), helios(), out_dir=tmp_path, options=ServerOptions(cycles=100),
                  connect_timeout=3.0)
    msg = str(err.value)
    assert "\n" not in msg and "only 0 of 11 players of nobody connected" in msg


def test_a_client_that_dies_at_start_is_its_own_error_at_once(real_stack, tmp_path):
    # it used to be "only 0 of 11 ... connected within 90 s", after 90 s, without the client's own words
    argv = ["bash", "-c", "echo 'soccerdecide: error: unknown team zzz' >&2; exit 2"]
    started = time.monotonic()
    with pytest.raises(RealGameError) as err:
        play_game(program("broken", argv), helios(), out_dir=tmp_path, options=ServerOptions(cycles=100),
                  connect_timeout=120.0)
    msg = str(err.value)
    assert "\n" not in msg and "only 0 of 11 players of broken connected" in msg
    assert "its processes ended (exit [2])" in msg and "unknown team zzz" in msg
    assert time.monotonic() - started < 60.0  # it did not wait out the connect timeout


def test_a_team_that_is_slow_to_start_still_plays_the_game(real_stack, tmp_path):
    # the server's auto mode used to kick off an empty game after connect_wait cycles, which an empty synch
    # server runs in seconds: a team starting 15 s late (our Python process on a busy machine) found it over
    argv = ["bash", "-c", f"sleep 15; exec {sys.executable} -m soccerdecide soccer2d play --server {{host}}:{{port}} "
            "--team late --policy base --goalie --players 11"]
    game = play_game(program("late", argv), helios(), out_dir=tmp_path, options=ServerOptions(cycles=100))
    assert game.left.connected == 11 and game.cycles == 100


def test_bad_options_are_refused_before_starting(tmp_path):
    with pytest.raises(Exception, match="multiple of 20"):
        ServerOptions(cycles=301).argv(tmp_path, tmp_path)
    with pytest.raises(Exception, match="both teams are called"):
        play_game(ours("base"), ours("base"), out_dir=tmp_path)


def test_our_coach_gives_the_types_helios_coach_gives_by_role(real_stack, tmp_path):
    """Our coach is HELIOS-base's first substitution for our roles: on the same seeded types both
    coaches hand out the same types in the same order of roles, and the players keep them."""
    import json

    from soccerdecide.soccer2d.server.logs.rcg import read_rcg
    from soccerdecide.soccer2d.team.rcss.coach import ROLE_PRIORITY

    helios_priority = (11, 2, 3, 10, 9, 6, 4, 5, 7, 8)  # SampleCoach::doFirstSubstitute, wing players first
    game = play_game(ours("base", "ours", coach=True), helios(coach=True), out_dir=tmp_path,
                     options=ServerOptions(cycles=100, player_seed=7))
    coach = json.loads(next(tmp_path.rglob("*ours-report.json")).read_text())["coach"]
    assert coach["error"] is None and all(a.startswith("(ok ") for a in coach["answers"].values()), coach
    show = next(s for s in read_rcg(game.rcg).shows if s.time >= 20)  # after the kick-off
    types = {(p.side, p.unum): p.type_id for p in show.players}
    assert types[("l", 1)] == types[("r", 1)] == 0
    assert [types[("l", u)] for u in ROLE_PRIORITY] == [types[("r", u)] for u in helios_priority]
    assert {str(u): types[("l", u)] for u in range(1, 12)} == coach["assigned"]
    check_our_side(game, "l", cycles=100)


def test_the_talk_team_tells_the_holder_where_the_players_are(real_stack, tmp_path):
    """`talk` on the real server: every command legal, and the players hear the places their team-mates
    say (rcssserver accepts our `attentionto` and delivers the focused speaker's message)."""
    game = play_game(ours("talk", "ours"), helios(), out_dir=tmp_path, options=ServerOptions(cycles=CYCLES))
    check_against_helios(game)
    heard = {u: p["heard_players"] for u, p in game.left.players.items()}
    assert sum(1 for n in heard.values() if n > 0.2 * CYCLES) >= 9, heard  # 117-205 each in a 300-cycle game
