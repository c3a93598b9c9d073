"""Trial protocol: metrics on hand-built trajectories, placements, and the runner (serial = parallel)."""

import math

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.episode import run_episode
from soccerdecide.humanoid.field import SIMSPARK_2012
from soccerdecide.humanoid.operators import make_controller
from soccerdecide.humanoid.placements import draw_placement
from soccerdecide.humanoid.trials import (
    OperatorSpec,
    Trajectory,
    TrialThresholds,
    WorldSpec,
    run_trial,
    run_trials,
    trial_metrics,
    trial_placements,
    trial_seed,
)
from soccerdecide.humanoid.worlds import make_world

GOAL = (15.0, 0.0)
BALL = (5.0, 0.0)


def traj(poses, skills, fallen=None, falls=None, ball=BALL, dt=1.0):
    n = len(poses)
    return Trajectory(time_s=np.arange(n) * dt + 7.0,  # times are taken relative to the first cycle
                      pose=poses, ball=[ball] * n, skill=skills,
                      fallen=fallen if fallen is not None else [False] * n,
                      falls=falls if falls is not None else [0] * n)


def test_hand_built_approach_from_the_side_then_behind_the_ball():
    poses = [(5, -3, math.pi / 2), (5, -2, math.pi / 2), (5, -1, math.pi / 2),
             (5, -0.5, math.pi / 2),  # t=3: distance 0.5 = reach radius
             (4.65, -0.3, 0.0),  # t=4: at the ball (0.46 m), straight 40.6 - 1.7 deg
             (4.7, 0.0, 0.0),  # t=5: the point 0.3 m behind the ball, facing the goal
             (4.7, 0.0, 0.0)]
    m = trial_metrics(traj(poses, [0, 0, 1, 1, 3, 1, -1]), GOAL)
    assert m.time_dis == 3.0
    assert m.angle == pytest.approx(90.0 - math.degrees(math.atan2(0.5, 10.0)))
    assert m.time_total == 5.0
    assert m.success and m.end_time == 5.0
    assert m.action_changes == 3  # 0 -> 1 -> 3 -> 1
    assert m.falls == 0 and m.cycles == 7


def test_action_changes_count_every_switch_of_the_commanded_skill():
    poses = [(0.0, 0.0, 0.0)] * 6
    assert trial_metrics(traj(poses, [0, 0, 1, 1, 1, -1]), GOAL).action_changes == 1
    assert trial_metrics(traj(poses, [0, 1, 0, 1, 0, 1]), GOAL).action_changes == 5
    # cycles without a command (-1) are skipped: the same skill before and after is no change
    assert trial_metrics(traj(poses, [2, -1, -1, 2, 2, -1]), GOAL).action_changes == 0
    assert trial_metrics(traj(poses, [-1] * 6), GOAL).action_changes == 0


def test_never_reaching_the_ball_gives_nan_and_the_last_time():
    poses = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)]
    m = trial_metrics(traj(poses, [0, 0, -1], dt=0.5), GOAL)
    assert math.isnan(m.time_dis) and math.isnan(m.angle) and math.isnan(m.time_total)
    assert not m.success and m.end_time == 1.0


def test_fallen_robot_neither_completes_nor_succeeds_and_falls_are_counted():
    poses = [(4.0, 0.0, 0.0), (4.7, 0.0, 0.0), (4.7, 0.0, 0.0), (4.7, 0.0, 0.0)]
    m = trial_metrics(traj(poses, [0, 0, 0, -1], fallen=[False, True, True, False], falls=[2, 3, 3, 3]), GOAL)
    assert m.time_dis == 1.0 and m.angle == 0.0  # reaching counts even while lying
    assert m.time_total == 3.0 and m.end_time == 3.0 and m.success  # standing again at t=3
    assert m.falls == 1  # falls during the trial, not the count before it


def test_success_needs_facing_the_goal_and_thresholds_matter():
    poses = [(4.7, 0.0, math.pi)]  # at the target, back to the goal
    m = trial_metrics(traj(poses, [-1]), GOAL)
    assert not m.success and m.time_total == 0.0
    wide = TrialThresholds(reach_radius=0.2)
    m = trial_metrics(traj([(4.65, -0.3, 0.0)], [-1]), GOAL, wide)
    assert math.isnan(m.time_dis)  # 0.46 m away: outside a 0.2 m reach radius
    loose = TrialThresholds(straight_tolerance_deg=40.0)
    assert trial_metrics(traj([(4.65, -0.3, 0.0)], [-1]), GOAL, loose).time_total == 0.0


def test_thresholds_and_trajectories_refuse_bad_input():
    with pytest.raises(SoccerdecideError, match=r"^trial threshold reach_radius must be a positive number \(got -1\)$"):
        TrialThresholds(reach_radius=-1)
    with pytest.raises(SoccerdecideError, match="^a trajectory needs at least one cycle$"):
        Trajectory([], np.zeros((0, 3)), np.zeros((0, 2)), [], [], [])
    with pytest.raises(SoccerdecideError, match=r"^the number of trials must be at least 1 \(got 0\)$"):
        trial_placements(0)


def test_placements_are_one_fixed_list_per_seed():
    a = trial_placements(5, seed=3)
    assert a == trial_placements(5, seed=3)
    assert a[:3] == trial_placements(3, seed=3)  # a longer run starts with the same placements
    assert a != trial_placements(5, seed=4)
    s, p = a[2]
    assert s == trial_seed(3, 2) and p == draw_placement(s, SIMSPARK_2012)


def test_metrics_of_a_real_trial_agree_with_the_episode_runner():
    world = make_world("kinematic")
    th = TrialThresholds()
    for (seed, placement), name in zip(trial_placements(3, seed=1), ("expert", "regular", "naive"), strict=True):
        metrics, tr = run_trial(world, make_controller(name), seed, placement, th)
        res = run_episode(world, make_controller(name), seed, ball=placement.ball, robot=placement.robot,
                          goal=th.goal, timeout_s=th.timeout_s)
        assert metrics.success == res.success
        assert metrics.action_changes == res.action_changes and metrics.falls == res.falls
        assert metrics.cycles == res.cycles + 1 and len(tr) == res.cycles + 1
        assert tr.pose[0] == pytest.approx(placement.robot)
        if res.success:
            assert metrics.end_time == pytest.approx(res.time_s)
            assert metrics.time_dis <= metrics.end_time  # standing behind the ball means at the ball
            # the referee's 0.2 m / 15 deg success test does not imply |straight| <= 15 deg: time_total may be NaN
            assert math.isnan(metrics.time_total) or metrics.time_dis <= metrics.time_total


def test_an_episode_trace_gives_the_same_metrics_as_the_trial_runner():
    world = make_world("kinematic")
    th = TrialThresholds(timeout_s=60.0)
    (seed, placement), = trial_placements(1, seed=8)
    metrics, _ = run_trial(world, make_controller("footballer"), seed, placement, th)
    res = run_episode(world, make_controller("footballer"), seed, ball=placement.ball, robot=placement.robot,
                      goal=th.goal, timeout_s=th.timeout_s, keep_trace=True)
    assert trial_metrics(Trajectory.from_episode(res.trace, res.final), world.field.opp_goal, th) == metrics


@pytest.mark.slow
def test_parallel_runs_give_the_serial_results():
    specs = [OperatorSpec("footballer"), OperatorSpec("naive")]
    kw = {"world": WorldSpec(), "thresholds": TrialThresholds(timeout_s=30.0), "keep_trajectories": 2}
    serial = run_trials(specs, 7, seed=5, jobs=1, **kw)
    parallel = run_trials(specs, 7, seed=5, jobs=2, **kw)
    for name in ("footballer", "naive"):
        assert [repr(r.row()) for r in serial[name].results] == [repr(r.row()) for r in parallel[name].results]
        assert [r.trial for r in serial[name].results] == list(range(7))
        kept = [r.trajectory is not None for r in parallel[name].results]
        assert kept == [True, True] + [False] * 5


def test_controller_names_must_be_unique():
    with pytest.raises(SoccerdecideError, match="controller names must be unique"):
        run_trials([OperatorSpec("expert"), OperatorSpec("expert")], 1)
