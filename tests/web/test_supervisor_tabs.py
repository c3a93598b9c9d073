"""Two tabs on one supervisor: a label goes only to the situation its tab shows, an undo only reverts
the label its tab means; a stale tab gets 409 and nothing changes. Two sessions on one file: the
second is refused (the process-level case is in test_guard_servers.py)."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from soccerdecide.filelock import LockedError
from soccerdecide.soccer2d.labels.examples import read_examples
from soccerdecide.web.supervisor_app import create_app
from soccerdecide.web.supervisor_session import SupervisorConflict, SupervisorSession, open_replay

from ..shared_paths import SHARED
from .helpers import LOCAL

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


@pytest.fixture(scope="module")
def replay():
    return open_replay(LOG)


@pytest.fixture
def tabs(replay, tmp_path):
    """One server, two pages (each keeps the last state it was given, as the page's JS does)."""
    session = SupervisorSession(replay, tmp_path / "ex.csv", log_path=LOG)
    with TestClient(create_app(session), base_url=LOCAL) as client:
        yield Tab(client), Tab(client), session
    session.close()


class Tab:
    def __init__(self, client: TestClient) -> None:
        self.client = client
        self.state = client.get("/api/state").json()

    def send(self, message: dict) -> tuple[int, dict]:
        """What the page sends: label/accept name `position`, undo names `undo_situation` of its state."""
        key = "undo_situation" if message["type"] == "undo" else "position"
        if message["type"] in ("label", "accept", "undo"):
            message = {**message, "situation": self.state[key]}
        r = self.client.post("/api/command", json=message)
        if r.status_code == 200:
            self.state = r.json()
        elif r.status_code == 409:  # the page reloads the state
            self.state = self.client.get("/api/state").json()
        return r.status_code, r.json()


def labels_on_disk(session) -> list[tuple[int, int]]:
    index = {session._key_of(r): i for i, r in enumerate(session.refs)}
    return [(index[e.key], int(e.action)) for e in read_examples(session.examples_path)]


def test_a_stale_tab_cannot_label_the_situation_it_does_not_show(tabs):
    a, b, session = tabs
    assert a.state["position"] == b.state["position"] == 0
    assert a.send({"type": "label", "action": 3})[0] == 200  # server now at situation 1
    code, body = b.send({"type": "label", "action": 11})  # b still shows situation 0
    assert code == 409 and body["field"] == "situation"
    assert body["message"].startswith("label refused: situation 0 (cycle 26 l8) is not the current one; the "
                                      "session is at situation 1")
    assert labels_on_disk(session) == [(0, 3)]  # b's SHOOT went nowhere
    assert b.state["position"] == 1  # b reloaded and shows situation 1 now
    assert b.send({"type": "label", "action": 11})[0] == 200
    assert labels_on_disk(session) == [(0, 3), (1, 11)]


def test_navigation_in_one_tab_makes_the_other_stale(tabs):
    a, b, session = tabs
    a.send({"type": "goto", "situation": 40})
    assert b.send({"type": "accept"})[0] == 409
    assert session.examples == []


def test_undo_does_not_undo_the_other_tabs_label(tabs):
    a, b, session = tabs
    a.send({"type": "label", "action": 1})  # situation 0 by a
    b.state = b.client.get("/api/state").json()
    b.send({"type": "label", "action": 2})  # situation 1 by b
    assert a.state["undo_situation"] == 0  # a last saw its own label as the one to undo
    code, body = a.send({"type": "undo"})
    assert code == 409 and body["message"].startswith("undo refused: it would not revert situation 0 (cycle 26 l8)")
    assert labels_on_disk(session) == [(0, 1), (1, 2)]
    assert a.state["undo_situation"] == 1  # reloaded: now a sees what an undo would revert
    assert a.send({"type": "undo"})[0] == 200
    assert labels_on_disk(session) == [(0, 1)]


def test_commands_that_change_the_file_must_name_their_situation(tabs):
    a, _, session = tabs
    for message in ({"type": "label", "action": 3}, {"type": "accept"}):
        r = a.client.post("/api/command", json=message)
        assert r.status_code == 400 and r.json()["field"] == "situation"
    a.send({"type": "label", "action": 3})
    r = a.client.post("/api/command", json={"type": "undo"})
    assert r.status_code == 400 and r.json()["message"].startswith("undo needs a 'situation'")
    r = a.client.post("/api/command", json={"type": "label", "action": 3, "situation": 10_000})
    assert r.status_code == 400 and "out of range" in r.json()["message"]
    assert labels_on_disk(session) == [(0, 3)]


def test_session_level_conflicts(replay, tmp_path):
    with SupervisorSession(replay, tmp_path / "ex.csv") as s:
        s.label(3, situation=0)
        with pytest.raises(SupervisorConflict):
            s.label(3, situation=0)
        with pytest.raises(SupervisorConflict):
            s.undo(situation=1)
        s.undo(situation=0)
        assert s.examples == []


def test_a_second_session_on_one_file_is_refused_until_the_first_closes(replay, tmp_path):
    path = tmp_path / "ex.parquet"
    first = SupervisorSession(replay, path)
    first.label(4)
    with pytest.raises(LockedError) as err:
        SupervisorSession(replay, path)
    assert str(err.value) == (f"{path} is in use by another supervisor (process {__import__('os').getpid()}): "
                              "stop it first, or give another file")
    other = SupervisorSession(replay, tmp_path / "other.csv")  # another file is fine
    other.close()
    first.close()
    with SupervisorSession(replay, path) as second:
        assert second.loaded == 1
