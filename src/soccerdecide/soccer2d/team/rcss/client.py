"""UDP clients for rcssserver: a player (port 6000) and a trainer (port 6001).

The protocol (rcssserver manual, "Soccer Server Protocol"): the client sends `(init ...)` to the
server's well-known port; the server answers from a fresh port that is this client's own for the
rest of the connection; every message is one S-expression, NUL-terminated. A client that hears
nothing for `loss_timeout` seconds decides the server is gone (`ServerLost`).

Python's socket module is all that is needed; librcsc (C++) is the reference client and cannot be
used from Python, hence this small hand-written one.
"""

from __future__ import annotations

import select
import socket
import time
from collections import Counter, deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.messages import (
    InitReply,
    Message,
    ServerError,
    Unparsed,
    Warning_,
    parse_message,
)

MAX_DATAGRAM = 8192
# what the server sends only when a new cycle has begun (synch mode: sense_body, see, fullstate, think)
NEW_CYCLE_HEADS = ("(sense_body ", "(see ", "(fullstate ", "(think)")


class ServerLost(SoccerdecideError):
    """The server stopped talking (no message within the loss timeout)."""


@dataclass
class ClientStats:
    received: Counter = field(default_factory=Counter)
    unparsed: int = 0
    errors: Counter = field(default_factory=Counter)
    warnings: Counter = field(default_factory=Counter)
    sent: int = 0
    foreign: int = 0  # datagrams from another address than the server's, dropped unread
    unparsed_examples: list[str] = field(default_factory=list)


class UdpClient:
    """One UDP conversation with the server: init, receive parsed messages, send commands."""

    def __init__(self, host: str = "127.0.0.1", port: int = 6000, *, loss_timeout: float = 2.0) -> None:
        self.server = (host, int(port))
        self.peer: tuple[str, int] | None = None  # the server's port for this client, after init
        self.loss_timeout = float(loss_timeout)
        self.stats = ClientStats()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1" if host in ("127.0.0.1", "localhost") else "0.0.0.0", 0))
        try:
            self._server_ip = socket.gethostbyname(host)
        except OSError as exc:
            self.sock.close()
            raise SoccerdecideError(f"server host {host!r}: cannot resolve it ({exc})") from None
        self._last_heard = time.monotonic()
        self.on_receive: Callable[[str], None] | None = None  # sees every message text (recording)
        self._backlog: deque[tuple[str, tuple[str, int]]] = deque()  # read ahead, not yet received
        self._refused = False

    def _from_server(self, addr: tuple[str, int]) -> bool:
        """After init only the server's port for this client may talk to it; before, only its host."""
        if self.peer is not None:
            return addr == self.peer
        return addr[0] == self._server_ip

    def send(self, text: str) -> None:
        target = self.peer or self.server
        self.sock.sendto(text.encode() + b"\x00", target)
        self.stats.sent += 1

    def new_cycle_waiting(self) -> bool:
        """The server has sent the next cycle's messages (read ahead, kept for `receive` in order).

        In synch mode nothing of a new cycle comes while the server waits for our `(done)`: seeing
        one means it gave up waiting and moved on. Other datagrams (a coach's player type change)
        may come at any time and do not count.
        """
        try:
            while select.select([self.sock], [], [], 0)[0]:
                data, addr = self.sock.recvfrom(MAX_DATAGRAM)
                self._backlog.append((data.rstrip(b"\x00").decode("utf-8", "replace"), addr))
        except ConnectionRefusedError:
            self._refused = True
        except (OSError, ValueError):  # a closed socket: nothing more will come
            pass
        return any(self._from_server(addr) and text.startswith(NEW_CYCLE_HEADS) for text, addr in self._backlog)

    def _receive_raw(self, timeout: float) -> tuple[str, tuple[str, int]] | None:
        if self._backlog:
            return self._backlog.popleft()
        if self._refused:
            raise ServerLost(f"server {self.server[0]}:{self.server[1]} refused the connection")
        self.sock.settimeout(max(timeout, 1e-3))
        try:
            data, addr = self.sock.recvfrom(MAX_DATAGRAM)
        except TimeoutError:
            return None
        except ConnectionRefusedError:
            raise ServerLost(f"server {self.server[0]}:{self.server[1]} refused the connection") from None
        return data.rstrip(b"\x00").decode("utf-8", "replace"), addr

    def receive(self, timeout: float | None = None) -> Message | None:
        """The next message, or None after `timeout` s; ServerLost after `loss_timeout` of silence."""
        limit = self.loss_timeout if timeout is None else min(timeout, self.loss_timeout)
        got = self._receive_raw(limit)
        now = time.monotonic()
        if got is not None and not self._from_server(got[1]):
            self.stats.foreign += 1  # another program's datagram: neither read nor taken as a sign of life
            got = None
        if got is None:
            if now - self._last_heard >= self.loss_timeout:
                raise ServerLost(f"no message from the server {self.server[0]}:{self.server[1]} for "
                                 f"{self.loss_timeout:g} s: it has gone away")
            return None
        text, addr = got
        self._last_heard = now
        if self.on_receive is not None:
            self.on_receive(text)
        msg = parse_message(text)
        self.stats.received[type(msg).__name__] += 1
        if isinstance(msg, Unparsed):
            self.stats.unparsed += 1
            if len(self.stats.unparsed_examples) < 20:
                self.stats.unparsed_examples.append(f"{msg.reason}: {text[:120]}")
        elif isinstance(msg, ServerError):
            self.stats.errors[msg.text] += 1
        elif isinstance(msg, Warning_):
            self.stats.warnings[msg.text] += 1
        if isinstance(msg, InitReply) and self.peer is None:
            self.peer = addr
        return msg

    def messages(self) -> Iterator[Message]:
        """Messages as they come, until the server is lost (ServerLost) or the caller stops."""
        while True:
            msg = self.receive()
            if msg is not None:
                yield msg

    def wait_init(self, init_text: str, attempts: int = 3) -> InitReply:
        """Send the init message and wait for the server's init reply."""
        for _ in range(attempts):
            self.send(init_text)
            deadline = time.monotonic() + self.loss_timeout
            while time.monotonic() < deadline:
                got = self._receive_raw(deadline - time.monotonic())
                if got is None:
                    break
                text, addr = got
                if not self._from_server(addr):
                    self.stats.foreign += 1
                    continue
                if self.on_receive is not None:
                    self.on_receive(text)
                msg = parse_message(text)
                if isinstance(msg, InitReply):
                    self.peer = addr
                    self._last_heard = time.monotonic()
                    self.stats.received["InitReply"] += 1
                    return msg
                if isinstance(msg, ServerError):
                    raise SoccerdecideError(f"server {self.server[0]}:{self.server[1]} refused "
                                            f"{init_text}: {msg.text}")
        raise ServerLost(f"no answer to {init_text} from {self.server[0]}:{self.server[1]} "
                         f"within {attempts * self.loss_timeout:g} s: is the server running?")

    def close(self) -> None:
        self.sock.close()


def player_init(team: str, version: int = 19, goalie: bool = False) -> str:
    if not 1 <= int(version) <= 19:
        raise SoccerdecideError(f"protocol version {version} is not supported (1..19)")
    if not team or any(c in team for c in ' ()"'):
        raise SoccerdecideError(f"team name {team!r} must be one word without parentheses or quotes")
    return f"(init {team} (version {version}){' (goalie)' if goalie else ''})"


def trainer_init(version: int = 19) -> str:
    return f"(init (version {version}))"
