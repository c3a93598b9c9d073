"""The inside of `realgame.play_game`: runs in a private network namespace, one game, then exits.

`python -m soccerdecide.soccer2d.team.rcss.netns_game SPEC.json` (started by `realgame` under `unshare
--net`): brings the loopback interface up, starts rcssserver with the spec's options, starts the
left team's clients and waits until the server reports all its players connected (so that it gets
the left side), then the right team's, waits for the server to end the game, gives the clients a
moment to leave, ends what is left (by process id: only what it started), and writes
`SPEC_DIR/outcome.json`: per client its processes' exit codes and CPU seconds (from `wait4`), how
many players the server saw connect, and the server's own output.
"""

from __future__ import annotations

import fcntl
import json
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

_CONNECTED = re.compile(r"A new \(v\d+\) player \((.+) (\d+)\) connected\.")
SIOCGIFFLAGS, SIOCSIFFLAGS, IFF_UP = 0x8913, 0x8914, 0x1


def loopback_up() -> None:
    """`ip link set lo up` without iproute2: the SIOCSIFFLAGS ioctl on 'lo'."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        req = struct.pack("16sH14s", b"lo", 0, b"\x00" * 14)
        flags = struct.unpack("16sH14s", fcntl.ioctl(s.fileno(), SIOCGIFFLAGS, req))[1]
        fcntl.ioctl(s.fileno(), SIOCSIFFLAGS, struct.pack("16sH14s", b"lo", flags | IFF_UP, b"\x00" * 14))


class ServerWatch(threading.Thread):
    """Reads the server's stdout (a pseudo-terminal, so that it is line-buffered): keeps every line
    and counts connected players per team."""

    def __init__(self, proc: subprocess.Popen, master_fd: int, log: Path, alive) -> None:
        super().__init__(daemon=True)
        self.proc = proc
        self.alive = alive
        self.master_fd = master_fd
        self.log = log
        self.lines: list[str] = []
        self.connected: dict[str, set[int]] = {}
        self.ready = threading.Event()
        self.changed = threading.Condition()

    def _lines(self):
        buf = b""
        while True:
            try:
                chunk = os.read(self.master_fd, 4096)
            except OSError:  # EIO: the server closed its terminal (it ended)
                chunk = b""
            if not chunk:
                if buf:
                    yield buf.decode("utf-8", "replace")
                return
            buf += chunk
            *lines, buf = buf.split(b"\n")
            for line in lines:
                yield line.decode("utf-8", "replace").rstrip("\r")

    def run(self) -> None:
        with self.log.open("w") as out:
            for line in self._lines():
                out.write(line + "\n")
                out.flush()
                self.lines.append(line)
                m = _CONNECTED.search(line)
                with self.changed:
                    if m:
                        self.connected.setdefault(m.group(1), set()).add(int(m.group(2)))
                    if "Waiting for players to connect" in line or "Hit CTRL-C" in line:
                        self.ready.set()
                    self.changed.notify_all()
        with self.changed:
            self.ready.set()
            self.changed.notify_all()

    def wait_players(self, team: str, n: int, timeout: float,
                     clients_alive: Callable[[], bool] | None = None) -> int:
        """How many of `team` connected, waiting up to `timeout` s for `n` (less if its processes all ended)."""
        deadline = time.monotonic() + timeout
        with self.changed:
            while len(self.connected.get(team, ())) < n and self.alive(self.proc) \
                    and (clients_alive is None or clients_alive()):
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self.changed.wait(min(left, 0.2))
            return len(self.connected.get(team, ()))


class Started:
    """Processes this run started, reaped with wait4 for their CPU time."""

    def __init__(self) -> None:
        self.procs: list[tuple[str, subprocess.Popen]] = []
        self.usage: dict[int, tuple[int | None, float, float]] = {}  # pid -> (exit code, user s, system s)
        self.lock = threading.Lock()

    def start(self, owner: str, argv: list[str], **kw) -> subprocess.Popen:
        p = subprocess.Popen(argv, **kw)
        self.procs.append((owner, p))
        return p

    def reap(self, p: subprocess.Popen, timeout: float) -> bool:
        """Wait up to `timeout` s for p; True when it has ended (and its usage is recorded)."""
        if p.pid in self.usage:
            return True
        deadline = time.monotonic() + timeout
        while True:
            with self.lock:
                if p.pid in self.usage:
                    return True
                try:
                    pid, status, ru = os.wait4(p.pid, os.WNOHANG)
                except ChildProcessError:  # reaped elsewhere: ended, usage unknown
                    self.usage[p.pid] = (p.returncode, 0.0, 0.0)
                    return True
                if pid == p.pid:
                    code = os.waitstatus_to_exitcode(status)
                    p.returncode = code
                    self.usage[p.pid] = (code, ru.ru_utime, ru.ru_stime)
                    return True
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.05)

    def alive(self, p: subprocess.Popen) -> bool:
        return not self.reap(p, 0.0)

    def end_all(self, grace: float) -> None:
        """Ask every process still running to stop (SIGTERM by pid), then SIGKILL after `grace` s."""
        for _, p in self.procs:
            if self.alive(p):
                with _quiet():
                    p.send_signal(signal.SIGTERM)
        for _, p in self.procs:
            if not self.reap(p, grace):
                with _quiet():
                    p.kill()
                self.reap(p, 5.0)


def _last_line(path: Path) -> str:
    """A client's last line of output (its one-line error), or a note that it wrote nothing."""
    try:
        lines = [ln for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        lines = []
    return lines[-1].strip()[:300] if lines else "it wrote nothing"


class _quiet:
    def __enter__(self):
        return self

    def __exit__(self, *exc) -> bool:
        return exc[0] is not None and issubclass(exc[0], ProcessLookupError | OSError)


def run(spec: dict) -> dict:
    out_dir = Path(spec["out_dir"])
    env = dict(spec["env"])
    started = Started()
    outcome: dict = {"clients": [], "server": {}, "error": None}
    t0 = time.monotonic()
    try:
        loopback_up()
        master, slave = os.openpty()
        server = started.start("server", spec["server_argv"], env=env, cwd=str(out_dir), stdout=slave,
                               stderr=slave, stdin=subprocess.DEVNULL)
        os.close(slave)
        watch = ServerWatch(server, master, out_dir / "server.out", started.alive)
        watch.start()
        if not watch.ready.wait(15.0) or not started.alive(server):
            raise RuntimeError("rcssserver did not start: " + " | ".join(watch.lines[-3:]))
        time.sleep(0.2)
        for client in spec["clients"]:
            procs: list[subprocess.Popen] = []

            def any_alive(procs=procs) -> bool:
                return any(started.alive(p) for p in procs)

            stdout = (out_dir / f"{client['label']}.out").open("w")
            for k, argv in enumerate(client["argvs"]):
                procs.append(started.start(client["label"], argv, env=env, cwd=client.get("cwd") or str(out_dir),
                                           stdout=stdout, stderr=subprocess.STDOUT))
                if client.get("stagger"):
                    time.sleep(client["stagger"])
                    if k == 0 and len(client["argvs"]) > 1:
                        # one process per player, the first the goalie: let it connect first, else on a busy
                        # machine a field player can take number 1 (and play the goalie's role without catching)
                        watch.wait_players(client["team"], 1, spec["connect_timeout"], any_alive)
            n = watch.wait_players(client["team"], client["players"], spec["connect_timeout"], any_alive)
            outcome["clients"].append({"label": client["label"], "team": client["team"], "connected_at_start": n,
                                       "pids": [p.pid for p in procs]})
            if n < client["players"] and not any_alive():
                stdout.flush()
                raise RuntimeError(f"only {n} of {client['players']} players of {client['team']} connected: "
                                   f"its processes ended (exit {[p.returncode for p in procs]}): "
                                   f"{_last_line(out_dir / (client['label'] + '.out'))}")
            if n < client["players"]:
                raise RuntimeError(f"only {n} of {client['players']} players of {client['team']} connected "
                                   f"within {spec['connect_timeout']:g} s")
        if not started.reap(server, spec["game_timeout"]):
            raise RuntimeError(f"the game did not end within {spec['game_timeout']:g} s")
        for _, p in started.procs[1:]:  # clients notice the end (time_over) or the silence (2 s)
            started.reap(p, max(0.0, spec["leave_timeout"] - 0.0))
    except Exception as exc:  # reported in outcome.json; the caller turns it into one line
        outcome["error"] = f"{exc.__class__.__name__}: {exc}"
    finally:
        started.end_all(grace=2.0)
    outcome["wall_seconds"] = time.monotonic() - t0
    code, user, system = started.usage.get(started.procs[0][1].pid, (None, 0.0, 0.0)) if started.procs else \
        (None, 0.0, 0.0)
    outcome["server"] = {"exit": code, "cpu_seconds": user + system,
                         "lines": watch.lines[-40:] if "watch" in locals() else []}
    for c in outcome["clients"]:
        use = [started.usage.get(pid, (None, 0.0, 0.0)) for pid in c["pids"]]
        c["exit_codes"] = [u[0] for u in use]
        c["cpu_seconds"] = sum(u[1] + u[2] for u in use)
        if "watch" in locals():
            c["connected_total"] = len(watch.connected.get(c["team"], ()))
    return outcome


def main(argv: list[str]) -> int:
    spec_path = Path(argv[0])
    spec = json.loads(spec_path.read_text())

    def stop(signum, frame):  # the caller gave up (Ctrl-C or its timeout): end what we started
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    try:
        outcome = run(spec)
    except KeyboardInterrupt:
        outcome = {"error": "interrupted", "clients": [], "server": {}}
    tmp = spec_path.with_name("outcome.json.tmp")
    tmp.write_text(json.dumps(outcome, indent=1))
    tmp.replace(spec_path.with_name("outcome.json"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
