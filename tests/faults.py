"""Injected faults shared by the tests: a disk that fills up in the middle of a write."""

from __future__ import annotations

import errno
import os


class FullDisk:
    """A stand-in for `os.write` that accepts `room` more bytes (cutting a write short at the limit, as
    a real full disk does), then fails with ENOSPC."""

    def __init__(self, room: int) -> None:
        self.room = room
        self.real = os.write

    def __call__(self, fd: int, data) -> int:
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        n = min(len(data), self.room)
        self.room -= n
        return self.real(fd, bytes(data[:n]))
