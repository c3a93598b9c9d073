"""Reading C4.5's `.names` / `.data` / `.test` files as Release 8 reads them (getnames.c, getdata.c).

The project's one reader of this format: the c45 and c45rules commands use it directly and the
data layer's `.names`/`.data` dataset format (`c45files.py`) builds its tables from it.

Both files are tokenised as R8's ReadName does: names end at `,` `:` or a newline, a period
followed by white space (or `|`, or the end) ends a name, `|` starts a comment, `\\` escapes a
character, runs of spaces become one and trailing white space goes. White space is R8's: space,
tab and newline only, so a carriage return is part of a name. A file with CRLF line endings is
therefore what the C program cannot use (every value list and class ends in "\r", every case's
class is illegal): refused here in one line that says so. The first list of the names file is
the classes; then each attribute is `name: continuous`, `name: discrete N`, `name: ignore`, or
`name: v1, v2, ...` (a list may go on over several lines).

A data case is the attribute values then the class, `?` for an unknown value; like R8, a case
may go on on the next line after a comma. Where R8 would read a short or long row into the next
case and report garbage there, every problem here is one line naming the file and the line.
Continuous values are stored as C `float` (float32) and widened to float64, as R8 holds them, so
printed cuts and ties match the C program.
"""

from __future__ import annotations

import re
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


_SPACE = " \t\n"  # R8's Space(): no carriage return


def _read_text(p: Path) -> str:
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise DataError("cannot open file (not found)", file=p) from None
    except IsADirectoryError:
        raise DataError("is a folder, not a file", file=p) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise DataError(f"line {line}: not UTF-8 text (byte 0x{raw[exc.start]:02x})", file=p) from None


def _refuse_cr(p: Path, text: str) -> None:
    """R8 reads a carriage return as part of a name: a CRLF file gives names ending in "\\r"."""
    at = text.find("\r")
    if at >= 0:
        line = text.count("\n", 0, at) + 1
        crlf = text[at + 1:at + 2] == "\n"
        what = "CRLF line endings" if crlf else "a carriage return"
        raise DataError(f"line {line}: {what}: C4.5 reads the carriage return as part of the name or value "
                        "before it (so the C program refuses such a file's classes and values as illegal); "
                        "save it with LF line endings", file=p)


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
        while c is not None and (c == "|" or c in _SPACE):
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
                if c is None or c == "|" or c in _SPACE:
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
        return "".join(buf).rstrip(_SPACE), start_line


def read_names(path: str | Path) -> NamesFile:
    """Parse a `.names` file; errors are one line naming the file and line."""
    p = Path(path)
    text = _read_text(p)
    _refuse_cr(p, text)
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


@dataclass
class Cases:
    """Cases read from a data file: raw strings per used attribute, plus the class index."""

    path: Path
    columns: list[np.ndarray]  # per used attribute: float64 (continuous, NaN = ?) or int codes (0 = ?)
    y: np.ndarray
    lines: np.ndarray


_PLAIN = re.compile(r"[^|\\ \t]*")  # a line that needs no more than splitting on , and :


def _line_names(line: str) -> tuple[list[str], bool]:
    """The names R8's ReadName reads from one line, and whether the line ends inside a case (a comma).

    Lines without comments, escapes or white space are split directly; the rest go through the
    character reader (`_Reader`), which is ReadName itself.
    """
    if _PLAIN.fullmatch(line) and ". " not in line:
        parts = re.split(r"[,:]", line)
        continued = len(parts) > 1 and parts[-1] == "" and line.endswith(",")
        if continued:
            parts.pop()
        elif parts and parts[-1].endswith("."):
            parts[-1] = parts[-1][:-1]
        if parts == [""]:
            return [], False
        return parts, continued
    r = _Reader(line + "\n")
    names: list[str] = []
    continued = False
    while True:
        got = r.read_name()
        if got is None:
            break
        names.append(got[0])
        continued = r.delimiter in (",", ":")
        if r.delimiter == "\n":
            break
    if names == [""] and not continued:
        return [], False
    return names, continued


def _is_c_number(s: str) -> bool:
    """What C's strtod accepts as the whole name (no underscores, unlike Python's float())."""
    return "_" not in s and s.strip() == s and s != ""


def case_texts(path: str | Path, n_fields: int, text: str | None = None) -> tuple[list[list[str]], list[int]]:
    """The value texts of every case of a data file (R8's names, `n_fields` per case) and the line
    each case starts on (`text`: the file's text if already read); wrong counts are one line naming
    the file and line(s)."""
    p = Path(path)
    if text is None:
        text = _read_text(p)
        _refuse_cr(p, text)
    cases: list[list[str]] = []
    lines: list[int] = []
    pending: list[str] = []
    start = 0
    physical = text.split("\n")
    if physical and physical[-1] == "":
        physical.pop()
    for lineno, raw in enumerate(physical, start=1):
        got, continued = _line_names(raw)
        if not got and not pending:
            continue
        if not pending:
            start = lineno
        pending.extend(got)
        if continued and len(pending) < n_fields:
            continue
        parts, pending = pending, []
        if len(parts) != n_fields:
            where = f"line {start}" if start == lineno else f"lines {start}-{lineno}"
            raise DataError(f"{where}: expected {n_fields} values ({n_fields - 1} attributes and the class), "
                            f"found {len(parts)}", file=p)
        cases.append(parts)
        lines.append(start)
    if pending:
        raise DataError(f"line {start}: the file ends inside a case ({len(pending)} of {n_fields} values)", file=p)
    return cases, lines


_NOT_PLAIN = "|\\ \t:"  # comments, escapes, white space or ':' need the full reader


def _plain_cases(p: Path, text: str, names: NamesFile) -> Cases | None:
    """The cases of a file whose every line is one whole case of plain comma-separated values, read
    column at a time (a 256,000-row file in a fraction of a second); None when anything is not that
    simple (comments, escapes, blank or continued lines, a final period, undeclared or bad values):
    `read_cases` then reads it line by line, which gives the same cases or the one-line error."""
    attrs = names.attributes
    n_fields = len(attrs) + 1
    if any(c in text for c in _NOT_PLAIN):
        return None
    rows = text.split("\n")
    if rows and rows[-1] == "":
        rows.pop()
    commas = n_fields - 1
    if not rows or any(not r or r.count(",") != commas or r.endswith((",", ".")) for r in rows):
        return None
    fields = ",".join(rows).split(",")
    n = len(rows)
    columns: list[np.ndarray] = []
    collected: list[tuple[NamesAttribute, list[str]]] = []
    for j, a in enumerate(attrs):
        if a.kind == "ignore":
            continue
        col = fields[j::n_fields]
        if a.kind == "continuous":
            if "_" in "".join(col):
                return None  # C's strtod reads no underscores (Python's float does)
            unknown = None
            if "?" in col:
                unknown = np.fromiter((s == "?" for s in col), dtype=bool, count=n)
                col = ["nan" if s == "?" else s for s in col]
            try:
                values = np.array(list(map(float, col)), dtype=np.float64)
            except ValueError:
                return None
            if not np.isfinite(values if unknown is None else values[~unknown]).all():
                return None
            columns.append(values.astype(np.float32).astype(np.float64))
            continue
        index = {v: i + 1 for i, v in enumerate(a.values)}
        index["?"] = 0
        new = [v for v in dict.fromkeys(col) if v not in index]
        if new:
            if not a.collect or len(a.values) + len(new) > a.max_values:
                return None
            for v in new:
                index[v] = len(index)  # codes after the declared ones, in order of first appearance
            collected.append((a, new))
        columns.append(np.fromiter((index[s] for s in col), dtype=np.int64, count=n))
    class_index = {c: i for i, c in enumerate(names.class_names)}
    labels = fields[n_fields - 1::n_fields]
    if any(label not in class_index for label in dict.fromkeys(labels)):
        return None
    for a, new in collected:
        a.values.extend(new)
    y = np.fromiter((class_index[label] for label in labels), dtype=np.int64, count=n)
    return Cases(p, columns, y, np.arange(1, n + 1, dtype=np.int64))


def read_cases(path: str | Path, names: NamesFile) -> Cases:
    """Read a `.data`/`.test` file against `names` (collects values of `discrete N` attributes)."""
    p = Path(path)
    text = _read_text(p)
    _refuse_cr(p, text)
    fast = _plain_cases(p, text, names)
    if fast is not None:
        return fast
    attrs = names.attributes
    class_index = {c: i for i, c in enumerate(names.class_names)}
    value_index = [{v: i + 1 for i, v in enumerate(a.values)} for a in attrs]
    cols: list[list] = [[] for _ in attrs]
    ys: list[int] = []
    texts, lines = case_texts(p, len(attrs) + 1, text)
    for parts, start in zip(texts, lines, strict=True):
        _add_case(p, names, parts, start, cols, value_index)
        label = parts[-1]
        if label not in class_index:
            if label == "?":
                raise DataError(f"line {start}: the class is unknown ('?'); every case needs a class", file=p)
            raise DataError(f"line {start}: unknown class label '{label}' (classes in {names.path.name}: "
                            f"{', '.join(names.class_names)})", file=p)
        ys.append(class_index[label])
    columns = []
    for a, col in zip(attrs, cols, strict=False):
        if a.kind == "ignore":
            continue
        if a.kind == "continuous":
            columns.append(np.asarray(col, dtype=np.float32).astype(np.float64))
        else:
            columns.append(np.asarray(col, dtype=np.int64))
    return Cases(p, columns, np.asarray(ys, dtype=np.int64), np.asarray(lines, dtype=np.int64))


def _add_case(p: Path, names: NamesFile, parts: list[str], lineno: int, cols: list[list],
              value_index: list[dict[str, int]]) -> None:
    """Append one case's attribute values to `cols` (R8 GetDescription, one line per error)."""
    for j, (a, s) in enumerate(zip(names.attributes, parts, strict=False)):
        if a.kind == "ignore":
            continue
        if a.kind == "continuous":
            if s == "?":
                cols[j].append(np.nan)
                continue
            try:
                v = float(s) if _is_c_number(s) else None
            except ValueError:
                v = None
            if v is None:
                raise DataError(f"line {lineno}: value '{s}' of continuous attribute '{a.name}' is not a number",
                                file=p)
            if not np.isfinite(v):
                raise DataError(f"line {lineno}: value '{s}' of attribute '{a.name}' is not finite "
                                "(write ? for unknown)", file=p)
            cols[j].append(v)
            continue
        if s == "?":
            cols[j].append(0)
            continue
        code = value_index[j].get(s)
        if code is None:
            if not a.collect:
                raise DataError(f"line {lineno}: value '{s}' of attribute '{a.name}' is not declared "
                                f"in {names.path.name} (declared: {', '.join(a.values)})", file=p)
            if len(a.values) >= a.max_values:
                raise DataError(f"line {lineno}: too many values for attribute '{a.name}' "
                                f"(declared discrete {a.max_values}); '{s}' is one more", file=p)
            a.values.append(s)
            code = value_index[j][s] = len(a.values)
        cols[j].append(code)
