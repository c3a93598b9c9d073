"""Atomic file writing: a reader never sees a half-written file under its final name.

Write to a temporary file in the destination's folder, flush and fsync it, then `os.replace` it over
the final name (atomic on POSIX). A crash or SIGKILL mid-write leaves at most a stray `.tmp-*` file,
never a truncated target. The standard library has no such helper, hence this small one.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from soccerdecide.errors import SoccerdecideError


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "w", encoding: str | None = "utf-8") -> Iterator[IO]:
    """Open a temporary file for writing that replaces `path` only when the block succeeds."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise SoccerdecideError(f"{target}: cannot write, folder '{folder}' does not exist")
    if "b" in mode:
        encoding = None
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{target.name}.", dir=folder)
    except OSError as exc:
        raise SoccerdecideError(f"{target}: cannot write ({exc.strerror})") from exc
    tmp = Path(tmp_name)
    try:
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
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise SoccerdecideError(f"{target}: cannot write, folder '{folder}' does not exist")
    fd, tmp_name = tempfile.mkstemp(prefix=f".tmp-{target.name}.", dir=folder)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
