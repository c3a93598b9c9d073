"""The text layout of .rcg records as rcssserver 19 writes them: numbers like C++ `ostream` (`%g`),
parameter lines, player and show lines of versions 4, 5 and 6 (see `rcg` for the layout)."""

from __future__ import annotations

import numpy as np

from soccerdecide.soccer2d.server.logs.model import PlayerShow, Show


def g(value: float) -> str:
    """C++ `ostream << double` with the default precision (= printf %g)."""
    return format(value, "g")


def quantize(value: float, prec: float) -> float:
    return float(np.rint(value / prec) * prec)


def format_param_value(value: bool | int | float | str) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return g(value)
    return f'"{value}"'


def format_params_line(kind: str, items: list[tuple[str, object]]) -> str:
    return f"({kind} " + "".join(f"({k} {format_param_value(v)})" for k, v in items) + ")"


def format_player(p: PlayerShow, version: int) -> str:
    parts = [f" (({p.side} {p.unum}) {p.type_id} {hex(p.state) if p.state else '0'}",
             f" {g(p.x)} {g(p.y)} {g(p.vx)} {g(p.vy)} {g(p.body)} {g(p.neck)}"]
    if p.point is not None:
        parts.append(f" {g(p.point[0])} {g(p.point[1])}")
    parts.append(f" (v {p.view_quality} {g(p.view_width)})")
    if version >= 6 and p.focus_point is not None:
        parts.append(f" (fp {g(p.focus_point[0])} {g(p.focus_point[1])})")
    if version >= 5 and p.capacity is not None:
        parts.append(f" (s {g(p.stamina)} {g(p.effort)} {g(p.recovery)} {g(p.capacity)})")
    else:
        parts.append(f" (s {g(p.stamina)} {g(p.effort)} {g(p.recovery)})")
    if p.focus is not None:
        parts.append(f" (f {p.focus[0]} {p.focus[1]})")
    parts.append(" (c " + " ".join(map(str, p.counts)) + "))")
    return "".join(parts)


def format_show(show: Show, version: int) -> str:
    b = show.ball
    head = f"(show {show.time} ((b) {g(b[0])} {g(b[1])} {g(b[2])} {g(b[3])})"
    return head + "".join(format_player(p, version) for p in show.players) + ")"
