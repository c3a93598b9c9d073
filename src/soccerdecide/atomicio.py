"""Atomic file writing: a reader never sees a half-written file under its final name.

Write to a temporary file in the destination's folder, flush and fsync it, then `os.replace` it over
the final name (atomic on POSIX). A crash or SIGKILL mid-write leaves at most a stray `.tmp-*` file,
never a truncated target. The standard library has no such helper, hence this small one.

The file gets the mode a plain `open(path, "w")` would give it: `0o666` less the umask for a new
file, the old file's mode when it replaces one (`mkstemp` alone makes every file 0600). A target
that is a folder is one clear line, not an `IsADirectoryError` from `os.replace`.
"""

from __future__ import annotations

import contextlib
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


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "w", encoding: str | None = "utf-8") -> Iterator[IO]:
    """Open a temporary file for writing that replaces `path` only when the block succeeds."""
    target = Path(path)
    folder = _check_target(target)
    if "b" in mode:
        encoding = None
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{target.name}.", dir=folder)
    except OSError as exc:
        raise SoccerdecideError(f"{target}: cannot write ({exc.strerror})") from exc
    tmp = Path(tmp_name)
    try:
        os.fchmod(fd, final_mode(target))
        with os.fdopen(fd, mode, encoding=encoding, newline="" if "b" not in mode else None) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def atomic_write_path(path: str | Path) -> contextlib.AbstractContextManager[Path]:
    """Like `atomic_write` but yields a temporary *path* for libraries that open files themselves."""
    return _atomic_path(Path(path))


@contextlib.contextmanager
def _atomic_path(target: Path) -> Iterator[Path]:
    folder = _check_target(target)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{target.name}.", dir=folder)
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
