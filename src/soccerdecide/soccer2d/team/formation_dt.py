"""HELIOS-style formations: a Delaunay triangulation of ball positions -> each player's home place.

A formation file of HELIOS-base (`formations-dt/*.conf`, JSON: `"method": "DelaunayTriangulation"`,
`"data"`: samples, each a ball position and the 11 players' places for it) is read by
`DelaunayFormation.from_file`. For a ball at (bx, by) the places are interpolated linearly inside the
triangle of samples that contains the ball (barycentric weights); a ball outside every triangle takes
the places of the nearest sample. That is what librcsc's `FormationDT::interpolate` computes (its
line-intersection formula is the same linear interpolation), learnt from rcsc/formation/formation_dt.cpp
and written here from scratch.

Why partly by hand: scipy.spatial.Delaunay gives the triangulation, the containing triangle
(`find_simplex`) and the affine map to barycentric weights (`transform`); what no library does is the
file format of HELIOS-base and the nearest-sample rule outside the hull, a few lines each.

Frame: the files' own (our team attacks toward +x, our goal at x = -52.5), which is also ours.
"""

from __future__ import annotations

import json
import math
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay

from soccerdecide.errors import SoccerdecideError

PLAYERS = 11
# the HELIOS-base files this package uses, by situation (helios-base Strategy::getFormation)
FORMATION_FILES = {"normal": "normal-formation.conf", "defense": "defense-formation.conf",
                   "offense": "offense-formation.conf", "setplay_opp": "setplay-opp-formation.conf",
                   "setplay_our": "setplay-our-formation.conf", "kickin_our": "kickin-our-formation.conf"}


class DelaunayFormation:
    """Samples (ball position -> 11 places) and their Delaunay triangulation (compared by identity)."""

    def __init__(self, balls: np.ndarray, places: np.ndarray, source: str = "") -> None:
        self.balls = np.asarray(balls, dtype=float)  # (n, 2) the samples' ball positions
        self.places = np.asarray(places, dtype=float)  # (n, 11, 2) each sample's places, index = unum - 1
        self.source = source
        if self.balls.ndim != 2 or self.balls.shape[1] != 2 or len(self.balls) < 3:
            raise SoccerdecideError(f"{self.source or 'formation'}: needs at least 3 samples (got {len(self.balls)})")
        if self.places.shape != (len(self.balls), PLAYERS, 2):
            raise SoccerdecideError(f"{self.source or 'formation'}: places must be (samples, 11, 2), "
                                    f"got {self.places.shape}")
        self._tri = Delaunay(self.balls)

    @classmethod
    def from_file(cls, path: str | Path) -> DelaunayFormation:
        path = Path(path)
        try:
            doc = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise SoccerdecideError(f"{path}: not a readable JSON formation file ({e})") from None
        return cls.from_dict(doc, str(path))

    @classmethod
    def from_dict(cls, doc: dict, source: str = "formation") -> DelaunayFormation:
        """The JSON document of a HELIOS-base formation file; errors name the sample and field."""
        if not isinstance(doc, dict) or doc.get("method") != "DelaunayTriangulation":
            raise SoccerdecideError(f"{source}: field 'method' must be 'DelaunayTriangulation'")
        data = doc.get("data")
        if not isinstance(data, list) or not data:
            raise SoccerdecideError(f"{source}: field 'data' must be a non-empty list of samples")
        balls, places = [], []
        for k, sample in enumerate(data):
            where = f"{source}: sample {sample.get('index', k) if isinstance(sample, dict) else k}"
            if not isinstance(sample, dict):
                raise SoccerdecideError(f"{where}: not an object")
            balls.append(_point(sample, "ball", where))
            places.append([_point(sample, str(u), where) for u in range(1, PLAYERS + 1)])
        return cls(np.array(balls, dtype=float), np.array(places, dtype=float), source)

    def positions(self, bx: float, by: float) -> np.ndarray:
        """The 11 places (11, 2) for the ball at (bx, by)."""
        return self._positions(float(bx), float(by)).copy()

    def position(self, unum: int, bx: float, by: float) -> tuple[float, float]:
        """Player `unum`'s (1..11) place for the ball at (bx, by)."""
        x, y = self._positions(float(bx), float(by))[unum - 1]
        return float(x), float(y)

    def weights(self, bx: float, by: float) -> tuple[np.ndarray, np.ndarray]:
        """(sample indices, weights) that make the places at (bx, by): three barycentric weights inside
        the triangulation, one sample (the nearest, weight 1) outside it."""
        tri = self._tri
        p = np.array([bx, by], dtype=float)
        s = int(tri.find_simplex(p))
        if s < 0 or not (math.isfinite(bx) and math.isfinite(by)):
            nearest = int(np.argmin(np.hypot(self.balls[:, 0] - bx, self.balls[:, 1] - by)))
            return np.array([nearest]), np.array([1.0])
        t = tri.transform[s]
        b = t[:2] @ (p - t[2])
        w = np.clip(np.array([b[0], b[1], 1.0 - b[0] - b[1]]), 0.0, 1.0)
        return tri.simplices[s].copy(), w / w.sum()

    # a game asks for the same ball point many times a cycle (every player, marking, support)
    @lru_cache(maxsize=256)  # noqa: B019  (instances live as long as the process: a handful of files)
    def _positions(self, bx: float, by: float) -> np.ndarray:
        idx, w = self.weights(bx, by)
        return np.tensordot(w, self.places[idx], axes=1)


def _point(sample: dict, key: str, where: str) -> tuple[float, float]:
    p = sample.get(key)
    if not isinstance(p, dict) or "x" not in p or "y" not in p:
        raise SoccerdecideError(f"{where}: field {key!r} must be an object with 'x' and 'y'")
    try:
        x, y = float(p["x"]), float(p["y"])
    except (TypeError, ValueError):
        raise SoccerdecideError(f"{where}: field {key!r} has a non-numeric x or y") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise SoccerdecideError(f"{where}: field {key!r} is not finite")
    return x, y


def helios_formations_dir() -> Path:
    """HELIOS-base's `formations-dt/` in the real stack (shared/rcss2d/real, or SOCCERDECIDE_RCSS2D_REAL)."""
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    return find_stack().helios_dir / "formations-dt"


@lru_cache(maxsize=4)
def helios_formations(directory: str | None = None) -> dict[str, DelaunayFormation]:
    """The situations' formations (`FORMATION_FILES`) read from `directory` (default: the real stack's)."""
    root = Path(directory) if directory else helios_formations_dir()
    return {name: DelaunayFormation.from_file(root / file) for name, file in FORMATION_FILES.items()}
