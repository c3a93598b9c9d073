"""S-expressions as the soccer server writes them: `(name arg (sub ...) "quoted text")`.

A hand-written tokenizer because the server's dialect is tiny (atoms, parentheses, double-quoted
strings) and this is on every message's path; no maintained library parses it faster.
Atoms stay strings (callers convert); quoted strings come back as `Quoted` (a str subclass) so a
team name "1" is not mistaken for a number.
"""

from __future__ import annotations

import re

_TOKEN = re.compile(r'\s*(?:(\()|(\))|"((?:[^"\\]|\\.)*)"|([^\s()"]+))')
# fast path: every token as one string (a lone '"' or other stray character means an error)
_FAST = re.compile(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()"]+|\S')


class Quoted(str):
    """A double-quoted string from the message (quotes removed)."""


class SexpError(ValueError):
    """The text is not a well-formed S-expression."""


Sexp = list["Sexp"] | str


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
