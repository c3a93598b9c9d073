"""S-expressions of the RoboCup 3D protocol (rcsssmj / SimSpark): parse bytes into nested lists.

`(time (now 1.2))(HJ (n q_hj1)(ax 0.5))` -> `[[b"time", [b"now", b"1.2"]], [b"HJ", [b"n", b"q_hj1"], ...]]`.
Atoms stay bytes (the caller converts what it needs). Written by hand: the grammar is three tokens
(open, close, atom) and a dependency for it would cost more than these lines; rcsssmj's own parser is
only importable with the optional extra installed, and the TCP client must not need it.
"""

from __future__ import annotations

import re

from soccerdecide.errors import SoccerdecideError

SExpr = list["SExpr | bytes"]

_TOKEN = re.compile(rb"\(|\)|[^\s()]+")


class SExprError(SoccerdecideError):
    """A message is not a well-formed sequence of S-expressions."""


def parse(data: bytes) -> SExpr:
    """All top-level expressions of `data`, as a list (unbalanced parentheses: SExprError)."""
    stack: list[SExpr] = [[]]
    for m in _TOKEN.finditer(data):
        tok = m.group()
        if tok == b"(":
            new: SExpr = []
            stack[-1].append(new)
            stack.append(new)
        elif tok == b")":
            if len(stack) == 1:
                raise SExprError(f"unbalanced ')' at byte {m.start()} of a {len(data)}-byte message")
            stack.pop()
        else:
            stack[-1].append(tok)
    if len(stack) != 1:
        raise SExprError(f"{len(stack) - 1} unclosed '(' in a {len(data)}-byte message")
    return stack[0]


def floats(expr: SExpr, start: int = 1) -> list[float]:
    """The atoms of `expr` from `start` on, as floats."""
    return [float(v) for v in expr[start:]]  # type: ignore[arg-type]


def child(expr: SExpr, tag: bytes) -> SExpr | None:
    """The first sub-expression of `expr` whose head is `tag`, or None."""
    for sub in expr:
        if isinstance(sub, list) and sub and sub[0] == tag:
            return sub
    return None


def dumps(expr: SExpr | bytes | str | float | int) -> str:
    """Serialise a nested list back to text (for commands we send)."""
    if isinstance(expr, list):
        return "(" + " ".join(dumps(e) for e in expr) + ")"
    if isinstance(expr, bytes):
        return expr.decode()
    if isinstance(expr, float):
        return f"{expr:.4f}".rstrip("0").rstrip(".") if expr == expr else "0"
    return str(expr)
