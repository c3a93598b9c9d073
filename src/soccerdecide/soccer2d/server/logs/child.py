"""A game log written by a child process: the show lines formatted off the game's process.

Why: formatting a cycle's show line (616 numbers) is ~16 % of a logged embedded game's CPU, and it
needs nothing the game does not already have. `ChildLogFile` has `LogFile`'s interface
(`write_line`, `write_show`, `close`, `abort`) but hands each cycle's raw numbers (one flat frame,
~4 KB) to `python -m soccerdecide.soccer2d.server.logs.child PATH`, which formats them with the same
`show_line_from_physics` and writes them with the same `LogFile`: the same bytes, while the game's
process goes on with the next cycle (on a second core). A thread would not help: the formatting
holds the GIL; the file writes alone are ~2 % of the game.

Nothing logged is lost: every frame goes into the pipe when it is written (one `os.write` per
line or show, as `LogFile` writes one line per call); when the game's process dies (SIGKILL, a
crash) the child reads to the end of the pipe, writes all it got, flushes and fsyncs, and leaves it
in the temporary file beside PATH, as a killed game leaves its `LogFile`'s temporary file (never a
half-written file under PATH). `close` commits (the file appears under PATH when `close` returns;
a game that raised closes its logs too, with the cycles it played: `Match.keep_interrupted_logs`);
`abort` drops it, as `LogFile.abort` does. The child runs in its own session: a terminal's Ctrl-C
signals the whole foreground process group, and a child that died of it lost the .rcg that the
game's process was about to commit; so only its pipe (a commit, an abort, or the end) ends it.

Frames: one kind byte, the payload's length (4 bytes, little-endian), the payload. `T` a text line
(UTF-8); `S` a show (time, version, then the state's arrays' raw bytes, `_FIELDS` order, the counters, the
ball, the attention targets); `C`
commit; `A` abort.
"""

from __future__ import annotations

import contextlib
import os
import struct
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from soccerdecide.errors import SoccerdecideError

#: the physics arrays a show line reads: (name, dtype, shape after the player count n)
_FIELDS: tuple[tuple[str, str, tuple[int, ...]], ...] = (
    ("pos", "<f8", (2,)), ("vel", "<f8", (2,)), ("body", "<f8", ()), ("neck", "<f8", ()),
    ("view_width", "<f8", ()), ("stamina", "<f8", ()), ("effort", "<f8", ()), ("recovery", "<f8", ()),
    ("capacity", "<f8", ()), ("type_id", "<i8", ()), ("state", "<i8", ()), ("enabled", "|b1", ()),
    ("high_quality", "|b1", ()),
)
_HEAD = struct.Struct("<cI")
_F_SETPIPE_SZ = 1031  # fcntl's F_SETPIPE_SZ (Linux); elsewhere the call fails and is skipped
_SHOW_HEAD = struct.Struct("<qqqq")  # time, version, players n, counters per player


def _show_payload(time: int, phys, version: int) -> bytes:
    """The raw numbers of one show: what `show_line_from_physics` reads of `phys`."""
    n, n_counts = phys.counts.shape
    parts = [_SHOW_HEAD.pack(time, version, n, n_counts)]
    for name, dtype, _ in _FIELDS:
        parts.append(np.ascontiguousarray(getattr(phys, name), dtype=dtype).tobytes())
    parts.append(np.ascontiguousarray(phys.counts, dtype="<i8").tobytes())
    parts.append(np.concatenate((phys.ball_pos, phys.ball_vel)).astype("<f8").tobytes())
    attention = getattr(phys, "attention", None)  # the UDP server's attentionto targets (-1 none)
    parts.append(np.full(n, -1, dtype="<i8").tobytes() if attention is None
                 else np.asarray(attention, dtype="<i8").tobytes())
    return b"".join(parts)


def _show_state(payload: bytes) -> tuple[int, int, SimpleNamespace]:
    """(time, version, a state with the arrays `show_line_from_physics` reads) of an `S` payload."""
    time, version, n, n_counts = _SHOW_HEAD.unpack_from(payload)
    at = _SHOW_HEAD.size
    state = SimpleNamespace()
    for name, dtype, shape in _FIELDS:
        a = np.frombuffer(payload, dtype=dtype, count=n * int(np.prod(shape)), offset=at)
        setattr(state, name, a.reshape((n, *shape)) if shape else a)
        at += a.nbytes
    counts = np.frombuffer(payload, dtype="<i8", count=n * n_counts, offset=at)
    state.counts = counts.reshape(n, n_counts)
    at += counts.nbytes
    ball = np.frombuffer(payload, dtype="<f8", count=4, offset=at)
    state.ball_pos, state.ball_vel = ball[:2], ball[2:]
    at += ball.nbytes
    state.attention = np.frombuffer(payload, dtype="<i8", count=n, offset=at).tolist()
    return time, version, state


class ChildLogFile:
    """`LogFile` written by a child process (module docstring)."""

    def __init__(self, path: str | Path) -> None:
        from soccerdecide.atomicio import _check_target

        self.path = Path(path)
        folder = _check_target(self.path)  # the same one-line errors as `LogFile`, before the child starts
        if not os.access(folder, os.W_OK):
            raise SoccerdecideError(f"{self.path}: cannot write (permission denied)")
        package_root = str(Path(__file__).resolve().parents[4])  # the folder holding `soccerdecide`
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH", "")) if p)
        self._proc = subprocess.Popen([sys.executable, "-m", "soccerdecide.soccer2d.server.logs.child",
                                       str(self.path)], stdin=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                                      start_new_session=True)  # a terminal's Ctrl-C must not kill it (below)
        self._fd = self._proc.stdin.fileno()
        with contextlib.suppress(OSError, ImportError):  # room for ~200 cycles: no wait for the child's start
            import fcntl

            fcntl.fcntl(self._fd, _F_SETPIPE_SZ, 1 << 20)
        self.closed = False

    def _send(self, kind: bytes, payload: bytes) -> None:
        data = memoryview(_HEAD.pack(kind, len(payload)) + payload)
        try:
            while data:
                data = data[os.write(self._fd, data):]
        except BrokenPipeError:
            raise self._failure() from None

    def _failure(self) -> SoccerdecideError:
        self.closed = True
        self._proc.stdin.close()
        self._proc.wait()
        lines = self._proc.stderr.read().decode("utf-8", "replace").strip().splitlines()
        self._proc.stderr.close()
        return SoccerdecideError(f"{self.path}: the log writer failed ({lines[-1] if lines else 'no message'})")

    def write_line(self, line: str) -> None:
        self._send(b"T", line.encode("utf-8"))

    def write_show(self, time: int, phys, version: int) -> None:
        self._send(b"S", _show_payload(time, phys, version))

    def _finish(self, kind: bytes) -> None:
        if self.closed:
            return
        self._send(kind, b"")
        self.closed = True
        self._proc.stdin.close()
        code = self._proc.wait()
        err = self._proc.stderr.read().decode("utf-8", "replace").strip().splitlines()
        self._proc.stderr.close()
        if code != 0 and kind == b"C":
            raise SoccerdecideError(f"{self.path}: the log writer failed ({err[-1] if err else f'exit {code}'})")

    def close(self) -> None:
        self._finish(b"C")

    def abort(self) -> None:
        with contextlib.suppress(SoccerdecideError):  # aborting: the file is dropped either way
            self._finish(b"A")


def _read_exact(fh, n: int) -> bytes | None:
    data = fh.read(n)
    return data if len(data) == n else None


def serve(path: str, stdin) -> int:
    """The child's loop: frames from `stdin` into the `LogFile` at `path` (module docstring)."""
    from soccerdecide.soccer2d.server.logs.writer import LogFile, show_line_from_physics

    log = LogFile(path)
    while True:
        head = _read_exact(stdin, _HEAD.size)
        if head is None:  # the game's process is gone: keep what it logged, in the temporary file
            log.keep_partial()
            return 0
        kind, size = _HEAD.unpack(head)
        payload = _read_exact(stdin, size) if size else b""
        if payload is None:
            log.keep_partial()
            return 0
        if kind == b"T":
            log.write_line(payload.decode("utf-8"))
        elif kind == b"S":
            time, version, state = _show_state(payload)
            log.write_line(show_line_from_physics(time, state, version))
        elif kind == b"C":
            log.close()
            return 0
        elif kind == b"A":
            log.abort()
            return 0
        else:
            raise SoccerdecideError(f"{path}: unknown log frame {kind!r}")


if __name__ == "__main__":  # pragma: no cover - run as the child process (covered through ChildLogFile)
    try:
        sys.exit(serve(sys.argv[1], sys.stdin.buffer))
    except SoccerdecideError as exc:
        print(f"soccerdecide: error: {exc}", file=sys.stderr)
        sys.exit(2)
