"""Reading game logs (.rcg): text formats 4, 5, 6 by hand (split / partition on the fixed layout),
binary format 3 through `rcg3`, plain or gzip, streamed with the bounds of `logs.source`.

`read_rcg` detects the format (`detect`) and reads ours and the real server's logs into an `RcgLog`;
it never stops at a bad line (unknown and malformed lines are kept with the reason), and numbers
each show's `stoppage` among the shows of its cycle."""

from __future__ import annotations

import functools
import gc
import itertools
import re
from collections.abc import Iterator
from pathlib import Path

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.logs.detect import RCL_LINE, TEXT_HEADER, detect_version
from soccerdecide.soccer2d.server.logs.model import LazyShow, PlayerShow, RcgLog, Show, UnknownLine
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
from soccerdecide.soccer2d.server.playmodes import PLAYMODE_STRINGS

_PARAM = re.compile(r'\((\w+) ("[^"]*"|[^()\s]*)\)')
_MSG = re.compile(r'\(msg (-?\d+) (-?\d+) "(.*)"\)$', re.DOTALL)
_SHOW_HEAD = re.compile(r"\(show (-?\d+)((?:\s*\((?:pm|tm)\b[^()]*\))*)\s*$")
_HEAD_GROUP = re.compile(r"\((pm|tm)\s+([^()]*)\)")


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


def _parse_later(path: str, row: int, line: str) -> Show:
    """`parse_show` for a `LazyShow`: a malformed line is one DataError naming the file and row."""
    try:
        return parse_show(line)
    except (ValueError, IndexError, KeyError, OverflowError) as exc:
        raise DataError(f"malformed show line: {exc}", file=path, row=row) from None


def _lazy_show(line: str, path: str, row: int) -> LazyShow | None:
    """A log file's show line (no monitor groups) kept as text, or None (parse it now)."""
    time_text, _, rest = line[6:].partition(" ")
    if not rest.startswith("((b) "):
        return None
    return LazyShow(int(time_text), line, functools.partial(_parse_later, path, row), row)


def parse_lines(lines: Iterator[tuple[int, bytes, int]], path: str, log: RcgLog, *,
                lazy_shows: bool = False) -> RcgLog:
    """The lines after the header (`source.iter_lines`) into `log`; unknown / malformed lines are kept,
    within the bounds of `logs.source` (past them: one line, see `_stopped`).

    `lazy_shows`: a log's show lines become `LazyShow`s, parsed when first used (a malformed one is a
    DataError then, not an unknown line): for a replay that needs few frames in full."""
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
                    show = (lazy_shows and _lazy_show(line, path, row)) or parse_show(line)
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


def read_rcg(path: str | Path, *, lazy_shows: bool = False) -> RcgLog:
    """Read a game log: text formats 4, 5, 6 or binary format 3, plain or gzip (detected by content).

    Unknown or malformed lines are kept in `RcgLog.unknown_lines` (never an error); a file that is
    not a supported game log at all raises a one-line `DataError` naming the file (and row / byte).
    `lazy_shows`: text shows are parsed when first used (`parse_lines`).
    """
    # a full game is ~150,000 small objects that all stay alive: the cyclic collector would rescan
    # them over and over while they are built (about a quarter of the time), so pause it meanwhile
    enabled = gc.isenabled()
    gc.disable()
    try:
        return _read_rcg(path, lazy_shows)
    finally:
        if enabled:
            gc.enable()


def _read_rcg(path: str | Path, lazy_shows: bool = False) -> RcgLog:
    src = LogSource(path)
    p = str(path)
    chunks = src.chunks()
    try:
        return _read_stream(src, chunks, p, lazy_shows)
    finally:
        chunks.close()


def _read_stream(src: LogSource, chunks: Iterator[bytes], p: str, lazy_shows: bool = False) -> RcgLog:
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
        if first[2] > MAX_LINE_BYTES or TEXT_HEADER.match(header) is None:
            raise DataError(f"not a text game log: first line is {header[:20]!r}, expected ULG4, ULG5 or ULG6",
                            file=p, row=1)
        parse_lines(lines, p, log, lazy_shows=lazy_shows)
    elif version == -1:
        raise DataError("JSON game logs (game_log_version -1) are not supported; write text logs (version 6)",
                        file=p, row=1)
    elif head[:3] == b"ULG":
        raise DataError(f"game log version {version} is not supported (text 4, 5, 6 and binary 3 are)",
                        file=p, row=1)
    elif RCL_LINE.match(head):
        raise DataError("this is a command log (.rcl), not a game log: give the .rcg (the .rcl next to it is "
                        "read with it)", file=p, row=1)
    else:
        first_line = repr(head.split(b"\n", 1)[0][:20])[1:]  # bytes' repr: every non-ASCII byte as one \xNN
        raise DataError(f"not a text game log: first line is {first_line}, expected ULG4, ULG5 or ULG6",
                        file=p, row=1)
    log.n_bytes = src.n_bytes  # read so far: a reader that stopped early reads no further
    return log
