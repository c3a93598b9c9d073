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


def test_presses_come_a_reaction_time_apart():
    world = KinematicWorld("t1")
    op = make_controller("regular")
    res = run_episode(world, op, 11, keep_trace=True)
    change_cycles = [st.cycle for (st, sk), (_, prev) in zip(res.trace[1:], res.trace, strict=False) if sk is not prev]
    assert change_cycles
    gaps = [b - a for a, b in zip(change_cycles, change_cycles[1:], strict=False)]
    assert min(gaps) >= round(0.1 / world.dt)  # no human presses two keys within 0.1 s
    drawn = op.stats.reaction_s
    assert drawn and min(drawn) >= 0.1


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
    off = math.radians(prof.precision.walk_cone_deg + prof.precision.hysteresis_deg / 2)  # between the thresholds
    st = _state(0.0, 0.0, off, (5.0, 0.0))
    assert plan_skill(st, SIMSPARK_2012, goal, prof, Skill.FORWARD_WALK) is Skill.FORWARD_WALK
    assert plan_skill(st, SIMSPARK_2012, goal, prof, Skill.TURN_RIGHT) is Skill.TURN_RIGHT


def test_slips_hit_a_neighbouring_key_at_the_profile_rate():
    from soccerdecide.humanoid.operators import NEIGHBOUR_KEYS

    base = OPERATOR_PROFILES["expert"]
    world = KinematicWorld("t1")
    st = world.reset(0, ball=(5.0, 0.0), robot=(0.0, 0.0, 0.0))
    sloppy = ScriptedOperator(replace(base, slip_prob=1.0))
    sloppy.reset(0, world.field)
    first = sloppy.act(st)
    assert first in NEIGHBOUR_KEYS[Skill.FORWARD_WALK]  # the planner says walk; W's neighbours were hit
    careful = ScriptedOperator(replace(base, slip_prob=0.0))
    careful.reset(0, world.field)
    assert careful.act(st) is Skill.FORWARD_WALK
    res = run_episode(world, ScriptedOperator(replace(base, slip_prob=0.3)), 5, timeout_s=60)
    assert res.action_changes > 0
    op = ScriptedOperator(replace(base, slip_prob=0.3))
    run_episode(world, op, 5, timeout_s=60)
    assert 0 < op.stats.slips < op.stats.presses  # some presses slipped, and were corrected


def test_people_press_stop_only_while_collecting():
    world = KinematicWorld("t1")
    collecting = ScriptedOperator("regular", pauses=True)
    run_episode(world, collecting, 3)
    in_trial = ScriptedOperator("regular", pauses=False)
    run_episode(world, in_trial, 3)
    assert collecting.stats.stops > 0 and in_trial.stats.stops == 0
    assert in_trial.stats.hesitations > 0  # hesitation is not STOP: it happens in trials too


def test_operator_statistics_are_deterministic_per_seed():
    world = KinematicWorld("t1")

    def run(name, seed):
        op = make_controller(name)
        res = run_episode(world, op, seed, keep_trace=True)
        return [int(s) for _, s in res.trace], op.stats

    a, sa = run("footballer", 42)
    b, sb = run("footballer", 42)
    c, _ = run("footballer", 43)
    assert a == b and sa == sb
    assert a != c


@pytest.mark.slow
def test_experts_fastest_regular_person_slowest():
    from soccerdecide.experiments.humanoid_experiment import summarise_trials
    from soccerdecide.humanoid.trials import OperatorSpec, run_trials

    out = run_trials([OperatorSpec(n) for n in ("expert", "footballer", "regular")], 60, seed=7, jobs=2)
    end = {n: summarise_trials(o.results)["end_time"]["mean"] for n, o in out.items()}
    assert end["expert"] < end["footballer"] < end["regular"]
    assert all(summarise_trials(o.results)["successes"] >= 55 for o in out.values())


def test_naive_controller_turns_in_place_then_walks_and_gets_there():
    world = KinematicWorld("t1")
    naive = NaiveController()
    res = run_episode(world, naive, 0, ball=(4.0, 0.0), robot=(0.0, 0.0, math.pi / 2), keep_trace=True,
                      timeout_s=60)
    skills = [sk for _, sk in res.trace]
    first_walk = skills.index(Skill.FORWARD_WALK)
    assert set(skills[:first_walk]) == {Skill.TURN_RIGHT}  # turns in place first
    start_heading = res.trace[first_walk][0].robot.theta
    assert abs(start_heading) < math.radians(10)  # ... until it faces the way to go
    assert res.success  # and it ends behind the ball facing the goal


@pytest.mark.slow
def test_naive_controller_reaches_the_target_on_most_placements():
    from soccerdecide.humanoid.trials import OperatorSpec, run_trials

    out = run_trials([OperatorSpec("naive")], 40, seed=0, jobs=2)["naive"]
    assert sum(r.metrics.success for r in out.results) >= 36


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
