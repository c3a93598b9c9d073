"""Goal differences of seeded games: a mean with a confidence interval, and paired tests (scipy.stats).

One game decides nothing, so Table 4 plays every pairing on the same list of seeds and reports, per
team, the mean goal difference (goals for - goals against, per game) with a t confidence interval, a
one-sample t test and a Wilcoxon signed-rank test of "the mean / median difference is 0"; and, for
two teams that played the same opponent on the same seeds and sides, the paired comparison of their
goal differences seed by seed (`scipy.stats.ttest_rel` and its confidence interval, `wilcoxon` on
the differences). `verdict` reads a confidence interval as better / worse / no difference shown.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

CONFIDENCE = 0.95


def _wilcoxon_p(d: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p of `d` around 0 (zeros dropped; all zero: 1.0; n < 1: NaN)."""
    from scipy.stats import wilcoxon

    if d.size == 0:
        return float("nan")
    if not np.any(d != 0):
        return 1.0
    with warnings.catch_warnings():  # small samples: scipy warns that the normal approximation is rough
        warnings.simplefilter("ignore")
        return float(wilcoxon(d, zero_method="wilcox", alternative="two-sided").pvalue)


def mean_difference(d: Sequence[float], confidence: float = CONFIDENCE) -> dict[str, Any]:
    """Mean of `d` with its t interval, the one-sample t test and the Wilcoxon test of 0.

    With one value, or with no spread (every game the same difference), the interval and the t test are
    undefined (NaN): no spread in a handful of games says nothing about the next one.
    """
    from scipy.stats import ttest_1samp

    x = np.asarray(d, dtype=np.float64)
    n = int(x.size)
    nan = float("nan")
    out: dict[str, Any] = {"n": n, "mean": float(x.mean()) if n else nan, "sd": float(x.std(ddof=1)) if n > 1 else nan,
                           "ci": [nan, nan], "confidence": confidence, "t_p": nan, "wilcoxon_p": nan,
                           "positive": int((x > 0).sum()), "zero": int((x == 0).sum()), "negative": int((x < 0).sum())}
    if n < 2:
        return out
    if out["sd"] > 0.0:
        res = ttest_1samp(x, 0.0)
        ci = res.confidence_interval(confidence_level=confidence)
        out["ci"] = [float(ci.low), float(ci.high)]
        out["t_p"] = float(res.pvalue)
    out["wilcoxon_p"] = _wilcoxon_p(x)
    return out


def goal_differences(scores: Sequence[Sequence[int]]) -> np.ndarray:
    """Goals for - goals against per game, from (for, against) pairs."""
    s = np.asarray(scores, dtype=np.int64).reshape(-1, 2)
    return s[:, 0] - s[:, 1]


def team_summary(scores: Sequence[Sequence[int]], confidence: float = CONFIDENCE) -> dict[str, Any]:
    """Games, wins / draws / losses, goals and the mean goal difference with its interval and tests."""
    s = np.asarray(scores, dtype=np.int64).reshape(-1, 2)
    gd = s[:, 0] - s[:, 1]
    return {"games": int(len(s)), "wins": int((gd > 0).sum()), "draws": int((gd == 0).sum()),
            "losses": int((gd < 0).sum()), "goals_for": int(s[:, 0].sum()), "goals_against": int(s[:, 1].sum()),
            "goal_difference": mean_difference(gd, confidence)}


def paired_comparison(a_scores: Sequence[Sequence[int]], b_scores: Sequence[Sequence[int]],
                      confidence: float = CONFIDENCE) -> dict[str, Any]:
    """Team A's goal difference minus team B's, game by game (the same opponent, seeds and sides).

    The mean difference, its interval and p from the paired t test (`scipy.stats.ttest_rel`, which is
    the one-sample test of the differences), and the Wilcoxon signed-rank p of the differences.
    """
    a, b = goal_differences(a_scores), goal_differences(b_scores)
    if a.size != b.size:
        raise ValueError(f"a paired comparison needs the same games for both teams ({a.size} vs {b.size})")
    out = mean_difference(a - b, confidence)
    if a.size >= 2 and out["sd"] > 0.0:
        from scipy.stats import ttest_rel

        res = ttest_rel(a, b)
        ci = res.confidence_interval(confidence_level=confidence)
        out["ci"], out["t_p"] = [float(ci.low), float(ci.high)], float(res.pvalue)
    return out


def verdict(diff: dict[str, Any]) -> str:
    """'better' (interval above 0), 'worse' (below 0), 'no difference shown' (contains 0) or 'undecided' (no interval)."""
    lo, hi = diff["ci"]
    if math.isnan(lo) or math.isnan(hi):
        return "undecided"
    if lo > 0:
        return "better"
    if hi < 0:
        return "worse"
    return "no difference shown"
