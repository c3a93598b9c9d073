"""The engine as a humanoid controller: world-model features in, one engine decision per cycle."""

import math

import numpy as np
import pytest

from soccerdecide.engine.humanoid import EngineController, EngineSpec, load_humanoid_engine
from soccerdecide.errors import ModelFileError
from soccerdecide.humanoid.collect import CollectConfig, collect
from soccerdecide.humanoid.features import FEATURE_NAMES, features_from_pose
from soccerdecide.humanoid.field import SIMSPARK_2012
from soccerdecide.humanoid.skills import SKILL_NAMES, Skill
from soccerdecide.humanoid.trials import TrialThresholds, run_trial, trial_placements
from soccerdecide.humanoid.world import Pose, State
from soccerdecide.humanoid.worlds import make_world
from soccerdecide.learn.kinds import make_learner, save_model


@pytest.fixture(scope="module")
def c45_file(tmp_path_factory):
    from soccerdecide.data.io import read_dataset

    d = tmp_path_factory.mktemp("ctl")
    collect(CollectConfig(rows=4000, seed=2), d / "rows.parquet")
    ds = read_dataset(d / "rows.parquet")
    model = make_learner("c45", 0, 6).fit(ds.X, ds.y)
    return save_model("c45", model, d / "c45.json", feature_names=FEATURE_NAMES, label_names=SKILL_NAMES,
                      domain="humanoid"), model


def _state(robot, believed, ball, seen_ball):
    return State(cycle=0, time_s=0.0, robot=Pose(*robot), ball=ball, fallen=False, falls=0, skill=None,
                 believed=Pose(*believed), seen_ball=seen_ball, ball_seen=True, ball_seen_cycle=0)


def test_controller_asks_the_model_with_world_model_features(c45_file):
    path, model = c45_file
    ctl = EngineController(load_humanoid_engine(path))
    assert (ctl.name, ctl.label) == ("c45_engine", "C4.5 engine")
    ctl.reset(0, SIMSPARK_2012)
    rng = np.random.default_rng(0)
    for _ in range(50):
        believed = (rng.uniform(-14, 14), rng.uniform(-9, 9), rng.uniform(-math.pi, math.pi))
        seen = (rng.uniform(-14, 14), rng.uniform(-9, 9))
        # ground truth far from the belief: the decision must follow the belief only
        state = _state((0.0, 0.0, 0.0), believed, (1.0, 1.0), seen)
        expect = model.predict(np.array([features_from_pose(Pose(*believed), seen, SIMSPARK_2012.opp_goal)]))[0]
        assert ctl.act(state) is Skill(int(expect))


def test_engine_decides_every_cycle_of_a_trial(c45_file):
    path, _ = c45_file
    spec = EngineSpec.from_file(path)
    ctl = spec.build()
    (seed, placement), = trial_placements(1, seed=9)
    metrics, traj = run_trial(make_world("kinematic"), ctl, seed, placement, TrialThresholds(timeout_s=20.0))
    assert ctl.latencies_ns().size == metrics.cycles - 1  # one decision per cycle, none on the final state
    assert set(np.unique(traj.skill[:-1])) <= set(range(6))


def test_a_model_of_another_domain_is_refused_in_one_line(tmp_path):
    from sklearn.datasets import load_iris

    X, y = load_iris(return_X_y=True)
    m = make_learner("c45", 0, 3).fit(X, y)
    path = save_model("c45", m, tmp_path / "iris.json", feature_names=["a", "b", "c", "d"],
                      label_names=["x", "y", "z"], domain="flowers")
    with pytest.raises(ModelFileError) as exc:
        EngineSpec.from_file(path)
    assert str(exc.value) == f"{path}: model is for the 'flowers' domain, not 'humanoid'"


def test_a_confirm_option_reaches_the_controller_and_its_config(c45_file):
    """`Consistency(hold, period, confirm)` drives the controller: the model is consulted on the filter's
    schedule only, and the engine config stores confirm where it differs from the period."""
    from soccerdecide.engine.consistency import Consistency

    path, _ = c45_file
    spec = EngineSpec.from_file(path, consistency=Consistency(hold=2, period=25, confirm=5))
    assert spec.engine_config() == {"hold": 2, "period": 25, "confirm": 5, "features": "seed"}
    assert EngineSpec.from_file(path, consistency=Consistency(2, 25)).engine_config() == {
        "hold": 2, "period": 25, "features": "seed"}
    ctl = spec.build()
    (seed, placement), = trial_placements(1, seed=9)
    metrics, _ = run_trial(make_world("kinematic"), ctl, seed, placement, TrialThresholds(timeout_s=20.0))
    consulted = ctl.latencies_ns().size
    assert ctl._filter.consultations == consulted
    assert (metrics.cycles - 1) / 25 <= consulted <= (metrics.cycles - 1) / 5 + 1
