"""Writing game logs as the server's `Logger` does: `RcgWriter` (header, then per cycle playmode,
team and show lines), `LogFile` (a text log line by line, atomically, gzip if `.gz`),
`show_from_physics` (a show of the embedded simulator's state), `atomic_bytes` (a whole binary log)."""

from __future__ import annotations

import gzip
from itertools import chain
from pathlib import Path

import numpy as np

from soccerdecide.atomicio import AtomicFile, atomic_write
from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.logs.lines import (
    format_param_value,
    format_params_line,
    format_show,
)
from soccerdecide.soccer2d.server.logs.model import PlayerShow, Show
from soccerdecide.soccer2d.server.playmodes import BEFORE_KICK_OFF, TIME_OVER
from soccerdecide.soccer2d.server.sides import SIDE_CHARS, UNUMS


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
    attention = getattr(phys, "attention", None)  # the UDP server's attentionto targets (indices, -1 none)
    players = []
    for i in range(22):
        players.append(PlayerShow(
            side=SIDE_CHARS[i], unum=UNUMS[i], type_id=types[i],
            state=states[i] if enabled[i] else states[i] & _OFF_PITCH_BITS,
            x=p_l[i][0], y=p_l[i][1], vx=v_l[i][0], vy=v_l[i][1], body=b_l[i], neck=n_l[i], point=None,
            view_quality="h" if phys.high_quality[i] else "l", view_width=w_l[i], focus_point=(0.0, 0.0),
            stamina=st[i], effort=ef[i], recovery=rc[i], capacity=cp[i],
            focus=(SIDE_CHARS[attention[i]], UNUMS[attention[i]]) if attention and attention[i] >= 0 else None,
            counts=tuple(counts[i])))
    return Show(time, tuple(ball.tolist()), players)


# what rcssserver's log keeps of a disabled player's state (`Player::disable`, `Player::discard`):
# its cards and the DISCARD bit of a sent-off player (0x100 | 0x40000 | 0x80000; never connected: 0)
_OFF_PITCH_BITS = 0x100 | 0x40000 | 0x80000


def _show_template(version: int) -> str:
    """The `%`-format of a show line after `(show TIME `: the ball, then 22 players as `format_player`
    lays them out for a `show_from_physics` show (no point, focus point (0, 0), capacity, no focus)."""
    n_counts = 12 if version >= 6 else 11
    fp = " (fp 0 0)" if version >= 6 else ""
    s = " (s %g %g %g %g)" if version >= 5 else " (s %g %g %g)"
    player = (" ((%s %d) %d %s %g %g %g %g %g %g (v %s %g)" + fp + s
              + " (c " + " ".join(["%d"] * n_counts) + "))")
    return "((b) %g %g %g %g)" + player * 22 + ")"


_SHOW_TEMPLATES = {v: _show_template(v) for v in (4, 5, 6)}
#: the show line's texts of the usual player states (standing, the goalie), of a view quality flag
_STATE_TEXT = {0: "0", 0x1: hex(0x1), 0x9: hex(0x9)}
_QUALITY = ("l", "h")


def show_line_from_physics(time: int, phys, version: int) -> str:
    """`format_show(show_from_physics(time, phys, version), version)` in one `%` formatting (the
    same text: `%g` is `format(x, "g")`; the game log's hot path, written every cycle). A player
    attending to another (`phys.attention`, the UDP server's `attentionto`) is written with its
    `(f SIDE UNUM)`, as rcssserver logs it, through `format_show` (the in-process simulator has none)."""
    attention = getattr(phys, "attention", None)
    if attention is not None and max(attention) >= 0:
        return format_show(show_from_physics(time, phys, version), version)
    pos = np.rint(phys.pos / 0.0001) * 0.0001
    vel = np.rint(phys.vel / 0.0001) * 0.0001
    body = (np.rint(np.degrees(phys.body) / 0.001) * 0.001).tolist()
    neck = (np.rint(np.degrees(phys.neck) / 0.001) * 0.001).tolist()
    width = (np.rint(phys.view_width / 0.001) * 0.001).tolist()
    ball = (np.rint(np.concatenate((phys.ball_pos, phys.ball_vel)) / 0.0001) * 0.0001).tolist()
    n_counts = 12 if version >= 6 else 11
    state = phys.state.tolist()
    if not phys.enabled.all():
        # a disabled player keeps only what rcssserver's log keeps of it (its cards, DISCARD)
        state = [st if on else st & _OFF_PITCH_BITS for st, on in zip(state, phys.enabled.tolist(), strict=True)]
    states = [_STATE_TEXT.get(st) or hex(st) for st in state]
    quality = [_QUALITY[q] for q in phys.high_quality.tolist()]
    # the template's fields of the 22 players, column by column, interleaved player by player
    columns = [SIDE_CHARS, UNUMS, phys.type_id.tolist(), states, pos[:, 0].tolist(), pos[:, 1].tolist(),
               vel[:, 0].tolist(), vel[:, 1].tolist(), body, neck, quality, width, phys.stamina.tolist(),
               phys.effort.tolist(), phys.recovery.tolist()]
    if version >= 5:
        columns.append(phys.capacity.tolist())
    columns += phys.counts[:, :n_counts].T.tolist()
    values = ball
    values += chain.from_iterable(zip(*columns, strict=True))
    return f"(show {time} " + _SHOW_TEMPLATES[version] % tuple(values)


# zlib's default level: on a game log (18 MB of text) level 9 took 5.6x as long as level 6 for a file
# only 5% smaller (3.64 against 3.82 MB; measured side by side, benchmarks/results/experiment2d.md)
LOG_GZIP_LEVEL = 6


class LogFile:
    """A text log written to a temporary file and moved into place on `close` (gzip if `.gz`, at
    `LOG_GZIP_LEVEL`): `atomicio.AtomicFile`, line by line."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._out = AtomicFile(self.path, "w", compress=self.path.suffix == ".gz", compresslevel=LOG_GZIP_LEVEL)
        self._fh = self._out.file

    @property
    def closed(self) -> bool:
        return self._out.closed

    def write_line(self, line: str) -> None:
        self._fh.write(line + "\n")  # one write call (the text layer's cost is per call)

    def write_show(self, time: int, phys, version: int) -> None:
        """The show line of `phys` at `time` (`show_line_from_physics`)."""
        self._fh.write(show_line_from_physics(time, phys, version) + "\n")

    def close(self) -> None:
        self._out.commit()

    def abort(self) -> None:
        self._out.discard()

    def keep_partial(self) -> Path:
        """What was written, flushed, left in the temporary file (the producer died: `logs.child`)."""
        return self._out.keep_partial()


class RcgWriter:
    """Writes a game as the server's `Logger` does: header, then per cycle playmode/team/show lines.
    `background=True`: a child process formats and writes them (`logs.child.ChildLogFile`, the same
    bytes), the game's process goes on."""

    def __init__(self, path: str | Path, *, version: int, server_params, player_params, player_types,
                 background: bool = False) -> None:
        if version not in (4, 5, 6):
            raise SoccerdecideError(f"game log version {version} is not supported (use 4, 5 or 6)")
        self.version = version
        if background:  # the show lines formatted and written by a child process (`logs.child`)
            from soccerdecide.soccer2d.server.logs.child import ChildLogFile

            self.file: LogFile | ChildLogFile = ChildLogFile(path)
        else:
            self.file = LogFile(path)
        self._mode = ""
        self._team: tuple | None = None
        self._wrote_final = False
        self.last_show_time: int | None = None  # the game time of the last show written (None: none yet)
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
        self.file.write_show(time, phys, self.version)
        self.last_show_time = time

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


def atomic_bytes(path: str | Path, payload: bytes) -> Path:
    """Write `payload` to `path` atomically (gzip-compressed, mtime 0, when the name ends in .gz)."""
    target = Path(path)
    if target.suffix == ".gz":
        payload = gzip.compress(payload, mtime=0)
    with atomic_write(target, "wb") as fh:
        fh.write(payload)
    return target
