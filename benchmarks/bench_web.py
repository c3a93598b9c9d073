"""A bounded load test of the two web apps (Trainer, supervisor): a few thousand requests on loopback.

Each app runs as the real CLI server (`soccerdecide trainer` / `soccerdecide supervisor`, uvicorn,
with the Host/Origin guard and the body checks of issue 20) in its own process on 127.0.0.1. One
client sends its requests one after another over one keep-alive connection (so the latency is the
server's answer time, not a queue), in rounds of: reads (`GET /api/state`, supervisor frames),
commands (Trainer: drop / action / stop while its 50 Hz clock steps the world and a WebSocket page
takes every state; supervisor: label + undo, each rewriting the examples file atomically), and
refused requests (a foreign Origin, a foreign Host: the 403 path). The server's resident memory is
read from /proc before the load (idle, after start-up) and after it, with its peak.

Bounded: at most `ROUNDS` x the requests per round; no request waits on another client.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx

ROUNDS = 250  # x 16 requests per round = 4,000 per app
EVIL = "http://evil.example"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def memory_mb(pid: int) -> tuple[float, float]:
    """(resident, peak resident) of a process, MB."""
    fields = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, value = line.partition(":")
        fields[key] = value
    return int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024


class Server:
    def __init__(self, args: list[str], cwd: Path) -> None:
        self.proc = subprocess.Popen([sys.executable, "-m", "soccerdecide", *args], cwd=cwd, text=True,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        while True:
            line = self.proc.stdout.readline()
            if not line:
                raise RuntimeError(self.proc.stderr.read())
            if "open http://" in line:
                break
        time.sleep(0.5)

    def stop(self) -> str:
        self.proc.send_signal(signal.SIGINT)
        out, err = self.proc.communicate(timeout=60)
        return err


class Timings:
    def __init__(self) -> None:
        self.ms: dict[str, list[float]] = {}

    def call(self, kind: str, fn, expect: int) -> httpx.Response:
        t0 = time.perf_counter()
        r = fn()
        self.ms.setdefault(kind, []).append((time.perf_counter() - t0) * 1000)
        if r.status_code != expect:
            raise RuntimeError(f"{kind}: {r.status_code} {r.text[:200]}")
        return r

    def rows(self) -> list[tuple[str, int, float, float]]:
        out = []
        for kind, values in self.ms.items():
            values = sorted(values)
            p99 = values[min(len(values) - 1, int(round(0.99 * (len(values) - 1))))]
            out.append((kind, len(values), statistics.median(values), p99))
        return out


def trainer_load(tmp: Path) -> tuple[Timings, tuple, tuple, tuple[int, int, float]]:
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    server = Server(["trainer", "--data-dir", "data", "--port", str(port)], tmp)
    before = memory_mb(server.proc.pid)
    t = Timings()
    states = [0]
    stop = threading.Event()

    def page() -> None:  # a browser tab taking every state the 50 Hz clock sends
        from websockets.sync.client import connect

        with connect(f"ws://127.0.0.1:{port}/ws", origin=base) as ws:
            while not stop.is_set():
                try:
                    ws.recv(timeout=0.5)
                    states[0] += 1
                except TimeoutError:
                    pass

    tab = threading.Thread(target=page, daemon=True)
    tab.start()
    t0 = time.perf_counter()
    cmd = {"content-type": "application/json", "origin": base}
    with httpx.Client(base_url=base, timeout=30) as c:
        t.call("command", lambda: c.post("/api/command", json={"type": "connect", "operator": "Bench"},
                                         headers=cmd), 200)
        skills = ["FORWARD_WALK", "TURN_LEFT", "TURN_RIGHT", "LEFT_WALK", "RIGHT_WALK", "BACKWARD_WALK"]
        for i in range(ROUNDS):
            for _ in range(8):
                t.call("GET /api/state", lambda: c.get("/api/state"), 200)
            t.call("command", lambda: c.post("/api/command", json={"type": "drop", "mode": "random"},
                                             headers=cmd), 200)
            for k in range(3):
                sk = skills[(i + k) % 6]
                t.call("command", lambda sk=sk: c.post("/api/command", json={"type": "action", "skill": sk},
                                                       headers=cmd), 200)
            t.call("command", lambda: c.post("/api/command", json={"type": "stop"}, headers=cmd), 200)
            t.call("refused (foreign Origin)", lambda: c.post("/api/command", content=json.dumps({"type": "stop"}),
                                                             headers={"content-type": "text/plain",
                                                                      "origin": EVIL}), 403)
            t.call("refused (foreign Host)", lambda: c.get("/api/state", headers={"host": f"evil.example:{port}"}),
                   403)
            t.call("GET /api/hello", lambda: c.get("/api/hello"), 200)
        rows = c.get("/api/state").json()["logging"]["rows"]
    after = memory_mb(server.proc.pid)
    stop.set()
    tab.join(timeout=5)
    server.stop()
    return t, before, after, (rows, states[0], time.perf_counter() - t0)


def supervisor_load(tmp: Path) -> tuple[Timings, tuple, tuple, int]:
    log = tmp / "g.rcg"
    subprocess.run([sys.executable, "-m", "soccerdecide", "soccer2d", "match", "--left", "scheme", "--right",
                    "base", "--cycles", "600", "--log", str(log)], check=True, capture_output=True, cwd=tmp)
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    server = Server(["supervisor", str(log), "--examples", str(tmp / "ex.csv"), "--port", str(port)], tmp)
    before = memory_mb(server.proc.pid)
    t = Timings()
    cmd = {"content-type": "application/json", "origin": base}
    with httpx.Client(base_url=base, timeout=30) as c:
        hello = c.get("/api/hello").json()
        frames, situations = hello["frames"], len(hello["situations"])
        for i in range(ROUNDS):
            st = None
            for _ in range(4):
                st = t.call("GET /api/state", lambda: c.get("/api/state"), 200).json()
            for k in range(4):
                t.call("GET /api/frame/i", lambda f=(7 * i + k) % frames: c.get(f"/api/frame/{f}"), 200)
            action = 1 + i % 15
            st = t.call("label (saves the file)", lambda st=st, a=action: c.post(
                "/api/command", json={"type": "label", "action": a, "situation": st["position"]},
                headers=cmd), 200).json()
            st = t.call("undo (saves the file)", lambda st=st: c.post(
                "/api/command", json={"type": "undo", "situation": st["undo_situation"]}, headers=cmd), 200).json()
            st = t.call("label (saves the file)", lambda st=st, a=action: c.post(
                "/api/command", json={"type": "label", "action": a, "situation": st["position"]},
                headers=cmd), 200).json()
            target = (5 * i) % situations
            st = t.call("navigation", lambda g=target: c.post("/api/command", json={"type": "goto", "situation": g},
                                                              headers=cmd), 200).json()
            t.call("refused (foreign Origin)", lambda: c.post("/api/command", content=json.dumps({"type": "skip"}),
                                                             headers={"content-type": "text/plain",
                                                                      "origin": EVIL}), 403)
            t.call("refused (foreign Host)", lambda: c.get("/api/state", headers={"host": f"evil.example:{port}"}),
                   403)
            stale = 0 if st["position"] else 1
            t.call("409 (a stale tab)", lambda stale=stale: c.post(
                "/api/command", json={"type": "label", "action": 3, "situation": stale}, headers=cmd), 409)
            t.call("GET /api/hello", lambda: c.get("/api/hello"), 200)
        labelled = c.get("/api/state").json()["file_rows"]
    after = memory_mb(server.proc.pid)
    server.stop()
    return t, before, after, labelled


def main() -> str:
    lines = [
        "## Web apps: a bounded load test on loopback",
        "",
        "`benchmarks/bench_web.py`: each app as the real CLI server (uvicorn, with issue 20's Host/Origin guard "
        "and body checks), one client sending its requests one after another over one keep-alive connection "
        f"({ROUNDS} rounds of 16 requests = {16 * ROUNDS:,} per app). Trainer: its 50 Hz clock runs and a "
        "WebSocket page takes every state meanwhile; commands are drop / action / stop. Supervisor: a 600-cycle "
        "game of our simulator; every label and undo rewrites the examples file atomically (CSV). Latency in ms; "
        "memory is the server process's resident set (MB) after start-up, after the load, and its peak.",
        "",
        "| app | requests | n | p50 ms | p99 ms |",
        "|---|---|---:|---:|---:|",
    ]
    mem = ["", "| app | memory before (MB) | after (MB) | peak (MB) | after the load |", "|---|---:|---:|---:|---|"]
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for name, run in (("Trainer", trainer_load), ("supervisor", supervisor_load)):
            (tmp / name).mkdir()
            t, before, after, extra = run(tmp / name)
            total = sum(len(v) for v in t.ms.values())
            for kind, n, p50, p99 in t.rows():
                lines.append(f"| {name} | {kind} | {n:,} | {p50:.2f} | {p99:.2f} |")
            what = (f"the page took {extra[1]:,} states in {extra[2]:.0f} s (a slow page skips states), "
                    f"{extra[0]} rows logged" if name == "Trainer"
                    else f"{extra} examples in the file")
            mem.append(f"| {name} ({total:,} requests) | {before[0]:.0f} | {after[0]:.0f} | {after[1]:.0f} | {what} |")
    load = os.getloadavg()[0]
    return "\n".join(lines + mem + ["", f"Load average during the run: {load:.1f} (2 cores, shared)."])


if __name__ == "__main__":
    print(main())
