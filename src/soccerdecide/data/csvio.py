"""CSV with a header row (seed A's Figure 3 layout) and the schema in a sidecar `<stem>.schema.json`.

Without a sidecar a plain CSV is still readable: the label is `current_skill` if present, else the
last column, the classes are the label's distinct values, the other numeric columns are features.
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
from soccerdecide.data.schema import Feature, Provenance, Schema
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
        doc = json.loads(side.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise DataError(f"schema sidecar is not valid JSON (line {exc.lineno}: {exc.msg})", file=side) from None
    if not isinstance(doc, dict) or "schema" not in doc:
        raise DataError("schema sidecar has no 'schema' field", file=side)
    return Schema.from_dict(doc["schema"], source=str(side)), Provenance.from_dict(doc.get("provenance"))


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
    path = Path(path)
    frame = _read_frame(path)
    header = [str(c) for c in frame.columns]
    side = read_sidecar(path)
    if side is None:
        schema, prov = infer_schema(frame, str(path), label), Provenance(source=str(path))
    else:
        schema, prov = side
        check_header(header, schema.column_order, str(path))
    X = feature_matrix(frame, schema, str(path))
    y = label_column(frame[schema.label], schema, str(path))
    meta = bookkeeping_columns(frame, schema, str(path))
    return Dataset(X, y, schema, meta, prov)


def empty_like(schema: Schema) -> Dataset:
    meta = {b.name: np.empty(0, dtype=object if b.kind == "str" else np.float64 if b.kind == "float" else np.int64)
            for b in schema.bookkeeping}
    return Dataset(np.empty((0, len(schema.features))), np.empty(0, dtype=np.int64), schema, meta)
