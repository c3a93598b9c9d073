"""The `rows-every` extension of the humanoid experiment: the FRBCS on seed A's 8 columns, trained on the
critical rows **plus every N-th row of the rest** (`data.critical.critical_plus_every`), in its own rows.

Why (docs/experiment.md, "Why the FRBCS engine is weak"): the critical rows alone cap the rules'
confidence at about 0.5, every row drowns the decisions near the changes; on validation placements
their union drove as steadily as the person it learned from. Seed A's method is unchanged; only the
training rows differ, so it never enters the seed-faithful configuration.

**How N is chosen, on training data only** (`choose_every`): the experiment's episode-grouped folds
taken `INNER_FOLDS` at a time (fold f goes to inner fold f mod 3: whole episodes); for every
candidate N the FRBCS is trained on the selected rows of the other inner folds' episodes and scored
on **every** row of the held-out episodes (what an engine meets). The rule, written before any run:
the one-standard-error rule (Breiman et al. 1984, as CART prunes): among the candidates whose mean
accuracy is within one standard error (over the inner folds) of the best one's, the **largest N**:
the fewest rows added to seed A's critical rows that the held-out accuracy allows. Table 2's row for
the extension is then a grouped cross-validation of the chosen N on the experiment's folds (scored
like every learner: the critical rows and every row of the held-out episodes). N is chosen once on
all the training episodes (the final model's training data), so that row is not nested with respect
to N (one choice among a few values); the test of the extension is the trial placements, which share
no episode with the training data.

**`rows-every-ego`** (`VARIANTS`): the same training rows, the same rule for N and the same hold x
period candidates, with the FRBCS on the `ego` input set (seed A's 8 columns + 4 derived ones,
`humanoid.feature_sets`) instead of seed A's 8 columns: learner `frbcs_rows_ego`, engine
`frbcs_engine_rows_ego` (docs/experiment.md, "Reacting sooner"). Its own rows, never in the
seed-faithful configuration.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from soccerdecide.data.critical import critical_plus_every
from soccerdecide.experiments.crossval import FitScore, fit_and_score
from soccerdecide.parallel import ordered_map

EXTENSION = "rows-every"
LEARNER = "frbcs_rows"
EXTENSION_EGO = "rows-every-ego"
LEARNER_EGO = "frbcs_rows_ego"
#: extension -> (learner, input set, results.json key of its choice of N): one code path per input set.
VARIANTS: dict[str, tuple[str, str, str]] = {EXTENSION: (LEARNER, "seed", "rows_every"),
                                             EXTENSION_EGO: (LEARNER_EGO, "ego", "rows_every_ego")}
#: learner -> its input set
LEARNERS: dict[str, str] = {learner: fs for learner, fs, _ in VARIANTS.values()}
DEFAULT_EVERY: tuple[int, ...] = (2, 4, 8)
INNER_FOLDS = 3
#: Hold x period candidates for this engine on the validation placements: its steadiness comes from a
#: long period (the diagnosis favoured 2x25), so longer ones and a few shorter ones that may be faster.
DEFAULT_CANDIDATES: tuple[tuple[int, int], ...] = ((2, 10), (2, 15), (3, 15), (2, 25), (3, 25), (2, 50))


def describe(every: int) -> str:
    """'critical + every 4th row' (the training rows, in words)."""
    if every == 1:
        return "every row"
    suffix = "th" if 10 <= every % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(every % 10, "th")
    return f"critical + every {every}{suffix} row"


def every_of(learner: str, every: int | dict[str, int] | None) -> int | None:
    """A rows learner's N: `every` is one N (any rows learner) or learner -> N; None for other learners."""
    if learner not in LEARNERS or every is None:
        return None
    return every.get(learner) if isinstance(every, dict) else every


def _fold_calls(X: np.ndarray, y: np.ndarray, critical: np.ndarray, folds: np.ndarray, every: int, seed: int,
                n_classes: int, split_base: int = 0, learner: str = LEARNER) -> list:
    selected = critical_plus_every(critical, every)
    calls = []
    for f in range(int(folds.max()) + 1):
        train = np.flatnonzero(selected & (folds != f))
        test = np.flatnonzero(critical & (folds == f))
        all_test = np.flatnonzero(folds == f)
        calls.append((fit_and_score, (learner, X, y, train, test, seed, n_classes, split_base + f, None, False,
                                      X, y, all_test)))
    return calls


def choose_every(X: np.ndarray, y: np.ndarray, critical: np.ndarray, all_folds: np.ndarray,
                 candidates: tuple[int, ...], seed: int, n_classes: int, jobs: int = 1,
                 progress: Callable[[FitScore], None] | None = None, learner: str = LEARNER) -> dict[str, Any]:
    """N by the rule of the module docstring. `X`, `y`: every row of the dataset (`X`: the columns of
    `learner`'s input set); `critical`: seed A's
    mask; `all_folds`: the grouped fold of every row (-1: an episode in no fold, always trained on).
    Returns the chosen N, the rule and every candidate's inner scores."""
    candidates = tuple(dict.fromkeys(int(c) for c in candidates))
    if len(candidates) == 1:
        return {"chosen": candidates[0], "candidates": list(candidates), "scores": {}, "inner_folds": 0,
                "rule": "one candidate given: no choice"}
    inner = np.where(all_folds >= 0, all_folds % INNER_FOLDS, -1)
    k = int(inner.max()) + 1
    calls = []
    for every in candidates:
        calls += _fold_calls(X, y, critical, inner, every, seed, n_classes, learner=learner)
    results = []
    for res in ordered_map(jobs, calls):
        results.append(res)
        if progress is not None:
            progress(res)
    scores: dict[int, dict[str, Any]] = {}
    for i, every in enumerate(candidates):
        part = results[i * k:(i + 1) * k]
        acc = np.array([s.all_acc for s in part])
        crit = np.array([s.test_acc for s in part])
        scores[every] = {"all_rows_acc": float(acc.mean()),
                         "all_rows_se": float(acc.std(ddof=1) / np.sqrt(acc.size)) if acc.size > 1 else 0.0,
                         "critical_acc": float(crit.mean()), "folds": acc.tolist(),
                         "train_rows": int(critical_plus_every(critical, every).sum())}
    best = max(candidates, key=lambda c: (scores[c]["all_rows_acc"], -candidates.index(c)))
    bar = scores[best]["all_rows_acc"] - scores[best]["all_rows_se"]
    chosen = max(c for c in candidates if scores[c]["all_rows_acc"] >= bar)
    return {"chosen": chosen, "best": best, "candidates": list(candidates), "inner_folds": k,
            "scores": {str(c): v for c, v in scores.items()},
            "rule": "one-standard-error rule on all-rows held-out accuracy, largest N"}


def cross_validate_every(X: np.ndarray, y: np.ndarray, critical: np.ndarray, all_folds: np.ndarray, every: int,
                         seed: int, n_classes: int, jobs: int = 1,
                         progress: Callable[[FitScore], None] | None = None, learner: str = LEARNER) -> list[FitScore]:
    """Table 2's row: one FitScore per grouped fold, trained on the fold's training episodes' selected
    rows, scored on the critical rows and every row of its held-out episodes. `test_index` is given as
    positions among the critical rows (like every other learner's), `all_index` as dataset rows."""
    crit_pos = np.cumsum(critical) - 1  # dataset row -> position among the critical rows
    out = []
    for res in ordered_map(jobs, _fold_calls(X, y, critical, all_folds, every, seed, n_classes, learner=learner)):
        res.test_index = crit_pos[res.test_index]
        out.append(res)
        if progress is not None:
            progress(res)
    return out
