"""Baselines at their best: each learner's settings chosen on training data only, by a small grid.

`choose_settings(kind, X, y, groups, seed)` splits the *training* rows it is given by episode
(`groups`) into an inner training part and an inner validation part (`INNER_VALIDATION` of the
episodes, scikit-learn's `GroupShuffleSplit`, seeded), fits every candidate of `GRIDS[kind]` on the
inner training part (capped at `INNER_MAX_ROWS` rows, whole episodes, so the search stays inside the
experiment's time budget) and returns the candidate with the best inner validation accuracy (ties:
the earlier, simpler one). The caller then fits the chosen settings on all its training rows.
Called inside each outer fold, this is nested: the test fold never takes part in the choice. For
the final models (trained on every critical row), the test is the trial placements, which no
training episode shares.

The grids (documented in docs/experiment.md):

* FRBCS: not searched. It is the proposed method, run as seed A publishes it.
* C4.5: pruning confidence `cf` in {0.25 (Quinlan's default), 0.1} x minimum leaf size `min_objs`
  in {2 (default), 25}: the two knobs Quinlan names for noisy data.
* MLP (two hidden layers of 64 and 32 ReLUs, standardised inputs, Adam): early stopping on a 10 %
  validation split (the previous default); the same with a 100x stronger L2 penalty; 100 epochs
  without early stopping (the "trained to convergence" candidate). Wider layers (128, 64) were left
  out: 4-8x the fit time in this budget.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from soccerdecide.learn.kinds import make_learner

GRIDS: dict[str, list[dict[str, Any]]] = {
    "frbcs": [{}],
    "c45": [{"cf": 0.25, "min_objs": 2}, {"cf": 0.25, "min_objs": 25}, {"cf": 0.1, "min_objs": 2},
            {"cf": 0.1, "min_objs": 25}],
    "mlp": [{"hidden_layer_sizes": [64, 32]}, {"hidden_layer_sizes": [64, 32], "alpha": 1e-2},
            {"hidden_layer_sizes": [64, 32], "early_stopping": False, "max_iter": 100}],
}
INNER_VALIDATION = 0.25
INNER_MAX_ROWS = 6_000


def inner_split(groups: np.ndarray, seed: int, max_rows: int = INNER_MAX_ROWS) -> tuple[np.ndarray, np.ndarray]:
    """(inner train, inner validation) row indices: whole episodes, the training part capped at max_rows."""
    from sklearn.model_selection import GroupShuffleSplit

    groups = np.asarray(groups)
    if np.unique(groups).size < 2:  # one episode: split its rows in time order instead
        n = groups.shape[0]
        cut = int(n * (1.0 - INNER_VALIDATION))
        return np.arange(min(cut, max_rows)), np.arange(cut, n)
    tr, va = next(GroupShuffleSplit(n_splits=1, test_size=INNER_VALIDATION, random_state=seed)
                  .split(np.zeros(groups.shape[0]), groups=groups))
    if tr.size > max_rows:
        rng = np.random.default_rng(seed)
        eps = np.unique(groups[tr])
        rng.shuffle(eps)
        sizes = np.array([np.count_nonzero(groups[tr] == e) for e in eps])
        keep = eps[: max(1, int(np.searchsorted(np.cumsum(sizes), max_rows, side="right")))]
        tr = tr[np.isin(groups[tr], keep)]
    return tr, va


def choose_settings(kind: str, X: np.ndarray, y: np.ndarray, groups: np.ndarray, seed: int,
                    n_classes: int) -> tuple[dict[str, Any], list[float]]:
    """The grid candidate of `kind` with the best inner validation accuracy, and every candidate's score."""
    from soccerdecide.learn.kinds import quiet_convergence

    grid = GRIDS[kind]
    if len(grid) == 1:
        return dict(grid[0]), []
    tr, va = inner_split(groups, seed)
    if np.unique(y[tr]).size < 2 or va.size == 0:
        return dict(grid[0]), []
    scores = []
    for params in grid:
        model = make_learner(kind, seed, n_classes, params)
        with quiet_convergence():
            model.fit(X[tr], y[tr])
        scores.append(float(np.mean(np.asarray(model.predict(X[va])) == y[va])))
    best = int(np.argmax(scores))  # first maximum: the earlier candidate wins ties
    return dict(grid[best]), scores
