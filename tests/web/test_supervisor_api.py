"""The supervisor's HTTP API (FastAPI TestClient): the page, hello/state/frame, commands, 4xx errors."""

from __future__ import annotations

import shutil

import pytest
from fastapi.testclient import TestClient

from soccerdecide.soccer2d.labels.examples import read_examples
from soccerdecide.web.supervisor_app import create_app
from soccerdecide.web.supervisor_session import SupervisorSession, open_replay

from ..shared_paths import SHARED
from .helpers import LOCAL, as_the_page_sends

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


@pytest.fixture(scope="module")
def replay():
    return open_replay(LOG)


@pytest.fixture
def env(replay, tmp_path):
    session = SupervisorSession(replay, tmp_path / "out" / "ex.csv", log_path=LOG)
    (tmp_path / "out").mkdir()
    with TestClient(create_app(session), base_url=LOCAL) as client:
        yield client, session


def post(client, message) -> tuple[int, dict]:
    """POST a command as the page does (label/accept/undo name the situation the page shows)."""
    if isinstance(message, dict):
        message = as_the_page_sends(message, client.get("/api/state").json())
    r = client.post("/api/command", json=message)
    return r.status_code, r.json()


def test_the_page_and_its_files_are_served(env):
    client, _ = env
    page = client.get("/")
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    for part in ('<canvas id="field"', 'id="actions"', 'id="accept"', 'id="undo"', 'id="skip"', 'id="play"',
                 'id="next-sit"', 'id="prev-sit"', 'id="attributes"', 'id="counter"', 'id="status"',
                 'id="suggestion"', "/static/supervisor.js"):
        assert part in page.text
    js = client.get("/static/supervisor.js")
    assert js.status_code == 200 and "javascript" in js.headers["content-type"]
    assert client.get("/static/supervisor.css").status_code == 200
    assert client.get("/static/../supervisor_session.py").status_code == 404


def test_hello_state_and_frames(env):
    client, session = env
    h = client.get("/api/hello").json()
    assert h["log"] == LOG.name and h["frames"] == 530 and len(h["situations"]) == 105
    assert [(a["number"], a["key"]) for a in h["actions"]][:3] == [(1, "1"), (2, "2"), (3, "3")]
    assert len(h["features"]) == 35 and h["features"][0]["values"] == ["goalie", "defender", "midfielder", "attacker"]
    st = client.get("/api/state").json()
    assert st["position"] == 0 and st["situation"]["frame"] == 25 and len(st["situation"]["attributes"]) == 35
    assert st["examples_file"] == str(session.examples_path.resolve())
    f = client.get("/api/frame/25").json()
    assert f["index"] == 25 and f["situations"] == [0] and len(f["players"]) == 22


@pytest.mark.parametrize("index, message", [
    ("530", "frame 530 is out of range (this log has 530 frames: 0..529)"),
    ("-3", "frame -3 is out of range (this log has 530 frames: 0..529)"),
    ("abc", "frame must be a whole number, got 'abc'"),
])
def test_a_bad_frame_is_a_400_naming_the_field(env, index, message):
    client, _ = env
    r = client.get(f"/api/frame/{index}")
    assert r.status_code == 400
    assert r.json() == {"type": "error", "message": message, "field": "frame"}


def test_label_accept_undo_over_http_save_the_file(env):
    client, session = env
    code, st = post(client, {"type": "label", "action": 3})
    assert code == 200 and st["labelled"] == 1 and st["position"] == 1
    code, st = post(client, {"type": "accept"})
    suggested = session.suggestion(1).action
    assert code == 200 and st["labelled"] == 2
    code, st = post(client, {"type": "label", "action": 11})
    code, st = post(client, {"type": "undo"})
    assert code == 200 and st["labelled"] == 2 and st["position"] == 2
    assert [int(e.action) for e in read_examples(session.examples_path)] == [3, int(suggested)]
    assert client.get("/api/state").json()["labels"][:3] == [3, int(suggested), 0]


def test_navigation_over_http(env):
    client, _ = env
    assert post(client, {"type": "next"})[1]["position"] == 1
    assert post(client, {"type": "goto", "situation": 50})[1]["position"] == 50
    assert post(client, {"type": "prev", "from_frame": 0}) == (400, {
        "type": "error", "message": "no situation before this one (the start of the log)", "field": "situation"})
    assert post(client, {"type": "skip"})[1]["position"] == 51


@pytest.mark.parametrize("message, text, field", [
    ({"type": "label", "action": 16}, "unknown action 16: give a number 1..15 (DRIBBLE .. KICK_OUT)", "action"),
    ({"type": "label", "action": "jump"}, "unknown action 'jump': give a number 1..15 (DRIBBLE .. KICK_OUT)",
     "action"),
    ({"type": "goto", "situation": 1000}, "situation 1000 is out of range (this log has 105 situations: 0..104)",
     "situation"),
    ({"type": "next", "from_frame": 9999}, "frame 9999 is out of range (this log has 530 frames: 0..529)", "frame"),
    ({"type": "dance"}, "unknown command type 'dance' (known: label, accept, undo, goto, next, prev, skip)", "type"),
    ({"action": 3}, "unknown command type None (known: label, accept, undo, goto, next, prev, skip)", "type"),
])
def test_bad_commands_are_400_naming_the_field(env, message, text, field):
    client, session = env
    assert post(client, message) == (400, {"type": "error", "message": text, "field": field})
    assert session.examples == [] and not session.examples_path.exists()


def test_malformed_json_and_nothing_to_undo(env):
    client, _ = env
    r = client.post("/api/command", content=b"{not json", headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.json()["field"] == "body"
    assert r.json()["message"].startswith("malformed JSON: Expecting property name enclosed in double quotes")
    r = client.post("/api/command", content=b"\xff\xfe", headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.json() == {"type": "error", "message": "malformed JSON: not UTF-8 (byte 0)",
                                                 "field": "body"}
    code, body = post(client, {"type": "undo"})
    assert code == 400 and body == {"type": "error", "message": "nothing to undo: no human label of this log's "
                                    "situations"}


def test_a_failed_save_is_a_500_and_changes_nothing(env):
    client, session = env
    post(client, {"type": "label", "action": 1})
    shutil.rmtree(session.examples_path.parent)
    code, body = post(client, {"type": "label", "action": 2})
    assert code == 500 and body["message"].startswith("cannot save the examples to ")
    assert body["message"].endswith("; nothing was changed")
    assert client.get("/api/state").json()["labelled"] == 1
