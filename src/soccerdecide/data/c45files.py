"""Quinlan's C4.5 `.names` / `.data` files, so the same data goes into the original C4.5 unchanged.

Reading goes through the one faithful reader of the format (`c45names`, R8's getnames/getdata);
this module maps its result to a `Dataset` (text -> numbers through `validate`, exact floats).

`.names`: the class values on the first line, then one line per attribute (`continuous`, a value
list, or `ignore` for bookkeeping columns, which C4.5 reads and skips). `.data`: one case per line,
attributes in `.names` order, class last, `?` for unknown. The full schema (units, readable class
names) rides in a `|` comment line, which C4.5 ignores.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from soccerdecide.atomicio import atomic_write
from soccerdecide.data import c45names
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.schema import Bookkeeping, Feature, Provenance, Schema, schema_document
from soccerdecide.data.textformat import bookkeeping_texts, feature_texts, label_texts
from soccerdecide.data.validate import bookkeeping_columns, feature_matrix, label_column
from soccerdecide.errors import DataError

SCHEMA_TAG = "| soccerdecide-schema: "
_SPECIAL = ",:|?\\"


def stem_of(path: str | Path) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix in (".names", ".data", ".test") else p


def _escape(name: str) -> str:
    out = "".join("\\" + ch if ch in _SPECIAL else ch for ch in name)
    return out[:-1] + "\\." if out.endswith(".") else out


def write_c45(ds: Dataset, path: str | Path) -> None:
    """Write STEM.names and STEM.data (`path` may be the stem or either file)."""
    stem = stem_of(path)
    doc = {"schema": ds.schema.to_dict(), "provenance": ds.provenance.to_dict()}
    lines = [SCHEMA_TAG + json.dumps(doc), ", ".join(_escape(c) for c in ds.schema.classes) + ".", ""]
    for feat in ds.schema.features:
        kind = ", ".join(_escape(v) for v in feat.values) if feat.kind == "discrete" else "continuous"
        lines.append(f"{_escape(feat.name)}: {kind}.")
    for b in ds.schema.bookkeeping:
        lines.append(f"{_escape(b.name)}: ignore.")
    with atomic_write(stem.with_name(stem.name + ".names")) as fh:
        fh.write("\n".join(lines) + "\n")
    cols = feature_texts(ds, missing="?") + [[_escape(v) for v in c] for c in bookkeeping_texts(ds)]
    cols.append([_escape(v) for v in label_texts(ds)])
    with atomic_write(stem.with_name(stem.name + ".data")) as fh:
        for row in zip(*cols, strict=True):
            fh.write(",".join(row) + "\n")


def read_names(path: Path) -> tuple[Schema, Provenance, list[str]]:
    """Return the schema, provenance and the `.data` column order (attributes then class).

    The file is read by the faithful R8 reader (`c45names.read_names`); a schema stored by
    `write_c45` in its `| soccerdecide-schema:` comment line gives units and readable names back.
    """
    names = c45names.read_names(path)
    stored = None
    for lineno, line in enumerate(path.read_text(encoding="utf-8").split("\n"), start=1):
        if line.startswith(SCHEMA_TAG.strip()):
            stored = schema_document(line[len(SCHEMA_TAG.strip()):], f"{path}, row {lineno}", "schema comment")
            break
    features: list[Feature] = []
    ignored: list[str] = []
    for a in names.attributes:
        if a.kind == "continuous":
            features.append(Feature(a.name))
        elif a.kind == "ignore":
            ignored.append(a.name)
        elif a.collect:
            raise DataError(f"attribute '{a.name}': 'discrete {a.max_values}' values are not declared; list them "
                            "(a dataset needs its values up front)", file=path)
        else:
            features.append(Feature(a.name, kind="discrete", values=tuple(a.values)))
    order = [a.name for a in names.attributes]
    if stored is not None:
        schema, prov = stored
        if sorted(order) != sorted(schema.feature_names + schema.bookkeeping_names) or len(set(order)) != len(order):
            raise DataError("the attribute lines differ from the stored schema (edited by hand?)", file=path)
    else:
        schema = Schema(tuple(features), "class", tuple(names.class_names),
                        bookkeeping=tuple(Bookkeeping(n, "str") for n in ignored), allow_nan=True, name=path.stem)
        prov = Provenance(source=str(path))
    return schema, prov, order + [schema.label]


def read_c45(path: str | Path, part: str = ".data") -> Dataset:
    """Read STEM.names with STEM.data (or `.test` with part='.test')."""
    stem = stem_of(path)
    schema, prov, order = read_names(stem.with_name(stem.name + ".names"))
    data_path = stem.with_name(stem.name + part)
    if data_path.exists() and data_path.stat().st_size == 0:
        raise DataError("empty file", file=data_path)
    rows, lines = c45names.case_texts(data_path, len(order))
    first = lines[0] if lines else 1
    frame = pd.DataFrame(rows, columns=order, dtype=object) if rows else pd.DataFrame(columns=order)
    X = feature_matrix(frame, schema, str(data_path), first_row=first)
    y = label_column(frame[schema.label], schema, str(data_path), first_row=first)
    meta = bookkeeping_columns(frame, schema, str(data_path), first_row=first)
    return Dataset(X, y, schema, meta, prov)
