"""No other web page can drive the Trainer or the supervisor (TestClient; the real servers are in
test_guard_servers.py): foreign Host (DNS rebinding) and Origin (cross-site) requests are refused
with 403 and one log line and change nothing; bodies must be JSON, small and shallow; any body gets
an answer, never a 500."""

from __future__ import annotations

import json
import logging

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from starlette.websockets import WebSocketDisconnect

try:  # starlette >= 0.37 lets a refused WebSocket upgrade answer 403; older ones close it (code 1008)
    from starlette.testclient import WebSocketDenialResponse
except ImportError:  # the minimum versions (fastapi 0.110)
    WebSocketDenialResponse = None

from soccerdecide.web.guard import MAX_BODY_BYTES, allowed_hosts, split_host
from soccerdecide.web.supervisor_app import create_app as supervisor_app
from soccerdecide.web.supervisor_session import SupervisorSession, open_replay
from soccerdecide.web.trainer_app import create_app as trainer_app

from ..shared_paths import SHARED
from .helpers import make_session

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
PORT = 8123
BASE = f"http://127.0.0.1:{PORT}"
JSON = {"content-type": "application/json"}
EVIL = "http://evil.example"


@pytest.fixture(scope="module")
def replay():
    return open_replay(LOG)


@pytest.fixture
def trainer(tmp_path):
    session = make_session(tmp_path / "data")
    app = trainer_app(session, realtime=False, hosts=allowed_hosts("127.0.0.1"), port=PORT)
    with TestClient(app, base_url=BASE) as client:
        yield client, session, tmp_path / "data"
    session.close()


@pytest.fixture
def supervisor(replay, tmp_path):
    session = SupervisorSession(replay, tmp_path / "ex.csv", log_path=LOG)
    with TestClient(supervisor_app(session, port=PORT), base_url=BASE) as client:
        yield client, session
    session.close()


def refused_lines(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if "refused" in r.getMessage()]


# ---------------------------------------------------------------- cross-site requests (a foreign page)

def test_a_cross_site_text_plain_post_does_not_connect_the_trainer(trainer, caplog):
    """The attack of the issue: a page on evil.example posts a `connect` as text/plain (no preflight)."""
    client, session, data = trainer
    body = json.dumps({"type": "connect", "operator": "Mallory", "file": "x.csv"})
    with caplog.at_level(logging.WARNING):
        r = client.post("/api/command", content=body, headers={"content-type": "text/plain", "origin": EVIL})
    assert r.status_code == 403
    assert r.json() == {"type": "error", "message": "refused: foreign Origin 'http://evil.example'"}
    assert session.world is None and not any(data.iterdir())
    assert refused_lines(caplog) == ["soccerdecide trainer: refused POST /api/command: foreign Origin "
                                     "'http://evil.example' (403)"]


def test_a_cross_site_post_does_not_label(supervisor, caplog):
    client, session = supervisor
    with caplog.at_level(logging.WARNING):
        r = client.post("/api/command", content=json.dumps({"type": "label", "action": 3, "situation": 0}),
                        headers={"content-type": "text/plain", "origin": EVIL})
    assert r.status_code == 403 and session.examples == [] and not session.examples_path.exists()
    assert len(refused_lines(caplog)) == 1


@pytest.mark.parametrize("origin", [
    EVIL, "null", f"http://127.0.0.1:{PORT + 1}", f"http://localhost.evil.example:{PORT}",
    f"http://127.0.0.1:{PORT}.evil.example", f"file://127.0.0.1:{PORT}", f"http://user@127.0.0.1:{PORT}", "",
])
def test_foreign_origins_are_refused_even_with_json(trainer, origin):
    client, session, _ = trainer
    r = client.post("/api/command", json={"type": "connect", "operator": "M"}, headers={"origin": origin})
    assert r.status_code == 403 and session.world is None


@pytest.mark.parametrize("origin", [BASE, f"http://localhost:{PORT}", f"http://[::1]:{PORT}", None])
def test_the_page_itself_and_scripts_are_served(trainer, origin):
    """Our own page sends its own origin; curl and scripts send none."""
    client, session, _ = trainer
    headers = {} if origin is None else {"origin": origin}
    r = client.post("/api/command", json={"type": "connect", "operator": "Ann"}, headers=headers)
    assert r.status_code == 200 and session.world is not None


def test_a_cross_site_fetch_without_origin_is_refused(trainer):
    client, session, _ = trainer
    r = client.post("/api/command", json={"type": "connect", "operator": "M"},
                    headers={"sec-fetch-site": "cross-site"})
    assert r.status_code == 403 and session.world is None


# ---------------------------------------------------------------- DNS rebinding (a foreign Host)

@pytest.mark.parametrize("host", ["evil.example", f"evil.example:{PORT}", f"127.0.0.1:{PORT + 1}", "127.0.0.1",
                                  f"127.0.0.1.evil.example:{PORT}", "", f"localhost:{PORT}x"])
def test_a_foreign_host_reads_nothing(trainer, supervisor, host, caplog):
    for client in (trainer[0], supervisor[0]):
        for path in ("/", "/api/state", "/api/hello", "/static/trainer.js"):
            with caplog.at_level(logging.WARNING):
                r = client.get(path, headers={"host": host})
            assert r.status_code == 403, (host, path)
            assert "refused: foreign Host header" in r.text and "Ann" not in r.text
    assert len(refused_lines(caplog)) == 8


@pytest.mark.parametrize("host", [f"127.0.0.1:{PORT}", f"localhost:{PORT}", f"LOCALHOST:{PORT}", f"[::1]:{PORT}"])
def test_loopback_hosts_with_the_port_are_served(trainer, host):
    assert trainer[0].get("/api/hello", headers={"host": host}).status_code == 200


def test_host_parsing():
    assert split_host("127.0.0.1:8000", "http") == ("127.0.0.1", 8000)
    assert split_host("[::1]:8000", "http") == ("[::1]", 8000)
    assert split_host("localhost", "http") == ("localhost", 80)
    assert split_host("localhost", "https") == ("localhost", 443)
    for bad in ("", "a b", "x@127.0.0.1", "127.0.0.1:", "127.0.0.1:x", "[::1", "h/p"):
        assert split_host(bad, "http") is None
    assert allowed_hosts("0.0.0.0") == ("127.0.0.1", "localhost", "[::1]")
    assert allowed_hosts("::1", ["Lab-PC"]) == ("127.0.0.1", "localhost", "[::1]", "lab-pc")
    assert allowed_hosts("192.168.1.5") == ("127.0.0.1", "localhost", "[::1]", "192.168.1.5")


# ---------------------------------------------------------------- the Trainer's WebSocket

def test_the_websocket_refuses_a_foreign_origin_or_host(trainer, caplog):
    client, session, _ = trainer
    with caplog.at_level(logging.WARNING):
        for headers in ({"origin": EVIL}, {"origin": "null"}, {"host": "evil.example"}):
            refused = WebSocketDenialResponse or WebSocketDisconnect
            with pytest.raises(refused) as err, client.websocket_connect(
                    f"ws://127.0.0.1:{PORT}/ws", headers=headers):
                pass  # pragma: no cover - refused before accept
            if WebSocketDenialResponse is not None:
                assert err.value.status_code == 403
            else:
                assert err.value.code == 1008
    assert session.viewers == 0 and len(refused_lines(caplog)) == 3
    assert all(" WebSocket /ws: " in line for line in refused_lines(caplog))
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws", headers={"origin": BASE}) as ws:
        assert ws.receive_json()["type"] == "hello"


def test_websocket_messages_are_held_to_the_body_rules(trainer):
    client, session, _ = trainer
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        ws.receive_json()
        ws.receive_json()
        for text, start in (("[" * 20_000 + "]" * 20_000, "malformed JSON: nested deeper than 64 levels"),
                            ('{"type": "drop", "ball": [NaN, 1]}', "malformed JSON: non-finite number NaN"),
                            ('{"type": "stop", "pad": "' + "x" * MAX_BODY_BYTES + '"}', "message too large")):
            ws.send_text(text)
            while (msg := ws.receive_json())["type"] == "state":
                pass
            assert msg["type"] == "error" and msg["message"].startswith(start)
        ws.send_json({"type": "connect", "operator": "Ann"})  # the channel is still open
        while (msg := ws.receive_json())["type"] == "state":
            pass
        assert msg["type"] == "reply" and session.world is not None


# ---------------------------------------------------------------- bodies

def test_a_json_content_type_is_required(trainer, supervisor):
    for client, cmd in ((trainer[0], {"type": "connect", "operator": "Ann"}),
                        (supervisor[0], {"type": "label", "action": 3, "situation": 0})):
        for ctype in ("text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x", None):
            headers = {} if ctype is None else {"content-type": ctype}
            r = client.post("/api/command", content=json.dumps(cmd), headers=headers)
            assert r.status_code == 415, ctype
            assert r.json()["message"].startswith("Content-Type must be application/json")
        r = client.post("/api/command", content=json.dumps(cmd), headers={"content-type": "application/json; "
                                                                          "charset=utf-8"})
        assert r.status_code == 200
    assert trainer[1].world is not None and len(supervisor[1].examples) == 1


def test_too_large_bodies_are_413_without_reading_them(trainer, supervisor):
    big = json.dumps({"type": "stop", "pad": "x" * MAX_BODY_BYTES}).encode()
    for client in (trainer[0], supervisor[0]):
        r = client.post("/api/command", content=big, headers=JSON)
        assert r.status_code == 413 and r.json()["message"].startswith("body too large")

        def chunks():  # no Content-Length: the limit is counted as the body streams in
            for _ in range(MAX_BODY_BYTES // 1024 + 2):
                yield b" " * 1024

        r = client.post("/api/command", content=chunks(), headers=JSON)
        assert r.status_code == 413 and r.json()["message"] == f"body too large (more than {MAX_BODY_BYTES} bytes)"


def test_deep_or_non_finite_json_is_400_not_500(trainer, supervisor):
    for client in (trainer[0], supervisor[0]):
        r = client.post("/api/command", content="[" * 20_000 + "]" * 20_000, headers=JSON)
        assert r.status_code == 400 and "nested deeper than 64 levels" in r.json()["message"]
        r = client.post("/api/command", content='{"type": "goto", "situation": Infinity}', headers=JSON)
        assert r.status_code == 400 and "non-finite number Infinity" in r.json()["message"]
        r = client.post("/api/command", content='{"type": "goto", "situation": 1e999}', headers=JSON)
        assert r.status_code == 400 and "too large" in r.json()["message"]


_json = st.recursive(st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False, allow_infinity=False)
                     | st.text(max_size=20),
                     lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4),
                     max_leaves=20)
_command = st.fixed_dictionaries({"type": st.sampled_from(["label", "accept", "undo", "goto", "next", "prev", "skip",
                                                           "connect", "drop", "action", "stop", "trial_start",
                                                           "operator", "disconnect"])},
                                 optional={"action": _json, "situation": _json, "from_frame": _json,
                                           "operator": _json, "file": _json, "mode": _json, "ball": _json,
                                           "skill": _json, "index": _json, "robot": _json, "velocity": _json})
_bodies = st.one_of(st.binary(max_size=300), _json.map(lambda v: json.dumps(v).encode()),
                    _command.map(lambda v: json.dumps(v).encode()))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(body=_bodies)
def test_any_body_gets_an_answer_never_a_500(trainer, supervisor, body):
    """Fuzz: whatever bytes arrive, each app answers with a JSON reply or a 4xx error and keeps serving."""
    for client in (trainer[0], supervisor[0]):
        r = client.post("/api/command", content=body, headers=JSON)
        assert r.status_code in (200, 400, 409), (body, r.status_code, r.text)
        assert isinstance(r.json(), dict)
        assert client.get("/api/state").status_code == 200
    # the supervisor's file is always what its session holds
    if supervisor[1].examples_path.exists():
        from soccerdecide.soccer2d.labels.examples import read_examples
        assert len(read_examples(supervisor[1].examples_path)) == len(supervisor[1].examples)


def test_a_page_that_reads_no_replies_is_disconnected_not_buffered(caplog):
    """The reply queue per WebSocket is bounded: a page that sends commands but reads nothing is closed
    (1008, one log line) instead of growing the server without limit; replies are never dropped silently."""
    import asyncio

    from soccerdecide.web.trainer_app import MAX_PENDING_REPLIES, _Page

    class StuckSocket:
        def __init__(self) -> None:
            self.sent: list[str] = []
            self.closed: int | None = None

        async def send_text(self, text: str) -> None:
            self.sent.append(text)

        async def close(self, code: int = 1000, reason: str = "") -> None:
            self.closed = code

    async def scenario() -> tuple[_Page, StuckSocket]:
        ws = StuckSocket()
        page = _Page(ws)  # type: ignore[arg-type]
        with caplog.at_level(logging.WARNING):
            for i in range(10 * MAX_PENDING_REPLIES):  # the pump never got to run: nothing was read
                page.reply(f"reply {i}")
        assert len(page.replies) == MAX_PENDING_REPLIES and page.overflowed
        await asyncio.wait_for(page.pump(), timeout=5)
        return page, ws

    page, ws = asyncio.run(scenario())
    assert ws.closed == 1008 and ws.sent == []
    assert [r.getMessage() for r in caplog.records] == [
        f"trainer: a page left {MAX_PENDING_REPLIES} replies unread: disconnected"]
