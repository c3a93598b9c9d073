"""The in-memory `Dataset`: features, labels, bookkeeping columns, schema and provenance together."""

from __future__ import annotations

import datetime as _dt
import os
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from soccerdecide import __version__
from soccerdecide.data.schema import Provenance, Schema
from soccerdecide.errors import DataError


def now_iso() -> str:
    """UTC time stamp for provenance (seconds resolution); SOURCE_DATE_EPOCH fixes it, so that the same
    seed gives the same bytes (sidecars, Parquet metadata), as `humanoid.collect.created_at` does."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = (_dt.datetime.fromtimestamp(int(epoch), _dt.UTC) if epoch and epoch.isdigit()
            else _dt.datetime.now(_dt.UTC))
    return when.replace(microsecond=0).isoformat()


def make_provenance(source: str, seed: int | None = None, **extra: Any) -> Provenance:
    """Provenance stamped with this tool's version and the current time."""
    return Provenance(source=source, seed=seed, tool_version=f"soccerdecide {__version__}",
                      created_at=now_iso(), extra=extra)


@dataclass
class Dataset:
    """A table of examples.

    X: float64 array (n_rows, n_features); NaN only where `schema.allow_nan` (unknown value).
    y: int64 array (n_rows,) of codes into `schema.classes`.
    meta: bookkeeping columns by name, each an array of length n_rows.
    """

    X: np.ndarray
    y: np.ndarray
    schema: Schema
    meta: dict[str, np.ndarray] = field(default_factory=dict)
    provenance: Provenance = field(default_factory=Provenance)

    def __post_init__(self) -> None:
        self.X = np.asarray(self.X, dtype=np.float64)
        self.y = np.asarray(self.y, dtype=np.int64)
        if self.X.ndim != 2 or self.X.shape[1] != len(self.schema.features):
            raise DataError(f"X has shape {self.X.shape}, schema has {len(self.schema.features)} features")
        if self.y.shape != (self.X.shape[0],):
            raise DataError(f"y has shape {self.y.shape}, expected ({self.X.shape[0]},)")
        if self.y.size and (self.y.min() < 0 or self.y.max() >= len(self.schema.classes)):
            raise DataError("y holds a code outside the schema's classes")
        missing = [b.name for b in self.schema.bookkeeping if b.name not in self.meta]
        if missing:
            raise DataError(f"bookkeeping columns missing from meta: {', '.join(missing)}")
        for name, col in list(self.meta.items()):
            col = np.asarray(col)
            if col.shape != (self.n_rows,):
                raise DataError(f"bookkeeping column '{name}' has {col.shape[0]} rows, expected {self.n_rows}")
            self.meta[name] = col

    @property
    def n_rows(self) -> int:
        return int(self.X.shape[0])

    @property
    def feature_names(self) -> list[str]:
        return self.schema.feature_names

    @property
    def classes(self) -> list[str]:
        return list(self.schema.classes)

    @property
    def class_names(self) -> list[str]:
        return list(self.schema.class_names)

    def class_histogram(self) -> dict[str, int]:
        """Rows per class name, in class order (zero counts included)."""
        counts = np.bincount(self.y, minlength=len(self.schema.classes))
        return {name: int(c) for name, c in zip(self.schema.class_names, counts, strict=True)}

    def labels_as_values(self) -> np.ndarray:
        """The labels as the strings written in files."""
        return np.asarray(self.schema.classes, dtype=object)[self.y]

    def subset(self, index: np.ndarray, source_note: str | None = None) -> Dataset:
        """Rows selected by an index or boolean mask, same schema; optionally noted in provenance."""
        idx = np.asarray(index)
        prov = self.provenance
        if source_note:
            extra = dict(prov.extra)
            extra.setdefault("derivations", [])
            extra["derivations"] = list(extra["derivations"]) + [source_note]
            prov = replace(prov, extra=extra)
        return Dataset(self.X[idx], self.y[idx], self.schema,
                       {k: v[idx] for k, v in self.meta.items()}, prov)

    def equals(self, other: Dataset) -> bool:
        """Same schema, same values (NaN equal to NaN), same bookkeeping columns."""
        if self.schema != other.schema or self.X.shape != other.X.shape:
            return False
        if not np.array_equal(self.X, other.X, equal_nan=True) or not np.array_equal(self.y, other.y):
            return False
        if set(self.meta) != set(other.meta):
            return False
        return all(np.array_equal(np.asarray(self.meta[k]).astype(str), np.asarray(other.meta[k]).astype(str))
                   for k in self.meta)
