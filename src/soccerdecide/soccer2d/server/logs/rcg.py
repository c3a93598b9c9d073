"""Game logs (.rcg): write text formats 4, 5, 6; read text 4, 5, 6 and (via `rcg3`) binary 3.

The writer lays lines out as rcssserver 19.0.0 does (`Logger::writeGameLogImpl`,
`DispSenderLoggerV4::sendShow`, `SerializerMonitorStdv3/v4/v5`, `InitSenderLoggerV4/5/6`):

    ULG6
    (server_param (name value)...)      all parameters, alphabetical, bools as 0/1, strings quoted
    (player_param (name value)...)
    (player_type (id N)(name value)...) one per type
    (playmode T mode)                   when the mode changed since the last show
    (team T left right score_l score_r) when names or score changed
    (show T ((b) X Y VX VY) ((l 1) TYPE STATE X Y VX VY BODY NECK (v h W) (fp D DIR)
             (s STA EFF REC CAP) (c kick dash turn catch move turn_neck change_view say tackle
             pointto attentionto change_focus)) ...)

Numbers: positions and velocities `Quantize(v, 0.0001)`, angles `Quantize(v, 0.001)`, printed like
C++ `ostream` (`%g`, 6 significant digits; `-0` kept); STATE in hex with `0x`; version 5 has no
`(fp ...)` and 11 counters; version 4 has no capacity either. Shows are written outside
before_kick_off, plus one at time_over.

`read_rcg` detects the format from the first bytes (gzip or not) as librcsc's `Parser::create`
does and reads ours and the real server's logs into `RcgLog`; every parsed show line can be
written back byte for byte (tested on the real ULG6 and ULG5 logs). It never stops at a bad
line: unknown lines and known lines that do not parse are kept in `RcgLog.unknown_lines` with the
reason. Each show gets its bookkeeping (playmode, score, team names in force; its `stoppage`
index among the shows of the same cycle). Parsing is by hand (split / partition on the fixed
layout): no maintained Python library reads these logs, and the hand parser can say which part of
a line is wrong.
"""

from __future__ import annotations

import gc
import gzip
import itertools
import re
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from soccerdecide.atomicio import AtomicFile, atomic_write
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.soccer2d.server.logs.source import (
    MAX_LINE_BYTES,
    MAX_RECORDS,
    ChunkReader,
    LogSource,
    StopReading,
    Unreadable,
    stop_line,
)
from soccerdecide.soccer2d.server.logs.source import iter_lines as iter_log_lines
from soccerdecide.soccer2d.server.playmodes import BEFORE_KICK_OFF, PLAYMODE_STRINGS, TIME_OVER
from soccerdecide.soccer2d.server.sides import side_of, unum_of


def g(value: float) -> str:
    """C++ `ostream << double` with the default precision (= printf %g)."""
    return format(value, "g")


def quantize(value: float, prec: float) -> float:
    return float(np.rint(value / prec) * prec)


def format_param_value(value: bool | int | float | str) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return g(value)
    return f'"{value}"'


def format_params_line(kind: str, items: list[tuple[str, object]]) -> str:
    return f"({kind} " + "".join(f"({k} {format_param_value(v)})" for k, v in items) + ")"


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
    shows: list[Show] = field(default_factory=list)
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


# ---------------------------------------------------------------------- formatting

def format_player(p: PlayerShow, version: int) -> str:
    parts = [f" (({p.side} {p.unum}) {p.type_id} {hex(p.state) if p.state else '0'}",
             f" {g(p.x)} {g(p.y)} {g(p.vx)} {g(p.vy)} {g(p.body)} {g(p.neck)}"]
    if p.point is not None:
        parts.append(f" {g(p.point[0])} {g(p.point[1])}")
    parts.append(f" (v {p.view_quality} {g(p.view_width)})")
    if version >= 6 and p.focus_point is not None:
        parts.append(f" (fp {g(p.focus_point[0])} {g(p.focus_point[1])})")
    if version >= 5 and p.capacity is not None:
        parts.append(f" (s {g(p.stamina)} {g(p.effort)} {g(p.recovery)} {g(p.capacity)})")
    else:
        parts.append(f" (s {g(p.stamina)} {g(p.effort)} {g(p.recovery)})")
    if p.focus is not None:
        parts.append(f" (f {p.focus[0]} {p.focus[1]})")
    parts.append(" (c " + " ".join(map(str, p.counts)) + "))")
    return "".join(parts)


def format_show(show: Show, version: int) -> str:
    b = show.ball
    head = f"(show {show.time} ((b) {g(b[0])} {g(b[1])} {g(b[2])} {g(b[3])})"
    return head + "".join(format_player(p, version) for p in show.players) + ")"


def show_from_physics(time: int, phys, version: int) -> Show:
    """A `Show` of the physics state, quantised as the server quantises."""
    pos = np.rint(phys.pos / 0.0001) * 0.0001
    vel = np.rint(phys.vel / 0.0001) * 0.0001
    body = np.rint(np.degrees(phys.body) / 0.001) * 0.001
    neck = np.rint(np.degrees(phys.neck) / 0.001) * 0.001
    width = np.rint(phys.view_width / 0.001) * 0.001
    ball = np.rint(np.r_[phys.ball_pos, phys.ball_vel] / 0.0001) * 0.0001
    n_counts = 12 if version >= 6 else 11
    counts = phys.counts[:, :n_counts].tolist()
    p_l, v_l, b_l, n_l, w_l = pos.tolist(), vel.tolist(), body.tolist(), neck.tolist(), width.tolist()
    st, ef, rc, cp = phys.stamina.tolist(), phys.effort.tolist(), phys.recovery.tolist(), phys.capacity.tolist()
    types, states = phys.type_id.tolist(), phys.state.tolist()
    enabled = phys.enabled.tolist()
    players = []
    for i in range(22):
        players.append(PlayerShow(
            side=side_of(i).char, unum=unum_of(i), type_id=types[i],
            state=states[i] if enabled[i] else 0,
            x=p_l[i][0], y=p_l[i][1], vx=v_l[i][0], vy=v_l[i][1], body=b_l[i], neck=n_l[i], point=None,
            view_quality="h" if phys.high_quality[i] else "l", view_width=w_l[i], focus_point=(0.0, 0.0),
            stamina=st[i], effort=ef[i], recovery=rc[i], capacity=cp[i], focus=None, counts=tuple(counts[i])))
    return Show(time, tuple(ball.tolist()), players)


# ---------------------------------------------------------------------- writing

class LogFile:
    """A text log written to a temporary file and moved into place on `close` (gzip if `.gz`):
    `atomicio.AtomicFile`, line by line."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._out = AtomicFile(self.path, "w", compress=self.path.suffix == ".gz")
        self._fh = self._out.file

    @property
    def closed(self) -> bool:
        return self._out.closed

    def write_line(self, line: str) -> None:
        self._fh.write(line)
        self._fh.write("\n")

    def close(self) -> None:
        self._out.commit()

    def abort(self) -> None:
        self._out.discard()


class RcgWriter:
    """Writes a game as the server's `Logger` does: header, then per cycle playmode/team/show lines."""

    def __init__(self, path: str | Path, *, version: int, server_params, player_params, player_types) -> None:
        if version not in (4, 5, 6):
            raise SoccerdecideError(f"game log version {version} is not supported (use 4, 5 or 6)")
        self.version = version
        self.file = LogFile(path)
        self._mode = ""
        self._team: tuple | None = None
        self._wrote_final = False
        self.file.write_line(f"ULG{version}")
        self.file.write_line(format_params_line("server_param", sorted(server_params.items())))
        self.file.write_line(format_params_line("player_param", sorted(player_params.items())))
        for t in player_types:
            self.file.write_line(f"(player_type (id {t.id})" + "".join(
                f"({k} {format_param_value(float(v))})" for k, v in t.items()) + ")")

    def log_cycle(self, time: int, playmode: str, names: tuple[str, str], score: tuple[int, int], phys) -> None:
        """`Logger::writeGameLog` after a step."""
        if playmode == BEFORE_KICK_OFF:
            return
        if playmode == TIME_OVER:
            if self._wrote_final:
                return
            self._wrote_final = True
        if playmode != self._mode:
            self._mode = playmode
            self.file.write_line(f"(playmode {time} {playmode})")
        team = (names[0] or "null", names[1] or "null", score[0], score[1])
        if team != self._team:
            self._team = team
            self.file.write_line(f"(team {time} {team[0]} {team[1]} {team[2]} {team[3]})")
        self.file.write_line(format_show(show_from_physics(time, phys, self.version), self.version))

    def write_msg(self, time: int, board: int, text: str) -> None:
        self.file.write_line(f'(msg {time} {board} "{text.replace(chr(10), " ")}")')

    def write_result(self, time: int, stamp: str, names: tuple[str, str], score: tuple[int, int]) -> None:
        """The end of a game as rcssserver's `Logger::closeGameLog` writes it: the result message
        `(msg T 1 "(result YYYYmmddHHMM L_n-vs-R_m)")` (rcgresultprinter takes the date from it), then
        the team line once more."""
        left, right = names[0] or "null", names[1] or "null"
        self.write_msg(time, 1, f"(result {stamp} {left}_{score[0]}-vs-{right}_{score[1]})")
        self.file.write_line(f"(team {time} {left} {right} {score[0]} {score[1]})")

    def close(self) -> None:
        self.file.close()

    def abort(self) -> None:
        self.file.abort()


# ---------------------------------------------------------------------- reading

_PARAM = re.compile(r'\((\w+) ("[^"]*"|[^()\s]*)\)')
_MSG = re.compile(r'\(msg (-?\d+) (-?\d+) "(.*)"\)$', re.DOTALL)
_SHOW_HEAD = re.compile(r"\(show (-?\d+)((?:\s*\((?:pm|tm)\b[^()]*\))*)\s*$")
_HEAD_GROUP = re.compile(r"\((pm|tm)\s+([^()]*)\)")
_TEXT_HEADER = re.compile(r"ULG([456])\s*$")
_RCL_LINE = re.compile(rb"\d+(,\d+)?\t")  # "T,S<TAB>message" (or "T<TAB>" before version 13)


def read_bytes(path: str | Path, limit: int = 1 << 16) -> tuple[bytes, bool, list[str]]:
    """The first `limit` bytes of the file's content (gunzipped if gzip), whether it was gzip, warnings.

    For sniffing a file's kind; the readers stream (`logs.source`), they never hold the whole file."""
    src = LogSource(path)
    out: list[bytes] = []
    have = 0
    chunks = src.chunks()
    try:
        for chunk in chunks:
            out.append(chunk)
            have += len(chunk)
            if have >= limit:
                break
    finally:
        chunks.close()
    return b"".join(out)[:limit], src.compressed, src.warnings


def parse_player(chunk: str) -> PlayerShow:
    """`l 1) 0 0x9 X Y ... (c ...))` (the text after ` ((` of one player); ValueError if malformed.

    Groups in any order; librcsc's `(fl 5)` spelling of the attention target is accepted too.
    """
    head, sep, rest = chunk.partition(") ")
    if not sep:
        raise ValueError(f"player {chunk[:12]!r}: no '(side unum)' key")
    side, unum_text = head.split(" ")
    unum = int(unum_text)
    if side not in ("l", "r") or not 1 <= unum <= 11:
        raise ValueError(f"player key ({head}) is not (l|r 1..11)")
    first_group = rest.find(" (")
    if first_group < 0 or not rest.endswith("))"):
        raise ValueError(f"player ({head}) is incomplete")
    nums = rest[:first_group].split()
    if len(nums) not in (8, 10):
        raise ValueError(f"player ({head}) has {len(nums)} numbers before its groups, expected 8 or 10")
    type_id, state = int(nums[0]), int(nums[1], 16)
    x, y, vx, vy, body, neck = float(nums[2]), float(nums[3]), float(nums[4]), float(nums[5]), \
        float(nums[6]), float(nums[7])
    point = (float(nums[8]), float(nums[9])) if len(nums) == 10 else None
    view = stamina = counts = None
    fp = focus = None
    for grp in rest[first_group + 2:].rstrip(")").split(") ("):
        key, _, val = grp.partition(" ")
        vals = val.split()
        if key == "v":
            view = (vals[0], float(vals[1]))
        elif key == "s":
            if len(vals) not in (3, 4):
                raise ValueError(f"player ({head}): (s ...) has {len(vals)} values, expected 3 or 4")
            stamina = (float(vals[0]), float(vals[1]), float(vals[2]), float(vals[3]) if len(vals) == 4 else None)
        elif key == "c":
            counts = tuple(map(int, vals))
        elif key == "fp":
            fp = (float(vals[0]), float(vals[1]))
        elif key == "f":
            focus = (vals[0], int(vals[1]))
        elif len(key) == 2 and key[0] == "f" and key[1] in "lr":  # librcsc's serializer writes (fl 5)
            focus = (key[1], int(vals[0]))
        else:
            raise ValueError(f"player ({head}): unknown group ({key} ...)")
    if view is None or stamina is None or counts is None:
        raise ValueError(f"player ({head}) lacks its (v ...), (s ...) or (c ...) group")
    if view[0] not in ("h", "l"):
        raise ValueError(f"player ({head}): view quality {view[0]!r} is not h or l")
    return PlayerShow(side, unum, type_id, state, x, y, vx, vy, body, neck, point, view[0], view[1], fp,
                      stamina[0], stamina[1], stamina[2], stamina[3], focus, counts)


def parse_show(line: str) -> Show:
    """One `(show ...)` line (with optional monitor `(pm N)` / `(tm ...)` groups); ValueError if malformed.

    A show from a monitor stream sets `playmode` / `score` from its pm / tm groups; from a log file
    they are left for the reader to fill in from the preceding playmode / team lines.
    """
    line = line.rstrip()
    if not line.endswith(")") or line.count("(") != line.count(")"):
        raise ValueError("unbalanced parentheses (line cut off?)")
    parts = line.split(" ((")
    m = _SHOW_HEAD.match(parts[0])
    if m is None:
        raise ValueError(f"show head {parts[0][:30]!r} is not '(show TIME'")
    if len(parts) < 2 or not parts[1].startswith("b) "):
        raise ValueError("no ((b) ...) ball group")
    ball_vals = parts[1][3:].rstrip(")").split()
    if len(ball_vals) != 4:
        raise ValueError(f"ball has {len(ball_vals)} values, expected 4")
    ball = (float(ball_vals[0]), float(ball_vals[1]), float(ball_vals[2]), float(ball_vals[3]))
    chunks = parts[2:]
    if chunks:
        if not chunks[-1].endswith(")))"):
            raise ValueError("show line does not close after its last player")
        chunks[-1] = chunks[-1][:-1]
    elif not parts[1].endswith("))"):
        raise ValueError("show line does not close after the ball")
    players = [parse_player(c) for c in chunks]
    if len(players) > 22:
        raise ValueError(f"{len(players)} players, at most 22")
    if len({(p.side, p.unum) for p in players}) != len(players):
        raise ValueError("a player appears twice")
    show = Show(int(m.group(1)), ball, players)
    if m.group(2):
        _monitor_groups(show, m.group(2))
    return show


def _monitor_groups(show: Show, text: str) -> None:
    """`(pm N)` -> playmode; `(tm L R SL SR [PSL PML PSR PMR])` -> teams, score, penalties."""
    for key, val in _HEAD_GROUP.findall(text):
        f = val.split()
        if key == "pm":
            idx = int(f[0])
            show.playmode = PLAYMODE_STRINGS[idx] if 0 <= idx < len(PLAYMODE_STRINGS) else f"playmode_{idx}"
        elif len(f) not in (4, 8):
            raise ValueError(f"(tm ...) has {len(f)} fields, expected 4 or 8")
        else:
            show.score = (int(f[2]), int(f[3]))
            show.teams = (f[0], f[1])
            show.penalties = tuple(int(v) for v in f[4:]) or None


def _check_params(line: str) -> dict[str, str]:
    if not line.endswith(")") or line.count("(") != line.count(")"):
        raise ValueError("unbalanced parentheses (line cut off?)")
    items = _PARAM.findall(line)
    if not items:
        raise ValueError("no (name value) pairs")
    return dict(items)


def parse_text(text: str, path: str, log: RcgLog) -> RcgLog:
    """Every line after the header of a text log (given whole) into `log`; see `parse_lines`."""
    data = text.encode("utf-8", "surrogateescape")
    lines = iter_log_lines(iter([data]))
    next(lines, None)  # the header
    return parse_lines(lines, path, log)


def parse_lines(lines: Iterator[tuple[int, bytes, int]], path: str, log: RcgLog) -> RcgLog:
    """The lines after the header (`source.iter_lines`) into `log`; unknown / malformed lines are kept,
    within the bounds of `logs.source` (past them: one line, see `_stopped`)."""
    mode, score = "", (0, 0)
    names = ("null", "null")
    shows, unknown = log.shows, log.unknown_lines
    bad = Unreadable(unknown)
    records = 0
    try:
        for row, data, length in lines:
            raw = data.decode("utf-8", "surrogateescape")
            line = raw.strip()
            if not line:
                continue
            if length > MAX_LINE_BYTES:
                reason = f"line of more than {MAX_LINE_BYTES:,} bytes, longer than any log line"
                bad.add(UnknownLine(row, raw, reason), length)
                continue
            records += 1
            if records > MAX_RECORDS:
                raise StopReading(row, f"more than {MAX_RECORDS:,} records, more than a game log holds")
            try:
                if line.startswith("(show "):
                    show = parse_show(line)
                    if show.playmode:
                        if show.playmode != mode:
                            mode = show.playmode
                            log.playmodes.append((show.time, mode))
                    else:
                        show.playmode = mode
                    if show.teams is not None:
                        if (show.teams, show.score) != (names, score):
                            names, score = show.teams, show.score
                            log.teams.append((show.time, names[0], names[1], score[0], score[1]))
                            if show.penalties:
                                log.penalties.append((show.time, *show.penalties))
                    else:
                        show.score = score
                        show.teams = names
                    show.row = row
                    shows.append(show)
                elif line.startswith("(playmode "):
                    f = line[1:-1].split() if line.endswith(")") else []
                    if len(f) != 3 or not f[2].replace("_", "").isalnum():
                        raise ValueError("expected '(playmode TIME MODE)'")
                    mode = f[2]
                    log.playmodes.append((int(f[1]), mode))
                elif line.startswith("(team "):
                    f = line[1:-1].split() if line.endswith(")") else []
                    if len(f) not in (6, 10) or "(" in line[1:] or ")" in line[:-1]:
                        raise ValueError("expected '(team TIME LEFT RIGHT SCORE_L SCORE_R [4 penalty counts])'")
                    vals = [int(v) for v in f[4:]]
                    t = int(f[1])
                    names, score = (f[2], f[3]), (vals[0], vals[1])
                    log.teams.append((t, f[2], f[3], score[0], score[1]))
                    if len(vals) == 6:
                        log.penalties.append((t, *vals[2:]))
                elif line.startswith("(msg "):
                    m = _MSG.match(line)
                    if m is None:
                        raise ValueError("expected '(msg TIME BOARD \"text\")'")
                    log.msgs.append((int(m.group(1)), int(m.group(2)), m.group(3)))
                elif line.startswith("(server_param "):
                    log.server_param = _check_params(line)
                elif line.startswith("(player_param "):
                    log.player_param = _check_params(line)
                elif line.startswith("(player_type "):
                    params = _check_params(line)
                    if "id" not in params:
                        raise ValueError("player_type without (id N)")
                    log.player_types.append(params)
                else:
                    records -= 1
                    bad.add(UnknownLine(row, raw.rstrip("\r"), "unknown line"), length)
            except (ValueError, IndexError, KeyError, OverflowError) as exc:
                records -= 1
                kind = line[1:].split(" ", 1)[0][:40]
                bad.add(UnknownLine(row, raw.rstrip("\r"), f"malformed {kind} line: {exc}"), length)
    except StopReading as stop:
        _stopped(log, path, stop, "row")
    finish_stoppage(shows)
    return log


def _stopped(log: RcgLog, path: str, stop: StopReading, where: str) -> None:
    """A bound of `logs.source` was reached: one line. Nothing usable read yet: a DataError; else a
    warning, and the shows read before it are kept."""
    if not log.shows and not log.server_param:
        raise DataError(f"stopped reading: {stop.reason}; not a game log", file=path,
                        row=stop.row if where == "row" else None) from None
    log.warnings.append(stop_line(where, stop, f"the {len(log.shows)} shows"))


def finish_stoppage(shows: list[Show]) -> None:
    """Number the shows of each run of equal times 0, 1, 2, ... (`Show.stoppage`)."""
    prev, k = None, 0
    for show in shows:
        if show.time == prev:
            k += 1
        else:
            prev, k = show.time, 0
        show.stoppage = k


def detect_version(head: bytes) -> int:
    """The game log version from the first bytes, as librcsc's `Parser::create` decides it.

    `ULG` + '4'..'6' (ASCII) -> text 4..6; `ULG` + byte 2 or 3 -> binary 2 or 3; '[' -> JSON (-1);
    anything else -> 1 (the headerless binary format 1). Returns 0 for an empty input.
    """
    if not head:
        return 0
    if head[:1] == b"[":
        return -1
    if head[:3] == b"ULG" and len(head) >= 4:
        c = head[3]
        if 0x30 <= c <= 0x39:
            return c - 0x30
        return c
    return 1


def read_rcg(path: str | Path) -> RcgLog:
    """Read a game log: text formats 4, 5, 6 or binary format 3, plain or gzip (detected by content).

    Unknown or malformed lines are kept in `RcgLog.unknown_lines` (never an error); a file that is
    not a supported game log at all raises a one-line `DataError` naming the file (and row / byte).
    """
    # a full game is ~150,000 small objects that all stay alive: the cyclic collector would rescan
    # them over and over while they are built (about a quarter of the time), so pause it meanwhile
    enabled = gc.isenabled()
    gc.disable()
    try:
        return _read_rcg(path)
    finally:
        if enabled:
            gc.enable()


def _read_rcg(path: str | Path) -> RcgLog:
    src = LogSource(path)
    p = str(path)
    chunks = src.chunks()
    try:
        return _read_stream(src, chunks, p)
    finally:
        chunks.close()


def _read_stream(src: LogSource, chunks: Iterator[bytes], p: str) -> RcgLog:
    head = b""
    for chunk in chunks:  # the first bytes decide the format
        head += chunk
        if len(head) >= 64 or head.strip():
            break
    if not head.strip() and not any(c.strip() for c in chunks):  # streams through a file of blanks
        raise DataError("empty file, expected a game log (ULG4/ULG5/ULG6 text or ULG\\x03 binary)",
                        file=p, row=1)
    stream = itertools.chain([head], chunks)
    version = detect_version(head[:4])
    log = RcgLog(version=version, path=p, compressed=src.compressed, warnings=src.warnings)
    if version == 3:
        from soccerdecide.soccer2d.server.logs.rcg3 import parse_v3_stream

        log.format = "binary"
        parse_v3_stream(ChunkReader(stream), p, log)
    elif version in (4, 5, 6):
        lines = iter_log_lines(stream)
        first = next(lines, (1, b"", 0))
        header = first[1].decode("utf-8", "surrogateescape")
        if first[2] > MAX_LINE_BYTES or _TEXT_HEADER.match(header) is None:
            raise DataError(f"not a text game log: first line is {header[:20]!r}, expected ULG4, ULG5 or ULG6",
                            file=p, row=1)
        parse_lines(lines, p, log)
    elif version == -1:
        raise DataError("JSON game logs (game_log_version -1) are not supported; write text logs (version 6)",
                        file=p, row=1)
    elif head[:3] == b"ULG":
        raise DataError(f"game log version {version} is not supported (text 4, 5, 6 and binary 3 are)",
                        file=p, row=1)
    elif _RCL_LINE.match(head):
        raise DataError("this is a command log (.rcl), not a game log: give the .rcg (the .rcl next to it is "
                        "read with it)", file=p, row=1)
    else:
        first_line = repr(head.split(b"\n", 1)[0][:20])[1:]  # bytes' repr: every non-ASCII byte as one \xNN
        raise DataError(f"not a text game log: first line is {first_line}, expected ULG4, ULG5 or ULG6",
                        file=p, row=1)
    log.n_bytes = src.n_bytes  # read so far: a reader that stopped early reads no further
    return log


def atomic_bytes(path: str | Path, payload: bytes) -> Path:
    """Write `payload` to `path` atomically (gzip-compressed, mtime 0, when the name ends in .gz)."""
    target = Path(path)
    if target.suffix == ".gz":
        payload = gzip.compress(payload, mtime=0)
    with atomic_write(target, "wb") as fh:
        fh.write(payload)
    return target
