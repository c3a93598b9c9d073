"""The mujoco world in-process: each skill moves the T1 its own way, falls are caught, vision is kept."""

from __future__ import annotations

import math

import pytest

from soccerdecide.humanoid.calibrate import run_track
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import HumanoidWorld

pytestmark = pytest.mark.slow

FAR_BALL = (20.0, 14.0)


def _run(world, skill: Skill, seconds: float, robot=(0.0, 0.0, 0.0)):
    start = world.reset(0, ball=FAR_BALL, robot=robot)
    return run_track(world, [skill] * round(seconds / world.dt), start), world.state


def test_is_a_humanoid_world(world) -> None:
    assert isinstance(world, HumanoidWorld)
    info = world.info()
    assert info["world"] == "mujoco" and info["mode"] == "in-process" and info["rcsssmj"] == "0.2.1"
    assert world.field.name == "rcsssmj"


def test_reset_places_robot_and_ball(world) -> None:
    s = world.reset(3, ball=(2.0, -1.0), robot=(-1.0, 2.0, math.radians(45)))
    assert s.cycle == 0 and s.time_s == 0.0 and not s.fallen and s.falls == 0 and s.skill is None
    assert s.robot.x == pytest.approx(-1.0, abs=0.1) and s.robot.y == pytest.approx(2.0, abs=0.1)
    assert math.degrees(s.robot.theta) == pytest.approx(45, abs=5)
    assert s.ball == pytest.approx((2.0, -1.0), abs=0.02)
    assert s.believed == s.robot


def test_forward_walk_10s_covers_2_5_m_without_a_fall(world) -> None:
    tr, s = _run(world, Skill.FORWARD_WALK, 10.0)
    assert tr.fwd[-1] >= 2.5
    assert s.falls == 0 and not s.fallen
    assert abs(math.degrees(tr.yaw[-1])) < 10.0  # the heading hold keeps it straight
    assert abs(tr.side[-1]) < 0.5


@pytest.mark.parametrize(
    "skill,axis,sign,least",
    [
        (Skill.TURN_LEFT, "yaw", +1, math.radians(60)),
        (Skill.TURN_RIGHT, "yaw", -1, math.radians(60)),
        (Skill.LEFT_WALK, "side", +1, 0.35),
        (Skill.RIGHT_WALK, "side", -1, 0.35),
        (Skill.BACKWARD_WALK, "fwd", -1, 0.6),
    ],
)
def test_each_skill_moves_in_its_own_direction(world, skill: Skill, axis: str, sign: int, least: float) -> None:
    tr, s = _run(world, skill, 5.0, robot=(0.0, 0.0, 1.0))
    main = {"fwd": tr.fwd, "side": tr.side, "yaw": tr.yaw}
    assert sign * main[axis][-1] >= least, f"{skill.name}: {axis} {main[axis][-1]:.2f}"
    for other in {"fwd", "side"} - {axis}:
        assert abs(main[other][-1]) < 0.5 * (least if axis != "yaw" else 1.0)
    if axis != "yaw":
        assert abs(math.degrees(tr.yaw[-1])) < 10.0
    assert s.falls == 0
    assert s.skill is skill


def test_a_fall_is_detected_counted_and_recovered(world) -> None:
    world.reset(0, ball=FAR_BALL, robot=(0.0, 0.0, 0.0))
    world.step(Skill.FORWARD_WALK)
    # The trainer lays the robot on its back (in-process access to the simulator).
    world._link.sim.request_place_player(1, world.settings.team, (0.0, 0.0, 0.3), (0.7071, 0.0, 0.7071, 0.0))
    states = [world.step(Skill.FORWARD_WALK) for _ in range(10)]
    assert any(s.fallen for s in states)
    fallen_at = next(s for s in states if s.fallen)
    assert fallen_at.falls == 1 and fallen_at.skill is None
    getup = round(world.settings.getup_s / world.dt)
    more = [world.step(Skill.FORWARD_WALK) for _ in range(getup + 5)]
    n_fallen = sum(s.fallen for s in states + more)
    assert n_fallen == getup  # commands are ignored for exactly the get-up time
    last = more[-1]
    assert not last.fallen and last.falls == 1 and last.skill is Skill.FORWARD_WALK
    assert world.perception.pos[2] > 0.5  # standing again


def test_ball_is_seen_in_view_and_kept_out_of_view(world) -> None:
    s = world.reset(0, ball=(2.0, 0.3), robot=(0.0, 0.0, 0.0))
    states = [s] + [world.step(Skill.TURN_LEFT) for _ in range(6)]
    seen = [x for x in states if x.ball_seen]
    assert seen, "the ball 2 m ahead must be seen"
    for x in seen:
        assert math.dist(x.seen_ball, x.ball) < 0.05
        assert x.ball_seen_cycle == x.cycle
    # Turn away until the ball is behind: the estimate stays where it was last seen.
    for _ in range(round(6.0 / world.dt)):
        s = world.step(Skill.TURN_LEFT)
    bearing = math.degrees(math.atan2(s.ball[1] - s.robot.y, s.ball[0] - s.robot.x) - s.robot.theta)
    bearing = (bearing + 180) % 360 - 180
    assert abs(bearing) > 70, bearing
    assert not s.ball_seen and s.ball_seen_cycle < s.cycle
    assert math.dist(s.seen_ball, (2.0, 0.3)) < 0.1


def test_same_seed_same_states(world) -> None:
    runs = []
    for _ in range(2):
        world.reset(5, ball=FAR_BALL, robot=(1.0, 1.0, 0.5))
        runs.append([world.step(Skill.LEFT_WALK).robot for _ in range(100)])
    assert runs[0] == runs[1]
