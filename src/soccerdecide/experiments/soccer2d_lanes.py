"""The `seedb+lanes` extension of seed B's evaluation: a C4.5 tree on seed B's 35 attributes plus how
free the team-mates are and which pass / shot lanes are open (`soccer2d.team.lanes`), in its own rows.

Why (docs/experiment2d.md, "Why the tree team is worse than its teacher"): over the 35 attributes the
tree cannot learn the scheme's pass, clearance and outplay rules, and its team loses to the scheme team
that labelled it. Seed B's method is unchanged (the faithful tree keeps every table as it is); only
the tree's inputs differ, so it never replaces the seed-faithful rows.

**What is chosen, on the training games only** (`choose`): which candidate column groups
(`CANDIDATE_GROUPS`: `free`, the 8 quantities of the diagnosis; `free + lanes`, those and the 4 lane
margins) and the pruning confidence factor (`CANDIDATE_CF`: C4.5's -c 10, 25, 50). Every candidate is
trained on the training examples of all training games but one and scored (pruned tree) on the
held-out game's examples, each training game held out once (whole games, so neighbouring cycles never
leak; with a single training game its two halves by row). The rule, fixed before any run: the highest
mean balanced accuracy over the held-out games, except that among the candidates within one standard
error of it the simplest wins (fewest columns, then the CF nearest seed B's 25 %: the one-standard-error
rule, as CART prunes). No test or Table 4 game is looked at.

The chosen extension tree is fitted on **the same rows** as the faithful tree of Table 4 (the largest
size, draw 1), so the two differ only in their inputs; it plays Table 3's test games (pruned and
unpruned), classifies Figure 6's held-out situations, and plays Table 4 as the team `tree_lanes`
head to head against its teacher, the scheme team, on the faithful tree's seeds
(`soccer2d_matches.EXTENSION_TEAMS`, `EXTENSION_OPPONENTS`), with its own teacher check.
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.soccer2d.team.lanes import LANE_ATTRIBUTE_NAMES, SEEDB_LANES, columns, extension_names

EXTENSION = SEEDB_LANES
CANDIDATE_GROUPS: tuple[tuple[str, ...], ...] = (("free",), ("free", "lanes"))
CANDIDATE_CF: tuple[float, ...] = (0.10, 0.25, 0.50)
SEED_B_CF = 0.25


def folds_of(groups: np.ndarray) -> list[np.ndarray]:
    """Held-out row masks: one per training game, or the two halves of a single game's rows."""
    games = np.unique(groups)
    if len(games) >= 2:
        return [groups == g for g in games]
    n = len(groups)
    first = np.arange(n) < n // 2
    return [first, ~first]


def score_candidate(groups_names: tuple[str, ...], cf: float, X: np.ndarray, lanes: np.ndarray, y: np.ndarray,
                    held: list[np.ndarray], discrete: list[int], cats: dict[int, list[float]]) -> dict[str, Any]:
    """One candidate: pruned trees trained on all folds but one, balanced accuracy and accuracy per held-out fold."""
    from sklearn.metrics import balanced_accuracy_score

    from soccerdecide.learn.c45.classifier import C45Classifier

    t0 = time.perf_counter()
    extra = extension_names(groups_names)
    Xe = np.hstack([X, lanes[:, columns(extra)]])
    bal, acc = [], []
    for mask in held:
        train = ~mask
        c = {j: sorted(set(v) | set(np.unique(Xe[train][:, j][~np.isnan(Xe[train][:, j])]).tolist()))
             for j, v in cats.items()}
        tree = C45Classifier(cf=cf, discrete_features=discrete, categories=c, classes=list(range(15)))
        tree.fit(Xe[train], y[train])
        pred = np.asarray(tree.predict(Xe[mask], tree="pruned"))
        with warnings.catch_warnings():  # an answer the fold's truth lacks is fine: recall is over the truth
            warnings.simplefilter("ignore", UserWarning)
            bal.append(float(balanced_accuracy_score(y[mask], pred)))
        acc.append(float(np.mean(pred == y[mask])))
    return {"groups": list(groups_names), "columns": len(extra), "cf": cf, "balanced_accuracy": bal, "accuracy": acc,
            "mean_balanced_accuracy": float(np.mean(bal)), "mean_accuracy": float(np.mean(acc)),
            "se": float(np.std(bal, ddof=1) / np.sqrt(len(bal))) if len(bal) > 1 else 0.0,
            "fit_s": time.perf_counter() - t0}


def pick(candidates: list[dict[str, Any]]) -> dict[str, Any]:
    """The one-standard-error rule: within one SE of the best mean balanced accuracy, the simplest."""
    best = max(candidates, key=lambda c: c["mean_balanced_accuracy"])
    close = [c for c in candidates if c["mean_balanced_accuracy"] >= best["mean_balanced_accuracy"] - best["se"]]
    return min(close, key=lambda c: (c["columns"], abs(c["cf"] - SEED_B_CF), c["cf"]))


def choose(X: np.ndarray, lanes: np.ndarray, y: np.ndarray, groups: np.ndarray, discrete: list[int],
           cats: dict[int, list[float]], jobs: int) -> dict[str, Any]:
    """Every candidate scored on held-out training games, and the choice (see the module docstring)."""
    from soccerdecide.parallel import ordered_map

    held = folds_of(groups)
    calls = [(score_candidate, (g, cf, X, lanes, y, held, discrete, cats)) for g in CANDIDATE_GROUPS
             for cf in CANDIDATE_CF]
    candidates = list(ordered_map(jobs, calls))
    chosen = pick(candidates)
    return {"folds": "training games" if len(np.unique(groups)) >= 2 else "the two halves of the training game",
            "held_out": len(held), "candidates": [{k: v for k, v in c.items() if k != "fit_s"} for c in candidates],
            "chosen": {"groups": chosen["groups"], "cf": chosen["cf"],
                       "attributes": list(extension_names(tuple(chosen["groups"])))},
            "rule": "highest mean balanced accuracy on held-out training games; within one SE of it the fewest "
                    "columns, then the CF nearest 25 %"}


def extension_matrix(X: np.ndarray, lanes: np.ndarray, extra: tuple[str, ...]) -> np.ndarray:
    """Seed B's 35 columns followed by the chosen lane columns."""
    return np.hstack([X, lanes[:, columns(extra)]])


def feature_names(base_names: list[str], extra: tuple[str, ...]) -> list[str]:
    return [*base_names, *extra]


def candidate_names() -> tuple[str, ...]:
    return LANE_ATTRIBUTE_NAMES


def model_stem(size: int, draw: int) -> str:
    return f"c45lanes_{size}_d{draw}"


def model_files(models: Path, size: int, draw: int) -> dict[str, Path]:
    return {v: models / f"{model_stem(size, draw)}_{v}.json" for v in ("pruned", "unpruned")}
