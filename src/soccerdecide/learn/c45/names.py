"""Reading C4.5's `.names` / `.data` / `.test` files (R8 getnames.c, getdata.c), domain-free.

The names file is tokenised as R8's ReadName does: names end at `,` `:` or a newline, a period
followed by white space (or `|`, or the end) ends a list, `|` starts a comment, `\\` escapes a
character and runs of spaces become one. The first list is the classes; then each attribute is
`name: continuous`, `name: discrete N`, `name: ignore`, or `name: v1, v2, ...`.

Data files hold one case per line: the attribute values then the class, comma-separated, `?` for
an unknown value. Unlike R8 (which reads names across lines and reports a short row as garbage in
the next), every problem here is one line naming the file and line number. Continuous values are
stored as C `float` (float32) and widened to float64, as R8 holds them, so printed cuts and ties
match the C program.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from soccerdecide.errors import DataError


@dataclass
class NamesAttribute:
    name: str
    kind: str  # "continuous" | "discrete" | "ignore"
    values: list[str] = field(default_factory=list)
    max_values: int = 0  # "discrete N": values are collected from the data, at most N
    collect: bool = False


@dataclass
class NamesFile:
    path: Path
    class_names: list[str]
    attributes: list[NamesAttribute]

    @property
    def used(self) -> list[NamesAttribute]:
        return [a for a in self.attributes if a.kind != "ignore"]


class _Reader:
    """Character reader with R8's ReadName semantics and line numbers."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.pos = 0
        self.line = 1
        self.delimiter: str | None = None

    def getc(self) -> str | None:
        if self.pos >= len(self.text):
            return None
        c = self.text[self.pos]
        self.pos += 1
        if c == "\n":
            self.line += 1
        return c

    def skip_comment(self) -> None:
        while True:
            c = self.getc()
            if c is None or c == "\n":
                return

    def read_name(self) -> tuple[str, int] | None:
        """Next name and the line it starts on; sets `delimiter` (None at end of file)."""
        c = self.getc()
        while c is not None and (c == "|" or c in " \t\n\r"):
            if c == "|":
                self.skip_comment()
            c = self.getc()
        if c is None:
            self.delimiter = None
            return None
        start_line = self.line - (1 if c == "\n" else 0)
        buf: list[str] = []
        while c is not None and c not in ":,\n|":
            if c == ".":
                c = self.getc()
                if c is None or c == "|" or c in " \t\n\r":
                    break
                buf.append(".")
            if c == "\\":
                c = self.getc()
                if c is None:
                    break
            buf.append(c)
            if c == " ":
                c = self.getc()
                while c == " ":
                    c = self.getc()
            else:
                c = self.getc()
        if c == "|":
            self.skip_comment()
        self.delimiter = c
        return "".join(buf).rstrip(" \t\r\n"), start_line


def read_names(path: str | Path) -> NamesFile:
    """Parse a `.names` file; errors are one line naming the file and line."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError("cannot open file (not found)", file=p) from None
    except IsADirectoryError:
        raise DataError("cannot open file (it is a folder)", file=p) from None
    except UnicodeDecodeError as exc:
        raise DataError(f"not a text file (byte {exc.start} is not UTF-8)", file=p) from None
    r = _Reader(text)

    def err(line: int, msg: str) -> DataError:
        return DataError(f"line {line}: {msg}", file=p)

    classes: list[str] = []
    first = r.read_name()
    if first is None:
        raise DataError("empty names file: the first entry must be the class list, e.g. 'yes, no.'", file=p)
    name, line = first
    if r.delimiter == ":":
        raise err(line, f"missing class line: '{name}:' looks like an attribute, but the file must "
                        "start with the class names, e.g. 'yes, no.'")
    classes.append(name)
    while r.delimiter == ",":
        nxt = r.read_name()
        if nxt is None:
            raise err(r.line, "unexpected end of file in the class list")
        classes.append(nxt[0])
    if len(set(classes)) != len(classes):
        raise err(line, f"class names repeat: {classes}")

    attributes: list[NamesAttribute] = []
    while True:
        got = r.read_name()
        if got is None:
            break
        name, line = got
        if r.delimiter != ":":
            raise err(line, f"colon expected after attribute name '{name}'")
        values: list[str] = []
        while True:
            v = r.read_name()
            if v is None:
                raise err(r.line, f"unexpected end of file while reading attribute '{name}'")
            values.append(v[0])
            if r.delimiter != ",":
                break
        if any(a.name == name for a in attributes):
            raise err(line, f"attribute '{name}' is declared twice")
        if len(values) == 1:
            word = values[0]
            if word == "continuous":
                attributes.append(NamesAttribute(name, "continuous"))
            elif word.startswith("discrete"):
                try:
                    n = int(word[8:].strip())
                except ValueError:
                    n = 0
                if n < 2:
                    raise err(line, f"attribute '{name}': illegal number of discrete values in '{word}' "
                                    "(expected 'discrete N' with N >= 2)")
                attributes.append(NamesAttribute(name, "discrete", [], n, True))
            elif word == "ignore":
                attributes.append(NamesAttribute(name, "ignore"))
            else:
                raise err(line, f"attribute '{name}': unknown type '{word}' (expected continuous, "
                                "discrete N, ignore, or a list of at least two values)")
        else:
            if len(set(values)) != len(values):
                raise err(line, f"attribute '{name}': values repeat in {values}")
            attributes.append(NamesAttribute(name, "discrete", values, len(values), False))
    if not attributes:
        raise DataError("no attributes declared after the class line", file=p)
    return NamesFile(p, classes, attributes)


def _split_case(line: str) -> list[str]:
    """Values of one data line: comma-separated, `|` comment, trailing period, spaces squeezed."""
    cut = line.find("|")
    if cut >= 0:
        line = line[:cut]
    parts = [" ".join(part.split()) for part in line.split(",")]
    if parts and parts[-1].endswith("."):
        parts[-1] = parts[-1][:-1].rstrip()
    return parts


@dataclass
class Cases:
    """Cases read from a data file: raw strings per used attribute, plus the class index."""

    path: Path
    columns: list[np.ndarray]  # per used attribute: float64 (continuous, NaN = ?) or int codes (0 = ?)
    y: np.ndarray
    lines: np.ndarray


def read_cases(path: str | Path, names: NamesFile) -> Cases:
    """Read a `.data`/`.test` file against `names` (collects values of `discrete N` attributes)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError("cannot open file (not found)", file=p) from None
    except IsADirectoryError:
        raise DataError("cannot open file (it is a folder)", file=p) from None
    except UnicodeDecodeError as exc:
        raise DataError(f"not a text file (byte {exc.start} is not UTF-8)", file=p) from None
    attrs = names.attributes
    n_fields = len(attrs) + 1
    class_index = {c: i for i, c in enumerate(names.class_names)}
    value_index = [{v: i + 1 for i, v in enumerate(a.values)} for a in attrs]
    cols: list[list] = [[] for _ in attrs]
    ys: list[int] = []
    lines: list[int] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.split("|", 1)[0].strip()
        if not stripped:
            continue
        parts = _split_case(raw)
        if len(parts) != n_fields:
            raise DataError(f"line {lineno}: expected {n_fields} values ({len(attrs)} attributes and the class), "
                            f"found {len(parts)}", file=p)
        for j, (a, s) in enumerate(zip(attrs, parts, strict=False)):
            if a.kind == "ignore":
                continue
            if a.kind == "continuous":
                if s == "?":
                    cols[j].append(np.nan)
                    continue
                try:
                    v = float(s)
                except ValueError:
                    raise DataError(f"line {lineno}: value '{s}' of continuous attribute '{a.name}' is not a number",
                                    file=p) from None
                if not np.isfinite(v):
                    raise DataError(f"line {lineno}: value '{s}' of attribute '{a.name}' is not finite "
                                    "(write ? for unknown)", file=p)
                cols[j].append(v)
            else:
                if s == "?":
                    cols[j].append(0)
                    continue
                code = value_index[j].get(s)
                if code is None:
                    if a.collect:
                        if len(a.values) >= a.max_values:
                            raise DataError(f"line {lineno}: too many values for attribute '{a.name}' "
                                            f"(declared discrete {a.max_values}); '{s}' is one more", file=p)
                        a.values.append(s)
                        code = value_index[j][s] = len(a.values)
                    else:
                        raise DataError(f"line {lineno}: value '{s}' of attribute '{a.name}' is not declared "
                                        f"in {names.path.name} (declared: {', '.join(a.values)})", file=p)
                cols[j].append(code)
        label = parts[-1]
        if label not in class_index:
            if label == "?":
                raise DataError(f"line {lineno}: the class is unknown ('?'); every case needs a class", file=p)
            raise DataError(f"line {lineno}: unknown class label '{label}' (classes in {names.path.name}: "
                            f"{', '.join(names.class_names)})", file=p)
        ys.append(class_index[label])
        lines.append(lineno)
    columns = []
    for a, col in zip(attrs, cols, strict=False):
        if a.kind == "ignore":
            continue
        if a.kind == "continuous":
            columns.append(np.asarray(col, dtype=np.float32).astype(np.float64))
        else:
            columns.append(np.asarray(col, dtype=np.int64))
    return Cases(p, columns, np.asarray(ys, dtype=np.int64), np.asarray(lines, dtype=np.int64))
