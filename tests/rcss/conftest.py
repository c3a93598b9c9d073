"""A UDP peer on 127.0.0.1 that plays the real server's recorded messages to our client."""

from __future__ import annotations

import socket
import threading
import time

import pytest

from tests.shared_paths import SHARED

PROTOCOL = SHARED / "rcss2d" / "protocol"


def recorded(name: str) -> list[str]:
    """Messages of a recorded file, newlines restored (the file writes them as the two chars \\n)."""
    return [line.replace("\\n", "\n") for line in (PROTOCOL / name).read_text().splitlines() if line]


class ReplayServer(threading.Thread):
    """Answers the first datagram (init) from a fresh port, then sends `messages` in order.

    After each message starting with `wait_after` (sense_body; `(think)` for synch mode) it waits up
    to `think_s` for the client's commands and records them per cycle; `silent_after` stops sending after that many messages (server loss).
    """

    def __init__(self, messages: list[str], think_s: float = 0.05, silent_after: int | None = None,
                 wait_after: str = "(sense_body") -> None:
        super().__init__(daemon=True)
        self.messages = messages
        self.think_s = think_s
        self.silent_after = silent_after
        self.wait_after = wait_after
        self.well_known = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.well_known.bind(("127.0.0.1", 0))
        self.port = self.well_known.getsockname()[1]
        self.own = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.own.bind(("127.0.0.1", 0))
        self.init_text: str | None = None
        self.cycles: list[list[str]] = []  # commands received after each sense_body
        self.to_well_known: list[str] = []
        self.done = threading.Event()

    def run(self) -> None:
        try:
            self._serve()
        except OSError:  # the test closed the sockets: stop quietly
            pass
        finally:
            self.done.set()

    def _serve(self) -> None:
        self.well_known.settimeout(30)  # the client may first import the whole CLI on a loaded machine
        data, client = self.well_known.recvfrom(8192)
        self.init_text = data.rstrip(b"\x00").decode()
        self.own.settimeout(self.think_s)
        for i, msg in enumerate(self.messages):
            if self.silent_after is not None and i >= self.silent_after:
                break
            self.own.sendto(msg.encode() + b"\x00", client)
            if msg.startswith(self.wait_after):
                got: list[str] = []
                deadline = time.monotonic() + self.think_s
                while time.monotonic() < deadline:
                    try:
                        data, _ = self.own.recvfrom(8192)
                        got.append(data.rstrip(b"\x00").decode())
                    except TimeoutError:
                        break
                    if self.wait_after == "(think)" and got[-1].endswith("(done)"):
                        break  # synch mode: the client said it is done with this cycle
                self.cycles.append(got)
        self.well_known.settimeout(0.05)
        try:
            while True:
                data, _ = self.well_known.recvfrom(8192)
                self.to_well_known.append(data.decode())
        except TimeoutError:
            pass
        self.done.set()

    def close(self) -> None:
        self.join(timeout=10)
        self.well_known.close()
        self.own.close()


@pytest.fixture
def replay_server():
    servers: list[ReplayServer] = []

    def start(messages, **kw) -> ReplayServer:
        s = ReplayServer(messages, **kw)
        s.start()
        servers.append(s)
        return s

    yield start
    for s in servers:
        s.close()
