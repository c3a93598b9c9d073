"""Replay a recorded session through our player offline: the same code path, no server, no sockets.

`replay_commands(path, policy)` feeds every message a player received (a `SessionRecorder` file,
`soccer2d play --record DIR`) to a `RemotePlayer` whose UDP client reads the recording instead of a
socket (`ReplayClient`: parsing, stats, world model, the agent's decision, view and say choices,
command formatting all run as in a game) and returns every text the player sent, in order. The same
sensations must give the same commands: `replay_commands(path) == recorded_sends(path)` is the
byte-identity check of the client-side speed work, and timing `replay_team` is its benchmark
(`benchmarks/bench_udp_team.py`). Only the team's own decisions are replayed; the server's
answers do not depend on them here (they are read from the recording).

`python -m soccerdecide.soccer2d.team.rcss.replay DIR` replays every `*.session.gz` of DIR in this
process and prints one JSON line: sessions, how many gave exactly the recorded sends, CPU seconds of
the replays (reading the files and the first imports excluded), decision cycles and game cycles.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.client import ClientStats, ServerLost, UdpClient
from soccerdecide.soccer2d.team.rcss.player import RemotePlayer
from soccerdecide.soccer2d.team.rcss.session import DONE, SessionRecorder, read_session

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
        self.events: list[tuple[str, str]] = []  # ('r' | 's', text) in the order they happened
        self._incoming = iter(received)

    def _receive_raw(self, timeout: float) -> tuple[str, tuple[str, int]] | None:
        text = next(self._incoming, None)
        if text is None:
            raise ServerLost("the end of the recording")
        self.events.append(("r", text))
        return text, _PEER

    def new_cycle_waiting(self) -> bool:
        """Never: a recording is replayed as if every answer reached the server in time."""
        return False

    def send(self, text: str) -> None:
        self.sent.append(text)
        self.events.append(("s", text))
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
        """Decisions taken (the answers to `(think)`, which end with `(done)`)."""
        return sum(1 for s in self.sent if s.endswith(DONE))


def joined_done(sent: list[str]) -> list[str]:
    """The sends of a session as the client frames them now: a cycle's commands and its `(done)` in one
    datagram. Sessions recorded before sent them as two (the commands, then a lone `(done)`); those
    are joined, so that they still replay byte for byte (the commands themselves are unchanged)."""
    if any(s.endswith(DONE) and s != DONE for s in sent):
        return sent  # already one datagram per answer
    out: list[str] = []
    for s in sent:
        if s == DONE and out and not out[-1].endswith(DONE) and not out[-1].startswith(("(init ", "(synch_see)")):
            out[-1] += DONE
        else:
            out.append(s)
    return out


def load_recording(path: str | Path) -> Recording:
    """Read a session file; a clear one-line error when it does not start with a player's init."""
    path = Path(path)
    items = read_session(path)
    sent = joined_done([t for k, t in items if k == "s"])
    if not sent or not sent[0].startswith("(init "):
        raise SoccerdecideError(f"{path}: not a player session (its first sent message is not an init)")
    init = sent[0]
    words = init.replace("(", " ").replace(")", " ").split()
    version = int(words[words.index("version") + 1]) if "version" in words else 19
    return Recording(path, [t for k, t in items if k == "r"], sent, words[1], version, "goalie" in words[2:])


def replay_commands(recording: Recording | str | Path, policy: str = "base") -> list[str]:
    """Every text the player sends when it receives the recorded messages (init, commands, done, bye)."""
    return _replay(recording, policy).sent


def _replay(recording: Recording | str | Path, policy: str) -> ReplayClient:
    from soccerdecide.soccer2d.team.rcss.play import _agent_factory  # play imports the team registry

    rec = recording if isinstance(recording, Recording) else load_recording(recording)
    client = ReplayClient(rec.received)
    factory, talk = _agent_factory(policy, rec.team)
    player = RemotePlayer(client, rec.team, factory, version=rec.version, goalie=rec.goalie,
                          answer_deadline_s=None, talk=talk)  # no server waits offline
    player.connect()
    while player.step(None) is None:
        pass
    player.bye()
    return client


def bless(path: str | Path, out: str | Path, policy: str = "base") -> int:
    """Write `out`: the session `path` with the sends this tree makes to its received messages.

    For a deliberate change of the team's behaviour (new decisions in `team/teams/`): the recorded
    sensations stay, the expected commands become the new ones. Returns how many sends changed."""
    rec = load_recording(path)
    client = _replay(rec, policy)
    recorder = SessionRecorder(out)
    for kind, text in client.events:
        (recorder.received if kind == "r" else recorder.sent)(text)
    recorder.close()
    return sum(a != b for a, b in zip(client.sent, rec.sent, strict=False)) + abs(len(client.sent) - len(rec.sent))


def game_cycles(rec: Recording) -> int:
    """The last simulation cycle the player sensed (the time of its last `sense_body`)."""
    for text in reversed(rec.received):
        if text.startswith("(sense_body "):
            return int(text.split()[1])
    return 0


def replay_team(recordings: list[Recording], policy: str = "base") -> dict:
    """Replay every player's session: how many gave the recorded sends, and the CPU it took."""
    if recordings:
        replay_commands(recordings[0], policy)  # imports and first-use set-up, not timed
    started = time.process_time()
    identical = sum(replay_commands(rec, policy) == rec.sent for rec in recordings)
    cpu = time.process_time() - started
    return {"sessions": len(recordings), "identical": identical, "cpu_seconds": cpu,
            "decisions": max((r.cycles for r in recordings), default=0),
            "cycles": max((game_cycles(r) for r in recordings), default=0)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m soccerdecide.soccer2d.team.rcss.replay",
                                 description="Replay recorded sessions offline; one JSON line out.")
    ap.add_argument("sessions", type=Path, help="a directory of *.session.gz (soccer2d play --record DIR)")
    ap.add_argument("--policy", default="base")
    ap.add_argument("--bless", type=Path, metavar="OUT_DIR",
                    help="write each session to OUT_DIR with this tree's sends as the expected ones")
    args = ap.parse_args(argv)
    paths = sorted(args.sessions.glob("*.session.gz"))
    if not paths:
        print(f"{args.sessions}: no *.session.gz files", file=sys.stderr)
        return 2
    try:
        recordings = [load_recording(p) for p in paths]
    except (OSError, EOFError, UnicodeError, SoccerdecideError) as exc:
        print(f"{exc}", file=sys.stderr)
        return 2
    if args.bless is not None:
        for rec in recordings:
            changed = bless(rec.path, args.bless / rec.path.name, args.policy)
            print(f"{args.bless / rec.path.name}: {changed} sends changed")
        return 0
    print(json.dumps(replay_team(recordings, args.policy)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
