"""What a log holds, in a few lines: `LogSummary.of(read_rcg(path))`, `RclSummary.of(read_rcl(path))`.

Used by `soccerdecide soccer2d log-info`, and by anyone who wants to check a log before using it
(how many shows, which cycles repeat or are missing, whether the reader met lines it does not know).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from soccerdecide.soccer2d.server.logs.model import RcgLog

EXAMPLES = 3


def printable(text: str, width: int = 70) -> str:
    """One line of log text safe to print: undecodable bytes as \\x.., cut to `width` characters."""
    text = text[: width * 4]  # cut first: a 150 MB line must not become 150 M strings
    safe = text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    safe = "".join(c if c.isprintable() else repr(c)[1:-1] for c in safe)
    return safe if len(safe) <= width else safe[:width - 3] + "..."


def n_of(n: int, word: str) -> str:
    """`n_of(1, "cycle")` -> "1 cycle", `n_of(2, "cycle")` -> "2 cycles"."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def ranges(values: list[int]) -> str:
    """`[1, 2, 3, 7]` -> `"1-3, 7"`."""
    out: list[str] = []
    i = 0
    while i < len(values):
        j = i
        while j + 1 < len(values) and values[j + 1] == values[j] + 1:
            j += 1
        out.append(str(values[i]) if i == j else f"{values[i]}-{values[j]}")
        i = j + 1
    return ", ".join(out)



def unknown_and_warning_lines(n_unknown: int, unit: str, where: str, examples, warnings) -> list[str]:
    """The `unknown` count, its first examples and the warnings, as both summaries print them."""
    out = [f"  unknown    {n_of(n_unknown, unit)}"]
    for row, reason, text in examples:
        out.append(f"    {where} {row}: {reason}: {printable(text, 60)}")
    if n_unknown > len(examples):
        out.append(f"    ... and {n_unknown - len(examples)} more")
    out.extend(f"  warning    {w}" for w in warnings)
    return out

@dataclass
class LogSummary:
    path: str
    format: str
    version: int
    compressed: bool
    n_bytes: int
    team_names: tuple[str, str]
    final_score: tuple[int, int]
    penalties: tuple[int, int, int, int] | None
    n_shows: int
    first_cycle: int | None
    last_cycle: int | None
    n_cycles: int
    repeated: dict[int, int]
    missing: list[int]
    n_playmode_changes: int
    n_team_lines: int
    n_msgs: int
    n_player_types: int
    n_unknown: int
    unknown_examples: list[tuple[int, str, str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @classmethod
    def of(cls, log: RcgLog) -> LogSummary:
        times = [s.time for s in log.shows]
        return cls(
            path=log.path, format=log.format, version=log.version, compressed=log.compressed,
            n_bytes=log.n_bytes, team_names=log.team_names, final_score=log.final_score,
            penalties=tuple(log.penalties[-1][1:]) if log.penalties else None,
            n_shows=len(log.shows), first_cycle=min(times) if times else None,
            last_cycle=max(times) if times else None, n_cycles=len(set(times)),
            repeated=log.repeated_cycles(), missing=log.missing_cycles(),
            n_playmode_changes=len(log.playmodes), n_team_lines=len(log.teams), n_msgs=len(log.msgs),
            n_player_types=len(log.player_types), n_unknown=len(log.unknown_lines),
            unknown_examples=[(u.row, u.reason, u.text) for u in log.unknown_lines[:EXAMPLES]],
            warnings=list(log.warnings))

    @property
    def extra_frames(self) -> int:
        """Shows beyond the first of each cycle (the stopped-clock repeats)."""
        return sum(n - 1 for n in self.repeated.values())

    def lines(self) -> list[str]:
        kind = f"{self.format} v{self.version}" + (", gzip" if self.compressed else "")
        where = "byte" if self.format == "binary" else "row"
        score = f"{self.final_score[0]}-{self.final_score[1]}"
        if self.penalties:
            score += f" (penalties {self.penalties[0]}-{self.penalties[2]})"
        out = [f"{self.path}",
               f"  format     {kind}, {self.n_bytes:,} bytes{' uncompressed' if self.compressed else ''}",
               f"  teams      {self.team_names[0]} vs {self.team_names[1]}, final score {score}"]
        if self.n_shows:
            out.append(f"  shows      {self.n_shows} over cycles {self.first_cycle}..{self.last_cycle} "
                       f"({self.n_cycles} distinct cycles)")
        else:
            out.append("  shows      none")
        if self.repeated:
            rep = ", ".join(f"{t} x{n}" for t, n in list(self.repeated.items())[:8])
            more = f", ... ({len(self.repeated)} cycles)" if len(self.repeated) > 8 else ""
            out.append(f"  repeated   {n_of(len(self.repeated), 'cycle')}, {n_of(self.extra_frames, 'extra show')} "
                       f"(stopped clock): {rep}{more}")
        else:
            out.append("  repeated   none")
        out.append(f"  missing    {ranges(self.missing) if self.missing else 'none'}")
        out.append(f"  events     {n_of(self.n_playmode_changes, 'playmode change')}, "
                   f"{n_of(self.n_team_lines, 'team line')}, {n_of(self.n_msgs, 'message')}, "
                   f"{n_of(self.n_player_types, 'player type')}")
        unit = "line" if self.format == "text" else "record"
        return out + unknown_and_warning_lines(self.n_unknown, unit, where, self.unknown_examples, self.warnings)

    def __str__(self) -> str:
        return "\n".join(self.lines())


@dataclass
class RclSummary:
    """What a command log (.rcl) holds: entries by kind, teams, cycles, stopped-clock steps, unknown lines."""

    path: str
    n_entries: int
    kinds: dict[str, int]
    teams: list[str]
    first_cycle: int | None
    last_cycle: int | None
    stopped: dict[int, int]
    n_unknown: int
    unknown_examples: list[tuple[int, str, str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @classmethod
    def of(cls, log) -> RclSummary:
        kinds: dict[str, int] = {}
        teams: list[str] = []
        stopped: dict[int, int] = {}
        for e in log:
            kinds[e.kind] = kinds.get(e.kind, 0) + 1
            if e.team is not None and e.team not in teams:
                teams.append(e.team)
            if e.stoppage > stopped.get(e.time, 0):
                stopped[e.time] = e.stoppage
        times = [e.time for e in log]
        return cls(path=log.path, n_entries=len(log), kinds=kinds, teams=teams,
                   first_cycle=min(times) if times else None, last_cycle=max(times) if times else None,
                   stopped=stopped, n_unknown=len(log.unknown_lines),
                   unknown_examples=[(u.row, u.reason, u.text) for u in log.unknown_lines[:EXAMPLES]],
                   warnings=list(log.warnings))

    def lines(self) -> list[str]:
        by_kind = ", ".join(f"{k} {v}" for k, v in sorted(self.kinds.items()))
        out = [self.path, "  format     command log (rcl)",
               f"  entries    {self.n_entries} ({by_kind}) over cycles {self.first_cycle}..{self.last_cycle}",
               f"  teams      {', '.join(self.teams) if self.teams else 'none'}"]
        if self.stopped:
            st = ", ".join(f"{t} S<={s}" for t, s in list(self.stopped.items())[:8])
            more = ", ..." if len(self.stopped) > 8 else ""
            out.append(f"  stoppage   {n_of(len(self.stopped), 'cycle')} with stoppage steps: {st}{more}")
        else:
            out.append("  stoppage   none")
        return out + unknown_and_warning_lines(self.n_unknown, "line", "row", self.unknown_examples, self.warnings)

    def __str__(self) -> str:
        return "\n".join(self.lines())


_RCL_LINE = re.compile(rb"^\d+(,\d+)?\t")


def describe(path: str) -> str:
    """The summary of a game log, or of a command log when the file has the rcl shape."""
    from soccerdecide.soccer2d.server.logs.detect import read_bytes
    from soccerdecide.soccer2d.server.logs.rcl import read_rcl
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    data, _, _ = read_bytes(path, limit=4096)  # the first bytes only: the readers stream the rest
    first = next((x for x in data.split(b"\n") if x.strip()), b"")
    if _RCL_LINE.match(first):
        return str(RclSummary.of(read_rcl(path)))
    return str(read_rcg(path).summary())
