"""The kinematic world: skill kinematics, ramps, signs, bounds, ball, vision, falls, determinism."""

from __future__ import annotations

import math

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.field import RCSSSMJ_7V7, SIMSPARK_2012
from soccerdecide.humanoid.kinematic import KinematicWorld, expected_motion
from soccerdecide.humanoid.profile import load_profile
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import HumanoidWorld

from .conftest import T1_ESTIMATED, quiet_profile

FAR_BALL = (14.0, 9.5)  # out of the way of a robot starting at the centre


def walk(world: KinematicWorld, skill: Skill, seconds: float):
    state = world.state
    for _ in range(int(round(seconds / world.dt))):
        state = world.step(skill)
    return state


def test_implements_the_protocol():
    assert isinstance(KinematicWorld(), HumanoidWorld)
    assert KinematicWorld().info() == {"world": "kinematic", "profile": "t1", "field": "simspark"}


@pytest.mark.parametrize("profile", ["t1", "nao2012"])
@pytest.mark.parametrize("skill", list(Skill))
def test_distance_after_n_seconds_within_tolerance(profile, skill):
    """With all the profile's noise on (but no falls), each skill achieves its speed within tolerance."""
    prof = load_profile(profile).replace(base_rate_per_min=0.0, switch_fall_prob=0.0)
    seconds = 8.0
    e_dist, e_turn = expected_motion(prof, skill, seconds)
    for seed in range(5):
        w = KinematicWorld(prof)
        start = w.reset(seed, ball=FAR_BALL, robot=(-2.0, 0.0, 0.3)).robot
        turn = 0.0
        state = w.state
        for _ in range(int(seconds / w.dt)):
            before = state.robot.theta
            state = w.step(skill)
            turn += math.degrees(math.remainder(state.robot.theta - before, 2 * math.pi))
        if skill in (Skill.TURN_LEFT, Skill.TURN_RIGHT):
            assert turn == pytest.approx(e_turn, rel=prof.speed_tolerance_rel)
        else:
            dist = math.hypot(state.robot.x - start.x, state.robot.y - start.y)
            assert dist == pytest.approx(e_dist, rel=prof.speed_tolerance_rel)


@pytest.mark.parametrize("skill,dx,dy,dth", [
    (Skill.FORWARD_WALK, 1, 0, 0), (Skill.BACKWARD_WALK, -1, 0, 0),
    (Skill.LEFT_WALK, 0, 1, 0), (Skill.RIGHT_WALK, 0, -1, 0),
    (Skill.TURN_LEFT, 0, 0, 1), (Skill.TURN_RIGHT, 0, 0, -1),
])
@pytest.mark.parametrize("heading", [0.0, math.pi / 2])
def test_direction_signs(quiet_t1, skill, dx, dy, dth, heading):
    """Body-frame directions: forward +x, left +y, TURN_LEFT counter-clockwise (theta grows)."""
    w = KinematicWorld(quiet_t1)
    s0 = w.reset(0, ball=FAR_BALL, robot=(0.0, 0.0, heading))
    s1 = walk(w, skill, 2.0)
    c, s = math.cos(heading), math.sin(heading)
    ddx, ddy = s1.robot.x - s0.robot.x, s1.robot.y - s0.robot.y
    fwd, left = c * ddx + s * ddy, -s * ddx + c * ddy
    turn = math.remainder(s1.robot.theta - s0.robot.theta, 2 * math.pi)
    for got, want in ((fwd, dx), (left, dy), (turn, dth)):
        if want == 0:
            assert abs(got) < 1e-9
        else:
            assert math.copysign(1, got) == want and abs(got) > 0.05


def test_ramp_up_and_down_are_linear(quiet_t1):
    prof = quiet_t1
    w = KinematicWorld(prof)
    w.reset(0, ball=FAR_BALL, robot=(0.0, 0.0, 0.0))
    ramp_cycles = round(prof.ramp_up_s / w.dt)
    xs = [w.state.robot.x]
    for _ in range(ramp_cycles + 10):
        xs.append(w.step(Skill.FORWARD_WALK).robot.x)
    speeds = [(b - a) / w.dt for a, b in zip(xs, xs[1:], strict=False)]
    for k in range(ramp_cycles):
        assert speeds[k] == pytest.approx(prof.forward_m_s * (k + 1) / ramp_cycles)
    assert speeds[ramp_cycles:] == pytest.approx([prof.forward_m_s] * 10)
    # Switching to backward: decelerate over ramp_down_s through zero, then accelerate backwards.
    down_cycles = round(prof.ramp_down_s / w.dt)
    prev = w.state.robot.x
    back = []
    for _ in range(down_cycles + ramp_cycles + 5):
        x = w.step(Skill.BACKWARD_WALK).robot.x
        back.append((x - prev) / w.dt)
        prev = x
    assert back[0] == pytest.approx(prof.forward_m_s * (1 - 1 / down_cycles))
    assert back[down_cycles - 1] == pytest.approx(0.0, abs=1e-9)
    assert back[-1] == pytest.approx(-prof.backward_m_s)
    assert all(b >= a - 1e-12 for a, b in zip(back[1:], back, strict=False))  # monotone


def test_robot_and_ball_stay_on_the_field(quiet_t1):
    for field in (SIMSPARK_2012, RCSSSMJ_7V7):
        w = KinematicWorld(quiet_t1, field=field)
        # Robot walks straight at the sideline with the ball in front of it.
        w.reset(0, ball=(0.0, field.half_width - 2.0), robot=(0.0, field.half_width - 2.5, math.pi / 2))
        for _ in range(int(30 / w.dt)):
            s = w.step(Skill.FORWARD_WALK)
            assert abs(s.robot.y) <= field.half_width + field.border + 1e-9
            assert abs(s.ball[1]) <= field.half_width - quiet_t1.radius_m + 1e-9
        assert s.robot.y == pytest.approx(field.half_width + field.border)
        assert s.ball[1] == pytest.approx(field.half_width - quiet_t1.radius_m)


def test_ball_is_pushed_and_rolls_with_friction(quiet_t1):
    prof = quiet_t1
    w = KinematicWorld(prof)
    w.reset(0, ball=(1.0, 0.0), robot=(0.0, 0.0, 0.0))
    contact = prof.robot_radius_m + prof.radius_m
    s = walk(w, Skill.FORWARD_WALK, 4.0)
    assert s.ball[0] > 1.3  # pushed ahead
    assert abs(s.ball[1]) < 1e-9  # straight ahead
    assert s.ball[0] - s.robot.x >= contact - 1e-9  # never inside the robot
    # Stop walking (turn in place, after the ramp down): the ball rolls on, slows down with the profile's
    # deceleration, and stops.
    walk(w, Skill.TURN_LEFT, prof.ramp_down_s)
    positions = [walk(w, Skill.TURN_LEFT, 0.02).ball[0] for _ in range(200)]
    steps = [b - a for a, b in zip(positions, positions[1:], strict=False)]
    assert steps[0] > 0
    assert all(b <= a + 1e-12 for a, b in zip(steps, steps[1:], strict=False))
    assert steps[-1] == 0.0
    # Speed lost per cycle = deceleration * dt while rolling.
    rolling = [d for d in steps if d > 0]
    assert (rolling[0] - rolling[1]) / w.dt == pytest.approx(prof.deceleration_m_s2 * w.dt, rel=1e-6)


def test_ball_beside_the_path_is_not_touched(quiet_t1):
    w = KinematicWorld(quiet_t1)
    w.reset(0, ball=(2.0, 0.5), robot=(0.0, 0.0, 0.0))
    s = walk(w, Skill.FORWARD_WALK, 10.0)
    assert s.ball == (2.0, 0.5)


@pytest.mark.parametrize("bearing,seen", [(59.5, True), (-59.5, True), (60.5, False), (-60.5, False),
                                          (0.0, True), (180.0, False)])
def test_vision_cone_edges(quiet_t1, bearing, seen):
    w = KinematicWorld(quiet_t1)
    a = math.radians(bearing + 20.0)
    robot = (0.0, 0.0, math.radians(20.0))
    s = w.reset(0, ball=(3.0 * math.cos(a), 3.0 * math.sin(a)), robot=robot)
    assert s.ball_seen is seen
    assert s.ball_seen_cycle == (0 if seen else -1)


def test_vision_every_second_cycle_and_last_seen_kept(quiet_t1):
    w = KinematicWorld(quiet_t1)
    w.reset(0, ball=(3.0, 0.0), robot=(0.0, 0.0, 0.0))
    seen = [w.step(Skill.TURN_LEFT).ball_seen for _ in range(20)]
    assert seen[:10] == [False, True] * 5  # cycles 1..10: vision on even cycles
    # Turn away from the ball, then let the ball be moved by hand: the world model keeps the last sighting.
    s = walk(w, Skill.TURN_LEFT, 8.0)
    assert not s.ball_seen and s.cycle - s.ball_seen_cycle > 2
    last = s.seen_ball
    w._bx, w._by = 4.0, -4.0  # the referee moves the ball behind the robot's back (test-only poke)
    s = walk(w, Skill.TURN_LEFT, 0.1)
    assert s.seen_ball == last and s.ball == (4.0, -4.0)


def test_vision_noise_and_world_model_differ_from_truth():
    prof = load_profile("nao2012")
    w = KinematicWorld(prof)
    w.reset(3, ball=(3.0, 0.5), robot=(0.0, 0.0, 0.0))
    s = walk(w, Skill.FORWARD_WALK, 3.0)
    assert s.seen_ball != s.ball and math.dist(s.seen_ball, s.ball) < 0.3
    assert s.believed != s.robot and math.dist(s.believed[:2], s.robot[:2]) < 0.5


def test_fall_and_get_up_timing():
    prof = quiet_profile(switch_fall_prob=1.0, reversal_factor=1.0, get_up_s=2.0)
    w = KinematicWorld(prof)
    w.reset(0, ball=FAR_BALL, robot=(0.0, 0.0, 0.0))
    walk(w, Skill.FORWARD_WALK, 2.0)
    s = w.step(Skill.BACKWARD_WALK)  # abrupt switch at full speed: falls (probability 1)
    assert s.fallen and s.falls == 1 and s.skill is None
    pose = s.robot
    lying = [s]
    while True:
        s = w.step(Skill.LEFT_WALK)  # ignored while lying / getting up
        if not s.fallen:
            break
        lying.append(s)
    assert len(lying) == round(2.0 / w.dt)  # fallen (commands ignored) for exactly get_up_s
    assert all(x.robot == pose and x.skill is None for x in lying)
    # Up again: this cycle's command is executed, from a standstill (no switch fall).
    assert s.skill is Skill.LEFT_WALK and s.falls == 1 and s.cycle == lying[0].cycle + len(lying)
    assert s.robot != pose


def _switch_falls(speed_s: float, first: Skill, second: Skill, n: int = 300) -> int:
    prof = load_profile(T1_ESTIMATED).replace(switch_fall_prob=0.2, base_rate_per_min=0.0, ball_contact_fall_per_s=0.0)
    w = KinematicWorld(prof)
    falls = 0
    for seed in range(n):
        w.reset(seed, ball=FAR_BALL, robot=(0.0, 0.0, 0.0))
        walk(w, first, speed_s)
        falls += w.step(second).fallen
    return falls


def test_fall_probability_rises_with_speed_and_reversal():
    at_rest = _switch_falls(0.0, Skill.FORWARD_WALK, Skill.BACKWARD_WALK)
    slow = _switch_falls(0.2, Skill.FORWARD_WALK, Skill.BACKWARD_WALK)
    full_turn = _switch_falls(2.0, Skill.FORWARD_WALK, Skill.TURN_LEFT)
    full_reverse = _switch_falls(2.0, Skill.FORWARD_WALK, Skill.BACKWARD_WALK)
    assert at_rest == 0
    assert slow < full_turn < full_reverse
    # Expected rates: 0.2 * (1/3)^2 * 3 ~ 0.067, 0.2, 0.6 (300 trials each).
    assert 30 < full_turn < 90 and 150 < full_reverse < 210


def test_walking_into_the_ball_raises_falls():
    prof = quiet_profile(ball_contact_fall_per_s=2.0)
    w = KinematicWorld(prof)
    into = beside = 0
    for seed in range(40):
        w.reset(seed, ball=(0.5, 0.0), robot=(0.0, 0.0, 0.0))
        into += walk(w, Skill.FORWARD_WALK, 3.0).falls
        w.reset(seed, ball=(0.5, 1.0), robot=(0.0, 0.0, 0.0))
        beside += walk(w, Skill.FORWARD_WALK, 3.0).falls
    assert beside == 0 and into > 10


def test_determinism_same_seed_same_states():
    def run(seed):
        w = KinematicWorld("nao2012")
        states = [w.reset(seed)]
        for i in range(600):
            states.append(w.step(Skill((i // 37) % 6)))
        return states

    assert run(5) == run(5)
    assert run(5) != run(6)


def test_bad_inputs():
    w = KinematicWorld()
    with pytest.raises(RuntimeError):
        w.step(0)
    w.reset(0)
    with pytest.raises(SoccerdecideError, match=r"^unknown skill 7 \(expected 0-5"):
        w.step(7)
    with pytest.raises(SoccerdecideError, match=r"^ball \(20, 0\) is off the simspark field"):
        w.reset(0, ball=(20.0, 0.0))


def test_rolling_ball_bounces_off_a_standing_robot(quiet_t1):
    w = KinematicWorld(quiet_t1)
    w.reset(0, ball=(2.0, 0.0), robot=(0.0, 0.0, 0.0))
    w._bvx = -2.0  # test-only: the ball rolls towards the robot
    contact = quiet_t1.robot_radius_m + quiet_t1.radius_m
    xs = [w.step(Skill.TURN_LEFT).ball[0] for _ in range(150)]
    assert min(xs) >= contact - 1e-9  # never inside the robot
    assert xs[-1] > min(xs) + 0.01  # bounced back


def test_a_thrown_ball_rolls_from_the_next_cycle_and_slows_down():
    """`throw_ball` is part of the world interface (the Trainer's thrown drop uses it)."""
    w = KinematicWorld()
    w.reset(0, ball=(0.0, 5.0), robot=(-10.0, -5.0, 0.0))
    w.throw_ball(2.0, 0.0)
    xs = [w.step(Skill.TURN_LEFT).ball[0] for _ in range(30)]  # turning on the spot, far from the ball
    steps = [b - a for a, b in zip([0.0, *xs], xs, strict=False)]
    assert steps[0] > 0.0 and all(s >= 0.0 for s in steps) and steps[-1] < steps[0]
    assert w.state.ball[1] == pytest.approx(5.0)
