"""`ServerProcess`: `rcssservermj` started on free loopback ports in a temporary folder, stopped by its PID."""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from soccerdecide.humanoid.link.messages import LinkError


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def server_command() -> list[str]:
    """How to run rcssservermj: the console script beside this Python, else `python -m rcsssmj`."""
    exe = Path(sys.executable).with_name("rcssservermj")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("rcssservermj")
    return [found] if found else [sys.executable, "-m", "rcsssmj"]


class ServerProcess:
    """`rcssservermj --no-render --no-realtime --sync --host 127.0.0.1` on free ports, in a temp dir."""

    def __init__(self, *, host: str = "127.0.0.1", startup_timeout: float = 30.0) -> None:
        self.host = host
        self.agent_port = free_port()
        self.monitor_port = free_port()
        while self.monitor_port == self.agent_port:
            self.monitor_port = free_port()
        self.workdir = Path(tempfile.mkdtemp(prefix="rcssservermj-"))
        cmd = [
            *server_command(), "--no-render", "--no-realtime", "--sync", "--host", host,
            "--aport", str(self.agent_port), "--mport", str(self.monitor_port),
        ]  # fmt: skip
        self._log = open(self.workdir / "stdout.log", "wb")  # noqa: SIM115 (closed in stop())
        try:
            self.proc = subprocess.Popen(
                cmd, cwd=self.workdir, stdout=self._log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                start_new_session=True,
            )  # fmt: skip
        except OSError as exc:
            self._log.close()
            raise LinkError(f"cannot start rcssservermj ({exc}); install it: pip install 'soccerdecide[mujoco]'") from None
        self.pid = self.proc.pid
        deadline = time.monotonic() + startup_timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                tail = (self.workdir / "stdout.log").read_text(errors="replace")[-300:]
                self.stop()
                raise LinkError(f"rcssservermj exited at start (code {self.proc.returncode}): {tail!r}")
            if self._listening(self.agent_port) and self._listening(self.monitor_port):
                return
            time.sleep(0.1)
        self.stop()
        raise LinkError(f"rcssservermj did not open ports {self.agent_port}/{self.monitor_port} in {startup_timeout} s")

    def _listening(self, port: int) -> bool:
        # The server logs 'listening' lines; a probe connection would register as an agent or monitor.
        try:
            text = (self.workdir / "console.log").read_text(errors="replace")
        except OSError:
            return False
        return f"connections on {self.host}:{port}" in text

    @property
    def address(self) -> str:
        return f"{self.host}:{self.agent_port}:{self.monitor_port}"

    def stop(self, timeout: float = 10.0) -> int | None:
        """SIGINT (the server's own clean shutdown), then SIGKILL by PID after `timeout` s."""
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(self.pid, signal.SIGKILL)
                self.proc.wait(5)
        with contextlib.suppress(Exception):
            self._log.close()
        shutil.rmtree(self.workdir, ignore_errors=True)
        return self.proc.returncode

    def __enter__(self) -> ServerProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
