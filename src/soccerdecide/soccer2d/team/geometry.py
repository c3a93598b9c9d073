"""Small plane-geometry helpers in the server's conventions (degrees, y down, angles in (-180, 180])."""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.angles import server_norm_deg as norm_deg  # noqa: F401  (re-exported: (-180, 180])
from soccerdecide.angles import server_norm_deg_array as norm_deg_array  # noqa: F401


def direction(x0: float, y0: float, x1: float, y1: float) -> float:
    """Global direction in degrees of the vector (x0, y0) -> (x1, y1)."""
    return math.degrees(math.atan2(y1 - y0, x1 - x0))


def dist(x0: float, y0: float, x1: float, y1: float) -> float:
    return math.hypot(x1 - x0, y1 - y0)


def segment_distance(px: np.ndarray, py: np.ndarray, ax: float, ay: float, bx: float,
                     by: float) -> tuple[np.ndarray, np.ndarray]:
    """Distance of points to the segment a->b, and their projection parameter t in [0, 1]."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    if length2 <= 0.0:
        t = np.zeros_like(np.asarray(px, dtype=float))
    else:
        t = np.clip(((px - ax) * dx + (py - ay) * dy) / length2, 0.0, 1.0)
    qx, qy = ax + t * dx, ay + t * dy
    return np.hypot(px - qx, py - qy), t


def ball_travel(speed: float, cycles: int, decay: float) -> float:
    """Distance a ball rolls in `cycles` cycles from `speed` (geometric series of the decay)."""
    return speed * (1.0 - decay ** cycles) / (1.0 - decay)


def first_speed_for(distance: float, end_speed: float, decay: float) -> float:
    """Initial ball speed that arrives `distance` away with `end_speed` (the decay's series)."""
    return end_speed + distance * (1.0 - decay)


def cycles_to_travel(distance: float, speed: float, decay: float) -> float:
    """Cycles for a ball at `speed` to roll `distance` (inf if it stops before)."""
    reach = speed / (1.0 - decay)
    if distance >= reach:
        return math.inf
    return math.log(1.0 - distance * (1.0 - decay) / speed) / math.log(decay)
