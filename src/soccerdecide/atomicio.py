"""Atomic file writing: a reader never sees a half-written file under its final name.

Write to a temporary file in the destination's folder, flush and fsync it, then `os.replace` it over
the final name (atomic on POSIX). A crash or SIGKILL mid-write leaves at most a stray `.tmp-*` file,
never a truncated target. The standard library has no such helper, hence this small one.

The file gets the mode a plain `open(path, "w")` would give it: `0o666` less the umask for a new
file, the old file's mode when it replaces one (`mkstemp` alone makes every file 0600). A target
that is a folder is one clear line, not an `IsADirectoryError` from `os.replace`.

This is the package's one atomic writer: `atomic_write` (a block that writes a file), `AtomicFile`
(the same, opened and committed by hand: the game logs, written cycle by cycle), `atomic_write_path`
(a temporary path for libraries that open files themselves: plots, GIFs). Each can compress with
gzip (mtime 0 and no file name in the header, so the same content gives the same bytes).
"""

from __future__ import annotations

import contextlib
import gzip
import io
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from soccerdecide.errors import SoccerdecideError


def current_umask() -> int:
    """The process umask, read without changing it (Linux: /proc; elsewhere set and restored)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # pragma: no cover - not Linux
    os.umask(mask)  # pragma: no cover
    return mask  # pragma: no cover


def final_mode(target: Path) -> int:
    """The mode the written file gets: the replaced file's, or 0o666 less the umask."""
    try:
        st = os.stat(target)
    except OSError:
        return 0o666 & ~current_umask()
    return st.st_mode & 0o7777


def _check_target(target: Path) -> Path:
    folder = target.parent if str(target.parent) else Path(".")
    if target.is_dir():
        raise SoccerdecideError(f"{target}: is a folder, not a file (give a file name)")
    if not folder.is_dir():
        raise SoccerdecideError(f"{target}: cannot write, folder '{folder}' does not exist")
    return folder


class AtomicFile:
    """A file written under a temporary name beside `path` and moved over `path` by `commit`.

    `file` is the open file (text for mode "w", bytes for "wb"); `compress` gzips what is written
    (at `compresslevel`, gzip's 9 unless told).
    `discard` (or a crash) leaves `path` as it was. Nothing is visible under `path` before `commit`.
    """

    def __init__(self, path: str | Path, mode: str = "w", encoding: str | None = "utf-8", *,
                 compress: bool = False, compresslevel: int = 9) -> None:
        if mode not in ("w", "wb"):
            raise ValueError(f"atomic files are written whole: mode 'w' or 'wb', not {mode!r}")
        self.path = Path(path)
        folder = _check_target(self.path)
        try:
            fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{self.path.name}.", dir=folder)
        except OSError as exc:
            raise SoccerdecideError(f"{self.path}: cannot write ({exc.strerror})") from exc
        self.tmp = Path(tmp_name)
        try:
            os.fchmod(fd, final_mode(self.path))
            self._raw = os.fdopen(fd, "wb")
        except BaseException:
            os.close(fd)
            self.tmp.unlink(missing_ok=True)
            raise
        self._gz = gzip.GzipFile(filename="", mode="wb", fileobj=self._raw, mtime=0,
                                 compresslevel=compresslevel) if compress else None
        inner: IO[bytes] = self._gz if self._gz is not None else self._raw
        self._text = None if mode == "wb" else io.TextIOWrapper(inner, encoding=encoding, newline="")
        self.file: IO = inner if self._text is None else self._text
        self.closed = False

    def commit(self) -> Path:
        """Flush, fsync and move the file into place (once; later calls do nothing)."""
        if self.closed:
            return self.path
        try:
            if self._text is not None:
                self._text.flush()
                self._text.detach()  # leaves the binary layers open, closed below in order
            if self._gz is not None:
                self._gz.close()
            self._raw.flush()
            os.fsync(self._raw.fileno())
            self._raw.close()
            os.replace(self.tmp, self.path)
        except BaseException:
            self.discard()
            raise
        self.closed = True
        return self.path

    def keep_partial(self) -> Path:
        """Flush and fsync what was written and leave it in the temporary file (`tmp`), `path` as it
        was: what a killed writer leaves, made explicit for a writer that outlives its producer
        (`soccer2d.server.logs.child`). A gzip stream is sync-flushed (readable up to there)."""
        if self.closed:
            return self.tmp
        self.closed = True
        with contextlib.suppress(OSError, ValueError):
            if self._text is not None:
                self._text.flush()
            if self._gz is not None:
                self._gz.flush()
            self._raw.flush()
            os.fsync(self._raw.fileno())
        with contextlib.suppress(OSError, ValueError):
            self._raw.close()
        return self.tmp

    def discard(self) -> None:
        """Drop what was written; `path` stays as it was."""
        if self.closed:
            return
        self.closed = True
        for layer in (self._text, self._gz, self._raw):  # outermost first: each close flushes inward
            if layer is not None:
                with contextlib.suppress(OSError, ValueError):
                    layer.close()
        with contextlib.suppress(OSError):
            self.tmp.unlink()


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "w", encoding: str | None = "utf-8", *,
                 compress: bool = False) -> Iterator[IO]:
    """Open a temporary file for writing that replaces `path` only when the block succeeds."""
    out = AtomicFile(path, mode, None if "b" in mode else encoding, compress=compress)
    try:
        yield out.file
        out.commit()
    except BaseException:
        out.discard()
        raise


def atomic_write_path(path: str | Path, *, keep_suffix: bool = False) -> contextlib.AbstractContextManager[Path]:
    """Like `atomic_write` but yields a temporary *path* for libraries that open files themselves;
    `keep_suffix` ends the temporary name with the target's suffix (for writers that pick the format
    by it, as Pillow does)."""
    return _atomic_path(Path(path), keep_suffix)


@contextlib.contextmanager
def _atomic_path(target: Path, keep_suffix: bool = False) -> Iterator[Path]:
    folder = _check_target(target)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{target.name}.", dir=folder,
                                        suffix=target.suffix if keep_suffix else "")
    except OSError as exc:
        raise SoccerdecideError(f"{target}: cannot write ({exc.strerror})") from exc
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        os.chmod(tmp, final_mode(target))
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
