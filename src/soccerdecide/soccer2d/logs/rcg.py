"""Game logs (.rcg) in the soccer server's text formats 5 and 6: write and read.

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
`(fp ...)` and 11 counters. Shows are written outside before_kick_off, plus one at time_over.

The reader parses both ours and the real server's logs (gzip or plain) into `RcgLog`; every parsed
line can be written back byte for byte (tested on the real ULG6 and ULG5 logs).
"""

from __future__ import annotations

import gzip
import io
import os
import re
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.soccer2d.playmodes import BEFORE_KICK_OFF, TIME_OVER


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
    time: int
    ball: tuple[float, float, float, float]
    players: list[PlayerShow]
    playmode: str = ""
    score: tuple[int, int] = (0, 0)

    def player(self, side: str, unum: int) -> PlayerShow:
        for p in self.players:
            if p.side == side and p.unum == unum:
                return p
        raise KeyError((side, unum))


@dataclass
class RcgLog:
    version: int
    server_param: dict[str, str] = field(default_factory=dict)
    player_param: dict[str, str] = field(default_factory=dict)
    player_types: list[dict[str, str]] = field(default_factory=list)
    playmodes: list[tuple[int, str]] = field(default_factory=list)
    teams: list[tuple[int, str, str, int, int]] = field(default_factory=list)
    msgs: list[tuple[int, int, str]] = field(default_factory=list)
    shows: list[Show] = field(default_factory=list)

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
            side="l" if i < 11 else "r", unum=i % 11 + 1, type_id=types[i],
            state=states[i] if enabled[i] else 0,
            x=p_l[i][0], y=p_l[i][1], vx=v_l[i][0], vy=v_l[i][1], body=b_l[i], neck=n_l[i], point=None,
            view_quality="h" if phys.high_quality[i] else "l", view_width=w_l[i], focus_point=(0.0, 0.0),
            stamina=st[i], effort=ef[i], recovery=rc[i], capacity=cp[i], focus=None, counts=tuple(counts[i])))
    return Show(time, tuple(ball.tolist()), players)


# ---------------------------------------------------------------------- writing

class LogFile:
    """A text log written to a temporary file and moved into place on `close` (gzip if `.gz`)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        folder = self.path.parent if str(self.path.parent) else Path(".")
        if not folder.is_dir():
            raise SoccerdecideError(f"{self.path}: cannot write, folder '{folder}' does not exist")
        fd, tmp = tempfile.mkstemp(prefix=f".tmp-{self.path.name}.", dir=folder)
        self.tmp = Path(tmp)
        self._raw = os.fdopen(fd, "wb")
        if self.path.suffix == ".gz":
            self._gz = gzip.GzipFile(filename="", mode="wb", fileobj=self._raw, mtime=0)
            self._fh = io.TextIOWrapper(self._gz, encoding="utf-8", newline="\n")
        else:
            self._gz = None
            self._fh = io.TextIOWrapper(self._raw, encoding="utf-8", newline="\n")
        self.closed = False

    def write_line(self, line: str) -> None:
        self._fh.write(line)
        self._fh.write("\n")

    def close(self) -> None:
        if self.closed:
            return
        self._fh.flush()
        self._fh.detach()
        if self._gz is not None:
            self._gz.close()
        self._raw.flush()
        os.fsync(self._raw.fileno())
        self._raw.close()
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(self.tmp, 0o666 & ~umask)
        os.replace(self.tmp, self.path)
        self.closed = True

    def abort(self) -> None:
        if not self.closed:
            self._raw.close()
            self.tmp.unlink(missing_ok=True)
            self.closed = True


class RcgWriter:
    """Writes a game as the server's `Logger` does: header, then per cycle playmode/team/show lines."""

    def __init__(self, path: str | Path, *, version: int, server_params, player_params, player_types) -> None:
        if version not in (5, 6):
            raise SoccerdecideError(f"game log version {version} is not supported (use 5 or 6)")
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

    def close(self) -> None:
        self.file.close()

    def abort(self) -> None:
        self.file.abort()


# ---------------------------------------------------------------------- reading

_GROUP = re.compile(r"\((\w+) ([^()]*)\)")
_PARAM = re.compile(r'\((\w+) ("[^"]*"|[^()\s]*)\)')


def open_text(path: str | Path) -> io.TextIOBase:
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            magic = fh.read(2)
        if magic == b"\x1f\x8b":
            return io.TextIOWrapper(gzip.open(path, "rb"), encoding="utf-8", errors="replace")
        return open(path, encoding="utf-8", errors="replace")
    except OSError as exc:
        raise DataError(f"cannot read log: {exc.strerror}", file=str(path)) from None


def parse_player(chunk: str) -> PlayerShow:
    """`l 1) 0 0x9 X Y ... (c ...))` (the text after ` ((` of one player)."""
    head, _, rest = chunk.partition(")")
    side, unum = head.split()
    first_group = rest.index("(")
    nums = rest[:first_group].split()
    type_id, state = int(nums[0]), int(nums[1], 16)
    x, y, vx, vy, body, neck = (float(v) for v in nums[2:8])
    point = (float(nums[8]), float(nums[9])) if len(nums) >= 10 else None
    vq, vw, fp, st, focus, counts = "h", 0.0, None, (0.0, 0.0, 0.0, None), None, ()
    for m in re.finditer(r"\((\w+) ([^()]*)\)", rest[first_group:]):
        key, val = m.group(1), m.group(2).split()
        if key == "v":
            vq, vw = val[0], float(val[1])
        elif key == "fp":
            fp = (float(val[0]), float(val[1]))
        elif key == "s":
            st = (float(val[0]), float(val[1]), float(val[2]), float(val[3]) if len(val) > 3 else None)
        elif key == "f":
            focus = (val[0], int(val[1]))
        elif key == "c":
            counts = tuple(int(c) for c in val)
        elif key.startswith("f") and len(key) == 2:  # librcsc writes (fl 5)
            focus = (key[1], int(val[0]))
    return PlayerShow(side, int(unum), type_id, state, x, y, vx, vy, body, neck, point, vq, vw, fp,
                      st[0], st[1], st[2], st[3], focus, counts)


def parse_show(line: str) -> Show:
    parts = line.rstrip().split(" ((")
    time = int(parts[0].split()[1])
    ball_vals = parts[1].split(")", 1)[1].strip().rstrip(")").split()
    ball = tuple(float(v) for v in ball_vals[:4])
    players = [parse_player(c) for c in parts[2:]]
    return Show(time, ball, players)


def iter_lines(path: str | Path) -> Iterator[tuple[int, str]]:
    with open_text(path) as fh:
        for row, line in enumerate(fh, start=1):
            yield row, line.rstrip("\n")


def read_rcg(path: str | Path) -> RcgLog:
    """Read a text .rcg (v4/v5/v6, plain or gzip) into an `RcgLog`."""
    lines = iter_lines(path)
    try:
        row, header = next(lines)
    except StopIteration:
        raise DataError("empty file, expected a ULG4/ULG5/ULG6 header", file=str(path), row=1) from None
    if not re.fullmatch(r"ULG[456]", header.strip()):
        raise DataError(f"not a text game log: first line is {header[:20]!r}, expected ULG4, ULG5 or ULG6",
                        file=str(path), row=1)
    log = RcgLog(version=int(header.strip()[3]))
    mode = ""
    score = (0, 0)
    for row, line in lines:
        if not line:
            continue
        try:
            if line.startswith("(show "):
                show = parse_show(line)
                show.playmode = mode
                show.score = score
                log.shows.append(show)
            elif line.startswith("(playmode "):
                _, t, mode = line.strip("()").split()
                log.playmodes.append((int(t), mode))
            elif line.startswith("(team "):
                f = line.strip("()").split()
                score = (int(f[4]), int(f[5]))
                log.teams.append((int(f[1]), f[2], f[3], score[0], score[1]))
            elif line.startswith("(msg "):
                m = re.match(r'\(msg (\d+) (\d+) "(.*)"\)$', line)
                if m:
                    log.msgs.append((int(m.group(1)), int(m.group(2)), m.group(3)))
            elif line.startswith("(server_param "):
                log.server_param = dict(_PARAM.findall(line))
            elif line.startswith("(player_param "):
                log.player_param = dict(_PARAM.findall(line))
            elif line.startswith("(player_type "):
                log.player_types.append(dict(_PARAM.findall(line)))
        except (ValueError, IndexError) as exc:
            raise DataError(f"malformed line ({exc}): {line[:60]!r}", file=str(path), row=row) from None
    return log
