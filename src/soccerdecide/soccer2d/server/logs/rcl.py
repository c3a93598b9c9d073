"""Command logs (.rcl) as the soccer server writes them: write and read.

One line per received message or referee decision (`Logger::writeTextLog`):

    T,S<TAB>Recv TEAM_UNUM: (dash 100)(turn_neck 0)
    T,S<TAB>(referee kick_off_l)

T is the game time, S the stoppage time (cycles with the clock stopped). A command received during
cycle T acts in the step to T+1, so it belongs with the show of time T in the .rcg.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.logs.model import UnknownLine
from soccerdecide.soccer2d.server.logs.source import (
    MAX_LINE_BYTES,
    MAX_RCL_ENTRIES,
    LogSource,
    StopReading,
    Unreadable,
    iter_lines,
    stop_line,
)
from soccerdecide.soccer2d.server.logs.writer import LogFile

_LINE = re.compile(r"^(\d+)(?:,(\d+))?\t(.*)$", re.DOTALL)
_RECV = re.compile(r"^Recv (.+)_(\d+|Coach): (.*)$")


@dataclass(frozen=True, slots=True)
class RclEntry:
    time: int
    stoppage: int
    kind: str  # "player", "coach", "referee" or "other"
    team: str | None
    unum: int | None
    text: str

    @property
    def commands(self) -> list[str]:
        """The top-level `(...)` groups of a player's message."""
        from soccerdecide.soccer2d.server.commands import split_message

        return split_message(self.text) or []


class RclWriter:
    """Writes a .rcl line by line. The players' lines are gathered and written together (one write a
    cycle instead of 22): `flush` writes them, as `referee` and `close` do first, so the file's lines
    keep their order."""

    def __init__(self, path: str | Path) -> None:
        self.file = LogFile(path)
        self._pending: list[str] = []

    def player(self, time: int, stoppage: int, team: str, unum: int, text: str) -> None:
        self._pending.append(f"{time},{stoppage}\tRecv {team}_{unum}: {text}")

    def coach(self, time: int, stoppage: int, text: str) -> None:
        """A message of the trainer (offline coach), as rcssserver's `Logger::writeCoachLog`."""
        self._pending.append(f"{time},{stoppage}\tRecv Coach: {text}")

    def online_coach(self, time: int, stoppage: int, team: str, text: str) -> None:
        """A message of a team's online coach, as rcssserver's `Logger::writeOnlineCoachLog`."""
        self._pending.append(f"{time},{stoppage}\tRecv {team}_Coach: {text}")

    def flush(self) -> None:
        if self._pending:
            self.file.write_line("\n".join(self._pending))
            self._pending.clear()

    def referee(self, time: int, stoppage: int, message: str) -> None:
        self.flush()
        self.file.write_line(f"{time},{stoppage}\t(referee {message})")

    def close(self) -> None:
        self.flush()
        self.file.close()

    def abort(self) -> None:
        self._pending.clear()
        self.file.abort()


class RclLog(list):
    """The entries of a .rcl (a `list[RclEntry]`, so older callers keep working) plus what was not read.

    `unknown_lines`: `UnknownLine(row, text)` with `.reason`, for every non-blank line that is not
    `T,S<TAB>message` (or the pre-13 `T<TAB>message`, read with stoppage 0). `warnings`: a cut-off
    gzip end. `path`: the file.
    """

    def __init__(self, entries=(), *, path: str = "") -> None:
        super().__init__(entries)
        self.path = path
        self.unknown_lines: list[UnknownLine] = []
        self.warnings: list[str] = []

    @property
    def entries(self) -> list[RclEntry]:
        return list(self)


def parse_entry(t: int, s: int, msg: str) -> RclEntry:
    r = _RECV.match(msg)
    if r:
        who = r.group(2)
        if who == "Coach":
            return RclEntry(t, s, "coach", r.group(1), None, r.group(3))
        return RclEntry(t, s, "player", r.group(1), int(who), r.group(3))
    if msg.startswith("Recv Coach: "):
        return RclEntry(t, s, "coach", None, None, msg[len("Recv Coach: "):])
    if msg.startswith("(referee ") and msg.endswith(")"):
        return RclEntry(t, s, "referee", None, None, msg[len("(referee "):-1])
    return RclEntry(t, s, "other", None, None, msg)


def read_rcl(path: str | Path) -> RclLog:
    """Read a .rcl (plain or gzip; `T,S<TAB>` prefixes as since rcssserver 13, or the older `T<TAB>`).

    Lines of another shape are kept in `.unknown_lines` (counted, never an error), within the bounds
    of `logs.source` (the file streams; past them, one line: a DataError when no entry came before,
    else a warning and the entries before it). An empty file, or one in which no line has the rcl
    shape, raises a one-line `DataError`.
    """
    src = LogSource(path)
    out = RclLog(path=str(path))
    first: tuple[int, str] | None = None
    bad = Unreadable(out.unknown_lines)
    chunks = src.chunks()
    try:
        for row, data, length in iter_lines(chunks):
            line = data.decode("utf-8", "surrogateescape").rstrip("\r")
            if not line.strip():
                continue
            if first is None:
                first = (row, line)
            if length > MAX_LINE_BYTES:
                reason = f"line of more than {MAX_LINE_BYTES:,} bytes, longer than any log line"
                bad.add(UnknownLine(row, line, reason), length)
                continue
            m = _LINE.match(line)
            if m is None:
                bad.add(UnknownLine(row, line, "expected 'time,stoppage<TAB>message'"), length)
                continue
            if len(out) >= MAX_RCL_ENTRIES:
                raise StopReading(row, f"more than {MAX_RCL_ENTRIES:,} entries, more than a command log holds")
            out.append(parse_entry(int(m.group(1)), int(m.group(2) or 0), m.group(3)))
    except StopReading as stop:
        if not out:
            raise DataError(f"stopped reading: {stop.reason}; not a command log", file=str(path),
                            row=stop.row) from None
        out.warnings.append(stop_line("row", stop, f"the {len(out)} entries"))
    finally:
        chunks.close()
    out.warnings[:0] = src.warnings
    if first is None:
        raise DataError("empty file, expected a command log (time,stoppage<TAB>message lines)",
                        file=str(path), row=1)
    if not out:
        raise DataError(f"not a command log: expected 'time,stoppage<TAB>message', got {first[1][:40]!r}",
                        file=str(path), row=first[0])
    return out


read_rcl_log = read_rcl
