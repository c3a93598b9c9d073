"""Replay a recorded session through our player offline: the same code path, no server, no sockets.

`replay_commands(path, policy)` feeds every message a player received (a `SessionRecorder` file,
`soccer2d play --record DIR`) to a `RemotePlayer` whose UDP client reads the recording instead of a
socket (`ReplayClient`: parsing, stats, world model, the agent's decision, view and say choices,
command formatting all run as in a game) and returns every text the player sent, in order. The same
sensations must give the same commands: `replay_commands(path) == recorded_sends(path)` is the
byte-identity check of the client-side speed work, and timing `replay_team` is its benchmark
(`benchmarks/bench_udp_team.py`). Only the team's own decisions are replayed; the server's
answers do not depend on them here (they are read from the recording).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.client import ClientStats, ServerLost, UdpClient
from soccerdecide.soccer2d.team.rcss.player import RemotePlayer
from soccerdecide.soccer2d.team.rcss.session import read_session

_PEER = ("127.0.0.1", 6000)


class ReplayClient(UdpClient):
    """A `UdpClient` whose datagrams come from a recording and whose sends are kept in `sent`."""

    def __init__(self, received: list[str]) -> None:  # no socket: nothing of UdpClient.__init__ is needed
        self.server = _PEER
        self.peer = None
        self.loss_timeout = 2.0
        self.stats = ClientStats()
        self._server_ip = _PEER[0]
        self._last_heard = time.monotonic()
        self.on_receive = None
        self.sent: list[str] = []
        self._incoming = iter(received)

    def _receive_raw(self, timeout: float) -> tuple[str, tuple[str, int]] | None:
        text = next(self._incoming, None)
        if text is None:
            raise ServerLost("the end of the recording")
        return text, _PEER

    def send(self, text: str) -> None:
        self.sent.append(text)
        self.stats.sent += 1

    def close(self) -> None:
        pass


@dataclass(frozen=True)
class Recording:
    """One player's recorded session: what it received, what it sent, and how it connected."""

    path: Path
    received: list[str]
    sent: list[str]
    team: str
    version: int
    goalie: bool

    @property
    def cycles(self) -> int:
        """Decisions taken (the `(done)` answers to `(think)`)."""
        return sum(1 for s in self.sent if s == "(done)")


def load_recording(path: str | Path) -> Recording:
    """Read a session file; a clear one-line error when it does not start with a player's init."""
    path = Path(path)
    items = read_session(path)
    sent = [t for k, t in items if k == "s"]
    if not sent or not sent[0].startswith("(init "):
        raise SoccerdecideError(f"{path}: not a player session (its first sent message is not an init)")
    init = sent[0]
    words = init.replace("(", " ").replace(")", " ").split()
    version = int(words[words.index("version") + 1]) if "version" in words else 19
    return Recording(path, [t for k, t in items if k == "r"], sent, words[1], version, "goalie" in words[2:])


def replay_commands(recording: Recording | str | Path, policy: str = "base") -> list[str]:
    """Every text the player sends when it receives the recorded messages (init, commands, done, bye)."""
    from soccerdecide.soccer2d.team.rcss.play import _agent_factory  # play imports the team registry

    rec = recording if isinstance(recording, Recording) else load_recording(recording)
    client = ReplayClient(rec.received)
    player = RemotePlayer(client, rec.team, _agent_factory(policy, rec.team), version=rec.version,
                          goalie=rec.goalie)
    player.connect()
    while player.step(None) is None:
        pass
    player.bye()
    return client.sent


def replay_team(recordings: list[Recording], policy: str = "base") -> tuple[list[list[str]], float]:
    """Replay every player's session; (the sends of each, CPU seconds of the replays)."""
    started = time.process_time()
    sends = [replay_commands(rec, policy) for rec in recordings]
    return sends, time.process_time() - started
