"""The world model from real server messages: localisation from flags, fullstate, referee."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.soccer2d.team.rcss.landmarks import LANDMARKS, landmark
from soccerdecide.soccer2d.team.rcss.messages import InitReply, parse_message
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld, localise
from tests.rcss.conftest import recorded


def polar(pose, point):
    dx, dy = point[0] - pose[0], point[1] - pose[1]
    return math.hypot(dx, dy), (math.degrees(math.atan2(dy, dx)) - pose[2] + 180) % 360 - 180


@settings(max_examples=100, deadline=None)
@given(st.floats(-50, 50), st.floats(-32, 32), st.floats(-179, 179))
def test_localise_recovers_the_pose_from_flags(x, y, face):
    flags = []
    for pos in list(LANDMARKS.values())[:12]:
        d, a = polar((x, y, face), pos)
        flags.append((pos, round(d, 1), round(a)))  # the server's quantisation
    got = localise(flags)
    assert got is not None
    assert math.hypot(got[0] - x, got[1] - y) < 1.0
    assert abs((got[2] - face + 180) % 360 - 180) < 1.5


def test_recorded_see_places_the_player_where_it_moved():
    world = RemoteWorld("PROBE")
    msgs = [parse_message(m) for m in recorded("player_protocol_v19.txt")]
    first_see = next(i for i, m in enumerate(msgs) if type(m).__name__ == "See")
    for m in msgs[: first_see + 1]:  # init, params, sense_body, the first see: it moved to (-0.5, 0)
        world.update(m)
    x, y = world.pos[0]
    assert abs(x + 0.5) < 0.3 and abs(y) < 0.3
    assert abs(world.body[0]) < 2


def test_right_side_player_sees_the_field_mirrored():
    assert landmark(("g", "r"), "r") == (-52.5, -0.0)
    world = RemoteWorld("R")
    world.update(InitReply("r", 2, "before_kick_off"))
    fs = parse_message("(fullstate 5 (pmode play_on) (vmode high normal) (score 1 0) ((b) 10 -5 1 0) "
                       "((p r 2 0) 20 4 0 0 180 0 (stamina 8000 1 1 130600)) ((p l 1 g 0) -50 0 0 0 0 0))")
    world.update(fs)
    wm = world.world_model()
    assert wm.ball[:2] == (-10.0, 5.0)  # own frame: we attack toward +x
    assert (wm.me.x, wm.me.y) == (-20.0, -4.0) and abs(wm.me.body) < 1e-9
    opp = next(p for p in wm.opponents if p.unum == 1)
    assert (opp.x, opp.goalie) == (50.0, True)
    assert wm.score == (1, 0)


def test_referee_messages_set_play_mode_and_score():
    world = RemoteWorld("L")
    world.update(InitReply("l", 5, "before_kick_off"))
    world.update(parse_message("(hear 10 referee kick_off_l)"))
    assert world.world_model().mode_side == "our" and world.world_model().mode_base == "kick_off"
    world.update(parse_message("(hear 80 referee goal_r_1)"))
    assert world.score == (0, 1)


def test_unseen_players_are_unknown():
    world = RemoteWorld("PROBE")
    view = world.team_view()
    assert np.isnan(view.pos[5]).all()


def _oracle_world(parts):
    world = RemoteWorld("R", oracle=frozenset(parts))
    world.update(InitReply("r", 2, "before_kick_off"))
    world.update(parse_message("(sense_body 5 (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) "
                               "(head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) "
                               "(move 0) (change_view 0))"))
    world.update(parse_message("(fullstate 5 (pmode play_on) (vmode high normal) (score 1 0) ((b) 10 -5 1 0) "
                               "((p r 2 0) 20 4 0 0 180 0 (stamina 8000 1 1 130600)) ((p l 1 g 0) -50 0 0 0 0 0) "
                               "((p r 3 0) 15 0 0 0 180 0))"))
    return world


def test_the_oracle_takes_only_its_parts_from_fullstate():
    ball_only = _oracle_world({"ball"})
    assert tuple(ball_only.ball_pos) == (-10.0, 5.0)  # the truth, in our frame
    assert np.isnan(ball_only.pos[11]).all() and np.isnan(ball_only.pos[2]).all()  # players: not seen yet
    opponents = _oracle_world({"opponents"})
    assert np.isnan(opponents.ball_pos).all()
    assert tuple(opponents.pos[11]) == (50.0, 0.0) and bool(opponents.goalie[11])
    assert np.isnan(opponents.pos[2]).all()  # a team-mate is not an opponent
    mates = _oracle_world({"mates", "self"})
    assert tuple(mates.pos[2]) == (-15.0, 0.0) and tuple(mates.pos[1]) == (-20.0, -4.0)
    assert not mates.has_fullstate  # see and hear still build the rest


def test_the_decision_oracles_give_their_decisions_a_true_world_and_keep_the_built_one():
    plan = _oracle_world({"plan"}).world_model().view
    assert np.isnan(plan.ball_pos).all() and np.isnan(plan.pos[11]).all()  # the built world: nothing seen yet
    truth = plan.cache["plan_view"]  # the plan's world: all of the fullstate
    assert tuple(truth.ball_pos) == (-10.0, 5.0) and tuple(truth.pos[2]) == (-15.0, 0.0)
    assert "oracle_view" not in plan.cache
    hold = _oracle_world({"hold", "defend"}).world_model().view
    assert np.isnan(hold.ball_pos).all() and "plan_view" not in hold.cache
    oracle = hold.cache["oracle_view"]  # the holder's and defenders' world: the true ball and opponents only
    assert tuple(oracle.ball_pos) == (-10.0, 5.0) and tuple(oracle.pos[11]) == (50.0, 0.0)
    assert np.isnan(oracle.pos[2]).all()  # team-mates as built
    assert hold.cache["oracle_decisions"] == {"hold", "defend"}


def test_without_a_fullstate_the_decision_oracles_add_nothing():
    world = RemoteWorld("R", oracle=frozenset({"plan", "hold"}))
    world.update(InitReply("r", 2, "before_kick_off"))
    view = world.world_model().view
    assert "plan_view" not in view.cache and "oracle_view" not in view.cache


def test_an_unknown_oracle_part_is_refused():
    import pytest

    with pytest.raises(ValueError, match="unknown oracle part 'goalie'"):
        RemoteWorld("R", oracle=frozenset({"goalie"}))
