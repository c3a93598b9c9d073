"""Recorded sessions of one player with the real server, and the world model replayed on them.

A session (`SessionRecorder`, `soccer2d play --record DIR`) keeps every message of one connection
in order, `r TEXT` received and `s TEXT` sent (gzip text). `replay_world(path)` feeds it to two
world models: one that uses only `see` and `sense_body` (what the player has in a real game) and,
when the server sent `fullstate` too (`server::fullstate_l/r`), one that reads it (the truth). At
every `(think)` (when the player decides) it compares them: `CycleError` per cycle, with whether a
`see` came that cycle, the own position / body / neck error, the ball's position and velocity error
(when both know the ball) and the position error of the players within 20 m seen lately.
"""

from __future__ import annotations

import contextlib
import gzip
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from soccerdecide.angles import wrap_deg
from soccerdecide.soccer2d.team.rcss.messages import GlobalView, Other, See, parse_message
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld

DONE = "(done)"  # a synch-mode answer ends with it (the same datagram as the cycle's commands)


class SessionRecorder:
    """Every message of one player's connection, in order: `r TEXT` received, `s TEXT` sent."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.file = gzip.open(self.path, "wt", encoding="utf-8", compresslevel=3)  # noqa: SIM115 (open for the session)

    def received(self, text: str) -> None:
        self.file.write("r " + _escape(text) + "\n")

    def sent(self, text: str) -> None:
        self.file.write("s " + _escape(text) + "\n")

    def close(self) -> None:
        with contextlib.suppress(OSError, ValueError):
            self.file.close()


def read_session(path: str | Path) -> list[tuple[str, str]]:
    """A recorded session: [('r' | 's', message text)]."""
    out = []
    with gzip.open(path, "rt", encoding="utf-8") as f:
        for line in f:
            kind, _, text = line.rstrip("\n").partition(" ")
            if kind in ("r", "s"):
                out.append((kind, _unescape(text)))
    return out


def _escape(text: str) -> str:
    """One line per message, reversibly (backslashes, newlines and any other control characters)."""
    return text.encode("unicode_escape").decode("ascii")


def _unescape(line: str) -> str:
    return line.encode("ascii").decode("unicode_escape")


@dataclass(frozen=True)
class CycleError:
    time: int
    playmode: str
    saw: bool  # a see came this cycle
    pos: float  # m, own position
    body: float  # deg, own body direction (absolute error)
    neck: float
    ball_pos: float  # m; NaN when one of the models does not know the ball
    ball_vel: float  # m/cycle
    ball_dist: float  # m, true distance from the player to the ball
    players: float  # m, mean position error of the players within 20 m seen in the last 3 cycles


def _ang(a: float) -> float:
    return abs(wrap_deg(a))


def replay_world(path: str | Path) -> list[CycleError]:
    """The world model's error against the server's fullstate, per decision cycle of a session."""
    return [_compare(model, truth, saw) for model, truth, saw in replay_pairs(path)]


def replay_pairs(path: str | Path) -> Iterator[tuple[RemoteWorld, RemoteWorld, bool]]:
    """(built world, true world, a see came this cycle) at each `(think)` of a session once the server's
    fullstate has come: the built world uses only see, sense_body and hear, the true one the fullstate.
    The same two objects each time, updated in place."""
    model, truth = RemoteWorld("?", use_fullstate=False), RemoteWorld("?")
    saw = False
    have_truth = False
    items = read_session(path)
    # sessions before commands and (done) shared one datagram sent a lone "(done)" after the commands
    merged = any(k == "s" and t.endswith(DONE) and t != DONE for k, t in items)
    for kind, text in items:
        if kind == "s":
            if text.startswith("(init "):
                team = text.split()[1]
                model.team = truth.team = team
            elif merged or text != DONE:
                commands = text.removesuffix(DONE)
                model.sent_commands(commands)
                truth.sent_commands(commands)
            continue
        msg = parse_message(text)
        if isinstance(msg, See):
            saw = True
        if isinstance(msg, GlobalView) and msg.kind == "fullstate":
            have_truth = True
        model.update(msg)
        truth.update(msg)
        if isinstance(msg, Other) and msg.head == "think":
            if have_truth:
                yield model, truth, saw
            saw = False


def _compare(model: RemoteWorld, truth: RemoteWorld, saw: bool) -> CycleError:
    me = model.me
    pos = math.hypot(*(model.pos[me] - truth.pos[me]))
    bp = bv = math.nan
    if not math.isnan(model.ball_pos[0]) and not math.isnan(truth.ball_pos[0]):
        bp = math.hypot(*(model.ball_pos - truth.ball_pos))
        bv = math.hypot(*(model.ball_vel - truth.ball_vel))
    bd = math.hypot(*(truth.ball_pos - truth.pos[me]))
    errs = []
    for k in range(22):
        if k == me or math.isnan(model.pos[k, 0]) or math.isnan(truth.pos[k, 0]) or model.count[k] > 3:
            continue
        if math.hypot(*(truth.pos[k] - truth.pos[me])) <= 20.0:
            errs.append(math.hypot(*(model.pos[k] - truth.pos[k])))
    return CycleError(truth.time, truth.playmode, saw, pos, _ang(model.body[me] - truth.body[me]),
                      _ang(model.neck[me] - truth.neck[me]), bp, bv, bd,
                      sum(errs) / len(errs) if errs else math.nan)
