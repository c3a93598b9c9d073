"""Append-as-you-go recording of a dataset: a crash or Ctrl-C keeps every row logged so far.

Rows go to a journal (`<output>.partial.csv` with its `.schema.json` sidecar), appended and flushed
per row, so the journal is itself a readable CSV dataset at any moment. `close()` converts it to the
requested format atomically and removes the journal. Used as a context manager, an exception still
finalises what was logged (and the caller can say so); after a SIGKILL the journal is left and
`soccerdecide data convert OUT.partial.csv OUT` recovers it.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import TracebackType

import numpy as np

from soccerdecide.atomicio import atomic_write
from soccerdecide.data.csvio import sidecar_document, sidecar_path
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.io import _format_of, read_dataset, write_dataset
from soccerdecide.data.schema import Provenance, Schema
from soccerdecide.errors import DataError


def journal_path(output: str | Path) -> Path:
    out = Path(output)
    return out.with_name(out.name + ".partial.csv")


class RowRecorder:
    """Log rows of one schema to `output` (any format `write_dataset` knows)."""

    def __init__(self, output: str | Path, schema: Schema, provenance: Provenance) -> None:
        self.output = Path(output)
        _format_of(self.output)  # unknown extension fails before anything is written
        if not self.output.parent.is_dir():
            raise DataError(f"cannot write: folder '{self.output.parent}' does not exist", file=self.output)
        self.schema = schema
        self.provenance = provenance
        self.journal = journal_path(self.output)
        self.rows = 0
        self._classes = list(schema.classes)
        self._discrete = [list(f.values) if f.kind == "discrete" else None for f in schema.features]
        empty = Dataset(np.empty((0, len(schema.features))), np.empty(0, dtype=np.int64), schema,
                        {b.name: np.empty(0) for b in schema.bookkeeping}, provenance)
        try:
            with atomic_write(sidecar_path(self.journal)) as fh:
                fh.write(sidecar_document(empty))
            self._fh = open(self.journal, "w", encoding="utf-8", newline="")  # noqa: SIM115
        except OSError as exc:
            raise DataError(f"cannot write ({exc.strerror})", file=self.output) from None
        self._writer = csv.writer(self._fh, lineterminator="\n")
        self._writer.writerow(schema.column_order)
        self._fh.flush()

    def _cell(self, j: int, v: float) -> str:
        if v != v:
            return ""
        values = self._discrete[j]
        return values[int(v)] if values is not None else repr(float(v))

    def append(self, features: Sequence[float], label: int, meta: Mapping[str, object]) -> None:
        """Append one row (label = class code) and flush it to the journal."""
        row = [self._cell(j, v) for j, v in enumerate(features)]
        row.append(self._classes[int(label)])
        for b in self.schema.bookkeeping:
            v = meta[b.name]
            row.append(repr(float(v)) if b.kind == "float" else str(int(v)) if b.kind == "int" else str(v))
        self._writer.writerow(row)
        self._fh.flush()
        self.rows += 1

    def append_many(self, X: np.ndarray, y: np.ndarray, meta: Mapping[str, Sequence[object]]) -> None:
        """Append a block of rows (flushed once the block is written)."""
        for i in range(len(y)):
            self.append(X[i], int(y[i]), {k: meta[k][i] for k in meta})

    def close(self) -> Dataset:
        """Finish: write the output atomically and remove the journal. Returns the dataset."""
        if not self._fh.closed:
            self._fh.close()
        ds = read_dataset(self.journal)
        ds = Dataset(ds.X, ds.y, self.schema, ds.meta, self.provenance)
        write_dataset(ds, self.output)
        if self.output.resolve() != self.journal.resolve():
            self.journal.unlink(missing_ok=True)
            sidecar_path(self.journal).unlink(missing_ok=True)
        return ds

    def __enter__(self) -> RowRecorder:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
