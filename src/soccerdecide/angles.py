"""Angle wrapping for the whole package: every convention in one place, each named by its range.

Both domains wrap angles, but not the same way, and the differences are deliberate: the 2D server
(rcssserver) normalises into (-180, 180] with `fmod`, its physics into [-pi, pi]; seed A's features
are in (-180, 180] and must stay so at the rounding edge (a value a hair above 180 is 180, not
-180); most team code only needs the cheap [-180, 180). The formulas are kept exactly as each caller
used them (the same bits for the same seeds), so they differ in their last ulp at the edges: pick
the function by the range you need, not by name similarity.

Floats and numpy arrays: `wrap_rad`, `wrap_deg` and the `_array` functions take either (numpy's `%`
is Python's floor modulo, elementwise); the others are scalar.
"""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap_rad(a):
    """Radians into [-pi, pi)."""
    return (a + math.pi) % TWO_PI - math.pi


def wrap_rad_incl_pi(a: float) -> float:
    """Radians into (-pi, pi] (also at the rounding edge just above pi)."""
    w = math.pi - ((math.pi - a) % TWO_PI)
    return math.pi if w <= -math.pi else w


def wrap_deg(a):
    """Degrees into [-180, 180)."""
    return (a + 180.0) % 360.0 - 180.0


def wrap_deg_incl_180(angle: float) -> float:
    """Degrees into (-180, 180] (also at the rounding edge just above 180): seed A's features."""
    w = 180.0 - ((180.0 - angle) % 360.0)
    return 180.0 if w <= -180.0 else w


def wrap_deg_incl_180_array(a: np.ndarray) -> np.ndarray:
    """`wrap_deg_incl_180`, elementwise."""
    w = 180.0 - np.mod(180.0 - a, 360.0)
    return np.where(w <= -180.0, 180.0, w)


def server_norm_deg(a: float) -> float:
    """Degrees into (-180, 180], as rcssserver's (and librcsc's) `normalize_angle` in degrees (fmod)."""
    a = math.fmod(a, 360.0)
    if a <= -180.0:
        a += 360.0
    elif a > 180.0:
        a -= 360.0
    return a


def server_norm_deg_array(a: np.ndarray) -> np.ndarray:
    """Degrees into (-180, 180], elementwise (the vectorised `server_norm_deg`)."""
    out = np.mod(np.asarray(a, dtype=float) + 180.0, 360.0) - 180.0
    return np.where(out == -180.0, 180.0, out)


def server_normalize_angle(a: float) -> float:
    """Radians into [-pi, pi], as the server's physics `normalize_angle` (one fmod, one correction)."""
    if abs(a) > 2.0 * math.pi:
        a = math.fmod(a, 2.0 * math.pi)
    if a < -math.pi:
        a += 2.0 * math.pi
    if a > math.pi:
        a -= 2.0 * math.pi
    return a
