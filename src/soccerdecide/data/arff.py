"""Weka's ARFF: features and label (label last, as Weka expects); the schema rides in a comment.

Bookkeeping columns (episode, cycle, ...) are not written: Weka would take them for features. Keep
them with CSV or Parquet. No maintained Python library writes ARFF with nominal classes and reads it
back exactly (scipy.io.arff only reads), so this small writer/reader is hand-written.
"""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import pandas as pd

from soccerdecide.atomicio import atomic_write
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.schema import Feature, Provenance, Schema, schema_document
from soccerdecide.data.textformat import feature_texts, label_texts
from soccerdecide.data.validate import feature_matrix, label_column
from soccerdecide.errors import DataError

SCHEMA_TAG = "% soccerdecide-schema: "
_SAFE = re.compile(r"^[A-Za-z0-9_.\-+]+$")


def _quote(name: str) -> str:
    if _SAFE.match(name):
        return name
    return "'" + name.replace("\\", "\\\\").replace("'", "\\'") + "'"


def write_arff(ds: Dataset, path: str | Path) -> None:
    schema = replace(ds.schema, bookkeeping=())
    doc = {"schema": schema.to_dict(), "provenance": ds.provenance.to_dict()}
    lines = [SCHEMA_TAG + json.dumps(doc), f"@relation {_quote(schema.name or Path(path).stem)}", ""]
    for feat in schema.features:
        typ = "{" + ",".join(_quote(v) for v in feat.values) + "}" if feat.kind == "discrete" else "numeric"
        lines.append(f"@attribute {_quote(feat.name)} {typ}")
    lines.append(f"@attribute {_quote(schema.label)} {{{','.join(_quote(c) for c in schema.classes)}}}")
    lines += ["", "@data"]
    cols = feature_texts(ds, missing="?")
    labels = [_quote(v) for v in label_texts(ds)]
    with atomic_write(path) as fh:
        fh.write("\n".join(lines) + "\n")
        for row in zip(*cols, labels, strict=True):
            fh.write(",".join(row) + "\n")


def _tokens(spec: str) -> list[str]:
    """Split an ARFF value list or data line on commas, honouring quotes."""
    out, cur, quote, esc = [], [], None, False
    for ch in spec:
        if esc:
            cur.append(ch)
            esc = False
        elif ch == "\\":
            esc = True
        elif quote:
            if ch == quote:
                quote = None
            else:
                cur.append(ch)
        elif ch in "'\"":
            quote = ch
        elif ch == ",":
            out.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
    out.append("".join(cur).strip())
    return out


def _split_name(rest: str) -> tuple[str, str]:
    rest = rest.strip()
    if not rest:
        return "", ""
    if rest[0] in "'\"":
        q = rest[0]
        i, name = 1, []
        while i < len(rest) and rest[i] != q:
            if rest[i] == "\\" and i + 1 < len(rest):
                i += 1
            name.append(rest[i])
            i += 1
        return "".join(name), rest[i + 1:].strip()
    parts = rest.split(None, 1)
    return parts[0], (parts[1] if len(parts) > 1 else "")


def read_arff(path: str | Path) -> Dataset:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError("no such file", file=path) from None
    except UnicodeDecodeError as exc:
        raise DataError(f"not a text file (byte {exc.start} is not UTF-8)", file=path) from None
    if not text.strip():
        raise DataError("empty file", file=path)
    stored: tuple[Schema, Provenance] | None = None
    attributes: list[tuple[str, str]] = []
    rows: list[list[str]] = []
    row_numbers: list[int] = []
    in_data = False
    for lineno, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if s.startswith(SCHEMA_TAG.strip()) and stored is None:
            stored = schema_document(s[len(SCHEMA_TAG.strip()):], f"{path}, row {lineno}", "schema comment")
            continue
        if not s or s.startswith("%"):
            continue
        if in_data:
            if s.startswith("{"):
                raise DataError("sparse ARFF data is not supported", file=path, row=lineno)
            values = _tokens(s)
            if len(values) != len(attributes):
                raise DataError(f"{len(values)} values, expected {len(attributes)}", file=path, row=lineno)
            rows.append(values)
            row_numbers.append(lineno)
            continue
        key = s.split(None, 1)[0].lower()
        if key == "@relation":
            continue
        if key == "@attribute":
            name, typ = _split_name(s.split(None, 1)[1] if len(s.split(None, 1)) > 1 else "")
            if not name or not typ:
                raise DataError("@attribute line without a name and a type", file=path, row=lineno)
            attributes.append((name, typ))
        elif key == "@data":
            in_data = True
        else:
            raise DataError(f"unexpected header line '{s[:40]}'", file=path, row=lineno)
    if not attributes:
        raise DataError("no @attribute lines", file=path)
    names = [a[0] for a in attributes]
    if stored is not None:
        schema, prov = stored
        if names != schema.feature_names + [schema.label]:
            raise DataError("attributes differ from the stored schema", file=path)
    else:
        feats = []
        for name, typ in attributes[:-1]:
            if typ.startswith("{"):
                feats.append(Feature(name, kind="discrete", values=tuple(_tokens(typ.strip()[1:-1]))))
            elif typ.lower() in ("numeric", "real", "integer"):
                feats.append(Feature(name))
            else:
                raise DataError(f"attribute type '{typ}' not supported", file=path, column=name)
        ltyp = attributes[-1][1]
        if not ltyp.startswith("{"):
            raise DataError("the last attribute (the class) must be nominal", file=path, column=names[-1])
        schema = Schema(tuple(feats), names[-1], tuple(_tokens(ltyp.strip()[1:-1])), name=path.stem,
                        allow_nan=True)
        prov = Provenance(source=str(path))
    frame = pd.DataFrame(rows, columns=names, dtype=object) if rows else pd.DataFrame(columns=names)
    first = row_numbers[0] if row_numbers else 1  # error rows are file lines (data assumed contiguous)
    X = feature_matrix(frame, schema, str(path), first_row=first)
    y = label_column(frame[schema.label], schema, str(path), first_row=first)
    return Dataset(X, y, schema, {}, prov)
