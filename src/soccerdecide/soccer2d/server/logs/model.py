"""What a game log (.rcg) holds, in memory: `PlayerShow`, `Show` (or `LazyShow`), `UnknownLine`, `RcgLog`.

The data model every reader fills (text 4/5/6 in `reader`, binary 3 in `rcg3`) and every writer
lays out (`lines`, `writer`); fields as the server writes them.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field
from typing import NamedTuple

from soccerdecide.errors import SoccerdecideError


@dataclass(slots=True)
class PlayerShow:
    """One player in a show line (fields as the server writes them)."""

    side: str
    unum: int
    type_id: int
    state: int
    x: float
    y: float
    vx: float
    vy: float
    body: float
    neck: float
    point: tuple[float, float] | None
    view_quality: str
    view_width: float
    focus_point: tuple[float, float] | None
    stamina: float
    effort: float
    recovery: float
    capacity: float | None
    focus: tuple[str, int] | None
    counts: tuple[int, ...]


@dataclass(slots=True)
class Show:
    """One frame: the state at game time `time`.

    `stoppage` counts the frames before this one with the same `time` (0, 1, 2, ... while the clock
    is stopped), so `(time, stoppage)` identifies a frame; it equals the `S` of the .rcl lines sent
    in answer to this frame (checked on the real ULG6 + rcl pair). `row` is the line number (text
    logs) or the byte offset of the record (binary logs). `teams` are the team names in force
    (`null` before a team connects); `penalties` are set only by a monitor `(tm ...)` group carrying
    penalty counts.
    """

    time: int
    ball: tuple[float, float, float, float]
    players: list[PlayerShow]
    playmode: str = ""
    score: tuple[int, int] = (0, 0)
    stoppage: int = 0
    row: int = 0
    teams: tuple[str, str] | None = None
    penalties: tuple[int, ...] | None = None

    def player(self, side: str, unum: int) -> PlayerShow:
        for p in self.players:
            if p.side == side and p.unum == unum:
                return p
        raise KeyError((side, unum))


_POSITIONS = re.compile(r"\(\(([lr]) (\d+)\) (\S+) (\S+) (\S+) (\S+)")
_BALL = re.compile(r"\(\(b\) (\S+) (\S+) ")


class LazyShow:
    """A show line kept as text and parsed on first use of `ball` / `players` (a `Show` otherwise).

    A replay touches every frame's ball and player positions (who can kick?) but the full players
    (22 `PlayerShow`s) only of the frames where someone can: `positions` reads just those numbers
    from the text, the same tokens `parse_show` reads, so they are the same floats. `parse` is the
    `reader.parse_show` that checks and builds the full show (a malformed line raises ValueError
    then, with the row; an eager reader would have kept it in `unknown_lines`)."""

    __slots__ = ("time", "playmode", "score", "stoppage", "row", "teams", "penalties", "line", "_parse", "_show")

    def __init__(self, time: int, line: str, parse, row: int = 0) -> None:
        self.time, self.line, self._parse, self.row = time, line, parse, row
        self.playmode, self.score, self.stoppage = "", (0, 0), 0
        self.teams: tuple[str, str] | None = None
        self.penalties: tuple[int, ...] | None = None
        self._show: Show | None = None

    def show(self) -> Show:
        """The parsed `Show` (parsed once), with this frame's bookkeeping."""
        if self._show is None:
            s = self._parse(self.line)
            s.playmode, s.score, s.stoppage, s.row = self.playmode, self.score, self.stoppage, self.row
            s.teams, s.penalties = self.teams, self.penalties
            self._show = s
        return self._show

    @property
    def ball(self) -> tuple[float, float, float, float]:
        return self.show().ball

    @property
    def players(self) -> list[PlayerShow]:
        return self.show().players

    def player(self, side: str, unum: int) -> PlayerShow:
        return self.show().player(side, unum)

    def positions(self) -> tuple[float, float, list[tuple[str, int, int, int, float, float]]]:
        """Ball x, y and every player's (side, unum, type_id, state, x, y), without building the show
        (the full parse when the text has another spacing than the writers' single spaces)."""
        if self._show is None:
            b = _BALL.search(self.line)
            found = _POSITIONS.findall(self.line)
            if b is not None and len(found) == self.line.count(" ((") - 1:
                try:
                    return float(b.group(1)), float(b.group(2)), [
                        (side, int(unum), int(t), int(st, 16), float(x), float(y)) for side, unum, t, st, x, y in found]
                except ValueError:
                    pass  # the full parse says what is wrong, with the row
        s = self.show()
        return s.ball[0], s.ball[1], [(p.side, p.unum, p.type_id, p.state, p.x, p.y) for p in s.players]


class _UnknownLineFields(NamedTuple):
    row: int
    text: str


class UnknownLine(_UnknownLineFields):
    """A line the reader did not use: `(row, text)` (a 2-tuple, as callers unpack it) plus `.reason`.

    `row` is the line number (text logs) or the byte offset (binary logs); `text` the line as read
    (undecodable bytes kept as surrogate escapes).
    """

    def __new__(cls, row: int, text: str, reason: str = "unknown line") -> UnknownLine:
        self = super().__new__(cls, row, text)
        self.reason = reason
        return self

    def __repr__(self) -> str:
        return f"UnknownLine(row={self.row}, text={self.text[:60]!r}, reason={self.reason!r})"


@dataclass
class RcgLog:
    """A game log in memory: parameters, events, every show, and what could not be read.

    `teams` rows are `(time, left, right, score_l, score_r)`; `penalties` rows `(time, score_l,
    miss_l, score_r, miss_r)` when the team lines carry penalty counts. `unknown_lines` keeps every
    line that is not a known record or that failed to parse (with `.reason`); `warnings` notes a
    cut-off end of file. `format` is "text" or "binary", `compressed` whether the file was gzip.
    """

    version: int
    server_param: dict[str, str] = field(default_factory=dict)
    player_param: dict[str, str] = field(default_factory=dict)
    player_types: list[dict[str, str]] = field(default_factory=list)
    playmodes: list[tuple[int, str]] = field(default_factory=list)
    teams: list[tuple[int, str, str, int, int]] = field(default_factory=list)
    msgs: list[tuple[int, int, str]] = field(default_factory=list)
    shows: list[Show] = field(default_factory=list)  # or LazyShow (`read_rcg(lazy_shows=True)`)
    unknown_lines: list[UnknownLine] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    penalties: list[tuple[int, int, int, int, int]] = field(default_factory=list)
    path: str = ""
    format: str = "text"
    compressed: bool = False
    n_bytes: int = 0

    @property
    def team_names(self) -> tuple[str, str]:
        return (self.teams[-1][1], self.teams[-1][2]) if self.teams else ("null", "null")

    @property
    def final_score(self) -> tuple[int, int]:
        return (self.teams[-1][3], self.teams[-1][4]) if self.teams else (0, 0)

    def show_at(self, time: int) -> Show:
        """The last show of cycle `time` (stopped-clock cycles repeat a time)."""
        found = None
        for s in self.shows:
            if s.time == time:
                found = s
            elif s.time > time:
                break
        if found is None:
            raise SoccerdecideError(f"no show for cycle {time} in the log (cycles {self.shows[0].time}"
                                    f"..{self.shows[-1].time})" if self.shows else "the log has no show lines")
        return found

    def frame(self, time: int, stoppage: int = 0) -> Show:
        """The show identified by `(time, stoppage)`."""
        for s in self.shows:
            if s.time == time and s.stoppage == stoppage:
                return s
        raise SoccerdecideError(f"no show for cycle {time}, stoppage {stoppage} in the log")

    def repeated_cycles(self) -> dict[int, int]:
        """Cycles logged more than once (the clock stopped): time -> number of shows."""
        counts = Counter(s.time for s in self.shows)
        return {t: n for t, n in sorted(counts.items()) if n > 1}

    def missing_cycles(self) -> list[int]:
        """Cycles between the first and the last show that have no show (e.g. 3000, half time)."""
        if not self.shows:
            return []
        seen = {s.time for s in self.shows}
        lo, hi = min(seen), max(seen)
        return [t for t in range(lo, hi + 1) if t not in seen]

    def summary(self):
        """A `LogSummary` (version, teams, score, cycles, repeats, gaps, unknown lines)."""
        from soccerdecide.soccer2d.server.logs.summary import LogSummary

        return LogSummary.of(self)
