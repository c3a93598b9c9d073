"""Bounded-memory input for the log readers (.rcg text and binary, .rcl): stream, never slurp.

A log file is read in 64 KiB chunks, gunzipped on the fly when it starts with the gzip magic, and
cut into lines (or binary records) as it streams, so memory follows what the log *holds*, not what
the file *is*: a 146 KB gzip of `ULG6` and 150 MB of NUL bytes used to cost 9 GB. The bounds:

- `MAX_LINE_BYTES`: a longer line is skipped as it streams (only its first bytes are kept, for the
  report); real lines are a few KB (a v6 show ~4 KB, the server_param line ~8 KB).
- `Unreadable`: the reader keeps every line it cannot use (`UnknownLine`, with the reason), up to
  `MAX_UNREADABLE_BYTES` or `MAX_UNREADABLE_LINES` of them; past that it stops with one line:
  a `DataError` when nothing usable came before, else a warning and what was read before it.
- `MAX_RECORDS`: at most this many records (shows, messages, events; rcl: `MAX_RCL_ENTRIES`
  entries), several games' worth; a file claiming more stops the same way.

A cut-off or corrupt gzip stream keeps what decoded before it (a crash mid-game keeps what was
logged), as a warning. The standard library's `gzip` does the decompression; only the bounds and
the line cutting are ours.
"""

from __future__ import annotations

import gzip
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from soccerdecide.errors import DataError

CHUNK_BYTES = 1 << 16
MAX_LINE_BYTES = 1 << 20
MAX_UNREADABLE_BYTES = 1 << 20
MAX_UNREADABLE_LINES = 10_000
MAX_RECORDS = 100_000  # a full game is about 6,000 shows and a few hundred events
MAX_RCL_ENTRIES = 2_000_000  # a full game's command log is about 200,000 lines
KEPT_BYTES = 200  # of an over-long line, for the report


class LogSource:
    """The content of a plain or gzip log file as a stream of chunks (`chunks()`, once).

    After (or while) streaming: `compressed`, `n_bytes` (uncompressed bytes read so far),
    `warnings` (a cut-off or corrupt gzip stream)."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        try:
            self._fh: IO[bytes] = open(path, "rb")  # noqa: SIM115 - closed by chunks()
        except IsADirectoryError:
            raise DataError("cannot read log: it is a directory", file=self.path) from None
        except OSError as exc:
            raise DataError(f"cannot read log: {exc.strerror}", file=self.path) from None
        self.compressed = self._fh.read(2) == b"\x1f\x8b"
        self._fh.seek(0)
        self.n_bytes = 0
        self.warnings: list[str] = []

    def close(self) -> None:
        self._fh.close()

    def chunks(self) -> Iterator[bytes]:
        try:
            if not self.compressed:
                while chunk := self._fh.read(CHUNK_BYTES):
                    self.n_bytes += len(chunk)
                    yield chunk
                return
            gz = gzip.GzipFile(fileobj=self._fh)
            try:
                while chunk := gz.read1(CHUNK_BYTES):
                    self.n_bytes += len(chunk)
                    yield chunk
            except EOFError:
                self.warnings.append(f"gzip stream ends early (file cut off?); kept the {self.n_bytes} bytes "
                                     "decoded")
            except (OSError, zlib.error) as exc:
                if not self.n_bytes:
                    raise DataError(f"not a readable gzip file ({exc})", file=self.path) from None
                self.warnings.append(f"gzip data corrupt ({exc}); kept the {self.n_bytes} bytes decoded before it")
        finally:
            self._fh.close()


def iter_lines(chunks: Iterator[bytes]) -> Iterator[tuple[int, bytes, int]]:
    """`(row, line, length)` for every `\\n`-separated line (rows from 1); a last line without a
    newline comes too. A line longer than `MAX_LINE_BYTES` comes as soon as it is known to be one:
    its first `KEPT_BYTES` bytes, with `length` the bytes seen so far (> MAX_LINE_BYTES); the rest
    of it is skipped as it streams, so a reader that stops there reads no further."""
    row = 1
    buf = b""
    skipping = False  # inside an over-long line, already reported
    for chunk in chunks:
        if skipping:
            k = chunk.find(b"\n")
            if k < 0:
                continue
            row += 1
            skipping = False
            chunk = chunk[k + 1:]
        data = buf + chunk if buf else chunk
        lines = data.split(b"\n")
        buf = lines.pop()
        for line in lines:
            yield row, (line[:KEPT_BYTES] if len(line) > MAX_LINE_BYTES else line), len(line)
            row += 1
        if len(buf) > MAX_LINE_BYTES:
            yield row, buf[:KEPT_BYTES], len(buf)
            buf, skipping = b"", True
    if buf and not skipping:
        yield row, buf, len(buf)


class ChunkReader:
    """Exact-size reads over a chunk stream (binary records); `offset` is the position in the stream."""

    def __init__(self, chunks: Iterator[bytes]) -> None:
        self._chunks = chunks
        self._buf = b""
        self._i = 0
        self.offset = 0

    def read(self, n: int) -> bytes:
        """`n` bytes, or fewer at the end of the stream."""
        while len(self._buf) - self._i < n:
            chunk = next(self._chunks, None)
            if chunk is None:
                break
            self._buf = self._buf[self._i:] + chunk
            self._i = 0
        out = self._buf[self._i:self._i + n]
        self._i += len(out)
        self.offset += len(out)
        return out

    def drain(self) -> int:
        """Skip to the end; the number of bytes skipped."""
        n = len(self._buf) - self._i
        self._buf, self._i = b"", 0
        for chunk in self._chunks:
            n += len(chunk)
        self.offset += n
        return n


class StopReading(Exception):
    """Raised inside a reader when a bound is reached; the reader turns it into one line."""

    def __init__(self, row: int, reason: str) -> None:
        super().__init__(reason)
        self.row = row
        self.reason = reason


class Unreadable:
    """Counts what a reader could not use; `add` raises StopReading past the bounds."""

    def __init__(self, unknown: list, unit: str = "line") -> None:
        self.unknown = unknown
        self.unit = unit
        self.bytes = 0

    def add(self, line, nbytes: int) -> None:
        self.unknown.append(line)
        self.bytes += nbytes
        if self.bytes > MAX_UNREADABLE_BYTES or len(self.unknown) > MAX_UNREADABLE_LINES:
            n = len(self.unknown)
            raise StopReading(line.row, f"more than {MAX_UNREADABLE_BYTES >> 20} MiB or {MAX_UNREADABLE_LINES:,} "
                              f"{self.unit}s of input it cannot read ({n:,} {self.unit}{'s' if n != 1 else ''}, "
                              f"{self.bytes:,} bytes; the first: {self.unknown[0].reason})")


def stop_line(where: str, stop: StopReading, kept: str) -> str:
    """The warning of a reader that stopped early, keeping what it read before."""
    return f"{where} {stop.row}: stopped reading: {stop.reason}; {kept} before it are kept"
