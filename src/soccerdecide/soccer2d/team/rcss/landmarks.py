"""Positions of the soccer server's flags, goals and lines (rcssserver `landmarkreader.cpp` defaults).

Server coordinates (left team's view): x toward the right goal, y toward the bottom touch line.
A right-side player's own frame is the mirror image (x, y) -> (-x, -y), as librcsc does it.
"""

from __future__ import annotations

HALF_LENGTH = 52.5
HALF_WIDTH = 34.0
PENALTY_X = 36.0
PENALTY_Y = 20.16
GOAL_Y = 7.01
OUT_X = 57.5  # pitch margin 5 m
OUT_Y = 39.0


def _build() -> dict[tuple[str, ...], tuple[float, float]]:
    lm: dict[tuple[str, ...], tuple[float, float]] = {
        ("f", "c"): (0.0, 0.0), ("f", "c", "t"): (0.0, -HALF_WIDTH), ("f", "c", "b"): (0.0, HALF_WIDTH),
        ("f", "l", "t"): (-HALF_LENGTH, -HALF_WIDTH), ("f", "l", "b"): (-HALF_LENGTH, HALF_WIDTH),
        ("f", "r", "t"): (HALF_LENGTH, -HALF_WIDTH), ("f", "r", "b"): (HALF_LENGTH, HALF_WIDTH),
        ("f", "p", "l", "t"): (-PENALTY_X, -PENALTY_Y), ("f", "p", "l", "c"): (-PENALTY_X, 0.0),
        ("f", "p", "l", "b"): (-PENALTY_X, PENALTY_Y), ("f", "p", "r", "t"): (PENALTY_X, -PENALTY_Y),
        ("f", "p", "r", "c"): (PENALTY_X, 0.0), ("f", "p", "r", "b"): (PENALTY_X, PENALTY_Y),
        ("f", "g", "l", "t"): (-HALF_LENGTH, -GOAL_Y), ("f", "g", "l", "b"): (-HALF_LENGTH, GOAL_Y),
        ("f", "g", "r", "t"): (HALF_LENGTH, -GOAL_Y), ("f", "g", "r", "b"): (HALF_LENGTH, GOAL_Y),
        ("g", "l"): (-HALF_LENGTH, 0.0), ("g", "r"): (HALF_LENGTH, 0.0),
        ("f", "t", "0"): (0.0, -OUT_Y), ("f", "b", "0"): (0.0, OUT_Y),
        ("f", "l", "0"): (-OUT_X, 0.0), ("f", "r", "0"): (OUT_X, 0.0),
    }
    for d in (10, 20, 30, 40, 50):
        lm[("f", "t", "l", str(d))] = (-float(d), -OUT_Y)
        lm[("f", "t", "r", str(d))] = (float(d), -OUT_Y)
        lm[("f", "b", "l", str(d))] = (-float(d), OUT_Y)
        lm[("f", "b", "r", str(d))] = (float(d), OUT_Y)
    for d in (10, 20, 30):
        lm[("f", "l", "t", str(d))] = (-OUT_X, -float(d))
        lm[("f", "l", "b", str(d))] = (-OUT_X, float(d))
        lm[("f", "r", "t", str(d))] = (OUT_X, -float(d))
        lm[("f", "r", "b", str(d))] = (OUT_X, float(d))
    return lm


LANDMARKS = _build()


def landmark(name: tuple[str, ...], side: str) -> tuple[float, float] | None:
    """A landmark's position in the own frame of a player on `side` ('l' or 'r'); None if unknown."""
    pos = LANDMARKS.get(name)
    if pos is None:
        return None
    return pos if side == "l" else (-pos[0], -pos[1])
