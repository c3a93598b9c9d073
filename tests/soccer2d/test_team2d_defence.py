"""The base team's defending (issue #18, read from real games against HELIOS-base): marking goal-side,
dashes in the target's direction instead of turns near it, no charge tackles, and a back-pass memory
that only our own kicks fill (so that the goalie catches)."""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.team.skills.low import Me, dash_to_position
from soccerdecide.soccer2d.team.teams.base import GOALIE_BALL_OFF, TeamBrain, _charges, goalie_body

from .setups import run_until, setup


def _me(x: float, y: float, body: float) -> Me:
    sp = ServerParams()
    return Me(x, y, 0.0, 0.0, body, 8000.0, 1.0, default_player_type(sp), sp)


def test_a_near_target_off_the_body_line_is_reached_by_a_directional_dash_not_a_turn() -> None:
    c = Commands()
    dash_to_position(_me(0.0, 0.0, 0.0), 0.0, 2.0, c, omni=True)  # 2 m to the left of the body line
    assert len(c.queue) == 1 and c.queue[0][0] == "dash"
    power, direction = c.queue[0][1]
    assert direction == 90.0 and 0.0 < power <= 100.0
    far = Commands()
    dash_to_position(_me(0.0, 0.0, 0.0), 0.0, 10.0, far, omni=True)  # far: turn, then run forward
    assert far.queue[0][0] == "turn"
    old = Commands()
    dash_to_position(_me(0.0, 0.0, 0.0), 0.0, 2.0, old)  # without omni: the old turn
    assert old.queue[0][0] == "turn"


class _View:
    """The few fields the back-pass memory and the charge test read."""

    def __init__(self, time: int, ball: tuple[float, float], ball_vel: tuple[float, float],
                 pos: dict[int, tuple[float, float]]) -> None:
        self.time = time
        self.ball_pos = np.array(ball, dtype=float)
        self.ball_vel = np.array(ball_vel, dtype=float)
        self.pos = np.full((22, 2), np.nan)
        for k, p in pos.items():
            self.pos[k] = p
        self.kickable_area = np.full(22, 1.085)
        self.ball_catcher = -1
        self.sp = ServerParams()


def test_a_velocity_jump_near_our_defender_is_no_back_pass_unless_we_kicked() -> None:
    # on the real server the ball's velocity is seen with noise: a jump near our defender is not his kick
    brain = TeamBrain()
    players = {2: (-40.0, 0.0), 15: (-30.0, 5.0)}
    brain._track_touch(_View(100, (-39.0, 0.0), (-2.0, 0.0), players))
    brain._track_touch(_View(101, (-41.0, 0.0), (-1.0, 0.8), players))
    assert brain.last_touch != "our"
    brain.our_kick_time = 101  # our defender sent a kick: now the goalie may not catch
    brain._track_touch(_View(102, (-42.0, 0.5), (-0.9, 0.7), players))
    assert brain.last_touch == "our"
    brain._track_touch(_View(110, (-30.5, 5.0), (0.0, 0.0), players))  # the opponent has it now
    assert brain.last_touch == "their"


def test_no_tackle_through_an_opponent_who_has_the_ball() -> None:
    me = _me(0.0, 0.0, 0.0)
    behind = _View(1, (1.3, 0.0), (0.0, 0.0), {12: (0.7, 0.1)})  # he stands between me and the ball
    assert _charges(behind, 1, me)
    beside = _View(1, (1.3, 0.0), (0.0, 0.0), {12: (1.3, 1.0)})  # he has it, but from the side: fair
    assert not _charges(beside, 1, me)
    far = _View(1, (1.3, 0.0), (0.0, 0.0), {12: (5.0, 0.0)})  # he is beyond the ball
    assert not _charges(far, 1, me)


def test_a_forward_waiting_near_our_goal_is_marked_goal_side() -> None:
    # an opponent holds the ball on our left at midfield; his forward waits 15 m in front of our goal, where
    # our left back's formation place (following the ball) is not
    forward = (-38.0, 10.0)
    ours = {0: (-50.0, 0.0, 0.0), 1: (-45.0, -15.0, 0.0), 2: (-45.0, -5.0, 0.0), 3: (-45.0, 5.0, 0.0),
            4: (-41.0, 12.0, 0.0), 5: (-30.0, -12.0, 0.0), 6: (-30.0, 0.0, 0.0), 7: (-30.0, 12.0, 0.0),
            8: (-15.0, -15.0, 0.0), 9: (-10.0, 0.0, 0.0), 10: (-15.0, 15.0, 0.0)}

    def marked(m) -> bool:
        pos = m.phys.pos[1:11]
        d = np.hypot(pos[:, 0] - forward[0], pos[:, 1] - forward[1])
        k = int(np.argmin(d))
        goal_side = math.hypot(pos[k, 0] + 52.5, pos[k, 1]) < math.hypot(forward[0] + 52.5, forward[1])
        return bool(d[k] <= 2.5 and goal_side)

    def trial(seed: int) -> bool:
        m = setup(1, seed, ours, {9: (forward[0], forward[1], 180.0), 10: (-2.0, -25.0, 180.0)}, ball=(-2.6, -25.0))
        run_until(m, lambda m: False, 5)  # time to get there (the pressers reach the ball in about 15)
        held = 0
        for _ in range(8):
            m.cycle()
            held += marked(m)
        return held >= 6
    assert sum(trial(seed) for seed in range(5)) >= 4


def test_the_guarding_goalie_stands_across_the_shot_line_so_a_dash_moves_him_sideways() -> None:
    # real games against HELIOS-base: a goalie facing the ball reached a shot's path only with side dashes
    # (side_dash_rate 0.4) or after a turn; across the line a forward or back dash moves him along the goal
    sp = ServerParams()
    for body in (0.0, 40.0, -40.0, 170.0):
        me = Me(-50.0, 0.0, 0.0, 0.0, body, 8000.0, 1.0, default_player_type(sp), sp)
        for ball in ((-35.0, 0.0), (-40.0, 12.0), (-38.0, -9.0)):
            target = goalie_body(me, *ball)
            ball_off = math.degrees(math.atan2(ball[1] - me.y, ball[0] - me.x)) - target
            ball_off = (ball_off + 180.0) % 360.0 - 180.0
            assert abs(abs(ball_off) - GOALIE_BALL_OFF) < 1e-6  # the ball stays within max_catch_angle (90)
            assert abs(ball_off) < float(sp.max_catch_angle)
            # the shot line's normal is within 90 - GOALIE_BALL_OFF of the body: a forward dash goes along it
            assert abs(abs(ball_off) - 90.0) <= 90.0 - GOALIE_BALL_OFF + 1e-6
    # of the two sides, the one nearer the body now (no half turn)
    me = Me(-50.0, 0.0, 0.0, 0.0, 50.0, 8000.0, 1.0, default_player_type(sp), sp)
    assert abs(goalie_body(me, -35.0, 0.0) - 60.0) < 1e-6
