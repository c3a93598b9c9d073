"""Scripted operators and the naive controller: they reach behind the ball, and behave like people."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.episode import run_episode
from soccerdecide.humanoid.field import SIMSPARK_2012
from soccerdecide.humanoid.kinematic import KinematicWorld
from soccerdecide.humanoid.operators import (
    OPERATOR_PROFILES,
    NaiveController,
    ScriptedOperator,
    make_controller,
    plan_skill,
)
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import Pose, State


def test_expert_reaches_behind_the_ball_in_95_percent_of_100_placements():
    world = KinematicWorld("t1")
    expert = make_controller("expert")
    results = [run_episode(world, expert, seed, timeout_s=120.0) for seed in range(100)]
    assert sum(r.success for r in results) >= 95
    goal = BehindBallGoal()
    for r in results:
        if r.success:  # the referee's test holds at the end, from ground truth
            assert goal.reached(r.final, world.field)
            assert r.time_s <= 120.0


@pytest.mark.parametrize("name", ["footballer", "regular"])
def test_other_operators_reach_too_and_are_slower(name):
    world = KinematicWorld("t1")
    seeds = range(30)
    expert = [run_episode(world, make_controller("expert"), s) for s in seeds]
    other = [run_episode(world, make_controller(name), s) for s in seeds]
    assert sum(r.success for r in other) >= 27
    assert sum(r.time_s for r in other) > sum(r.time_s for r in expert)


def test_labels_say_simulated():
    for name, prof in OPERATOR_PROFILES.items():
        assert prof.label.endswith("(simulated)") and make_controller(name).label == prof.label
    assert make_controller("naive").label == "naive turn-then-walk"
    with pytest.raises(SoccerdecideError, match=r"^unknown operator 'pro' \(expected one of: expert, footballer, "
                                                r"regular, naive\)$"):
        make_controller("pro")


def test_decisions_only_every_reaction_interval():
    world = KinematicWorld("t1")
    op = make_controller("regular")
    res = run_episode(world, op, 11, keep_trace=True)
    lo = OPERATOR_PROFILES["regular"].reaction_s[0]
    change_cycles = [st.cycle for (st, sk), (_, prev) in zip(res.trace[1:], res.trace, strict=False) if sk is not prev]
    assert change_cycles
    gaps = [b - a for a, b in zip(change_cycles, change_cycles[1:], strict=False)]
    assert min(gaps) >= round(lo / world.dt)


def _state(x, y, th, ball) -> State:
    pose = Pose(x, y, th)
    return State(0, 0.0, pose, ball, False, 0, None, pose, ball, True, 0)


def test_planner_geometry():
    prof = OPERATOR_PROFILES["expert"]
    goal = BehindBallGoal()
    f = SIMSPARK_2012
    # Far behind the ball, facing it and the goal: walk.
    assert plan_skill(_state(0, 0, 0.0, (5.0, 0.0)), f, goal, prof, None) is Skill.FORWARD_WALK
    # Target to the left: turn left; to the right: turn right.
    assert plan_skill(_state(0, 0, -math.pi / 2, (5.0, 0.0)), f, goal, prof, None) is Skill.TURN_LEFT
    assert plan_skill(_state(0, 0, math.pi / 2, (5.0, 0.0)), f, goal, prof, None) is Skill.TURN_RIGHT
    # In front of the ball (goal side), facing the ball: do not walk through the ball, go round it.
    st = _state(7.0, 0.0, math.pi, (5.0, 0.0))
    assert plan_skill(st, f, goal, prof, None) in (Skill.TURN_LEFT, Skill.TURN_RIGHT)
    # Near the target facing the goal but 0.2 m too far left: step right; too far forward: step back.
    tx, ty = goal.target((5.0, 0.0), f)
    assert plan_skill(_state(tx, ty + 0.2, 0.0, (5.0, 0.0)), f, goal, prof, None) is Skill.RIGHT_WALK
    assert plan_skill(_state(tx, ty - 0.2, 0.0, (5.0, 0.0)), f, goal, prof, None) is Skill.LEFT_WALK
    assert plan_skill(_state(tx + 0.15, ty, 0.0, (5.0, 0.0)), f, goal, prof, None) is Skill.BACKWARD_WALK


def test_hysteresis_keeps_walking_slightly_off_heading():
    prof = OPERATOR_PROFILES["expert"]
    goal = BehindBallGoal()
    off = math.radians(prof.walk_cone_deg + prof.hysteresis_deg / 2)  # between the two thresholds
    st = _state(0.0, 0.0, off, (5.0, 0.0))
    assert plan_skill(st, SIMSPARK_2012, goal, prof, Skill.FORWARD_WALK) is Skill.FORWARD_WALK
    assert plan_skill(st, SIMSPARK_2012, goal, prof, Skill.TURN_RIGHT) is Skill.TURN_RIGHT


def test_mistakes_happen_at_the_profile_rate():
    base = OPERATOR_PROFILES["expert"]
    world = KinematicWorld("t1")
    st = world.reset(0, ball=(5.0, 0.0), robot=(0.0, 0.0, 0.0))
    sloppy = ScriptedOperator(replace(base, mistake_prob=1.0, reaction_s=(0.02, 0.02)))
    sloppy.reset(0, world.field)
    choices = [sloppy.act(replace(st, cycle=i)) for i in range(200)]
    assert Skill.FORWARD_WALK not in choices  # the planner says walk; a mistake is always another skill
    careful = ScriptedOperator(replace(base, mistake_prob=0.0, reaction_s=(0.02, 0.02)))
    careful.reset(0, world.field)
    assert {careful.act(replace(st, cycle=i)) for i in range(200)} == {Skill.FORWARD_WALK}


def test_naive_controller_turns_then_walks():
    world = KinematicWorld("t1")
    naive = NaiveController()
    res = run_episode(world, naive, 0, ball=(4.0, 0.0), robot=(0.0, 0.0, math.pi / 2), keep_trace=True,
                      timeout_s=30)
    skills = [sk for _, sk in res.trace]
    first_walk = skills.index(Skill.FORWARD_WALK)
    assert set(skills[:first_walk]) == {Skill.TURN_RIGHT}
    at_ball = [st for st, _ in res.trace if math.dist(st.robot[:2], st.ball) <= naive.reach_radius]
    assert at_ball  # gets to the ball
    gx, gy = world.field.opp_goal
    facing = [abs(math.remainder(math.atan2(gy - st.robot.y, gx - st.robot.x) - st.robot.theta, 2 * math.pi))
              for st in at_ball]
    assert min(facing) <= math.radians(2 * naive.facing_tolerance_deg)  # turns to face the goal there


def test_operator_is_deterministic():
    world = KinematicWorld("t1")
    a = run_episode(world, make_controller("footballer"), 42, keep_trace=True)
    b = run_episode(world, make_controller("footballer"), 42, keep_trace=True)
    assert [s for _, s in a.trace] == [s for _, s in b.trace] and a.final == b.final


def test_feature_controller_drives_from_the_world_model():
    from soccerdecide.humanoid.operators import FeatureController

    seen = []

    def decide(x):
        seen.append(x.copy())
        # A two-rule "model": turn towards the ball when it is off the heading, else walk.
        if abs(x[1]) > 15.0:
            return 1 if x[1] > 0 else 2
        return 0

    world = KinematicWorld("t1")
    ctrl = FeatureController(decide, name="rules", label="two rules")
    res = run_episode(world, ctrl, 3, ball=(4.0, 2.0), robot=(0.0, 0.0, math.pi), timeout_s=30, keep_trace=True)
    assert seen[0].shape == (8,) and seen[0].dtype == np.float64
    start_d = math.dist(res.start.robot[:2], res.start.ball)
    assert math.dist(res.final.robot[:2], res.final.ball) < start_d - 1.0  # it gets closer
    assert {sk for _, sk in res.trace} == {Skill.FORWARD_WALK, Skill.TURN_RIGHT}  # ball starts on its right
    # The controller only ever saw the world model: the first observation is the start's features.
    from soccerdecide.humanoid.features import features_from_state

    assert tuple(seen[0]) == features_from_state(res.start, world.field)
    bad = FeatureController(lambda x: 9)
    bad.reset(0, world.field)
    with pytest.raises(SoccerdecideError, match="^unknown skill 9 "):
        bad.act(res.start)
