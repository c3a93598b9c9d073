"""CSV with a header row (seed A's Figure 3 layout) and the schema in a sidecar `<stem>.schema.json`.

Without a sidecar a plain CSV is still readable: the label is `current_skill` if present, else the
last column, the classes are the label's distinct values, the other numeric columns are features.

A file cut inside its last line (a crash or a full disk mid-row) is never read silently: our files
always end with a newline, so a CSV with a sidecar whose last line has none is an error naming that
row; a plain CSV whose unterminated last line has too few fields is too. A journal
(`*.partial.csv`, written row by row by `RowRecorder`) is what a killed run leaves: there the cut
row is dropped and counted (`read_csv_counted`), and every complete row is kept.
"""

from __future__ import annotations

import contextlib
import csv
import json
from pathlib import Path

import numpy as np
import pandas as pd

from soccerdecide.atomicio import atomic_write
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.schema import Feature, Provenance, Schema, schema_document
from soccerdecide.data.textformat import bookkeeping_texts, feature_texts, label_texts
from soccerdecide.data.validate import (
    bookkeeping_columns,
    check_header,
    feature_matrix,
    label_column,
    numeric_column,
)
from soccerdecide.errors import DataError


def sidecar_path(path: str | Path) -> Path:
    p = Path(path)
    return p.with_name(p.name.removesuffix(".csv") + ".schema.json") if p.name.endswith(".csv") \
        else p.with_name(p.name + ".schema.json")


def sidecar_document(ds: Dataset) -> str:
    return json.dumps({"schema": ds.schema.to_dict(), "provenance": ds.provenance.to_dict()}, indent=1) + "\n"


def write_csv(ds: Dataset, path: str | Path) -> None:
    """Write the CSV and its sidecar, each atomically (sidecar first, so the CSV is never orphaned)."""
    path = Path(path)
    with atomic_write(sidecar_path(path)) as fh:
        fh.write(sidecar_document(ds))
    columns = feature_texts(ds, missing="") + [label_texts(ds)] + bookkeeping_texts(ds)
    with atomic_write(path) as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(ds.schema.column_order)
        writer.writerows(zip(*columns, strict=True))


def read_sidecar(path: str | Path) -> tuple[Schema, Provenance] | None:
    side = sidecar_path(path)
    if not side.exists():
        return None
    try:
        raw = side.read_bytes()
    except IsADirectoryError:
        raise DataError("schema sidecar is a folder", file=side) from None
    return schema_document(raw, str(side), "schema sidecar")


JOURNAL_SUFFIX = ".partial.csv"


def last_line(path: Path) -> tuple[bool, bytes]:
    """(whether the file ends with a newline, its last line without it); reads only the tail."""
    with open(path, "rb") as fh:
        size = fh.seek(0, 2)
        start = max(0, size - (1 << 16))
        fh.seek(start)
        tail = fh.read()
    if not tail:
        return True, b""
    if tail.endswith(b"\n"):
        return True, tail[:-1].rsplit(b"\n", 1)[-1]
    return False, tail.rsplit(b"\n", 1)[-1]


def _fields(line: bytes) -> int:
    try:
        return len(next(csv.reader([line.decode("utf-8")])))
    except (UnicodeDecodeError, StopIteration, csv.Error):
        return -1


def _read_frame(path: Path) -> pd.DataFrame:
    try:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    except FileNotFoundError:
        raise DataError("no such file", file=path) from None
    except pd.errors.EmptyDataError:
        raise DataError("empty file (no header row)", file=path) from None
    except pd.errors.ParserError as exc:
        raise DataError(f"malformed CSV ({str(exc).strip()})", file=path) from None
    except UnicodeDecodeError:
        raise DataError("not a text file (not UTF-8)", file=path) from None
    frame.columns = [str(c).strip() for c in frame.columns]
    return frame


def infer_schema(frame: pd.DataFrame, file: str, label: str | None = None) -> Schema:
    columns = list(frame.columns)
    if label is None:
        label = "current_skill" if "current_skill" in columns else columns[-1]
    if label not in columns:
        raise DataError(f"label column '{label}' not in the header", file=file, row=1)
    values = sorted(set(frame[label].astype(str).str.strip()))
    with contextlib.suppress(ValueError):  # numeric labels sort numerically
        values = sorted(values, key=float)
    features = []
    for name in columns:
        if name == label:
            continue
        numeric_column(frame[name], name, file, allow_nan=False)  # raises on text
        features.append(Feature(name))
    return Schema(features=tuple(features), label=label, classes=tuple(values), name=Path(file).stem)


def read_csv(path: str | Path, label: str | None = None) -> Dataset:
    """Read a CSV dataset (see the module docstring for a cut-off last line)."""
    return read_csv_counted(path, label)[0]


def read_csv_counted(path: str | Path, label: str | None = None) -> tuple[Dataset, int]:
    """`read_csv`, and how many cut-off last rows were dropped (0, or 1 for a journal cut mid-row)."""
    path = Path(path)
    frame = _read_frame(path)
    header = [str(c) for c in frame.columns]
    side = read_sidecar(path)
    dropped = 0
    complete, tail = last_line(path)
    if not complete and len(frame):
        row = len(frame) + 1  # file line of the last row (row 1 is the header)
        if path.name.endswith(JOURNAL_SUFFIX):
            frame, dropped = frame.iloc[:-1], 1
        elif side is not None or _fields(tail) != len(header):
            raise DataError("the last line is cut off (the file ends inside this row, without a newline: "
                            "truncated?)", file=path, row=row)
    elif not complete and path.name.endswith(JOURNAL_SUFFIX):
        raise DataError("the journal's header line is cut off: no row was logged", file=path, row=1)
    if side is None:
        schema, prov = infer_schema(frame, str(path), label), Provenance(source=str(path))
    else:
        schema, prov = side
        check_header(header, schema.column_order, str(path))
    X = feature_matrix(frame, schema, str(path))
    y = label_column(frame[schema.label], schema, str(path))
    meta = bookkeeping_columns(frame, schema, str(path))
    return Dataset(X, y, schema, meta, prov), dropped


def empty_like(schema: Schema) -> Dataset:
    meta = {b.name: np.empty(0, dtype=object if b.kind == "str" else np.float64 if b.kind == "float" else np.int64)
            for b in schema.bookkeeping}
    return Dataset(np.empty((0, len(schema.features))), np.empty(0, dtype=np.int64), schema, meta)
