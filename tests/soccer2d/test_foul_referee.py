"""The foul referee (rcssserver's `FoulRef` and `Referee::checkFoul`) on constructed tackles: a charge
from behind through a dribbling opponent is called with `foul_detect_probability`, the wait, the
free kick (indirect in the fouler's penalty area), the intentional foul, cards and the send-off."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerdecide.soccer2d.server.commands import parse_command
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams
from soccerdecide.soccer2d.server.physics import FOUL_CHARGED, RED_CARD, YELLOW_CARD

from .helpers import IdleTeam

TACKLER, VICTIM = 4, 11 + 6  # left 5, right 7


def playing(**sp) -> Match:
    m = Match(IdleTeam("L"), IdleTeam("R"), seed=1, noise=False, kick_off_wait=1,
              server_params=ServerParams(**sp))
    m.cycle()
    m.ref.change_play_mode("play_on")
    for i in range(22):  # everyone far away, at rest
        m.phys.place_player(i, -40.0 + 3.5 * i, 30.0)
    return m


class Always:
    """A generator whose uniform draws are all `value` (0.0: every bernoulli with p > 0 is true)."""

    def __init__(self, value: float) -> None:
        self.value = value
        self.draws = 0

    def random(self) -> float:
        self.draws += 1
        return self.value

    def uniform(self, lo: float, hi: float) -> float:
        return lo


def charge(m: Match, *, victim_dashed: bool = True, victim_body: float = 0.0, tx: float = 9.0,
           foul: bool = False) -> str:
    """The right 7 at (10, 0) with the ball in front of him at (10.7, 0), the left 5 behind him at
    (tx, 0) tackles towards the ball: the victim stands between the tackler and the ball."""
    p = m.phys
    p.place_player(VICTIM, 10.0, 0.0, victim_body)
    p.place_player(TACKLER, tx, 0.0, 0.0)
    p.place_ball(10.7, 0.0)
    p.dash_cycles[VICTIM] = 0 if victim_dashed else -1
    return p.tackle(TACKLER, 0.0, foul)


def messages(m: Match) -> list[str]:
    return [msg for _, _, msg in m.referee_log]


def test_charge_called_then_wait_then_free_kick_for_the_other_side() -> None:
    m = playing()
    m.phys.rng = Always(0.0)
    assert charge(m) == "tackle"
    assert m.playmode == "foul_charge_l" and messages(m)[-1] == "foul_charge_l"
    # the ball at rest at the tackler; the free kick is the right side's
    assert tuple(m.phys.ball_pos) == (9.0, 0.0) and tuple(m.phys.ball_vel) == (0.0, 0.0)
    assert m.ref.kick_off_side == -1
    assert m.phys.foul_count[TACKLER] == 1
    t = m.time
    m.phys.place_player(TACKLER, 10.0, 3.0)  # the fouler near the ball is cleared in the last cycles
    stopped = 0
    while m.playmode == "foul_charge_l":
        m.cycle()
        stopped += 1
        assert m.time in (t, t + 1)
    assert stopped == 31 and m.playmode == "free_kick_r" and m.time == t + 1
    assert math.dist(m.phys.pos[TACKLER], m.phys.ball_pos) >= 9.15


@pytest.mark.parametrize(("dashed", "body", "tx", "why"), [
    (False, 0.0, 9.0, "the victim did not dash"),
    (True, 180.0, 9.0, "the victim faces away from the ball"),
    (True, 0.0, 11.4, "the victim is behind the tackler (the tackler is between him and the ball)"),
])
def test_no_charge(dashed: bool, body: float, tx: float, why: str) -> None:
    m = playing()
    m.phys.rng = Always(0.0)
    if tx > 10.7:  # tackle back towards the ball from beyond it
        m.phys.place_player(VICTIM, 10.0, 0.0, body)
        m.phys.place_player(TACKLER, tx, 0.0, 180.0)
        m.phys.place_ball(10.7, 0.0)
        m.phys.dash_cycles[VICTIM] = 0
        assert m.phys.tackle(TACKLER, 0.0) == "tackle"
    else:
        assert charge(m, victim_dashed=dashed, victim_body=body, tx=tx) == "tackle", why
    assert m.playmode == "play_on", why


def test_detection_is_a_draw_with_foul_detect_probability() -> None:
    """A draw at or above the probability (0.5 by default) lets the charge go."""
    m = playing()
    draws = iter([0.0, 0.5])  # the tackle succeeds; the detection misses
    m.phys.rng = type("R", (), {"random": lambda self: next(draws), "uniform": lambda self, a, b: a})()
    assert charge(m) == "tackle"
    assert m.playmode == "play_on"


def test_detection_rate_over_many_tackles_matches_the_probability() -> None:
    called = 0
    n = 400
    for seed in range(n):
        m = playing(foul_detect_probability=0.3)
        m.phys.rng = np.random.default_rng(seed)
        assert charge(m, tx=9.5) in ("tackle", "fault")
        called += m.playmode == "foul_charge_l"
    # the tackle at 1.2 m straight ahead succeeds with 1 - (1.2/2)^6 (0.95); then 0.3
    p = (1.0 - (1.2 / 2.0) ** 6) * 0.3
    assert abs(called / n - p) < 4.0 * math.sqrt(p * (1 - p) / n)


def test_the_victims_dash_counts_in_this_cycle_only_when_it_came_before_the_tackle() -> None:
    """`dashed()` is `M_dash_cycles >= 0`, set by the dash as it arrives: the victim's dash of this
    cycle makes the charge only if the server ran it before the tackle (issue 24, session 12)."""
    m = playing()
    m.phys.rng = Always(0.0)
    p = m.phys
    p.place_player(VICTIM, 10.0, 0.0, 0.0)
    p.place_player(TACKLER, 9.0, 0.0, 0.0)
    p.place_ball(10.7, 0.0)
    p.dash_cycles[VICTIM] = -1  # no dash in the last cycle
    assert p.tackle(TACKLER, 0.0) == "tackle"
    assert m.playmode == "play_on"  # his dash comes too late
    assert p.dash(VICTIM, 50.0)
    m = playing()
    m.phys.rng = Always(0.0)
    p = m.phys
    p.place_player(VICTIM, 10.0, 0.0, 0.0)
    p.place_player(TACKLER, 9.0, 0.0, 0.0)
    p.place_ball(10.7, 0.0)
    p.dash_cycles[VICTIM] = -1
    assert p.dash(VICTIM, 50.0)  # the dash first: the tackle is a charge
    assert p.tackle(TACKLER, 0.0) == "tackle"
    assert m.playmode == "foul_charge_l"


def test_a_failed_tackle_is_never_a_foul_even_an_intentional_one() -> None:
    """`FoulRef::failedTackleTaken` is empty: a tackle that misses calls nothing and freezes nobody."""
    for foul in (False, True):
        m = playing()
        m.phys.rng = Always(0.999999)  # above the success probability: the tackle fails
        assert charge(m, foul=foul) == "fault"
        assert m.playmode == "play_on" and not m.phys.state[VICTIM] & FOUL_CHARGED
        assert m.phys.foul_cycles[VICTIM] == 0 and m.phys.foul_count[TACKLER] == 0


def test_a_second_tackle_in_the_cycle_of_a_call_neither_moves_the_ball_nor_calls_again() -> None:
    """The first call makes the mode foul_charge at once; a later tackle of the same cycle is in a
    mode in which a tackle does not move the ball (`Player::tackle` returns before `tackleTaken`)."""
    m = playing()
    m.phys.rng = Always(0.0)
    p = m.phys
    assert charge(m) == "tackle" and m.playmode == "foul_charge_l"
    ball = tuple(p.ball_pos)
    p.place_player(TACKLER + 1, 8.5, 0.0, 0.0)  # the left 6 right behind the ball at the tackler
    p.place_player(VICTIM, ball[0] + 0.6, 0.0, 180.0)
    p.dash_cycles[VICTIM] = 0
    assert p.tackle(TACKLER + 1, 0.0) == "fault"  # NO_TACKLE: the success does not act
    assert tuple(p.ball_accel) == (0.0, 0.0) and tuple(p.ball_pos) == ball
    assert messages(m).count("foul_charge_l") == 1 and p.foul_count[TACKLER + 1] == 0


def test_foul_in_own_penalty_area_gives_an_indirect_free_kick() -> None:
    m = playing()
    m.phys.rng = Always(0.0)
    p = m.phys
    p.place_player(VICTIM, -46.0, 0.0, 180.0)
    p.place_player(TACKLER, -45.0, 0.0, 180.0)
    p.place_ball(-46.7, 0.0)
    p.dash_cycles[VICTIM] = 0
    assert p.tackle(TACKLER, 0.0) == "tackle"
    assert m.playmode == "foul_charge_l"
    assert tuple(p.ball_pos) == (-45.0, 0.0)  # the left penalty area is the fouler's: not moved out
    while m.playmode == "foul_charge_l":
        m.cycle()
    assert m.playmode == "indirect_free_kick_r"


def test_ball_placed_out_of_the_goal_area_and_the_other_sides_penalty_area() -> None:
    m = playing()
    m.phys.rng = Always(0.0)
    p = m.phys
    p.place_player(TACKLER + 11 - 11, 0.0, 0.0)
    # right 7 tackles (fouls) the left 5 in the left penalty area: the ball goes out of the left's
    # (the free kick taker's) penalty area
    p.place_player(TACKLER, -46.0, 0.0, 180.0)
    p.place_player(VICTIM, -45.0, 0.0, 180.0)
    p.place_ball(-46.7, 0.0)
    p.dash_cycles[TACKLER] = 0
    assert p.tackle(VICTIM, 0.0) == "tackle"
    assert m.playmode == "foul_charge_r"
    x, y = p.ball_pos
    assert x == pytest.approx(-52.5 + 16.5) and y == pytest.approx(-20.16)


def test_intentional_foul_freezes_the_victim_and_is_a_yellow_then_a_red_card() -> None:
    m = playing()
    m.phys.rng = Always(0.0)
    assert charge(m, foul=True) == "tackle"
    assert m.playmode == "foul_charge_l"
    assert messages(m)[-2:] == ["foul_charge_l", "yellow_card_l_5"]
    p = m.phys
    assert p.card_count[TACKLER] == 1 and p.state[TACKLER] & YELLOW_CARD
    # the victim is frozen for foul_cycles (5): his body commands are ignored, sense_body says so
    assert p.foul_cycles[VICTIM] == 5 and p.state[VICTIM] & FOUL_CHARGED and p.command_done[VICTIM]
    assert not p.dash(VICTIM, 100.0)
    # the tackler is free at once (an intentional foul leaves no tackle cycles)
    assert p.tackle_cycles[TACKLER] == 0
    for _ in range(4):
        m.cycle()
        assert p.command_done[VICTIM]
    m.cycle()
    assert not p.command_done[VICTIM] and not p.state[VICTIM] & FOUL_CHARGED
    m.ref.change_play_mode("play_on")
    assert charge(m, foul=True) == "tackle"
    assert messages(m)[-3:] == ["foul_charge_l", "yellow_card_l_5", "red_card_l_5"]
    assert not p.enabled[TACKLER] and p.state[TACKLER] & RED_CARD and p.card_count[TACKLER] == 2
    assert tuple(p.pos[TACKLER]) == (-15.0, -37.0)  # parked off the pitch, as `Player::disable`


def test_intentional_foul_without_an_opponent_on_the_ball_is_an_ordinary_tackle() -> None:
    m = playing()
    m.phys.rng = Always(0.0)
    p = m.phys
    p.place_player(TACKLER, 9.0, 0.0, 0.0)
    p.place_ball(10.0, 0.0)
    assert p.tackle(TACKLER, 0.0, True) == "tackle"
    assert m.playmode == "play_on" and p.tackle_cycles[TACKLER] == int(m.sp.tackle_cycles)


def test_red_card_probability_one_sends_off_at_the_first_detected_intentional_foul() -> None:
    m = playing(red_card_probability=1.0)
    m.phys.rng = Always(0.0)
    charge(m, foul=True)
    assert messages(m)[-2:] == ["foul_charge_l", "red_card_l_5"] and not m.phys.enabled[TACKLER]


def test_tackle_command_parses_the_foul_switch() -> None:
    assert parse_command("(tackle 30 on)") == ("tackle", (30.0, True))
    assert parse_command("(tackle 30 true)") == ("tackle", (30.0, True))
    assert parse_command("(tackle 30 off)") == ("tackle", (30.0, False))
    assert parse_command("(tackle 30)") == ("tackle", (30.0,))
    assert parse_command("(tackle 30 maybe)") is None


def test_sense_body_reports_the_charge_and_the_card() -> None:
    from soccerdecide.soccer2d.server.udp.body import sense_body_message

    m = playing()
    m.phys.rng = Always(0.0)
    charge(m, foul=True)
    assert "(foul (charged 5) (card none))" in sense_body_message(m.phys, VICTIM, m.time, 19, 0)
    assert "(foul (charged 0) (card yellow))" in sense_body_message(m.phys, TACKLER, m.time, 19, 0)


def test_fullstate_flags_the_frozen_victim_and_the_carded_tackler() -> None:
    from soccerdecide.soccer2d.server.udp.body import fullstate_message

    m = playing()
    m.phys.rng = Always(0.0)
    charge(m, foul=True)
    text = fullstate_message(m.phys, 0, m.time, (0, 0), 19)
    def item(name: str) -> str:
        rest = text[text.index(name):]
        return rest[:rest.find(" ((p", 1)] if " ((p" in rest[1:] else rest

    assert item("((p r 7 ").endswith(" f)")
    assert item("((p l 5 ").endswith(" y)")
    assert " f)" not in fullstate_message(m.phys, 0, m.time, (0, 0), 13)


def test_a_sent_off_player_no_longer_acts_in_the_match() -> None:
    acted: list[int] = []

    class Recorder:
        def act(self, world, commands) -> None:
            acted.append(1)
            commands.dash(100.0)

    m = playing(red_card_probability=1.0)
    m.phys.rng = Always(0.0)
    charge(m, foul=True)
    assert not m.phys.enabled[TACKLER]
    m.agents[0][TACKLER] = Recorder()
    for _ in range(3):
        m.cycle()
    assert acted == [] and tuple(m.phys.pos[TACKLER]) == (-15.0, -37.0)
