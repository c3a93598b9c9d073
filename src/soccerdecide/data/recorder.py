"""Append-as-you-go recording of a dataset: a crash, Ctrl-C or a full disk keeps every row logged.

Rows go to a journal (`<output>.partial.csv` with its `.schema.json` sidecar), each written with one
`os.write` straight to the file (no buffer that a failing flush could leave half-written in
memory), so the journal is itself a readable CSV dataset at any moment. `close()` converts it to the
requested format atomically and removes the journal. Used as a context manager, an exception still
finalises what was logged (and the caller can say so).

What is never lost:
- An existing output or journal is not replaced unless `overwrite=True`; `resume=True` continues a
  journal a killed run left (its rows are kept, a row cut in the middle is dropped and counted).
- A write that fails (disk full, I/O error) raises one `DataError` line naming the journal and the
  rows it keeps, and the recorder stops; `close()` then leaves the journal for recovery. A journal
  cut mid-row is recovered by `soccerdecide data convert OUT.partial.csv OUT` (the cut row dropped,
  counted) or continued by `--resume`.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import TracebackType

import numpy as np

from soccerdecide.atomicio import atomic_write
from soccerdecide.data.csvio import read_csv_counted, read_sidecar, sidecar_document, sidecar_path
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.io import _format_of, write_dataset
from soccerdecide.data.schema import Provenance, Schema
from soccerdecide.errors import DataError, SoccerdecideError


def journal_path(output: str | Path) -> Path:
    out = Path(output)
    return out.with_name(out.name + ".partial.csv")


def output_files(output: str | Path) -> list[Path]:
    """The files writing `output` would replace (.names/.data: both)."""
    out = Path(output)
    if out.suffix.lower() in (".names", ".data"):
        stem = out.with_suffix("")
        return [stem.with_name(stem.name + ".names"), stem.with_name(stem.name + ".data")]
    return [out]


def read_journal(path: str | Path) -> tuple[Dataset, int]:
    """A journal's complete rows, and how many cut-off rows were dropped (0 or 1)."""
    p = Path(path)
    if not p.is_file():
        raise DataError("no such journal", file=p)
    return read_csv_counted(p)


def _recover_hint(journal: Path, output: Path) -> str:
    return (f"recover them with `soccerdecide data convert {journal} {output}`, or continue the run "
            "with --resume")


class RowRecorder:
    """Log rows of one schema to `output` (any format `write_dataset` knows).

    `overwrite`: replace an existing output and journal (default: refuse with one line).
    `resume`: continue the journal left by an interrupted run of the same schema (its provenance
    is kept; `resumed_rows` complete rows were found, `dropped_rows` cut-off rows removed).
    """

    def __init__(self, output: str | Path, schema: Schema, provenance: Provenance, *, overwrite: bool = False,
                 resume: bool = False) -> None:
        self.output = Path(output)
        _format_of(self.output)  # unknown extension fails before anything is written
        if not self.output.parent.is_dir():
            raise DataError(f"cannot write: folder '{self.output.parent}' does not exist", file=self.output)
        self.schema = schema
        self.provenance = provenance
        self.journal = journal_path(self.output)
        self.rows = 0
        self.resumed_rows = 0
        self.dropped_rows = 0
        self.failed: str | None = None
        self.recovered: Dataset | None = None  # the journal's rows, when resuming
        self._classes = list(schema.classes)
        self._discrete = [list(f.values) if f.kind == "discrete" else None for f in schema.features]
        for p in [*output_files(self.output), self.journal]:
            if p.is_dir():
                raise DataError("is a folder: give a file name to write", file=p)
        if resume:
            self._fd = self._resume()
        else:
            self._check_free(overwrite)
            self._fd = self._start()

    # ------------------------------------------------------------------ opening
    def _check_free(self, overwrite: bool) -> None:
        if overwrite:
            return
        if self.journal.exists():
            raise DataError(f"its journal {self.journal.name} is there: an earlier run was interrupted; give "
                            "--resume to continue it, or --overwrite to start again (its rows are then lost)",
                            file=self.output)
        existing = [p for p in output_files(self.output) if p.exists()]
        if existing:
            raise DataError("already exists: give --overwrite to replace it, or another name", file=existing[0])

    def _start(self) -> int:
        empty = Dataset(np.empty((0, len(self.schema.features))), np.empty(0, dtype=np.int64), self.schema,
                        {b.name: np.empty(0) for b in self.schema.bookkeeping}, self.provenance)
        try:
            with atomic_write(sidecar_path(self.journal)) as fh:
                fh.write(sidecar_document(empty))
            fd = os.open(self.journal, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        except OSError as exc:
            raise DataError(f"cannot write ({exc.strerror})", file=self.journal) from None
        self._write(fd, self._line(self.schema.column_order))
        return fd

    def _resume(self) -> int:
        if not self.journal.is_file():
            raise DataError(f"nothing to resume: no journal {self.journal.name}", file=self.output)
        stored = read_sidecar(self.journal)
        if stored is None:
            raise DataError(f"cannot resume: the journal has no {sidecar_path(self.journal).name}", file=self.journal)
        if stored[0].to_dict() != self.schema.to_dict():
            raise DataError("cannot resume: the journal holds another schema", file=self.journal)
        ds, self.dropped_rows = read_journal(self.journal)
        self.provenance = stored[1]
        self.resumed_rows = self.rows = ds.n_rows
        self.recovered = ds
        size = _complete_size(self.journal)
        try:
            fd = os.open(self.journal, os.O_WRONLY)
            os.ftruncate(fd, size)  # drop the cut-off row: appends start on a line of their own
            os.lseek(fd, 0, os.SEEK_END)
        except OSError as exc:
            raise DataError(f"cannot write ({exc.strerror})", file=self.journal) from None
        return fd

    # ------------------------------------------------------------------ writing
    @staticmethod
    def _line(cells: Sequence[str]) -> bytes:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(cells)
        return buf.getvalue().encode("utf-8")

    def _write(self, fd: int, data: bytes) -> None:
        """Write `data` completely (one row); an OSError stops the recorder with one line."""
        try:
            view = memoryview(data)
            while view:
                n = os.write(fd, view)
                view = view[n:]
        except OSError as exc:
            self.failed = exc.strerror or str(exc)
            raise DataError(f"cannot write the journal ({self.failed}); the {self.rows} rows logged so far are "
                            f"kept in it: {_recover_hint(self.journal, self.output)}", file=self.journal) from None

    def _cell(self, j: int, v: float) -> str:
        if v != v:
            return ""
        values = self._discrete[j]
        return values[int(v)] if values is not None else repr(float(v))

    def append(self, features: Sequence[float], label: int, meta: Mapping[str, object]) -> None:
        """Append one row (label = class code); it is in the file when this returns."""
        if self.failed is not None:
            raise DataError(f"the journal could not be written ({self.failed}); no more rows are logged",
                            file=self.journal)
        row = [self._cell(j, v) for j, v in enumerate(features)]
        row.append(self._classes[int(label)])
        for b in self.schema.bookkeeping:
            v = meta[b.name]
            row.append(repr(float(v)) if b.kind == "float" else str(int(v)) if b.kind == "int" else str(v))
        self._write(self._fd, self._line(row))
        self.rows += 1

    def append_many(self, X: np.ndarray, y: np.ndarray, meta: Mapping[str, Sequence[object]]) -> None:
        """Append a block of rows."""
        for i in range(len(y)):
            self.append(X[i], int(y[i]), {k: meta[k][i] for k in meta})

    # ------------------------------------------------------------------ finishing
    def _close_fd(self) -> None:
        fd, self._fd = self._fd, -1
        if fd >= 0:
            try:
                os.close(fd)
            except OSError as exc:  # pragma: no cover - e.g. NFS reporting a failed write late
                self.failed = self.failed or exc.strerror or str(exc)

    def abandon(self) -> None:
        """Stop without converting: the journal stays as it is (for `data convert` or `--resume`)."""
        self._close_fd()

    def close(self) -> Dataset:
        """Finish: write the output atomically and remove the journal. Returns the dataset.

        After a failed write (or when the output cannot be written) the journal is left in place and
        a one-line `DataError` says how to recover it."""
        self._close_fd()
        if self.failed is not None:
            raise DataError(f"the journal could not be written ({self.failed}); the {self.rows} rows logged "
                            f"are kept in it: {_recover_hint(self.journal, self.output)}", file=self.journal)
        ds, _ = read_journal(self.journal)
        ds = Dataset(ds.X, ds.y, self.schema, ds.meta, self.provenance)
        try:
            write_dataset(ds, self.output)
        except (OSError, SoccerdecideError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) else getattr(exc, "reason", str(exc))
            raise DataError(f"cannot write the dataset ({reason}); the {ds.n_rows} rows are kept in the journal "
                            f"{self.journal.name}: {_recover_hint(self.journal, self.output)}",
                            file=self.output) from None
        if self.output.resolve() != self.journal.resolve():
            self.journal.unlink(missing_ok=True)
            sidecar_path(self.journal).unlink(missing_ok=True)
        return ds

    def __enter__(self) -> RowRecorder:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self.failed is not None:
            self.abandon()
            return
        self.close()


def _complete_size(path: Path) -> int:
    """The byte length of `path` up to and including its last newline."""
    with open(path, "rb") as fh:
        size = fh.seek(0, 2)
        pos = size
        while pos > 0:
            step = min(pos, 1 << 16)
            fh.seek(pos - step)
            chunk = fh.read(step)
            k = chunk.rfind(b"\n")
            if k >= 0:
                return pos - step + k + 1
            pos -= step
    return 0

