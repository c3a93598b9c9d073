"""Markdown tables for the reports and the printed summaries: one header, one alignment rule, rows.

`table(["Method", "Accuracy (%)"], rows, "lr")` gives `| Method | Accuracy (%) |`, `|---|---:|` and one
`| ... |` line per row (cells through `str`). Alignment letters: `l` left (`---`), `r` right (`---:`),
`c` centred (`:---:`). Written here once so every report lays its tables out the same way (no
library renders GitHub-style pipe tables with this exact spacing, which the reports' tests and
readers rely on).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

_RULE = {"l": "---|", "r": "---:|", "c": ":---:|"}


def row(cells: Iterable[object]) -> str:
    """One table line: `| a | b |`."""
    return "| " + " | ".join(str(c) for c in cells) + " |"


def rule(align: str) -> str:
    """The line under the header, one letter per column (l, r, c): `|---|---:|`."""
    try:
        return "|" + "".join(_RULE[a] for a in align)
    except KeyError as exc:
        raise ValueError(f"alignment {align!r}: use l, r or c per column") from exc


def table(header: Sequence[object], rows: Iterable[Sequence[object]], align: str) -> list[str]:
    """Header, rule and rows as lines; `align` has one letter per column of the header."""
    if len(align) != len(header):
        raise ValueError(f"{len(header)} columns but {len(align)} alignment letters ({align!r})")
    return [row(header), rule(align), *(row(r) for r in rows)]
