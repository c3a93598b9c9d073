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
from soccerdecide.soccer2d.logs.rcg import LogFile, iter_lines

_LINE = re.compile(r"^(\d+),(\d+)\t(.*)$")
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
        from soccerdecide.soccer2d.commands import split_message

        return split_message(self.text) or []


class RclWriter:
    def __init__(self, path: str | Path) -> None:
        self.file = LogFile(path)

    def player(self, time: int, stoppage: int, team: str, unum: int, text: str) -> None:
        self.file.write_line(f"{time},{stoppage}\tRecv {team}_{unum}: {text}")

    def referee(self, time: int, stoppage: int, message: str) -> None:
        self.file.write_line(f"{time},{stoppage}\t(referee {message})")

    def close(self) -> None:
        self.file.close()

    def abort(self) -> None:
        self.file.abort()


def read_rcl(path: str | Path) -> list[RclEntry]:
    """Read a .rcl (plain or gzip; `T,S<TAB>` prefixes, as since rcssserver 13)."""
    out: list[RclEntry] = []
    for row, line in iter_lines(path):
        if not line:
            continue
        m = _LINE.match(line)
        if m is None:
            raise DataError(f"expected 'time,stoppage<TAB>message', got {line[:40]!r}", file=str(path), row=row)
        t, s, msg = int(m.group(1)), int(m.group(2)), m.group(3)
        r = _RECV.match(msg)
        if r:
            who = r.group(2)
            if who == "Coach":
                out.append(RclEntry(t, s, "coach", r.group(1), None, r.group(3)))
            else:
                out.append(RclEntry(t, s, "player", r.group(1), int(who), r.group(3)))
        elif msg.startswith("(referee ") and msg.endswith(")"):
            out.append(RclEntry(t, s, "referee", None, None, msg[len("(referee "):-1]))
        else:
            out.append(RclEntry(t, s, "other", None, None, msg))
    return out
