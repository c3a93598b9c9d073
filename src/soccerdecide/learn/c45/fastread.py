"""Reading a big, plain `.data` file at C speed: pyarrow's CSV reader, with R8's reading kept.

Why: `soccerdecide c45 -f STEM` on 256,000 cases spent about a fifth of its run reading the 40 MB
data file (`data.c45names`, whose fastest path still makes one Python string and one float per
value). pyarrow (a dependency already, for Parquet) parses the same file in native code.

Only a file that `data.c45names` would read column at a time takes this path: every line one whole
case of comma-separated values, no blank lines, no white space, comments (`|`), escapes (`\\`),
colons, quotes, carriage returns, NUL bytes or byte-order mark, no final period on a class, every
class declared, every discrete value declared (or collected by a `discrete N` attribute within its
N), every continuous value a finite number. Anything else, and any error pyarrow reports, returns
None and `read_cases` reads the file with `data.c45names.read_cases`, which gives the same cases
or the one-line error naming the file and line. Numbers: pyarrow's float parser rounds correctly,
as Python's float() and C's strtod do, and the value is then stored as C `float`, as R8 stores it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from soccerdecide.data.c45names import Cases, NamesFile
from soccerdecide.data.c45names import read_cases as read_cases_exact

#: Below this size the exact reader is as fast (pyarrow's import and set-up cost more than they save).
MIN_BYTES = 1 << 20
_REFUSED = (b"|", b"\\", b" ", b"\t", b":", b'"', b"\r", b"\x00", b"\n\n")


def read_cases(path: str | Path, names: NamesFile) -> Cases:
    """`data.c45names.read_cases(path, names)`, through pyarrow when the file is big and plain."""
    fast = _arrow_cases(Path(path), names)
    return fast if fast is not None else read_cases_exact(path, names)


def _arrow_cases(p: Path, names: NamesFile) -> Cases | None:
    try:
        if p.stat().st_size < MIN_BYTES:
            return None
        raw = p.read_bytes()
    except OSError:
        return None
    if raw.startswith((b"\n", b"\xef\xbb\xbf")) or any(c in raw for c in _REFUSED):
        return None
    import pyarrow as pa
    import pyarrow.csv as pacsv

    attrs = names.attributes
    n_fields = len(attrs) + 1
    # strings as dictionaries (codes and values in order of first appearance, per chunk): no
    # pyarrow.compute, whose import would cost more than the reading
    text = pa.dictionary(pa.int32(), pa.string())
    types = {f"f{j}": (pa.float64() if a.kind == "continuous" else text) for j, a in enumerate(attrs)}
    types[f"f{n_fields - 1}"] = text
    try:
        table = pacsv.read_csv(
            pa.py_buffer(raw),
            read_options=pacsv.ReadOptions(column_names=[f"f{j}" for j in range(n_fields)]),
            parse_options=pacsv.ParseOptions(delimiter=",", quote_char=False, double_quote=False,
                                             escape_char=False, newlines_in_values=False,
                                             ignore_empty_lines=False),
            convert_options=pacsv.ConvertOptions(column_types=types, null_values=["?"], true_values=[],
                                                 false_values=[], strings_can_be_null=False,
                                                 quoted_strings_can_be_null=False))
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError, UnicodeDecodeError):
        return None
    n = table.num_rows
    if n == 0 or table.num_columns != n_fields:
        return None
    columns: list[np.ndarray] = []
    collected = []
    for j, a in enumerate(attrs):
        if a.kind == "ignore":
            continue
        col = table.column(j)
        if a.kind == "continuous":
            values = _floats(col)
            if values is None:
                return None
            columns.append(values.astype(np.float32).astype(np.float64))
            continue
        codes = _codes(col, {v: i + 1 for i, v in enumerate(a.values)} | {"?": 0})
        if codes is None:
            return None
        mapped, new = codes
        if new:
            if not a.collect or len(a.values) + len(new) > a.max_values:
                return None
            collected.append((a, new))
        columns.append(mapped)
    labels = _codes(table.column(n_fields - 1), {c: i for i, c in enumerate(names.class_names)}, last=True)
    if labels is None or labels[1]:
        return None  # an undeclared class, '?', or a class ending in a period: the exact reader says which
    for a, new in collected:
        a.values.extend(new)
    return Cases(p, columns, labels[0], np.arange(1, n + 1, dtype=np.int64))


def _floats(col) -> np.ndarray | None:
    """A float64 column (chunked) as one array, NaN where '?' stood (a null); None if a value
    written out is not finite (the exact reader refuses it in one line). Read from the buffers:
    pyarrow's own conversion of a column with nulls goes through pandas."""
    parts = []
    for chunk in col.chunks:
        n, at = len(chunk), chunk.offset
        validity, data = chunk.buffers()[:2]
        values = np.frombuffer(data, dtype=np.float64)[at:at + n] if n else np.zeros(0)
        if not np.isfinite(values).all():
            if chunk.null_count == 0:
                return None
            known = np.unpackbits(np.frombuffer(validity, dtype=np.uint8), bitorder="little")[at:at + n] == 1
            if not np.isfinite(values[known]).all():
                return None
        if chunk.null_count:
            known = np.unpackbits(np.frombuffer(validity, dtype=np.uint8), bitorder="little")[at:at + n] == 1
            values = np.where(known, values, np.nan)
        parts.append(values)
    return np.concatenate(parts) if parts else np.zeros(0)


def _codes(col, index: dict[str, int], last: bool = False) -> tuple[np.ndarray, list[str]] | None:
    """Codes of a dictionary column (chunked) under `index`, values not in it getting the next
    codes in order of first appearance (returned as `new`, for `discrete N`); None if the column
    has nulls or, for the `last` column, a value ends with a period (R8 reads 'v.' at the end of a
    line as 'v')."""
    if col.null_count:
        return None
    table = dict(index)
    new: list[str] = []
    parts = []
    for chunk in col.chunks:
        values = chunk.dictionary.to_pylist()  # in order of first appearance within the chunk
        if last and any(v.endswith(".") for v in values):
            return None
        for v in values:
            if v not in table:
                new.append(v)
                table[v] = len(table)  # codes after the declared ones (and '?'), as the exact reader numbers them
        lookup = np.array([table[v] for v in values], dtype=np.int64)
        indices = chunk.indices  # int32, no nulls; read from its buffer (`to_numpy` imports pandas)
        parts.append(lookup[np.frombuffer(indices.buffers()[1], dtype=np.int32)[indices.offset:indices.offset + len(indices)]])
    return (np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)), new
