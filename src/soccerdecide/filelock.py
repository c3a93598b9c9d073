"""An exclusive lock on a file we rewrite as a whole, so that two processes never both write it.

Two supervisors on one examples file would each rewrite the whole file after every label and lose
each other's labels (last writer wins). `FileLock(path)` takes an advisory `flock` on a companion
file `<path>.lock` (not on `path` itself: an atomic write replaces that file, and a lock on the old
one would protect nothing), holds it while the program runs, and writes its process id there so the
second program can say who holds it. The kernel drops the lock when the holder exits, however it
exits (even SIGKILL). `release()` removes the `.lock` file while still holding it, and `acquire()`
checks after locking that the name still leads to the file it locked (else it retries), so removing
it opens no race; a `.lock` left by a killed program is simply taken over. The standard library's
`fcntl.flock` does the locking; this wrapper only names the file and says who holds it.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from types import TracebackType
from typing import IO

from soccerdecide.errors import SoccerdecideError


class LockedError(SoccerdecideError):
    """The file is locked by another process."""


def lock_path(path: str | Path) -> Path:
    p = Path(path)
    return p.with_name(p.name + ".lock")


class FileLock:
    """`with FileLock(path, "supervisor"):` or `acquire()` / `release()`; LockedError (one line) if taken."""

    def __init__(self, path: str | Path, holder: str = "program") -> None:
        self.path = Path(path)
        self.lock_file = lock_path(self.path)
        self.holder = holder
        self._fh: IO[str] | None = None

    @property
    def held(self) -> bool:
        return self._fh is not None

    def acquire(self) -> FileLock:
        if self._fh is not None:
            return self
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX: no advisory locks, nothing to hold
            return self
        for _attempt in range(100):
            try:
                fh = open(self.lock_file, "a+", encoding="utf-8")  # noqa: SIM115 - held open while locked
            except OSError as exc:
                raise SoccerdecideError(f"{self.path}: cannot create the lock file {self.lock_file.name} "
                                        f"({exc.strerror})") from None
            try:
                fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                fh.seek(0)
                owner = fh.read(32).strip()
                fh.close()
                who = f" (process {owner})" if owner.isdigit() else ""
                raise LockedError(f"{self.path} is in use by another {self.holder}{who}: stop it first, or "
                                  "give another file") from None
            try:
                same = os.stat(self.lock_file).st_ino == os.fstat(fh.fileno()).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            fh.close()  # the holder removed it between our open and our lock: take the new one
        else:  # pragma: no cover - 100 releases in a row while we tried
            raise LockedError(f"{self.path}: could not take its lock (it kept changing hands)")
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        self._fh = fh
        return self

    def release(self) -> None:
        fh, self._fh = self._fh, None
        if fh is not None:
            with contextlib.suppress(OSError):
                self.lock_file.unlink(missing_ok=True)  # still locked: nobody can have taken it
            fh.close()  # closing the descriptor drops the lock

    def __enter__(self) -> FileLock:
        return self.acquire()

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.release()
