"""Parquet via pyarrow, with the schema and provenance as JSON in the file's key-value metadata.

So that other tools read the file as it is meant: the label is a dictionary (pandas: categorical)
column whose categories are the readable class names (the skill names for seed A's data, e.g.
FORWARD_WALK), and every column's field metadata carries its unit and description (the label's,
the class values in order: `classes`). Files with the label as plain class-value strings (before
this layout) still read.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from soccerdecide.atomicio import atomic_write_path
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.schema import Schema, schema_document
from soccerdecide.data.validate import check_finite, check_header, label_column
from soccerdecide.errors import DataError

METADATA_KEY = b"soccerdecide"


def _field_meta(**items: str) -> dict[bytes, bytes]:
    return {k.encode(): v.encode() for k, v in items.items() if v}


def write_parquet(ds: Dataset, path: str | Path) -> None:
    arrays: list[pa.Array] = []
    fields: list[pa.Field] = []
    for j, feat in enumerate(ds.schema.features):
        arrays.append(pa.array(ds.X[:, j], type=pa.float64()))
        extra = {"values": json.dumps(list(feat.values))} if feat.kind == "discrete" else {}
        fields.append(pa.field(feat.name, pa.float64(),
                               metadata=_field_meta(unit=feat.unit, description=feat.description, kind=feat.kind,
                                                    **extra)))
    names = pa.array(list(ds.schema.class_names), type=pa.string())
    label = pa.DictionaryArray.from_arrays(pa.array(ds.y, type=pa.int32()), names)
    arrays.append(label)
    fields.append(pa.field(ds.schema.label, label.type,
                           metadata=_field_meta(description="the label: categories are the class names",
                                                classes=json.dumps(list(ds.schema.classes)))))
    for b in ds.schema.bookkeeping:
        col = ds.meta[b.name]
        typ = {"int": pa.int64(), "float": pa.float64(), "str": pa.string()}[b.kind]
        arrays.append(pa.array([str(v) for v in col] if b.kind == "str" else col, type=typ))
        fields.append(pa.field(b.name, typ, metadata=_field_meta(unit=b.unit, kind=f"bookkeeping ({b.kind})")))
    meta = json.dumps({"schema": ds.schema.to_dict(), "provenance": ds.provenance.to_dict()})
    table = pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata={METADATA_KEY: meta.encode()}))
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
    y = _labels(table.column(schema.label), schema, path)
    meta = {}
    for b in schema.bookkeeping:
        col = table.column(b.name).to_numpy(zero_copy_only=False)
        meta[b.name] = np.asarray(col, dtype=object) if b.kind == "str" else col
    return Dataset(X, y, schema, meta, prov)


def _labels(col: pa.ChunkedArray, schema: Schema, path: Path) -> np.ndarray:
    """Label codes: a dictionary column holds class names (this layout), a string column class values."""
    if pa.types.is_dictionary(col.type):
        col = col.cast(col.type.value_type)
        text = np.asarray(col.to_numpy(zero_copy_only=False), dtype=object)
        index = {name: i for i, name in enumerate(schema.class_names)}
        codes = np.fromiter((index.get(v, -1) if isinstance(v, str) else -1 for v in text), dtype=np.int64,
                            count=len(text))
        if (codes >= 0).all():
            return codes
        labels = text
    else:
        labels = col.to_numpy(zero_copy_only=False)
    return label_column(labels, schema, str(path), first_row=1)
