"""Fuzzification: min-max normalisation and the 14 triangular fuzzy sets plus "don't care".

Seed A (Formula 1, Figure 4) normalises every attribute with the training minimum and maximum and
puts four uniform partitions on [0, 1] with K = 2, 3, 4 and 5 symmetric triangles (2+3+4+5 = 14
sets), plus "don't care" whose membership is 1 everywhere (spec `frbcs.md` §2).

Set index convention (the spec's table §2.2, the order of the Ishibuchi lab's MoFGBML):
0 = don't care, 1-2 = K=2, 3-5 = K=3, 6-9 = K=4, 10-14 = K=5. For set k of partition K:
peak b = (k-1)/(K-1), half width w = 1/(K-1), mu(x) = max(0, 1 - |x - b| / w).

Values outside the training range are clipped to [0, 1] before fuzzification (spec §2.3), so a
test value below the training minimum has the membership of the minimum. A constant attribute
(max == min) maps to 0 and is excluded from rule antecedents (it carries no information).
Written by hand because no maintained Python library offers this exact fixed grid of partitions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PARTITION_SIZES: tuple[int, ...] = (2, 3, 4, 5)
DONT_CARE = 0
N_SETS = sum(PARTITION_SIZES)  # 14 (don't care excluded)

# Linguistic labels per partition size, low to high.
_LABELS: dict[int, tuple[str, ...]] = {
    2: ("low", "high"),
    3: ("low", "medium", "high"),
    4: ("low", "medium low", "medium high", "high"),
    5: ("very low", "low", "medium", "high", "very high"),
}


def _build_table() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    sizes, ks, peaks, halfwidths = [0], [0], [np.nan], [np.inf]
    for big_k in PARTITION_SIZES:
        for k in range(1, big_k + 1):
            sizes.append(big_k)
            ks.append(k)
            peaks.append((k - 1) / (big_k - 1))
            halfwidths.append(1.0 / (big_k - 1))
    return (np.array(sizes), np.array(ks), np.array(peaks, dtype=np.float64),
            np.array(halfwidths, dtype=np.float64))


#: Per set index 0..14: partition size K (0 for don't care), position k, peak b and half width w.
SET_PARTITION, SET_POSITION, SET_PEAK, SET_HALFWIDTH = _build_table()


def set_triangle(index: int) -> tuple[float, float, float]:
    """(left foot a, peak b, right foot c) of set `index` in 1..14 (the spec's table §2.2)."""
    if not 1 <= index <= N_SETS:
        raise ValueError(f"fuzzy set index must be in 1..{N_SETS}, got {index}")
    b, w = float(SET_PEAK[index]), float(SET_HALFWIDTH[index])
    return b - w, b, b + w


def set_label(index: int) -> str:
    """Linguistic label with the partition size, e.g. "very high (5)"; index 0 is "don't care"."""
    if index == DONT_CARE:
        return "don't care"
    big_k, k = int(SET_PARTITION[index]), int(SET_POSITION[index])
    return f"{_LABELS[big_k][k - 1]} ({big_k})"


def membership_1d(x: np.ndarray, index: int) -> np.ndarray:
    """Membership of normalised values `x` in set `index` (0..14); no clipping is applied here."""
    x = np.asarray(x, dtype=np.float64)
    if index == DONT_CARE:
        return np.ones_like(x)
    return np.maximum(0.0, 1.0 - np.abs(x - SET_PEAK[index]) / SET_HALFWIDTH[index])


@dataclass(frozen=True)
class MinMaxScaling:
    """Per-attribute training minimum and span; `transform` maps into [0, 1] and clips."""

    data_min: np.ndarray  # (n,)
    data_max: np.ndarray  # (n,)

    @classmethod
    def fit(cls, X: np.ndarray) -> MinMaxScaling:
        X = np.asarray(X, dtype=np.float64)
        return cls(X.min(axis=0), X.max(axis=0))

    @property
    def constant(self) -> np.ndarray:
        """Boolean mask of attributes with max == min (never used in a rule)."""
        return self.data_max <= self.data_min

    @property
    def inverse_span(self) -> np.ndarray:
        """1 / (max - min), and 0 for constant attributes (which then map to 0)."""
        span = self.data_max - self.data_min
        with np.errstate(divide="ignore"):
            return np.where(span > 0, 1.0 / np.where(span > 0, span, 1.0), 0.0)

    def transform(self, X: np.ndarray, dtype: type = np.float64) -> np.ndarray:
        """Normalise and clip to [0, 1]; the result is a new array (`X` is never modified)."""
        Z = (np.asarray(X, dtype=np.float64) - self.data_min) * self.inverse_span
        np.clip(Z, 0.0, 1.0, out=Z)
        return Z.astype(dtype, copy=False)


def membership_tensor(Z: np.ndarray, dtype: type = np.float64) -> np.ndarray:
    """Memberships U[p, i, s-1] of normalised rows `Z` (m, n) in the 14 sets s = 1..14: (m, n, 14).

    Don't care is not stored (it is 1). Computed in `dtype` (float32 halves the memory of large fits).
    """
    Z = np.asarray(Z, dtype=dtype)
    peaks = SET_PEAK[1:].astype(dtype)
    inv_w = (1.0 / SET_HALFWIDTH[1:]).astype(dtype)
    U = np.empty((Z.shape[0], Z.shape[1], N_SETS), dtype=dtype)  # C order: reshaping to (m, n*14) is free
    np.subtract(Z[:, :, None], peaks, out=U)
    np.abs(U, out=U)
    U *= inv_w
    np.subtract(dtype(1.0), U, out=U)
    np.maximum(U, dtype(0.0), out=U)
    return U
