"""The real servers (`soccerdecide trainer` / `supervisor` processes on loopback): cross-site and
DNS-rebinding requests and WebSocket upgrades get 403 and one line in the server's log; a second
supervisor on the same examples file refuses to start with one line, so no label is lost."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from soccerdecide.soccer2d.labels.examples import read_examples

from ..shared_paths import SHARED

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
EVIL = "http://evil.example"
pytestmark = pytest.mark.slow


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """A CLI server process; `ready()` waits for its "open http://..." line."""

    def __init__(self, args: list[str], cwd: Path) -> None:
        self.stderr_path = cwd / f"stderr-{len(list(cwd.glob('stderr-*')))}.txt"
        self.stderr = open(self.stderr_path, "w")  # noqa: SIM115
        self.proc = subprocess.Popen([sys.executable, "-m", "soccerdecide", *args], cwd=cwd, text=True,
                                     stdout=subprocess.PIPE, stderr=self.stderr)
        self.out: list[str] = []

    def ready(self, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                raise AssertionError(f"server ended: {self.stderr_path.read_text()}")
            self.out.append(line)
            if "open http://" in line:
                time.sleep(0.3)  # uvicorn binds right after printing
                return
        raise AssertionError("server did not start")

    def stop(self) -> str:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:  # pragma: no cover
                self.proc.kill()
        self.stderr.close()
        return self.stderr_path.read_text()


def refused(stderr: str) -> list[str]:
    return [ln for ln in stderr.splitlines() if "refused" in ln]


def test_trainer_server_refuses_foreign_pages(tmp_path):
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    server = Server(["trainer", "--data-dir", "data", "--port", str(port)], tmp_path)
    try:
        server.ready()
        body = json.dumps({"type": "connect", "operator": "Mallory"})
        r = httpx.post(f"{base}/api/command", content=body, headers={"content-type": "text/plain", "origin": EVIL})
        assert r.status_code == 403
        r = httpx.get(f"{base}/api/state", headers={"host": f"evil.example:{port}"})  # DNS rebinding
        assert r.status_code == 403
        with pytest.raises(InvalidStatus) as err, connect(f"ws://127.0.0.1:{port}/ws", origin=EVIL):
            pass  # pragma: no cover
        assert err.value.response.status_code == 403
        with connect(f"ws://127.0.0.1:{port}/ws", origin=base) as ws:  # the page itself
            assert json.loads(ws.recv(timeout=10))["type"] == "hello"
        r = httpx.post(f"{base}/api/command", json={"type": "connect", "operator": "Ann"}, headers={"origin": base})
        assert r.status_code == 200
        assert httpx.get(f"{base}/api/state").json()["operator"] == "Ann"
    finally:
        stderr = server.stop()
    assert refused(stderr) == [
        "soccerdecide trainer: refused POST /api/command: foreign Origin 'http://evil.example' (403)",
        f"soccerdecide trainer: refused GET /api/state: foreign Host header 'evil.example:{port}' (403)",
        "soccerdecide trainer: refused WebSocket /ws: foreign Origin 'http://evil.example' (403)",
    ]
    assert "Traceback" not in stderr
    assert not list((tmp_path / "data").glob("*Mallory*"))


def label_all(base: str, n: int) -> None:
    for _ in range(n):
        st = httpx.get(f"{base}/api/state").json()
        r = httpx.post(f"{base}/api/command", json={"type": "label", "action": 1, "situation": st["position"]})
        assert r.status_code == 200, r.text


def test_two_supervisor_processes_on_one_file_lose_no_label(tmp_path):
    """The issue's case: two supervisors each labelling 5 on one file kept 8 of 10. Now the second one
    refuses to start while the first runs (even after the first was SIGKILLed, the kernel frees it)."""
    examples = tmp_path / "ex.csv"
    p1, p2 = free_port(), free_port()
    first = Server(["supervisor", str(LOG), "--examples", str(examples), "--port", str(p1)], tmp_path)
    try:
        first.ready()
        label_all(f"http://127.0.0.1:{p1}", 5)
        second = subprocess.run([sys.executable, "-m", "soccerdecide", "supervisor", str(LOG), "--examples",
                                 str(examples), "--port", str(p2)], cwd=tmp_path, capture_output=True, text=True,
                                timeout=120)
        assert second.returncode == 2 and second.stdout == ""
        assert second.stderr == (f"soccerdecide: error: {examples} is in use by another supervisor (process "
                                 f"{first.proc.pid}): stop it first, or give another file\n")
        r = httpx.post(f"http://127.0.0.1:{p1}/api/command", content=json.dumps({"type": "skip"}),
                       headers={"content-type": "text/plain", "origin": EVIL})
        assert r.status_code == 403
    finally:
        os.kill(first.proc.pid, signal.SIGKILL)  # a hard kill: the lock goes with the process
        first.proc.wait(timeout=30)
        stderr = first.stop()
    assert len(refused(stderr)) == 1
    assert len(read_examples(examples)) == 5
    again = Server(["supervisor", str(LOG), "--examples", str(examples), "--port", str(p2)], tmp_path)
    try:
        again.ready()
        assert "(5 example(s) read, 5 of these situations labelled)" in "".join(again.out)
        label_all(f"http://127.0.0.1:{p2}", 5)
    finally:
        again.stop()
    assert len(read_examples(examples)) == 10
    assert not examples.with_name("ex.csv.lock").exists()  # a clean stop removes its lock file
