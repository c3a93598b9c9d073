"""KEEL's `.dat` format (the KEEL data-set repository, where fuzzy-classifier benchmarks live).

A KEEL file is ARFF-like: `@relation`, one `@attribute NAME real [lo, hi]` / `integer [lo, hi]` /
`{v1, v2, ...}` per column, `@inputs` and `@outputs` (the class, nominal), then `@data` with
comma-separated rows; `?` (or `<null>`) is a missing value. The `[lo, hi]` header ranges are the
domain KEEL's fuzzy methods partition, so they are kept: on reading they are checked against the
data (a value outside its declared range is an error naming the row and column) and stored in the
features' descriptions; on writing they are the data's min and max unless the schema stored
others. Bookkeeping columns are not written (KEEL would take them as inputs). The schema and
provenance ride in a `%` comment line, so a dataset written here reads back exactly.

No maintained Python library reads KEEL files (scipy reads ARFF only and knows no @inputs or
ranges), hence this small hand-written reader and writer.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from soccerdecide.atomicio import atomic_write
from soccerdecide.data.arff import _quote, _split_name, _tokens
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.schema import Feature, Provenance, Schema
from soccerdecide.data.textformat import feature_texts, label_texts
from soccerdecide.data.validate import feature_matrix, label_column
from soccerdecide.errors import DataError

SCHEMA_TAG = "% soccerdecide-schema: "
_RANGE = re.compile(r"^\s*(real|integer|numeric)\s*(?:\[\s*([^,\]]+)\s*,\s*([^\]]+)\s*\])?\s*$", re.IGNORECASE)
MISSING = ("?", "<null>")


def _fmt(v: float, integer: bool) -> str:
    if integer:
        return str(int(v))
    return repr(float(v))


def write_keel(ds: Dataset, path: str | Path) -> None:
    """Write `ds` as a KEEL .dat file (atomically): ranges from the data, the class as output."""
    schema = replace(ds.schema, bookkeeping=())
    doc = {"schema": schema.to_dict(), "provenance": ds.provenance.to_dict()}
    lines = [SCHEMA_TAG + json.dumps(doc), f"@relation {_quote(schema.name or Path(path).stem)}"]
    for j, feat in enumerate(schema.features):
        if feat.kind == "discrete":
            lines.append(f"@attribute {_quote(feat.name)} {{{', '.join(_quote(v) for v in feat.values)}}}")
            continue
        col = ds.X[:, j]
        known = col[~np.isnan(col)]
        integer = bool(known.size) and bool(np.all(known == np.round(known))) and bool(np.all(np.abs(known) < 2**53))
        typ = "integer" if integer else "real"
        if known.size:
            lines.append(f"@attribute {_quote(feat.name)} {typ} [{_fmt(known.min(), integer)}, "
                         f"{_fmt(known.max(), integer)}]")
        else:
            lines.append(f"@attribute {_quote(feat.name)} {typ}")
    lines.append(f"@attribute {_quote(schema.label)} {{{', '.join(_quote(c) for c in schema.classes)}}}")
    lines.append("@inputs " + ", ".join(_quote(f.name) for f in schema.features))
    lines.append("@outputs " + _quote(schema.label))
    lines.append("@data")
    cols = feature_texts(ds, missing="?")
    labels = [_quote(v) for v in label_texts(ds)]
    with atomic_write(path) as fh:
        fh.write("\n".join(lines) + "\n")
        for row in zip(*cols, labels, strict=True):
            fh.write(", ".join(row) + "\n")


def _number(text: str, path: Path, lineno: int, name: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise DataError(f"attribute '{name}': range bound '{text}' is not a number", file=path, row=lineno) from None
    if not math.isfinite(v):
        raise DataError(f"attribute '{name}': range bound '{text}' is not finite", file=path, row=lineno)
    return v


def read_keel(path: str | Path) -> Dataset:
    """Read a KEEL .dat file; every problem is one line naming the file, line and column."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError("no such file", file=path) from None
    except IsADirectoryError:
        raise DataError("is a folder, not a file", file=path) from None
    except UnicodeDecodeError:
        raise DataError("not UTF-8 text", file=path) from None
    if not text.strip():
        raise DataError("empty file", file=path)
    stored: dict | None = None
    attributes: list[tuple[str, str, int]] = []
    inputs: list[str] | None = None
    outputs: list[str] | None = None
    rows: list[list[str]] = []
    row_numbers: list[int] = []
    in_data = False
    for lineno, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if s.startswith(SCHEMA_TAG.strip()) and stored is None:
            try:
                stored = json.loads(s[len(SCHEMA_TAG.strip()):])
            except json.JSONDecodeError as exc:
                raise DataError(f"the soccerdecide-schema comment is not valid JSON ({exc.msg})", file=path,
                                row=lineno) from None
            continue
        if not s or s.startswith("%"):
            continue
        if in_data:
            values = _tokens(s)
            if len(values) != len(attributes):
                raise DataError(f"{len(values)} values, expected {len(attributes)}", file=path, row=lineno)
            rows.append(["?" if v in MISSING else v for v in values])
            row_numbers.append(lineno)
            continue
        key, _, rest = s.partition(" ")
        key = key.lower()
        if key == "@relation":
            continue
        if key == "@attribute":
            name, typ = _split_name(rest)
            if not name:
                raise DataError("@attribute without a name", file=path, row=lineno)
            attributes.append((name, typ, lineno))
        elif key in ("@inputs", "@input"):
            inputs = [v for v in _tokens(rest) if v]
        elif key in ("@outputs", "@output"):
            outputs = [v for v in _tokens(rest) if v]
        elif key == "@data":
            in_data = True
        else:
            raise DataError(f"unexpected header line '{s[:40]}'", file=path, row=lineno)
    if not attributes:
        raise DataError("no @attribute lines", file=path)
    names = [a[0] for a in attributes]
    by_name = {a[0]: a for a in attributes}
    for what, listed in (("@inputs", inputs), ("@outputs", outputs)):
        for n in listed or []:
            if n not in by_name:
                raise DataError(f"{what} names '{n}', which is not an @attribute", file=path)
    if outputs is None:
        outputs = [n for n in names if inputs is None or n not in inputs][-1:]
    if len(outputs) != 1:
        raise DataError(f"@outputs must name one class attribute, found {len(outputs)}", file=path)
    label = outputs[0]
    if inputs is None:
        inputs = [n for n in names if n != label]
    if label in inputs:
        raise DataError(f"'{label}' is both an input and the output", file=path)
    feats: list[Feature] = []
    ranges: dict[str, tuple[float, float, bool]] = {}
    for n in inputs:
        _, typ, lineno = by_name[n]
        if typ.startswith("{"):
            feats.append(Feature(n, kind="discrete", values=tuple(v for v in _tokens(typ.strip()[1:-1]))))
            continue
        m = _RANGE.match(typ)
        if not m:
            raise DataError(f"attribute type '{typ}' not supported (real [lo, hi], integer [lo, hi] or {{...}})",
                            file=path, row=lineno, column=n)
        integer = m.group(1).lower() == "integer"
        if m.group(2) is not None:
            lo, hi = _number(m.group(2), path, lineno, n), _number(m.group(3), path, lineno, n)
            if lo > hi:
                raise DataError(f"range [{m.group(2)}, {m.group(3)}] is empty", file=path, row=lineno, column=n)
            ranges[n] = (lo, hi, integer)
        feats.append(Feature(n, description=f"KEEL range [{m.group(2)}, {m.group(3)}]" if m.group(2) else ""))
    _, ltyp, llineno = by_name[label]
    if not ltyp.startswith("{"):
        raise DataError("the output (the class) must be nominal", file=path, row=llineno, column=label)
    classes = tuple(_tokens(ltyp.strip()[1:-1]))
    if stored is not None:
        schema = Schema.from_dict(stored["schema"], source=str(path))
        prov = Provenance.from_dict(stored.get("provenance"))
        if inputs != schema.feature_names or label != schema.label:
            raise DataError("attributes differ from the stored schema", file=path)
    else:
        schema = Schema(tuple(feats), label, classes, name=path.stem, allow_nan=True)
        prov = Provenance(source=str(path))
    frame = pd.DataFrame(rows, columns=names, dtype=object) if rows else pd.DataFrame(columns=names)
    try:
        X = feature_matrix(frame[inputs], schema, str(path), first_row=0)
        y = label_column(frame[label], schema, str(path), first_row=0)
    except DataError as exc:  # row index -> the file's line (comments may sit between data lines)
        if exc.row is None:
            raise
        raise DataError(exc.reason, file=path, row=row_numbers[exc.row], column=exc.column) from None
    for j, n in enumerate(inputs):
        if n not in ranges:
            continue
        lo, hi, integer = ranges[n]
        col = X[:, j]
        bad = np.flatnonzero(~np.isnan(col) & ((col < lo) | (col > hi) | (integer & (col != np.round(col)))))
        if bad.size:
            i = int(bad[0])
            what = "not an integer" if integer and lo <= col[i] <= hi else f"outside the declared range [{lo:g}, {hi:g}]"
            raise DataError(f"value {col[i]:g} is {what}", file=path, row=row_numbers[i], column=n)
    return Dataset(X, y, schema, {}, prov)
