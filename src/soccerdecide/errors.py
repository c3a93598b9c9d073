"""The project's error types: every user-facing failure is one clear line.

The CLI catches `SoccerdecideError` and prints `soccerdecide: error: <message>` with exit code 2, so
a message must stand alone: name the file, row and column (or field) where that makes sense.
"""

from __future__ import annotations

from pathlib import Path


class SoccerdecideError(Exception):
    """Base class of errors a user can fix (bad input, bad file, bad option)."""


class DataError(SoccerdecideError, ValueError):
    """A data file or array is malformed; the message names file, row and column when known."""

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        row: int | None = None,
        column: str | None = None,
    ) -> None:
        self.file = None if file is None else str(file)
        self.row = row
        self.column = column
        message = " ".join(line.strip() for line in message.splitlines() if line.strip())  # one line, always
        self.reason = message
        where = []
        if self.file is not None:
            where.append(self.file)
        if row is not None:
            where.append(f"row {row}")
        if column is not None:
            where.append(f"column '{column}'")
        super().__init__(f"{': '.join([', '.join(where), message]) if where else message}")


class ModelFileError(SoccerdecideError, ValueError):
    """A model file is broken, of another kind, or written by a newer version."""
