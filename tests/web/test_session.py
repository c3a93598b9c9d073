"""The Trainer session without a browser: logging semantics, drops, STOP, trials, pauses."""

from __future__ import annotations

import json

import numpy as np
import pytest

from soccerdecide.data.io import read_dataset
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.episode import DEFAULT_GOAL
from soccerdecide.humanoid.features import FEATURE_NAMES, features_from_state
from soccerdecide.humanoid.placements import draw_placement
from soccerdecide.humanoid.skills import SKILLS, Skill
from soccerdecide.humanoid.trials import trial_placements, trial_seed
from soccerdecide.web.session import TrainerError, trial_placement
from soccerdecide.web.trialfile import read_trial, read_trials

from .helpers import expert_choice, falling_world_factory, files_under, make_session, quick_trial_index


@pytest.fixture
def session(tmp_path):
    s = make_session(tmp_path / "data")
    yield s
    s.close()


def connect_and_drop(s, operator="Ann", **drop):
    s.handle({"type": "connect", "operator": operator})
    return s.handle({"type": "drop", **({"mode": "random"} | drop)})


def test_one_row_per_cycle_while_an_action_is_active(session):
    connect_and_drop(session)
    expected = []
    for skill in SKILLS:
        session.handle({"type": "action", "skill": skill.name})
        for _ in range(10):
            before = session.world.state
            expected.append((features_from_state(before, session.world.field), int(skill), before.cycle))
            assert session.tick()
    assert session.rows == 60
    session.handle({"type": "stop"})
    state = session.world.state
    for _ in range(25):  # STOP: the world is frozen and nothing is logged
        assert not session.tick()
    assert session.world.state is state and session.rows == 60
    out = session.handle({"type": "disconnect"})
    ds = read_dataset(session.data_dir / out["file"])
    assert ds.n_rows == 60
    assert list(ds.feature_names) == list(FEATURE_NAMES)
    np.testing.assert_array_equal(ds.X, np.array([e[0] for e in expected]))
    assert [ds.classes[c] for c in ds.y] == [str(e[1]) for e in expected]
    assert list(ds.meta["cycle"]) == [e[2] for e in expected]
    assert set(ds.meta["operator"]) == {"Ann"} and set(ds.meta["world"]) == {"kinematic"}
    assert set(ds.meta["episode"]) == {0}
    assert ds.provenance.extra["simulated_operator"] is False
    assert ds.provenance.source == "soccerdecide trainer"


def test_rows_are_in_the_journal_before_disconnect(session):
    connect_and_drop(session)
    session.handle({"type": "action", "skill": 0})
    for _ in range(7):
        session.tick()
    journal = session.data_dir / session.snapshot()["logging"]["journal"]
    lines = journal.read_text().splitlines()
    assert len(lines) == 1 + 7  # header + flushed rows
    assert lines[0].startswith("distance_to_ball,theta_to_ball")


def test_each_drop_starts_a_new_episode_and_the_robot_stays(session):
    connect_and_drop(session)
    session.handle({"type": "action", "skill": "FORWARD_WALK"})
    for _ in range(30):
        session.tick()
    pose = session.world.state.robot
    r = session.handle({"type": "drop", "mode": "place", "ball": [3.0, -2.0]})
    assert r["episode"] == 1 and r["ball"] == [3.0, -2.0]
    assert session.world.state.ball == (3.0, -2.0)
    assert tuple(session.world.state.robot) == pytest.approx(tuple(pose))
    assert session.action is None  # a drop stops the robot: the operator chooses again
    session.handle({"type": "action", "skill": "TURN_LEFT"})
    for _ in range(5):
        session.tick()
    out = session.handle({"type": "disconnect"})
    ds = read_dataset(session.data_dir / out["file"])
    assert list(ds.meta["episode"]) == [0] * 30 + [1] * 5
    assert list(ds.meta["cycle"][30:]) == [0, 1, 2, 3, 4]  # the world restarts its clock per episode


def test_random_drop_moves_the_robot_when_asked(session):
    session.handle({"type": "connect", "operator": "Ann"})
    r = session.handle({"type": "drop", "mode": "random", "robot": "random"})
    assert session.world.state.robot == pytest.approx(r["robot"])
    r2 = session.handle({"type": "drop", "mode": "place", "ball": [1, 1], "robot": [0.0, 0.0, 1.5]})
    assert tuple(session.world.state.robot) == (0.0, 0.0, 1.5)
    assert r2["robot"] == [0.0, 0.0, 1.5]


def test_random_drops_are_seeded(tmp_path):
    balls = []
    for run in range(2):
        s = make_session(tmp_path / f"d{run}", seed=7)
        s.handle({"type": "connect", "operator": "x"})
        balls.append([s.handle({"type": "drop"})["ball"] for _ in range(3)])
        s.close()
    assert balls[0] == balls[1]
    assert len({tuple(b) for b in balls[0]}) == 3


def test_throw_gives_the_ball_a_velocity(session):
    session.handle({"type": "connect", "operator": "Ann"})
    session.handle({"type": "drop", "mode": "throw", "ball": [0.0, 0.0], "velocity": [2.0, 1.0],
                    "robot": [-10.0, -8.0, 0.0]})
    session.handle({"type": "action", "skill": "TURN_LEFT"})
    for _ in range(25):
        session.tick()
    bx, by = session.world.state.ball
    assert bx > 0.5 and by > 0.25  # rolling along (2, 1), slowed by friction
    assert by == pytest.approx(bx / 2, rel=1e-6)


@pytest.mark.parametrize(("message", "error"), [
    ({"type": "drop", "mode": "place"}, "drop: 'ball' must be a list of 2 numbers, got None"),
    ({"type": "drop", "mode": "place", "ball": [1, "a"]}, "drop: 'ball' must be a list of 2 numbers, got [1, 'a']"),
    ({"type": "drop", "mode": "place", "ball": [40, 0]}, "ball (40, 0) is off the simspark field (|x| <= 15, |y| <= 10)"),
    ({"type": "drop", "mode": "kick"}, "unknown drop mode 'kick' (expected one of: random, place, throw)"),
    ({"type": "drop", "mode": "throw", "velocity": [30, 0]}, "throw speed 30 m/s is above 12 m/s"),
    ({"type": "drop", "mode": "throw"}, "drop: 'velocity' must be a list of 2 numbers, got None"),
    ({"type": "drop", "robot": [0, 0]}, "drop: 'robot' must be a list of 3 numbers, got [0, 0]"),
    ({"type": "action", "skill": "JUMP"},
     "unknown skill 'JUMP' (expected 0-5 or one of FORWARD_WALK, TURN_LEFT, TURN_RIGHT, LEFT_WALK, RIGHT_WALK, BACKWARD_WALK)"),
    ({"type": "action", "skill": 6},
     "unknown skill 6 (expected 0-5 or one of FORWARD_WALK, TURN_LEFT, TURN_RIGHT, LEFT_WALK, RIGHT_WALK, BACKWARD_WALK)"),
    ({"type": "action"}, "action message has no 'skill'"),
    ({"type": "fly"}, "unknown message type 'fly' (expected one of: connect, disconnect, operator, drop, action, stop, trial_start, "
     "engine_load, engine_drive, retrain)"),
    ({"kind": "stop"}, "message has no 'type' (expected one of: connect, disconnect, operator, drop, action, stop, trial_start, "
     "engine_load, engine_drive, retrain)"),
    ({"type": "trial_start", "index": 100}, "trial index must be a whole number 0-99, got 100"),
    ({"type": "trial_start", "index": "3"}, "trial index must be a whole number 0-99, got '3'"),
    ({"type": "connect", "operator": "B"}, "already connected (Disconnect first)"),
])
def test_bad_messages_are_one_clear_line(session, message, error):
    connect_and_drop(session)
    before = (session.world.state, session.episode, session.rows)
    with pytest.raises(SoccerdecideError) as exc:
        session.handle(message)
    assert str(exc.value) == error
    assert (session.world.state, session.episode, session.rows) == before


def test_not_a_json_object(session):
    with pytest.raises(TrainerError, match=r"^a message must be a JSON object, got list$"):
        session.handle([1, 2])


def test_order_of_the_seed_connect_then_drop_then_act(session):
    with pytest.raises(TrainerError, match=r"^not connected: press Connect first$"):
        session.handle({"type": "drop"})
    with pytest.raises(TrainerError, match=r"^operator name is empty: type your name in Connection$"):
        session.handle({"type": "connect", "operator": "  "})
    session.handle({"type": "connect", "operator": "Ann"})
    with pytest.raises(TrainerError, match=r"^no ball dropped yet: use Drop Ball first$"):
        session.handle({"type": "action", "skill": 0})
    assert session.handle({"type": "stop"}) == {"ok": True, "type": "stop"}  # STOP is always safe


def test_no_rows_logged_while_the_robot_lies(tmp_path):
    s = make_session(tmp_path / "data", world_factory=falling_world_factory)
    connect_and_drop(s)
    s.handle({"type": "action", "skill": "FORWARD_WALK"})
    fallen_ticks = 0
    for _ in range(1500):
        fallen_ticks += s.world.state.fallen
        s.tick()
    assert s.world.state.falls >= 1 and fallen_ticks > 0
    assert s.rows == 1500 - fallen_ticks
    s.close()


def test_operator_name_can_change_between_episodes(session):
    connect_and_drop(session)
    session.handle({"type": "action", "skill": 0})
    session.tick()
    session.handle({"type": "operator", "name": "Bob"})
    session.tick()
    out = session.handle({"type": "disconnect"})
    ds = read_dataset(session.data_dir / out["file"])
    assert list(ds.meta["operator"]) == ["Ann", "Bob"]


def test_named_file_and_existing_file(session):
    r = session.handle({"type": "connect", "operator": "Ann", "file": "runs/ann.parquet"})
    assert r["file"] == "runs/ann.parquet"
    session.handle({"type": "drop"})
    session.handle({"type": "action", "skill": 0})
    session.tick()
    session.handle({"type": "disconnect"})
    assert read_dataset(session.data_dir / "runs" / "ann.parquet").n_rows == 1
    with pytest.raises(TrainerError, match=r"^file 'runs/ann.parquet' already exists in the data folder"):
        session.handle({"type": "connect", "operator": "Ann", "file": "runs/ann.parquet"})
    with pytest.raises(TrainerError, match=r"^file 'x.txt': unknown file type '.txt' \(known: .csv, .parquet"):
        session.handle({"type": "connect", "operator": "Ann", "file": "x.txt"})


@pytest.mark.parametrize(("name", "error"), [
    ("../escape.csv", "file name '../escape.csv' leaves the data folder ('..' is not allowed)"),
    ("a/../../escape.csv", "file name 'a/../../escape.csv' leaves the data folder ('..' is not allowed)"),
    ("/tmp/escape.csv", "file name '/tmp/escape.csv' is an absolute path (give a name inside the data folder)"),
    ("C:\\escape.csv", "file name 'C:\\escape.csv' is an absolute path (give a name inside the data folder)"),
    ("out/escape.csv", "file name 'out/escape.csv' leaves the data folder (through a symbolic link)"),
])
def test_paths_that_leave_the_data_folder_are_refused(tmp_path, name, error):
    data = tmp_path / "data"
    outside = tmp_path / "outside"
    outside.mkdir()
    s = make_session(data)
    (data / "out").symlink_to(outside, target_is_directory=True)
    with pytest.raises(TrainerError) as exc:
        s.handle({"type": "connect", "operator": "Ann", "file": name})
    assert str(exc.value) == error
    assert s.world is None
    assert files_under(outside) == set() and not (tmp_path / "escape.csv").exists()


def test_trial_success_with_the_expert_is_saved_and_reads_back(tmp_path):
    index, _expert_s = quick_trial_index(0, candidates=30)
    s = make_session(tmp_path / "data")
    s.handle({"type": "connect", "operator": "Ann Lee"})
    r = s.handle({"type": "trial_start", "index": index})
    placement = trial_placement(0, index, s.world.field)
    assert placement == draw_placement(trial_seed(0, index), s.world.field)
    assert placement == trial_placements(index + 1, 0, s.world.field)[index][1]  # the automated trials' list
    assert r["trial"]["placement"] == {"ball": list(placement.ball), "robot": list(placement.robot)}
    assert s.world.state.cycle == 0
    for _ in range(20):  # no action yet: the timer has not started, the world waits
        assert not s.tick()
    current = None
    for _ in range(3000):
        if s.trial is None:
            break
        current = expert_choice(s.snapshot(), current)
        if s.action is not current:
            s.handle({"type": "action", "skill": current.name})
        s.tick()
    last = s.last_trial
    assert last["outcome"] == "success", last
    assert s.rows == 0  # trials log no dataset rows
    rec = read_trial(s.data_dir / last["files"][0])
    assert rec.meta["outcome"] == "success" and rec.meta["operator"] == "Ann Lee"
    assert rec.meta["index"] == index and rec.meta["placement_list"]["seed"] == 0
    assert rec.meta["placement_seed"] == trial_seed(0, index)
    res = rec.result
    assert res.start.cycle == 0 and tuple(res.start.robot) == pytest.approx(placement.robot)
    assert DEFAULT_GOAL.reached(res.final, s.world.field)
    assert not any(DEFAULT_GOAL.reached(st, s.world.field) for st, _ in res.trace)
    assert res.time_s == pytest.approx(res.cycles * 0.02) == pytest.approx(last["time_s"])
    assert len(res.trace) == res.cycles
    assert res.action_changes == rec.meta["action_changes"] == last["action_changes"]
    assert res.final == s.world.state  # exact round trip of every float
    assert s.next_trial == index + 1
    s.close()


def test_trial_stop_timeout_abort_and_cancel(tmp_path):
    s = make_session(tmp_path / "data", trial_timeout_s=0.5)
    s.handle({"type": "connect", "operator": "Ann"})
    s.handle({"type": "trial_start", "index": 3})
    with pytest.raises(TrainerError, match=r"^a trial is running: finish it \(STOP\) before dropping the ball$"):
        s.handle({"type": "drop"})
    with pytest.raises(TrainerError, match=r"^a trial is already running \(STOP ends it\)$"):
        s.handle({"type": "trial_start"})
    s.handle({"type": "action", "skill": "TURN_LEFT"})
    for _ in range(24):
        s.tick()
    assert s.trial is not None
    s.tick()
    assert s.trial is None and s.last_trial["outcome"] == "timeout"
    assert read_trial(s.data_dir / s.last_trial["files"][0]).result.cycles == 25  # 0.5 s
    r = s.handle({"type": "trial_start"})  # next in the list
    assert r["trial"]["index"] == 4
    assert s.handle({"type": "stop"})["trial"] == {"index": 4, "outcome": "cancelled", "files": None}
    s.handle({"type": "trial_start", "index": 4})
    s.handle({"type": "action", "skill": 0})
    s.tick()
    s.handle({"type": "action", "skill": 1})
    s.tick()
    out = s.handle({"type": "stop"})["trial"]
    assert out["outcome"] == "stopped" and out["action_changes"] == 1
    s.handle({"type": "trial_start", "index": 4})
    s.handle({"type": "action", "skill": 0})
    s.tick()
    out = s.handle({"type": "disconnect"})
    assert out["trial"]["outcome"] == "aborted" and out["file"] is None
    names = sorted(p.name for p in (s.data_dir / "trials").iterdir())
    assert names == ["Ann-seed0-trial003.csv", "Ann-seed0-trial003.json", "Ann-seed0-trial004-2.csv",
                     "Ann-seed0-trial004-2.json", "Ann-seed0-trial004.csv", "Ann-seed0-trial004.json"]
    doc = json.loads((s.data_dir / "trials" / "Ann-seed0-trial004-2.json").read_text())
    assert doc["outcome"] == "aborted" and doc["format"] == "soccerdecide-trainer-trial"
    recs = read_trials(s.data_dir / "trials")
    assert [(r.meta["index"], r.meta["outcome"]) for r in recs] == [(3, "timeout"), (4, "stopped"), (4, "aborted")]
    assert read_trials(s.data_dir / "trials", operator="Bob") == []


def test_after_a_trial_data_collection_needs_a_new_drop(session):
    connect_and_drop(session)
    session.handle({"type": "trial_start", "index": 0})
    session.handle({"type": "stop"})
    with pytest.raises(TrainerError, match=r"^no ball dropped yet: use Drop Ball first$"):
        session.handle({"type": "action", "skill": 0})


def test_last_browser_leaving_pauses_and_loses_nothing(session):
    session.viewer_joined()
    connect_and_drop(session)
    session.handle({"type": "action", "skill": Skill.FORWARD_WALK})
    for _ in range(12):
        session.tick()
    session.viewer_left()
    assert session.action is None and not session.tick()
    assert session.snapshot()["paused"] == "browser disconnected: the world is paused"
    journal = session.data_dir / session.snapshot()["logging"]["journal"]
    assert len(journal.read_text().splitlines()) == 13
    session.viewer_joined()
    session.handle({"type": "action", "skill": 0})
    session.tick()
    assert session.rows == 13 and session.snapshot()["paused"] is None


def test_trial_survives_a_browser_that_leaves(session):
    session.viewer_joined()
    session.handle({"type": "connect", "operator": "Ann"})
    session.handle({"type": "trial_start", "index": 1})
    session.handle({"type": "action", "skill": 0})
    for _ in range(10):
        session.tick()
    session.viewer_left()
    for _ in range(10):
        session.tick()
    assert session.trial is not None and session.world.state.cycle == 10  # the trial clock is frozen
    session.viewer_joined()
    session.handle({"type": "action", "skill": 0})
    session.tick()
    assert session.world.state.cycle == 11


def test_close_writes_the_final_file(tmp_path):
    s = make_session(tmp_path / "data")
    connect_and_drop(s)
    s.handle({"type": "action", "skill": 0})
    for _ in range(4):
        s.tick()
    name = s.snapshot()["logging"]["file"]
    s.close()
    s.close()
    assert read_dataset(s.data_dir / name).n_rows == 4
    assert files_under(s.data_dir) == {name, name.replace(".csv", ".schema.json")}


def test_snapshot_has_what_the_page_shows(session):
    connect_and_drop(session)
    session.handle({"type": "action", "skill": "TURN_RIGHT"})
    session.tick()
    snap = session.snapshot()
    json.dumps(snap)
    assert snap["connected"] and snap["action"] == "TURN_RIGHT"
    assert list(snap["features"]) == [*FEATURE_NAMES, "current_skill"]
    assert snap["features"]["current_skill"] == 2
    assert snap["logging"]["recording"] and snap["logging"]["rows"] == 1 and snap["logging"]["episode"] == 0
    assert snap["target"] == list(DEFAULT_GOAL.target(session.world.state.ball, session.world.field))
    hello = session.hello()
    assert [k["action"] for k in hello["keys"]] == [s.name for s in SKILLS] + ["stop"]
    assert hello["camera"]["fov_deg"] == session.world.profile.fov_deg
