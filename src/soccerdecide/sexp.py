"""S-expressions of both RoboCup servers, the one module both domains use (it imports no domain).

* `parse(text)`: one message of the 2D soccer server, `(name arg (sub ...) "quoted text")`, into
  nested lists of str; quoted strings come back as `Quoted` (a str subclass) so that a team name "1"
  is not mistaken for a number. A fast path for well-formed messages, a careful parser that names
  the offset of the problem otherwise.
* `parse_all(data)`: every top-level expression of a 3D (rcsssmj / SimSpark) message, bytes in,
  atoms as bytes: `(time (now 1.2))(HJ (n q_hj1)(ax 0.5))` ->
  `[[b"time", [b"now", b"1.2"]], [b"HJ", [b"n", b"q_hj1"], ...]]`; `child`, `floats`, `dumps` go with it.
* `split_top_level(text)`: the top-level groups of a 2D client message as text, as the embedded
  server splits the commands it receives.

Atoms stay strings or bytes: callers convert what they need. Written by hand: the grammars are a few
tokens (atoms, parentheses, double-quoted strings in 2D) and on every message's path; no maintained
library parses them faster, and rcsssmj's own parser is only importable with its optional extra.
"""

from __future__ import annotations

import re

from soccerdecide.errors import SoccerdecideError

_TOKEN = re.compile(r'\s*(?:(\()|(\))|"((?:[^"\\]|\\.)*)"|([^\s()"]+))')
# fast path: every token as one string (a lone '"' or other stray character means an error)
_FAST = re.compile(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()"]+|\S')
_TOKEN_3D = re.compile(rb"\(|\)|[^\s()]+")


class Quoted(str):
    """A double-quoted string from the message (quotes removed)."""


class SexpError(SoccerdecideError, ValueError):
    """The text is not a well-formed S-expression (the message says where)."""


Sexp = list["Sexp"] | str
SExpr = list["SExpr | bytes"]
SExprError = SexpError  # the 3D protocol's name for it


# ---------------------------------------------------------------------- the 2D soccer server

def parse(text: str) -> list:
    """Parse one message (a single top-level list) into nested Python lists of strings."""
    tokens = _FAST.findall(text.rstrip("\x00 \n\r\t"))
    if not tokens or tokens[0] != "(":
        return _parse_checked(text)
    root: list = []
    stack = [root]
    top = root
    last = len(tokens) - 1
    for k in range(1, len(tokens)):
        tok = tokens[k]
        if tok == "(":
            new: list = []
            top.append(new)
            stack.append(new)
            top = new
        elif tok == ")":
            stack.pop()
            if not stack:
                if k != last:
                    return _parse_checked(text)  # text after the end of the message
                return root
            top = stack[-1]
        elif tok[0] == '"':
            if len(tok) < 2 or tok[-1] != '"':
                return _parse_checked(text)
            top.append(Quoted(tok[1:-1]))
        else:
            top.append(tok)
    return _parse_checked(text)  # unclosed '('


def _parse_checked(text: str) -> list:
    """The careful parser: the same result, or a SexpError naming the offset of the problem."""
    stack: list[list] = []
    result: list | None = None
    pos = 0
    end = len(text.rstrip("\x00 \n\r\t"))
    while pos < end:
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            raise SexpError(f"unexpected character {text[pos]!r} at offset {pos}")
        pos = m.end()
        if m.group(1):
            new: list = []
            if stack:
                stack[-1].append(new)
            elif result is not None:
                raise SexpError(f"text after the end of the message at offset {m.start(1)}")
            stack.append(new)
        elif m.group(2):
            if not stack:
                raise SexpError(f"unbalanced ')' at offset {m.start(2)}")
            done = stack.pop()
            if not stack:
                result = done
        else:
            atom: str = Quoted(m.group(3)) if m.group(3) is not None else m.group(4)
            if not stack:
                raise SexpError(f"atom {atom!r} outside parentheses at offset {m.start()}")
            stack[-1].append(atom)
    if stack:
        raise SexpError(f"{len(stack)} unclosed '(' at the end of the message")
    if result is None:
        raise SexpError("empty message")
    return result


def split_top_level(text: str) -> list[str] | None:
    """Top-level parenthesised groups of a message; None if the parentheses do not balance."""
    groups: list[str] = []
    depth = 0
    start = -1
    in_string = False
    for k, ch in enumerate(text):
        if ch == '"':
            in_string = not in_string
        if in_string:
            continue
        if ch == "(":
            if depth == 0:
                start = k
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth < 0:
                return None
            if depth == 0:
                groups.append(text[start:k + 1])
        elif depth == 0 and not ch.isspace():
            return None
    return groups if depth == 0 and not in_string else None


# ---------------------------------------------------------------------- the 3D server (rcsssmj)

def parse_all(data: bytes) -> SExpr:
    """All top-level expressions of `data`, as a list (unbalanced parentheses: SexpError)."""
    stack: list[SExpr] = [[]]
    for m in _TOKEN_3D.finditer(data):
        tok = m.group()
        if tok == b"(":
            new: SExpr = []
            stack[-1].append(new)
            stack.append(new)
        elif tok == b")":
            if len(stack) == 1:
                raise SexpError(f"unbalanced ')' at byte {m.start()} of a {len(data)}-byte message")
            stack.pop()
        else:
            stack[-1].append(tok)
    if len(stack) != 1:
        raise SexpError(f"{len(stack) - 1} unclosed '(' in a {len(data)}-byte message")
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
