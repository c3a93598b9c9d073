"""Parquet via pyarrow, with the schema and provenance as JSON in the file's key-value metadata."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from soccerdecide.atomicio import atomic_write_path
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.schema import schema_document
from soccerdecide.data.validate import check_finite, check_header, label_column
from soccerdecide.errors import DataError

METADATA_KEY = b"soccerdecide"


def write_parquet(ds: Dataset, path: str | Path) -> None:
    arrays: dict[str, pa.Array] = {}
    for j, feat in enumerate(ds.schema.features):
        arrays[feat.name] = pa.array(ds.X[:, j], type=pa.float64())
    arrays[ds.schema.label] = pa.array(np.asarray(ds.schema.classes, dtype=object)[ds.y].tolist()
                                       if ds.n_rows else [], type=pa.string())
    for b in ds.schema.bookkeeping:
        col = ds.meta[b.name]
        typ = {"int": pa.int64(), "float": pa.float64(), "str": pa.string()}[b.kind]
        arrays[b.name] = pa.array([str(v) for v in col] if b.kind == "str" else col, type=typ)
    table = pa.table(arrays)
    meta = json.dumps({"schema": ds.schema.to_dict(), "provenance": ds.provenance.to_dict()})
    table = table.replace_schema_metadata({METADATA_KEY: meta.encode()})
    with atomic_write_path(path) as tmp:
        pq.write_table(table, tmp)


def read_parquet(path: str | Path) -> Dataset:
    path = Path(path)
    try:
        table = pq.read_table(path)
    except FileNotFoundError:
        raise DataError("no such file", file=path) from None
    except (pa.ArrowInvalid, OSError) as exc:
        raise DataError(f"not a readable Parquet file ({exc})", file=path) from None
    raw = (table.schema.metadata or {}).get(METADATA_KEY)
    if raw is None:
        raise DataError("Parquet file has no soccerdecide schema in its metadata", file=path)
    schema, prov = schema_document(raw, str(path), "the Parquet file's soccerdecide metadata")
    check_header(table.column_names, schema.column_order, str(path))
    X = np.empty((table.num_rows, len(schema.features)), dtype=np.float64)
    for j, feat in enumerate(schema.features):
        col = table.column(feat.name)
        if not pa.types.is_floating(col.type) and not pa.types.is_integer(col.type):
            raise DataError(f"column type {col.type} is not numeric", file=path, column=feat.name)
        X[:, j] = col.to_numpy(zero_copy_only=False).astype(np.float64)
        check_finite(X[:, j], feat.name, str(path), allow_nan=schema.allow_nan, first_row=1)
        if feat.kind == "discrete":
            ok = np.isnan(X[:, j]) | ((X[:, j] >= 0) & (X[:, j] < len(feat.values)) & (X[:, j] == np.round(X[:, j])))
            if not ok.all():
                raise DataError(f"code {X[int(np.argmin(ok)), j]} outside the declared values",
                                file=path, row=int(np.argmin(ok)) + 1, column=feat.name)
    labels = table.column(schema.label).to_numpy(zero_copy_only=False)
    y = label_column(labels, schema, str(path), first_row=1)
    meta = {}
    for b in schema.bookkeeping:
        col = table.column(b.name).to_numpy(zero_copy_only=False)
        meta[b.name] = np.asarray(col, dtype=object) if b.kind == "str" else col
    return Dataset(X, y, schema, meta, prov)
