"""The Trainer's HTTP and websocket API (FastAPI TestClient): every command, bad input, paths, pauses."""

from __future__ import annotations

import time

import pytest
from fastapi.testclient import TestClient

from soccerdecide.data.io import read_dataset
from soccerdecide.humanoid.skills import SKILLS
from soccerdecide.web.trainer_app import create_app
from soccerdecide.web.trialfile import read_trial

from .helpers import LOCAL, LOCAL_WS, files_under, make_session


@pytest.fixture
def env(tmp_path):
    session = make_session(tmp_path / "data", trial_timeout_s=0.2)
    app = create_app(session, realtime=False)
    with TestClient(app, base_url=LOCAL) as client:
        yield client, session, tmp_path
    session.close()


def command(ws, message: dict) -> dict:
    """Send a command over the websocket and return its reply or error (states in between are skipped)."""
    ws.send_json(message)
    while True:
        msg = ws.receive_json()
        if msg["type"] in ("reply", "error"):
            return msg


def post(client, message) -> tuple[int, dict]:
    r = client.post("/api/command", json=message)
    return r.status_code, r.json()


def test_the_page_and_its_files_are_served(env):
    client, _, _ = env
    page = client.get("/")
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    for part in ("<legend>Connection</legend>", "<legend>Drop Ball</legend>", "<legend>Action</legend>",
                 'id="stop"', "<canvas", 'id="operator"', "<legend>Logging</legend>", "Features"):
        assert part in page.text
    for skill in SKILLS:
        assert f'data-skill="{skill.name}"' in page.text
    js = client.get("/static/trainer.js")
    assert js.status_code == 200 and "javascript" in js.headers["content-type"]
    assert client.get("/static/trainer.css").status_code == 200
    assert client.get("/static/../session.py").status_code == 404


def test_every_action_over_the_websocket_logs_its_label(env):
    client, session, _ = env
    with client.websocket_connect(LOCAL_WS) as ws:
        hello = ws.receive_json()
        assert hello["type"] == "hello" and hello["field"]["length"] == 30.0
        assert ws.receive_json()["type"] == "state"
        r = command(ws, {"type": "connect", "operator": "Ann", "id": 1})
        assert r["command"] == "connect" and r["id"] == 1 and r["file"].endswith(".csv")
        assert ws.receive_json()["type"] == "hello"  # with the world's camera
        r = command(ws, {"type": "drop", "mode": "random"})
        assert r["episode"] == 0
        for skill in SKILLS:
            r = command(ws, {"type": "action", "skill": skill.name})
            assert r == {"ok": True, "type": "reply", "command": "action", "action": skill.name, "id": None}
            for _ in range(3):
                session.tick()
        r = command(ws, {"type": "stop"})
        assert r["command"] == "stop"
        for _ in range(5):
            session.tick()
        state = client.get("/api/state").json()
        assert state["action"] is None and state["logging"]["rows"] == 18
        assert not state["logging"]["recording"]
        r = command(ws, {"type": "disconnect"})
        assert r["rows"] == 18
    ds = read_dataset(session.data_dir / r["file"])
    assert [ds.classes[c] for c in ds.y] == [str(int(s)) for s in SKILLS for _ in range(3)]


def test_drops_over_the_api(env):
    client, session, _ = env
    assert post(client, {"type": "connect", "operator": "Ann"})[0] == 200
    code, r = post(client, {"type": "drop", "mode": "place", "ball": [2.5, -1.0]})
    assert code == 200 and r["ball"] == [2.5, -1.0] and r["episode"] == 0
    code, r = post(client, {"type": "drop", "mode": "throw", "ball": [0, 0], "velocity": [1.0, 0.0]})
    assert code == 200 and r["velocity"] == [1.0, 0.0] and r["episode"] == 1
    post(client, {"type": "action", "skill": "TURN_LEFT"})
    for _ in range(10):
        session.tick()
    assert client.get("/api/state").json()["ball"][0] > 0.1
    code, r = post(client, {"type": "drop", "robot": "random"})
    assert code == 200 and r["episode"] == 2


@pytest.mark.parametrize(("body", "error"), [
    (b'{"type": "action", ', "malformed JSON: Expecting property name enclosed in double quotes at line 1 column 20"),
    (b"", "malformed JSON: Expecting value at line 1 column 1"),
    (b"\xff\xfe", "malformed JSON: not UTF-8 (byte 0)"),
    (b"[1]", "a message must be a JSON object, got list"),
    (b'{"type": "action", "skill": "SHOOT"}',
     "unknown skill 'SHOOT' (expected 0-5 or one of FORWARD_WALK, TURN_LEFT, TURN_RIGHT, LEFT_WALK, RIGHT_WALK, BACKWARD_WALK)"),
    (b'{"type": "teleport"}',
     "unknown message type 'teleport' (expected one of: connect, disconnect, operator, drop, action, stop, trial_start, "
     "engine_load, engine_drive, retrain)"),
    (b'{"type": "connect", "operator": "Ann", "file": "../../evil.csv"}',
     "file name '../../evil.csv' leaves the data folder ('..' is not allowed)"),
    (b'{"type": "connect", "operator": "Ann", "file": "/etc/evil.csv"}',
     "file name '/etc/evil.csv' is an absolute path (give a name inside the data folder)"),
    (b'{"type": "drop"}', "not connected: press Connect first"),
])
def test_bad_commands_get_a_clear_error_and_write_nothing(env, body, error):
    client, session, tmp_path = env
    before = files_under(tmp_path)
    r = client.post("/api/command", content=body, headers={"content-type": "application/json"})
    assert r.status_code == 400
    assert r.json()["type"] == "error" and r.json()["message"] == error
    assert files_under(tmp_path) == before
    assert session.world is None


def test_bad_messages_over_the_websocket_keep_the_channel_open(env):
    client, session, tmp_path = env
    with client.websocket_connect(LOCAL_WS) as ws:
        ws.receive_json(), ws.receive_json()
        ws.send_text("not json")
        err = ws.receive_json()
        assert err == {"type": "error", "message": "malformed JSON: Expecting value at line 1 column 1"}
        err = command(ws, {"type": "connect", "operator": "Ann", "file": "a/../../x.csv", "id": 9})
        assert err == {"type": "error", "message": "file name 'a/../../x.csv' leaves the data folder ('..' is not allowed)",
                       "id": 9}
        command(ws, {"type": "connect", "operator": "Ann"})
        command(ws, {"type": "drop"})
        err = command(ws, {"type": "action", "skill": 17})
        assert err["type"] == "error" and err["message"].startswith("unknown skill 17 (expected 0-5")
        assert command(ws, {"type": "action", "skill": 0})["action"] == "FORWARD_WALK"
    assert not (tmp_path / "x.csv").exists() and not (tmp_path.parent / "x.csv").exists()


def test_trial_start_and_finish_over_the_websocket(env):
    client, session, _ = env
    with client.websocket_connect(LOCAL_WS) as ws:
        ws.receive_json(), ws.receive_json()
        command(ws, {"type": "connect", "operator": "Ann"})
        r = command(ws, {"type": "trial_start", "index": 5})
        assert r["trial"]["index"] == 5 and r["trial"]["started"] is False
        command(ws, {"type": "action", "skill": "FORWARD_WALK"})
        for _ in range(10):  # timeout 0.2 s = 10 cycles
            session.tick()
        last = client.get("/api/state").json()["last_trial"]
        assert last["outcome"] == "timeout" and last["index"] == 5
        assert read_trial(session.data_dir / last["files"][0]).result.cycles == 10
        r = command(ws, {"type": "trial_start"})
        assert r["trial"]["index"] == 6
        command(ws, {"type": "action", "skill": "TURN_LEFT"})
        session.tick()
        r = command(ws, {"type": "stop"})
        assert r["trial"]["outcome"] == "stopped" and r["trial"]["files"][0] == "trials/Ann-seed0-trial006.json"
        err = command(ws, {"type": "trial_start", "index": -1})
        assert err["message"] == "trial index must be a whole number 0-99, got -1"


def test_a_browser_that_disconnects_pauses_the_world_and_keeps_the_rows(env):
    client, session, _ = env
    with client.websocket_connect(LOCAL_WS) as ws:
        ws.receive_json(), ws.receive_json()
        command(ws, {"type": "connect", "operator": "Ann"})
        command(ws, {"type": "drop"})
        command(ws, {"type": "action", "skill": "FORWARD_WALK"})
        for _ in range(8):
            session.tick()
    deadline = time.monotonic() + 5
    while session.viewers and time.monotonic() < deadline:
        time.sleep(0.01)
    assert session.viewers == 0 and session.action is None and session.world is not None
    cycle = session.world.state.cycle
    assert not session.tick() and session.world.state.cycle == cycle
    with client.websocket_connect(LOCAL_WS) as ws:
        ws.receive_json()
        state = ws.receive_json()
        assert state["paused"] == "browser disconnected: the world is paused"
        assert state["logging"]["rows"] == 8 and state["connected"]
        command(ws, {"type": "action", "skill": "FORWARD_WALK"})
        session.tick()
    assert session.rows == 9


def test_server_shutdown_writes_the_final_file(tmp_path):
    session = make_session(tmp_path / "data")
    with TestClient(create_app(session, realtime=False), base_url=LOCAL) as client:
        post(client, {"type": "connect", "operator": "Ann", "file": "ann.csv"})
        post(client, {"type": "drop"})
        post(client, {"type": "action", "skill": 0})
        for _ in range(6):
            session.tick()
    assert read_dataset(tmp_path / "data" / "ann.csv").n_rows == 6
    assert not (tmp_path / "data" / "ann.csv.partial.csv").exists()


def test_the_clock_steps_the_world_in_real_time(tmp_path):
    session = make_session(tmp_path / "data")
    with TestClient(create_app(session), base_url=LOCAL) as client, client.websocket_connect(LOCAL_WS) as ws:
        ws.receive_json()
        command(ws, {"type": "connect", "operator": "Ann"})
        command(ws, {"type": "drop"})
        command(ws, {"type": "action", "skill": "FORWARD_WALK"})
        t0 = time.monotonic()
        seqs = []
        while time.monotonic() - t0 < 1.0:
            msg = ws.receive_json()
            if msg["type"] == "state":
                seqs.append(msg["seq"])
        command(ws, {"type": "stop"})
        elapsed = time.monotonic() - t0
        rows = session.rows
    # 50 cycles per second of wall time; loose bounds, the machine is shared
    assert 5 <= rows <= 50 * elapsed + 5
    assert seqs == sorted(seqs) and len(seqs) >= 5


def test_cli_help_and_bad_options(tmp_path, capsys):
    from soccerdecide.cli import build_parser, main

    assert build_parser().parse_args(["trainer"]).port == 8000
    with pytest.raises(SystemExit):
        main(["trainer", "--help"])
    out = capsys.readouterr().out
    for option in ("--world", "--data-dir", "--host", "--port", "--seed", "--trials", "--trial-timeout"):
        assert option in out
    assert "127.0.0.1" in out
    assert main(["trainer", "--port", "0"]) == 2
    assert capsys.readouterr().err == "soccerdecide: error: --port must be 1-65535 (got 0)\n"
    (tmp_path / "f").write_text("x")
    assert main(["trainer", "--data-dir", str(tmp_path / "f")]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: --data-dir '{tmp_path / 'f'}' is a file, not a folder\n"
    assert main(["trainer", "--profile", "nope", "--data-dir", str(tmp_path / "d")]) == 2
    assert capsys.readouterr().err.startswith("soccerdecide: error: unknown profile 'nope'")
    assert not (tmp_path / "d").exists()


def test_cli_refuses_a_busy_port_and_bad_trial_options(tmp_path, capsys):
    import socket

    from soccerdecide.cli import main

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert main(["trainer", "--port", str(port), "--data-dir", str(tmp_path / "d")]) == 2
        err = capsys.readouterr().err
        assert err == (f"soccerdecide: error: cannot listen on 127.0.0.1:{port} (Address already in use): "
                       "choose another --port or stop the program using it\n")
    assert main(["trainer", "--trials", "0", "--data-dir", str(tmp_path / "d")]) == 2
    assert capsys.readouterr().err == "soccerdecide: error: --trials must be at least 1 (got 0)\n"
    assert main(["trainer", "--trial-timeout", "-1", "--data-dir", str(tmp_path / "d")]) == 2
    assert capsys.readouterr().err == "soccerdecide: error: --trial-timeout must be positive (got -1.0)\n"
    assert not (tmp_path / "d").exists()  # nothing created for a run that never started


def test_loopback_detection():
    from soccerdecide.cli.trainer_cmd import _is_loopback

    assert _is_loopback("127.0.0.1") and _is_loopback("::1") and _is_loopback("localhost")
    assert not _is_loopback("0.0.0.0") and not _is_loopback("192.168.1.5") and not _is_loopback("example.org")


def test_a_failing_cycle_stops_the_robot_and_tells_the_page(tmp_path):
    from soccerdecide.humanoid.kinematic import KinematicWorld

    class BrokenWorld(KinematicWorld):
        def step(self, skill):
            if self.state.cycle >= 5:
                raise OSError(28, "No space left on device")
            return super().step(skill)

    session = make_session(tmp_path / "data", world_factory=lambda w, p, f: BrokenWorld(profile=p, field=f))
    with TestClient(create_app(session), base_url=LOCAL) as client, client.websocket_connect(LOCAL_WS) as ws:
        ws.receive_json()
        command(ws, {"type": "connect", "operator": "Ann"})
        command(ws, {"type": "drop"})
        command(ws, {"type": "action", "skill": 0})
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            msg = ws.receive_json()
            if msg["type"] == "error":
                break
        assert msg == {"type": "error", "message": "cycle failed, stopped: [Errno 28] No space left on device"}
        assert session.action is None and session.rows == 6
        assert client.get("/api/state").json()["connected"]  # the server goes on


def test_a_full_disk_while_the_trainer_logs_stops_in_one_line_and_keeps_the_journal(tmp_path, monkeypatch):
    """ENOSPC in the journal (not in the world): the robot stops, the page gets one line naming the journal,
    disconnect says where the rows are, and the journal (its cut row dropped) holds every row logged."""
    from soccerdecide.data import recorder as recorder_module
    from soccerdecide.data.recorder import read_journal
    from soccerdecide.errors import DataError
    from tests.faults import FullDisk

    session = make_session(tmp_path / "data")
    with TestClient(create_app(session, realtime=False), base_url=LOCAL) as client:
        post(client, {"type": "connect", "operator": "Ann", "file": "ann.csv"})
        post(client, {"type": "drop"})
        post(client, {"type": "action", "skill": 0})
        for _ in range(10):
            session.tick()
        disk = FullDisk(room=80)
        monkeypatch.setattr(recorder_module.os, "write", disk)
        with pytest.raises(DataError) as err:
            for _ in range(5):
                session.tick()
        assert "cannot write the journal (No space left on device); the 10 rows logged so far are kept" in str(err.value)
        monkeypatch.setattr(recorder_module.os, "write", disk.real)
        code, reply = post(client, {"type": "disconnect"})
        assert code == 400 and reply["message"].startswith("ann.csv.partial.csv: the journal could not be written "
                                                           "(No space left on device); its 10 rows are kept")
        assert session.world is None  # the world is released all the same
    ds, dropped = read_journal(tmp_path / "data" / "ann.csv.partial.csv")
    assert (ds.n_rows, dropped) == (10, 1)
