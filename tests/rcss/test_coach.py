"""Our online coach: librcsc's type measures, HELIOS-base's first substitution, and the protocol with our
UDP server (in a thread on loopback, no network namespace needed)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from soccerdecide.soccer2d.server.params import (
    PlayerParams,
    ServerParams,
    default_player_type,
    generate_player_types,
)
from soccerdecide.soccer2d.team.rcss.coach import ROLE_PRIORITY, first_substitution, run_coach, type_speed
from soccerdecide.soccer2d.team.rcss.play import play_team
from tests.serverudp.test_protocol import Raw, start_server

DEFAULT = default_player_type(ServerParams())


def _type(tid: int, *, speed_max: float = 1.05, dash_power_rate: float = 0.006, decay: float = 0.4,
          stamina_inc_max: float = 45.0) -> object:
    return dataclasses.replace(DEFAULT, id=tid, player_speed_max=speed_max, dash_power_rate=dash_power_rate,
                               player_decay=decay, stamina_inc_max=stamina_inc_max)


def test_type_measures_are_librcsc_s_on_the_default_type():
    s = type_speed(DEFAULT)
    # accel 100 * 0.006 * 1.0 = 0.6 a cycle; top speed 0.6 / (1 - 0.4) = 1.0 (below player_speed_max 1.05)
    assert math.isclose(s.real_speed_max, 1.0)
    # 0.6, 0.84, 0.936, 0.9744, 0.98976, 0.9959...: within 0.01 of 1.0 at the 6th cycle
    assert s.cycles_to_max == 6
    # the dash power that keeps 1.05 (capped at 100) less stamina_inc_max 45
    assert math.isclose(s.stamina_per_cycle, 55.0)
    capped = type_speed(_type(3, speed_max=0.9))
    # 0.6, 0.84, then 0.936 capped at 0.9; keeping 0.9 takes 0.9 * 0.6 / 0.006 = 90 of power
    assert math.isclose(capped.real_speed_max, 0.9) and capped.cycles_to_max == 3
    assert math.isclose(capped.stamina_per_cycle, 45.0)


def test_the_goalie_keeps_the_default_type_and_the_roles_take_the_fastest_in_order():
    types = [DEFAULT] + [_type(k, dash_power_rate=0.0050 + 0.0001 * k) for k in range(1, 18)]  # faster with k
    got = first_substitution(types)
    assert got[1] == 0
    assert [got[u] for u in ROLE_PRIORITY] == list(range(17, 7, -1))  # centre forward 17, centre backs 16, 15 ...
    assert sorted(got) == list(range(1, 12)) and len(set(got.values())) == 11  # each type once (pt_max 1)


def test_near_equal_speeds_go_to_fewer_cycles_then_to_less_stamina():
    fast_slow_start = _type(1, dash_power_rate=0.0066, decay=0.45)  # top speed 1.05 (capped)
    quick = _type(2, dash_power_rate=0.0090, decay=0.2)  # top 1.05 too, reached sooner
    quick_tireless = _type(3, dash_power_rate=0.0090, decay=0.2, stamina_inc_max=50.0)
    speeds = {t.id: type_speed(t) for t in (fast_slow_start, quick, quick_tireless)}
    assert speeds[2].cycles_to_max < speeds[1].cycles_to_max and speeds[3].stamina_per_cycle < speeds[2].stamina_per_cycle
    got = first_substitution([DEFAULT, fast_slow_start, quick, quick_tireless], players=(1, 10, 3, 4))
    assert got == {1: 0, 10: 3, 3: 2, 4: 1}


def test_pt_max_and_missing_players():
    types = [DEFAULT, _type(1, dash_power_rate=0.0070), _type(2, dash_power_rate=0.0059)]
    # pt_max 2: each type twice, the default's second one (after the goalie's) to a field player
    assert first_substitution(types, pt_max=2, players=(1, 10, 3, 4, 9)) == {1: 0, 10: 1, 3: 1, 4: 0, 9: 2}
    assert first_substitution(types, players=(2, 3)) == {3: 1, 2: 0}  # no goalie connected: the default is free


def test_the_coach_gives_our_players_their_types_on_our_server_and_they_are_told():
    server, thread, _ = start_server()
    players = [Raw(server.player_port) for _ in range(3)]
    try:
        for k, p in enumerate(players):
            p.init("(init AA (version 19)" + (" (goalie))" if k == 0 else ")"))
        report = run_coach("127.0.0.1", server.olcoach_port, "AA", players=(1, 2, 3))
        assert report.error is None and report.side == "l"
        types = server.match.player_types
        assert report.assigned == first_substitution(types, players=(1, 2, 3))
        assert report.accepted == 3, report.answers
        assert [int(server.phys.type_id[u - 1]) for u in (1, 2, 3)] == [report.assigned[u] for u in (1, 2, 3)]
        assert players[1].until("(change_player_type 3") == f"(change_player_type 3 {report.assigned[3]})"
    finally:
        for p in players:
            p.close()
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


def test_a_coach_the_server_refuses_says_why_and_the_team_plays_on():
    server, thread, _ = start_server()
    try:
        report = run_coach("127.0.0.1", server.olcoach_port, "NOBODY", timeout=1.0)
        assert report.assigned == {} and "no_such_team_or_already_have_coach" in report.error
    finally:
        server.match.ref.change_play_mode("time_over")
        thread.join(5)


@pytest.mark.parametrize("coach", [True, False])
def test_play_team_with_the_coach_plays_with_the_types_it_chose(coach):
    server, thread, _ = start_server("server::half_time=2", max_seconds=30.0)
    try:
        run = play_team("127.0.0.1", server.player_port, "AA", "base", players=11, max_cycles=15, coach=coach,
                        coach_port=server.olcoach_port)
        assert not run.errors and len(run.results) == 11
        on_field = {u: int(server.phys.type_id[u - 1]) for u in range(1, 12)}
    finally:
        server.match.ref.change_play_mode("time_over")
        thread.join(5)
    if coach:
        assert run.coach is not None and run.coach.accepted == 11, run.coach
        assert on_field == run.coach.assigned
    else:
        assert run.coach is None


def test_generated_types_differ_in_speed_by_a_fifth():
    """Why a coach matters: rcssserver's random types span a wide range of top speeds."""
    speeds = [type_speed(t).real_speed_max for t in generate_player_types(ServerParams(), PlayerParams(), 5)]
    assert max(speeds) / min(speeds) > 1.2


def test_the_play_and_realgame_commands_say_what_the_coach_got_in_one_format():
    from soccerdecide.soccer2d.team.rcss.coach import CoachReport, coach_line

    ok = {"assigned": {"1": 0, "10": 8}, "answers": {"1": "(ok change_player_type 1 0)",
                                                     "10": "(warning no_subs_left)"}, "error": None}
    assert coach_line(ok) == "coach: types 1:0 10:8 (1 of 2 taken)"
    refused = {"assigned": {}, "answers": {}, "error": "SoccerdecideError: server refused it"}
    assert coach_line(refused) == "coach: types  (SoccerdecideError: server refused it)"
    report = CoachReport("l", {1: 0, 10: 8}, {1: "(ok change_player_type 1 0)", 10: "(warning no_subs_left)"})
    assert coach_line(report.as_dict()) == coach_line(ok)  # `play --coach` prints what `realgame` prints
