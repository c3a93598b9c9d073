"""Quinlan's C4.5 `.names` / `.data` files, so the same data goes into the original C4.5 unchanged.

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


def _split(line: str, seps: str) -> list[str]:
    """Split on unescaped separators, dropping the backslashes of escapes."""
    out, cur, esc = [], [], False
    for ch in line:
        if esc:
            cur.append(ch)
            esc = False
        elif ch == "\\":
            esc = True
        elif ch in seps:
            out.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
    out.append("".join(cur).strip())
    return out


def _strip_comment(line: str) -> str:
    esc = False
    for i, ch in enumerate(line):
        if esc:
            esc = False
        elif ch == "\\":
            esc = True
        elif ch == "|":
            return line[:i]
    return line


def _strip_period(text: str) -> str:
    text = text.rstrip()
    return text[:-1] if text.endswith(".") and not text.endswith("\\.") else text


def read_names(path: Path) -> tuple[Schema, Provenance, list[str]]:
    """Return the schema, provenance and the `.data` column order (attributes then class)."""
    try:
        raw = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise DataError("no such file", file=path) from None
    except UnicodeDecodeError as exc:
        raise DataError(f"not a text file (byte {exc.start} is not UTF-8)", file=path) from None
    stored = None
    body: list[tuple[int, str]] = []
    for lineno, line in enumerate(raw, start=1):
        if line.startswith(SCHEMA_TAG.strip()) and stored is None:
            stored = schema_document(line[len(SCHEMA_TAG.strip()):], f"{path}, row {lineno}", "schema comment")
            continue
        s = _strip_comment(line).strip()
        if s:
            body.append((lineno, s))
    if not body:
        raise DataError("no class line (the first non-comment line lists the classes)", file=path)
    classes = tuple(_split(_strip_period(body[0][1]), ","))
    features: list[Feature] = []
    ignored: list[str] = []
    order: list[str] = []
    for lineno, s in body[1:]:
        parts = _split(s, ":")
        if len(parts) < 2:
            raise DataError(f"attribute line without ':' ('{s[:40]}')", file=path, row=lineno)
        name, kind = parts[0], _strip_period(":".join(parts[1:])).strip()
        order.append(name)
        if kind == "continuous":
            features.append(Feature(name))
        elif kind == "ignore":
            ignored.append(name)
        elif kind.startswith("discrete"):
            raise DataError(f"attribute '{name}': 'discrete N' values are not declared; list them", file=path,
                            row=lineno)
        elif "," in kind or kind:
            values = tuple(_split(kind, ","))
            if len(values) < 2 and kind in ("integer", "real", "numeric", "float"):
                raise DataError(f"attribute '{name}': unknown type '{kind}'", file=path, row=lineno)
            features.append(Feature(name, kind="discrete", values=values))
    if stored is not None:
        schema, prov = stored
        if sorted(order) != sorted(schema.feature_names + schema.bookkeeping_names) or len(set(order)) != len(order):
            raise DataError("the attribute lines differ from the stored schema (edited by hand?)", file=path)
    else:
        schema = Schema(tuple(features), "class", classes, bookkeeping=tuple(Bookkeeping(n, "str") for n in ignored),
                        allow_nan=True, name=path.stem)
        prov = Provenance(source=str(path))
    return schema, prov, order + [schema.label]


def read_c45(path: str | Path, part: str = ".data") -> Dataset:
    """Read STEM.names with STEM.data (or `.test` with part='.test')."""
    stem = stem_of(path)
    schema, prov, order = read_names(stem.with_name(stem.name + ".names"))
    data_path = stem.with_name(stem.name + part)
    try:
        lines = data_path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise DataError("no such file", file=data_path) from None
    except UnicodeDecodeError as exc:
        raise DataError(f"not a text file (byte {exc.start} is not UTF-8)", file=data_path) from None
    rows, first = [], None
    for lineno, line in enumerate(lines, start=1):
        s = _strip_comment(line).strip()
        if not s:
            continue
        values = _split(_strip_period(s), ",")
        if len(values) != len(order):
            raise DataError(f"{len(values)} values, expected {len(order)}", file=data_path, row=lineno)
        first = lineno if first is None else first
        rows.append(values)
    if not rows and not lines:
        raise DataError("empty file", file=data_path)
    frame = pd.DataFrame(rows, columns=order, dtype=object) if rows else pd.DataFrame(columns=order)
    X = feature_matrix(frame, schema, str(data_path), first_row=first or 1)
    y = label_column(frame[schema.label], schema, str(data_path), first_row=first or 1)
    meta = bookkeeping_columns(frame, schema, str(data_path), first_row=first or 1)
    return Dataset(X, y, schema, meta, prov)
