"""Format dataset columns as text (shared by the CSV, ARFF and C4.5 writers).

Floats are written with Python's shortest round-trip repr, so text files read back bit-identical.
"""

from __future__ import annotations

import numpy as np

from soccerdecide.data.dataset import Dataset


def format_floats(col: np.ndarray, missing: str) -> list[str]:
    return [missing if v != v else repr(float(v)) for v in col.tolist()]


def feature_texts(ds: Dataset, missing: str) -> list[list[str]]:
    """One list of strings per feature column (discrete codes become their value names)."""
    out = []
    for j, feat in enumerate(ds.schema.features):
        col = ds.X[:, j]
        if feat.kind == "discrete":
            values = list(feat.values)
            out.append([missing if v != v else values[int(v)] for v in col.tolist()])
        else:
            out.append(format_floats(col, missing))
    return out


def bookkeeping_texts(ds: Dataset) -> list[list[str]]:
    out = []
    for b in ds.schema.bookkeeping:
        col = ds.meta[b.name]
        if b.kind == "float":
            out.append(format_floats(np.asarray(col, dtype=np.float64), ""))
        elif b.kind == "int":
            out.append([str(int(v)) for v in np.asarray(col).tolist()])
        else:
            out.append([str(v) for v in np.asarray(col).tolist()])
    return out


def label_texts(ds: Dataset) -> list[str]:
    classes = list(ds.schema.classes)
    return [classes[c] for c in ds.y.tolist()]
