"""Turn columns of text into validated arrays, failing with one line that names file, row and column.

Row numbers are file line numbers: row 1 is the header, the first data row is row 2 (as in seed A's
Figure 3). Used by every text reader (CSV, ARFF, C4.5 `.data`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from soccerdecide.data.schema import Schema
from soccerdecide.errors import DataError

MISSING_TOKENS = frozenset({"", "?", "nan", "NaN", "NA"})


def check_header(header: Sequence[str], expected: Sequence[str], file: str) -> None:
    """Missing or extra columns (by name) are an error on row 1."""
    missing = [c for c in expected if c not in header]
    if missing:
        raise DataError(f"missing column '{missing[0]}'", file=file, row=1, column=missing[0])
    extra = [c for c in header if c not in expected]
    if extra:
        raise DataError(f"extra column '{extra[0]}' not in the schema", file=file, row=1, column=extra[0])
    dupes = [c for c in header if list(header).count(c) > 1]
    if dupes:
        raise DataError(f"duplicate column '{dupes[0]}'", file=file, row=1, column=dupes[0])


def numeric_column(
    values: pd.Series | np.ndarray, name: str, file: str, *, allow_nan: bool, first_row: int = 2
) -> np.ndarray:
    """Parse a column of strings as float64; unknown tokens become NaN only if `allow_nan`."""
    text = pd.Series(np.asarray(values, dtype=object)).astype(str).str.strip()
    missing = text.isin(MISSING_TOKENS)
    parsed = pd.to_numeric(text.where(~missing, "nan"), errors="coerce").to_numpy(dtype=np.float64, copy=True)
    good = ~np.isnan(parsed)
    if good.any():  # pandas < 3 parses some decimals off by an ulp; Python's float() is correctly rounded
        strings = text.to_numpy(dtype=object)[good]
        try:
            parsed[good] = np.asarray(strings, dtype=np.float64)
        except ValueError:  # older pandas also reads text such as '1.5\x002' as a number: float() decides
            parsed[good] = [_float_or_nan(v) for v in strings]
    bad = np.isnan(parsed) & ~missing.to_numpy()
    if bad.any():
        i = int(np.argmax(bad))
        raise DataError(f"'{text.iloc[i]}' is not a number", file=file, row=first_row + i, column=name)
    check_finite(parsed, name, file, allow_nan=allow_nan, first_row=first_row)
    return parsed


def _float_or_nan(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        return np.nan


def check_finite(col: np.ndarray, name: str, file: str, *, allow_nan: bool, first_row: int = 2) -> None:
    """inf is never allowed; NaN (unknown) only where the schema allows it."""
    inf = np.isinf(col)
    if inf.any():
        i = int(np.argmax(inf))
        raise DataError("infinite value not allowed", file=file, row=first_row + i, column=name)
    if not allow_nan:
        nan = np.isnan(col)
        if nan.any():
            i = int(np.argmax(nan))
            raise DataError("missing or NaN value not allowed", file=file, row=first_row + i, column=name)


def discrete_column(
    values: pd.Series | np.ndarray, name: str, allowed: Sequence[str], file: str, *,
    allow_nan: bool, first_row: int = 2, what: str = "value",
) -> np.ndarray:
    """Map value strings to codes 0..len(allowed)-1 (float64; NaN = unknown when allowed)."""
    text = pd.Series(np.asarray(values, dtype=object)).astype(str).str.strip()
    lookup = {v: i for i, v in enumerate(allowed)}
    codes = text.map(lookup)
    missing = text.isin(MISSING_TOKENS) & codes.isna()
    unknown = codes.isna() & ~missing
    if unknown.any():
        i = int(np.argmax(unknown.to_numpy()))
        shown = ", ".join(allowed[:20]) + (", ..." if len(allowed) > 20 else "")
        raise DataError(f"unknown {what} '{text.iloc[i]}' (expected one of {shown})",
                        file=file, row=first_row + i, column=name)
    out = codes.to_numpy(dtype=np.float64, na_value=np.nan)
    if not allow_nan and missing.any():
        i = int(np.argmax(missing.to_numpy()))
        raise DataError(f"missing {what} not allowed", file=file, row=first_row + i, column=name)
    return out


def label_column(values: pd.Series | np.ndarray, schema: Schema, file: str, first_row: int = 2) -> np.ndarray:
    """Class values as written in the file -> int64 codes; unknown or missing labels are errors."""
    codes = discrete_column(values, schema.label, list(schema.classes), file, allow_nan=False,
                            first_row=first_row, what="label")
    return codes.astype(np.int64)


def feature_matrix(frame: pd.DataFrame, schema: Schema, file: str, first_row: int = 2) -> np.ndarray:
    """All feature columns of a text frame as a float64 matrix in schema order."""
    X = np.empty((len(frame), len(schema.features)), dtype=np.float64)
    for j, feat in enumerate(schema.features):
        if feat.kind == "discrete":
            X[:, j] = discrete_column(frame[feat.name], feat.name, list(feat.values), file,
                                      allow_nan=schema.allow_nan, first_row=first_row)
        else:
            X[:, j] = numeric_column(frame[feat.name], feat.name, file, allow_nan=schema.allow_nan,
                                     first_row=first_row)
    return X


def bookkeeping_columns(frame: pd.DataFrame, schema: Schema, file: str, first_row: int = 2) -> dict[str, np.ndarray]:
    meta: dict[str, np.ndarray] = {}
    for b in schema.bookkeeping:
        col = frame[b.name]
        if b.kind == "str":
            meta[b.name] = np.asarray(col.astype(str).to_numpy(), dtype=object)
        else:
            parsed = numeric_column(col, b.name, file, allow_nan=False, first_row=first_row)
            if b.kind == "int":
                if not np.all(parsed == np.round(parsed)):
                    i = int(np.argmax(parsed != np.round(parsed)))
                    raise DataError(f"'{col.iloc[i]}' is not an integer", file=file, row=first_row + i,
                                    column=b.name)
                meta[b.name] = parsed.astype(np.int64)
            else:
                meta[b.name] = parsed
    return meta


def refuse_unknowns(X: np.ndarray, feature_names: Sequence[str], file: str, who: str, hint: str = "") -> None:
    """One line naming the first unknown (NaN) cell of `X` (row-major: the first of the file) when `who`
    (a learner) takes no unknown values; `hint` says what to do instead."""
    missing = np.isnan(X)
    if not missing.any():
        return
    rows, cols = np.nonzero(missing)
    first, col = int(rows[0]), int(cols[0])
    raise DataError(f"{int(missing[:, col].sum())} unknown value(s) (first in data row {first + 1}; "
                    f"{int(missing.any(axis=1).sum())} rows have some): {who} takes none"
                    + (f"; {hint}" if hint else ""), file=file, column=feature_names[col])
