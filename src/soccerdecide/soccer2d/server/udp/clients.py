"""The server's view of one connected client: a player, an online coach or the trainer.

Every client gets its own UDP socket (an ephemeral port on the server's address), as rcssserver
gives each `RemoteClient` one: the init reply comes from it, and the client talks to it from then on.
"""

from __future__ import annotations

import contextlib
import re
import socket
import time
from dataclasses import dataclass, field

# (init TEAM (version V) (goalie)) / (init (version V)) / (reconnect TEAM UNUM)
PLAYER_INIT = re.compile(r"^\(init\s+([^\s()]+)\s*(?:\(version\s+([0-9.]+)\s*\))?\s*(\(goalie\))?\s*\)$")
COACH_INIT = re.compile(r"^\(init\s+([^\s()]+)?\s*(?:\(version\s+([0-9.]+)\s*\))?\s*\)$")
RECONNECT = re.compile(r"^\(reconnect\s+([^\s()]+)\s+(\d+)\s*\)$")
TEAM_NAME = re.compile(r"^[-_a-zA-Z0-9]{1,15}$")
MAX_DATAGRAM = 8192


def version_of(text: str | None, default: int = 3) -> int:
    """The protocol version (`(version 18)`, `(version 15.1)`: 15), rcssserver's default 3."""
    if not text:
        return default
    try:
        return int(float(text))
    except ValueError:
        return default


@dataclass(eq=False)
class Client:
    sock: socket.socket
    addr: tuple[str, int]
    version: int
    last_heard: float = field(default_factory=time.monotonic)
    done: bool = False
    alive: bool = True

    def send(self, text: str) -> None:
        """One message, NUL-terminated as rcssserver sends it; a vanished peer is not an error."""
        if not self.alive:
            return
        with contextlib.suppress(OSError):
            self.sock.sendto(text.encode("utf-8", "replace") + b"\x00", self.addr)


@dataclass(eq=False)
class PlayerClient(Client):
    index: int = 0  # 0..21 in the physics arrays
    side: str = "l"
    unum: int = 1
    team: str = ""
    goalie: bool = False
    synch_see: bool = False
    see_count: int = 0
    # ear: (complete, partial) hearing of the left and the right team's players: complete on, partial
    # off by default (`AudioSenderPlayerv8`'s M_*_complete true, M_*_partial false): a say beyond the
    # hearing capacity is not heard at all until the player asks for `(ear (on our partial))`
    ear: dict = field(default_factory=lambda: {"l": [True, False], "r": [True, False]})


@dataclass(eq=False)
class CoachClient(Client):
    side: str | None = None  # None: the trainer (offline coach)
    team: str = ""
    eye: bool = False
    ear: bool = False


@dataclass(eq=False)
class MonitorClient(Client):
    """A monitor (rcssmonitor, soccerwindow2) of the text protocol 3-5."""
