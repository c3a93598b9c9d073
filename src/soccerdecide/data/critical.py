"""Seed A's critical-row selection: keep alpha rows before and after each label change.

The skill label changes rarely (the robot walks forward most of the time), so the rows around the
changes carry the decisions. Windows never cross an episode boundary.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from soccerdecide.data.dataset import Dataset
from soccerdecide.errors import DataError


@dataclass(frozen=True)
class CriticalReport:
    alpha: int
    rows_before: int
    rows_after: int
    changes: int
    histogram_before: dict[str, int]
    histogram_after: dict[str, int]

    def as_table(self) -> list[tuple[str, int, int]]:
        return [(name, self.histogram_before[name], self.histogram_after[name]) for name in self.histogram_before]


def critical_mask(labels: np.ndarray, episodes: np.ndarray, alpha: int) -> np.ndarray:
    """Boolean mask of rows within `alpha` rows of a label change inside the same episode.

    A change at row i (labels[i] != labels[i-1], same episode) keeps rows i-alpha .. i+alpha-1,
    clipped to that episode's contiguous block. alpha = 0 keeps nothing.
    """
    if alpha < 0:
        raise DataError(f"alpha must be >= 0, got {alpha}")
    labels = np.asarray(labels)
    episodes = np.asarray(episodes)
    n = labels.shape[0]
    mask = np.zeros(n, dtype=bool)
    if n < 2 or alpha == 0:
        return mask
    same_episode = episodes[1:] == episodes[:-1]
    changes = np.flatnonzero((labels[1:] != labels[:-1]) & same_episode) + 1
    if changes.size == 0:
        return mask
    # Block (contiguous episode run) boundaries for clipping.
    block_start = np.concatenate(([0], np.flatnonzero(~same_episode) + 1))
    block_end = np.concatenate((block_start[1:], [n]))
    block_of = np.searchsorted(block_start, changes, side="right") - 1
    lo = np.maximum(changes - alpha, block_start[block_of])
    hi = np.minimum(changes + alpha, block_end[block_of])
    delta = np.zeros(n + 1, dtype=np.int64)
    np.add.at(delta, lo, 1)
    np.add.at(delta, hi, -1)
    return np.cumsum(delta[:-1]) > 0


def select_critical(ds: Dataset, alpha: int, episode_column: str = "episode") -> tuple[Dataset, CriticalReport]:
    """The critical rows of `ds` and a report with the class histogram before and after."""
    # Without an episode column the whole file is one episode.
    episodes = ds.meta[episode_column] if episode_column in ds.meta else np.zeros(ds.n_rows, dtype=np.int64)
    mask = critical_mask(ds.y, episodes, alpha)
    n_changes = int(np.sum((ds.y[1:] != ds.y[:-1]) & (np.asarray(episodes)[1:] == np.asarray(episodes)[:-1])))
    out = ds.subset(mask, source_note=f"critical rows, alpha={alpha}")
    report = CriticalReport(alpha, ds.n_rows, out.n_rows, n_changes, ds.class_histogram(), out.class_histogram())
    return out, report


def critical_plus_every(critical: np.ndarray, every: int) -> np.ndarray:
    """Seed A's critical rows plus every `every`-th row of the rest (an extension, docs/experiment.md).

    A row is kept when it is critical or when its position in the dataset (0-based) is a multiple of
    `every`; `every` = 1 keeps every row. The critical rows alone cap the rules' confidence (each state
    near a change is there with the old label and the new one); the thinned rest makes the rules of
    the long stretches between changes confident. Deterministic: no randomness, the same mask for the
    same input.
    """
    if isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1:
        raise DataError(f"every must be a whole number >= 1, got {every!r}")
    critical = np.asarray(critical, dtype=bool)
    return critical | (np.arange(critical.shape[0]) % int(every) == 0)
