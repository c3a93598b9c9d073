"""The supervision scheme on canned situations from the paper's text (section 3.3).

The defensive block is the paper's printed excerpt, so its tests follow the excerpt line by line:
turn, pass to a very free team-mate ahead, dribble when the path is fairly free, else clear."""

from __future__ import annotations

import numpy as np
import pytest

from soccerdecide.soccer2d.team.actions import Action
from soccerdecide.soccer2d.team.attributes import compute_attributes
from soccerdecide.soccer2d.team.scheme import decide, scheme_selector
from soccerdecide.soccer2d.team.worldmodel import EgoWorld


def ego(unum: int, me, body: float, mates=(), opps=(), goalie=None, ball_offset=0.6) -> EgoWorld:
    """Own-frame situation with the whole field visible (the scheme's tests, not the cone, matter).

    `mates` fill the other field players' slots in unum order; `opps` the opponents 2..11.
    """
    pos = np.full((22, 2), np.nan)
    pos[unum - 1] = me
    free = [k for k in range(1, 11) if k != unum - 1]
    for k, p in zip(free, mates, strict=False):
        pos[k] = p
    for k, p in zip(range(12, 22), opps, strict=False):
        pos[k] = p
    if goalie is not None:
        pos[11] = goalie
    rad = np.radians(body)
    ball = (me[0] + ball_offset * np.cos(rad), me[1] + ball_offset * np.sin(rad))
    return EgoWorld.from_own_frame(unum - 1, pos, np.full(22, body), np.zeros(22), np.full(22, 120.0), ball,
                                   full_view=True)


def rule(e: EgoWorld) -> tuple[Action, str]:
    d = decide(e)
    return d.action, d.rule[:2]


def test_scoring_probability_very_high_shoots() -> None:
    assert rule(ego(10, (40.0, 2.0), 0.0, goalie=(51.0, 3.0))) == (Action.SHOOT, "S1")


def test_defender_facing_our_goal_with_no_opponent_close_turns() -> None:
    assert rule(ego(3, (-45.0, 0.0), 180.0, opps=[(-20.0, 5.0)])) == (Action.TURN_TO_OPPONENT_GOAL, "D1")


def test_defender_pressed_passes_to_a_very_free_midfielder_ahead() -> None:
    # unum 3 (defender); the 5th entry is unum 7 (a midfielder), the others stand behind him
    mates = [(-50.0, -30.0), (-50.0, 30.0), (-52.0, 20.0), (-52.0, -20.0), (-25.0, 15.0)]
    assert rule(ego(3, (-40.0, 5.0), 0.0, mates=mates, opps=[(-37.0, 3.0)])) == (Action.DIRECT_PASS_BUILDUP, "D2")


def test_defender_with_a_fairly_free_path_dribbles() -> None:
    # the opponent is close (4.5 m) but off the path toward the goal; nobody to pass to
    assert rule(ego(3, (-40.0, 5.0), 0.0, opps=[(-38.0, 9.0)])) == (Action.DRIBBLE, "D3")


def test_defender_blocked_with_nobody_free_clears() -> None:
    opps = [(-37.5, 5.0), (-38.0, 2.0), (-37.0, 8.0)]
    assert rule(ego(3, (-40.0, 5.0), 0.0, opps=opps)) == (Action.CLEAR_BALL, "D4")


def test_defender_pressed_on_the_wing_clears_as_the_paper_says() -> None:
    # the paper's block ends in "else clear ball" for every defensive region, the wings too
    opps = [(-28.0, -28.0), (-28.5, -30.0), (-28.0, -26.0)]
    assert rule(ego(2, (-30.0, -28.0), 0.0, opps=opps)) == (Action.CLEAR_BALL, "D4")


def test_midfielder_with_a_free_path_dribbles() -> None:
    assert rule(ego(7, (0.0, 0.0), 0.0, opps=[(-10.0, 5.0)])) == (Action.DRIBBLE, "M2")


def test_pressed_midfielder_passes_back_to_a_free_teammate() -> None:
    mates = [(-30.0, -20.0), (-30.0, 20.0), (-40.0, 0.0), (-20.0, 0.0), (-12.0, -8.0)]
    assert rule(ego(7, (0.0, 0.0), 0.0, mates=mates, opps=[(2.0, 0.5), (1.5, -1.5)])) == (Action.BACK_PASS, "M8")


def test_pressed_defender_with_a_free_but_not_very_free_teammate_clears() -> None:
    # the paper passes only to a *very* free team-mate ahead; this one is free (7.9 m), not very free (8 m),
    # and an opponent 3.5 m ahead blocks the path: clear ball
    mates = [(-50.0, -30.0), (-50.0, 30.0), (-52.0, 20.0), (-52.0, -20.0), (-33.0, 9.0)]
    opps = [(-38.5, 3.0), (-40.5, 2.8), (-25.1, 9.0), (-36.5, 4.5)]
    assert rule(ego(3, (-40.0, 5.0), 0.0, mates=mates, opps=opps)) == (Action.CLEAR_BALL, "D4")


@pytest.mark.parametrize("me, receiver, ahead, kind", [
    (3, 10, True, Action.DIRECT_PASS_ATTACK),   # to an attacker (what the action plays) ...
    (1, 10, True, Action.DIRECT_PASS_ATTACK),   # ... whoever passes
    (1, 7, True, Action.DIRECT_PASS_BUILDUP),   # defender to midfielder
    (0, 6, True, Action.DIRECT_PASS_BUILDUP),   # the goalie counts as a defender
    (2, 7, True, Action.FORWARD_PASS),          # midfielder to midfielder in front
    (3, 7, True, Action.FORWARD_PASS),          # attacker to midfielder in front
    (1, 3, True, Action.FORWARD_PASS),          # defender to defender in front
    (2, 3, False, Action.BACK_PASS),            # anyone to a team-mate behind
])
def test_direct_pass_kinds_follow_the_papers_categories(me, receiver, ahead, kind) -> None:
    from soccerdecide.soccer2d.team.scheme import direct_pass_kind

    assert direct_pass_kind(me, receiver, ahead) == kind


def test_defender_passes_to_a_very_free_attacker_ahead_directly() -> None:
    # unum 3 (defender); only unum 10 (an attacker) stands ahead, very free
    mates = [(-50.0, -30.0), (-50.0, 30.0), (-52.0, 20.0), (-52.0, -20.0), (-52.0, 0.0), (-52.0, 10.0), (-52.0, -10.0),
             (-25.0, 15.0)]
    assert rule(ego(3, (-40.0, 5.0), 0.0, mates=mates, opps=[(-37.0, 3.0)])) == (Action.DIRECT_PASS_ATTACK, "D2")


def test_midfielder_facing_back_turns_when_nobody_is_close() -> None:
    assert rule(ego(7, (0.0, 0.0), 170.0, opps=[(20.0, 5.0)])) == (Action.TURN_TO_OPPONENT_GOAL, "M1")


def test_wing_close_to_the_goal_line_crosses() -> None:
    e = ego(9, (38.0, -28.0), 0.0, mates=[(44.0, 0.0)], opps=[(40.0, -25.0)], goalie=(51.0, 0.0))
    assert rule(e) == (Action.CROSS, "W1")


def test_midfielder_with_space_behind_the_line_plays_a_through_pass() -> None:
    mates = [(-30.0, -20.0), (-30.0, 20.0), (-40.0, 0.0), (-20.0, 0.0), (-5.0, 25.0), (-5.0, -25.0), (-5.0, 30.0),
             (12.0, 2.0)]
    # an opponent 6 m away half-blocks the path; the defensive line is at x = 15
    opps = [(5.0, -3.0), (15.0, -8.0), (15.0, 10.0)]
    assert rule(ego(7, (0.0, 0.0), 0.0, mates=mates, opps=opps, goalie=(50.0, 0.0))) == (Action.THROUGH_PASS, "M3")


def test_attack_centre_blocked_outplays_and_penalty_area_shoots() -> None:
    opps = [(44.0, 0.0), (44.0, 1.5), (44.0, -1.5), (44.0, 3.0), (44.0, -3.0), (47.0, 5.0), (47.0, -5.0)]
    assert rule(ego(10, (32.0, 0.0), 0.0, opps=[(34.0, 0.0), (34.0, 2.0), (34.0, -2.0)],
                    goalie=(51.5, 0.0))) == (Action.OUTPLAY_OPPONENT, "A7")
    assert rule(ego(10, (42.0, 0.0), 0.0, opps=opps, goalie=(51.5, 0.0))) == (Action.SHOOT, "A2")


def test_selector_signature_returns_the_action_number() -> None:
    e = ego(10, (40.0, 2.0), 0.0, goalie=(51.0, 3.0))
    assert scheme_selector(compute_attributes(e), e) == 11


@pytest.mark.parametrize("seed", range(3))
def test_scheme_always_returns_one_of_the_15_actions(seed: int) -> None:
    rng = np.random.default_rng(seed)
    for _ in range(40):
        pos = np.column_stack([rng.uniform(-52, 52, 22), rng.uniform(-34, 34, 22)])
        k = int(rng.integers(1, 11))
        e = EgoWorld.from_own_frame(k, pos, rng.uniform(-180, 180, 22), rng.uniform(-90, 90, 22),
                                    np.full(22, 120.0), pos[k] + 0.5)
        assert 1 <= int(decide(e).action) <= 15
