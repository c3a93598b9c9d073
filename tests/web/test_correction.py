"""The Trainer's correction mode: a loaded engine drives, the person takes over, Retrain reloads it.

Session level (ticked by hand) and through the app (TestClient on the loopback URL)."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from fastapi.testclient import TestClient

from soccerdecide.data.critical import critical_mask
from soccerdecide.data.io import read_dataset
from soccerdecide.engine.humanoid import DOMAIN, load_humanoid_engine
from soccerdecide.humanoid.collect import CollectConfig, collect
from soccerdecide.humanoid.corrections import read_training_rows
from soccerdecide.humanoid.features import FEATURE_NAMES
from soccerdecide.humanoid.skills import SKILL_NAMES
from soccerdecide.learn.kinds import make_learner, save_model
from soccerdecide.web.session import TrainerError
from soccerdecide.web.trainer_app import create_app

from .helpers import LOCAL, make_session


@pytest.fixture(scope="module")
def model_files(tmp_path_factory):
    """base.csv (3000 expert rows) and model.json (C4.5 on its critical rows)."""
    root = tmp_path_factory.mktemp("model")
    collect(CollectConfig(rows=3000, seed=1), root / "base.csv")
    ds = read_dataset(root / "base.csv")
    mask = critical_mask(ds.y, ds.meta["episode"], 10)
    model = make_learner("c45", 0, 6)
    model.fit(ds.X[mask], ds.y[mask])
    save_model("c45", model, root / "model.json", feature_names=list(FEATURE_NAMES), label_names=list(SKILL_NAMES),
               domain=DOMAIN)
    return root


@pytest.fixture
def session(tmp_path, model_files):
    data = tmp_path / "data"
    data.mkdir()
    for name in ("base.csv", "base.schema.json", "model.json"):
        if (model_files / name).exists():
            shutil.copy(model_files / name, data / name)
    s = make_session(data)
    s.handle({"type": "connect", "operator": "Ann"})
    yield s
    s.close()


def _ticks(s, n):
    for _ in range(n):
        s.tick()


def test_the_engine_drives_the_person_corrects_and_retrain_reloads_it(session, tmp_path):
    s = session
    r = s.handle({"type": "engine_load", "file": "model.json", "data": "base.csv"})
    assert r["kind"] == "c45" and r["round"] == 1 and "current_skill" not in r["text"] and r["text"].strip()
    assert r["base_rows"] == 3000
    s.handle({"type": "drop", "mode": "random", "robot": "random"})
    s.handle({"type": "engine_drive"})
    start = s.world.state.robot
    _ticks(s, 100)
    assert s.world.state.cycle == 100 and s.world.state.robot != start  # the engine moved the robot
    assert s.rows == 0  # engine-driven cycles are not labelled: no rows
    snap = s.snapshot()
    assert snap["engine"]["driver"] == "engine" and snap["engine"]["proposal"] in SKILL_NAMES

    took = s.handle({"type": "action", "skill": "TURN_LEFT"})  # take over
    assert took["took_over"] is True and s.snapshot()["engine"]["driver"] == "person"
    _ticks(s, 30)
    s.handle({"type": "action", "skill": "FORWARD_WALK"})
    _ticks(s, 30)
    assert s.rows >= 50
    s.handle({"type": "engine_drive"})  # hand back
    _ticks(s, 20)
    rows_round1 = s.rows
    assert s.snapshot()["engine"]["corrections"] == rows_round1

    out = s.handle({"type": "retrain"})
    assert out["round"] == 2 and out["correction_rows"] == rows_round1 and out["rows"] > rows_round1
    new_model = s.data_dir / out["model"]
    assert new_model.is_file() and new_model.parent.name == "models"
    assert s.snapshot()["engine"]["model"] == out["model"]
    assert "distance_to_ball" in out["text"] or "theta_to" in out["text"]  # the tree, with the features' names

    s.handle({"type": "action", "skill": "TURN_RIGHT"})  # correct the new engine
    _ticks(s, 20)
    written = s.handle({"type": "disconnect"})["file"]
    ds = read_training_rows(s.data_dir / written)
    rnd = ds.meta["round"]
    assert set(ds.meta["source"].tolist()) == {"correction"} and set(rnd.tolist()) == {1, 2}
    assert int(np.sum(rnd == 1)) == rows_round1
    # each row's engine_skill is what that round's engine proposed for the very state logged
    for r_, path in ((1, s.data_dir / "model.json"), (2, new_model)):
        engine = load_humanoid_engine(path)
        idx = np.flatnonzero(rnd == r_)
        assert np.array_equal(ds.meta["engine_skill"][idx], [engine.decide(ds.X[i]) for i in idx])
    assert ds.y[rnd == 2].tolist() == [2] * int(np.sum(rnd == 2))  # TURN_RIGHT: the person's choice is the label


def test_plain_driving_with_a_model_loaded_logs_the_proposals_too(session):
    s = session
    s.handle({"type": "engine_load", "file": "model.json"})
    s.handle({"type": "drop", "mode": "random"})
    s.handle({"type": "action", "skill": "FORWARD_WALK"})
    _ticks(s, 10)
    assert s.rows == 10 and s.snapshot()["engine"]["driver"] == "person"


@pytest.mark.parametrize("message, text", [
    ({"type": "engine_drive"}, "no model loaded"),
    ({"type": "retrain"}, "no model loaded"),
    ({"type": "engine_load", "file": "../model.json"}, "leaves the data folder"),
    ({"type": "engine_load", "file": "nope.json"}, "not in the data folder"),
    ({"type": "engine_load"}, "give the name of a file"),
    ({"type": "engine_load", "file": "base.csv"}, "model:"),
    ({"type": "engine_load", "file": "model.json", "data": "model.json"}, "base data:"),
])
def test_bad_correction_messages_get_one_line(session, message, text):
    with pytest.raises(TrainerError, match=text):
        session.handle(message)


def test_retrain_needs_rows_of_two_skills_and_engine_drive_a_drop(session):
    s = session
    s.handle({"type": "engine_load", "file": "model.json"})  # no base data
    with pytest.raises(TrainerError, match="Drop Ball first"):
        s.handle({"type": "engine_drive"})
    with pytest.raises(TrainerError, match="nothing to retrain on"):
        s.handle({"type": "retrain"})
    assert s.snapshot()["engine"]["busy"] is False


def test_retrain_through_the_app_runs_off_the_event_loop(tmp_path, model_files):
    data = tmp_path / "data"
    data.mkdir()
    shutil.copy(model_files / "model.json", data / "model.json")
    shutil.copy(model_files / "base.csv", data / "base.csv")
    if (model_files / "base.schema.json").exists():
        shutil.copy(model_files / "base.schema.json", data / "base.schema.json")
    s = make_session(data)
    with TestClient(create_app(s, realtime=False), base_url=LOCAL) as client:
        def cmd(msg):
            return client.post("/api/command", json=msg)

        assert cmd({"type": "connect", "operator": "Bo"}).status_code == 200
        assert cmd({"type": "engine_load", "file": "model.json", "data": "base.csv"}).json()["round"] == 1
        cmd({"type": "drop", "mode": "random"})
        cmd({"type": "action", "skill": "LEFT_WALK"})
        _ticks(s, 25)
        r = cmd({"type": "retrain", "id": 7})
        assert r.status_code == 200, r.text
        body = r.json()
        assert body["command"] == "retrain" and body["id"] == 7 and body["round"] == 2
        assert client.get("/api/state").json()["engine"]["round"] == 2
