"""Strict JSON for untrusted input (model files, web request bodies): one clear line, never a crash.

`json.loads` alone accepts `NaN`, `Infinity` and `1e999` (a non-finite float), and a 100,000-deep
`[[[...]]]` ends in a `RecursionError` with a traceback. `loads` here refuses all three with a
`StrictJSONError` (a `ValueError`) whose message says where: the nesting is measured before parsing
(one regular-expression pass over the text, strings skipped), the numbers are checked as they are
parsed. The standard library does the parsing; only these checks are ours (no maintained library
adds a depth limit to `json`).
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

#: Deeper than any file or message we write (model files nest about 6 levels).
MAX_DEPTH = 64

_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]', re.DOTALL)


class StrictJSONError(ValueError):
    """The text is not strict JSON (syntax, nesting too deep, a non-finite number); one line.

    `msg`, `lineno`, `colno` as `json.JSONDecodeError` has them (position None when not known)."""

    def __init__(self, msg: str, lineno: int | None = None, colno: int | None = None) -> None:
        where = f" at line {lineno} column {colno}" if lineno is not None else ""
        super().__init__(msg + where)
        self.msg, self.lineno, self.colno = msg, lineno, colno


def nesting_depth(text: str, limit: int = MAX_DEPTH) -> int:
    """The deepest nesting of arrays/objects in `text` (strings ignored); stops counting past `limit`.

    Raises `StrictJSONError` naming the position when `limit` is exceeded.
    """
    depth = deepest = 0
    for m in _TOKENS.finditer(text):
        tok = m.group()
        if tok in "[{":
            depth += 1
            if depth > limit:
                line = text.count("\n", 0, m.start()) + 1
                raise StrictJSONError(f"nested deeper than {limit} levels (at line {line}, "
                                      f"character {m.start() + 1})")
            deepest = max(deepest, depth)
        elif tok in "]}":
            depth -= 1
    return deepest


def _refuse_constant(name: str) -> Any:
    raise StrictJSONError(f"non-finite number {name} (only finite numbers are allowed)")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise StrictJSONError(f"number {text[:30]} is too large (not a finite float)")
    return value


def loads(text: str | bytes, *, max_depth: int = MAX_DEPTH) -> Any:
    """Parse strict JSON: raises `StrictJSONError` (one line) for anything `json` would reject, for
    nesting deeper than `max_depth`, for NaN/Infinity and numbers that overflow a float, and for
    bytes that are not UTF-8."""
    if isinstance(text, bytes | bytearray):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise StrictJSONError(f"not UTF-8 (byte {exc.start})") from None
    nesting_depth(text, max_depth)
    try:
        return json.loads(text, parse_constant=_refuse_constant, parse_float=_finite_float)
    except json.JSONDecodeError as exc:
        raise StrictJSONError(exc.msg, exc.lineno, exc.colno) from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise StrictJSONError(f"nested deeper than {max_depth} levels") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        if isinstance(exc, StrictJSONError):
            raise
        raise StrictJSONError(str(exc).splitlines()[0]) from None
