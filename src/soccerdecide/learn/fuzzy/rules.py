"""Heuristic rule generation: candidate antecedents, consequents, rule weights, criteria, selection.

Seed A (Formulas 2-5) and spec `frbcs.md` §3-§4: enumerate every antecedent with 1..L conditions
(each condition one of the 14 sets on one attribute, the others "don't care"), compute the
compatibility of every training pattern with the product t-norm, sum it per class (beta_h), take
the consequent with the largest confidence c_h = beta_h / beta (no rule on a tie), give the rule a
heuristic weight (CF_I..CF_IV or none), rank the rules by a criterion (support, confidence, product
or the seed's e(R)) and keep the best Q per class.

Vectorised as the spec suggests: per class h, the normalised rows become a matrix V_h of
memberships (m_h, n*14); its column sums are beta for all length-1 rules and the Gram matrix
V_h^T V_h holds beta for every length-2 rule (one BLAS call for all attribute pairs). Length-3
rules multiply each pair's columns and contract with V_h again. Written by hand: no library
implements Ishibuchi-style heuristic rule generation.

Generation order (also the tie-breaking order of the selection): shorter rules first, then by
attribute indices, then by set indices, all ascending.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from soccerdecide.learn.fuzzy.options import CRITERIA, RULE_WEIGHTS
from soccerdecide.learn.fuzzy.partitions import N_SETS, SET_HALFWIDTH, SET_PEAK, membership_tensor

# Two classes whose beta differ by less than this fraction of beta are a tie (summation-order noise).
TIE_RTOL = 1e-12


@dataclass
class Candidates:
    """All generated antecedents with their per-class compatibility sums."""

    antecedents: np.ndarray  # (C, n) int8: 0 = don't care, 1..14 = fuzzy set index
    beta: np.ndarray  # (C, M) float64: sum of (weighted) compatibilities per class
    n_patterns: float  # number of patterns, or their total weight


@dataclass
class RuleBase:
    """A set of weighted rules; arrays are aligned by rule."""

    antecedents: np.ndarray  # (R, n) int8
    consequents: np.ndarray  # (R,) int64 class index
    weights: np.ndarray  # (R,) float64 (the heuristic CF, or the learned weight)
    confidence: np.ndarray  # (R,) confidence of the consequent class
    support: np.ndarray  # (R,) support of the consequent class
    criterion: np.ndarray  # (R,) value of the selection criterion

    def __len__(self) -> int:
        return int(self.consequents.shape[0])

    def subset(self, keep: np.ndarray) -> RuleBase:
        return RuleBase(self.antecedents[keep], self.consequents[keep], self.weights[keep],
                        self.confidence[keep], self.support[keep], self.criterion[keep])

    @property
    def lengths(self) -> np.ndarray:
        return (self.antecedents > 0).sum(axis=1)


def count_antecedents(n_features: int, max_length: int) -> int:
    """Seed A's Formula 2 generalised: sum over L = 1..max_length of C(n, L) * 14^L."""
    from math import comb

    return sum(comb(n_features, k) * N_SETS**k for k in range(1, max_length + 1))


def _antecedent_block(n: int, feats: tuple[int, ...]) -> np.ndarray:
    """All 14^len(feats) antecedents on the attributes `feats` (sets in ascending lexicographic order)."""
    k = len(feats)
    grid = np.indices((N_SETS,) * k).reshape(k, -1).T + 1  # (14^k, k), last attribute fastest
    block = np.zeros((grid.shape[0], n), dtype=np.int8)
    block[:, list(feats)] = grid
    return block


def generate_candidates(Z: np.ndarray, y: np.ndarray, n_classes: int, max_length: int,
                        usable: np.ndarray | None = None, weights: np.ndarray | None = None) -> Candidates:
    """Enumerate antecedents of length 1..max_length on the `usable` attributes and compute beta.

    Z: normalised training rows (m, n) in [0, 1]; y: class codes 0..M-1; weights: (m,) pattern
    weights (None = 1 each): beta sums weight x compatibility, and supports divide by the total weight.
    """
    Z = np.asarray(Z, dtype=np.float64)
    m, n = Z.shape
    feats = np.arange(n) if usable is None else np.flatnonzero(usable)
    nu = feats.size
    blocks: list[np.ndarray] = []
    total = float(m) if weights is None else float(np.sum(weights))
    if nu == 0 or max_length < 1:
        return Candidates(np.zeros((0, n), np.int8), np.zeros((0, n_classes)), total)

    groups = [tuple(g) for k in range(1, min(max_length, nu) + 1) for g in combinations(range(nu), k)]
    for g in groups:
        blocks.append(_antecedent_block(n, tuple(int(feats[i]) for i in g)))
    per_group = [np.zeros((N_SETS ** len(g), n_classes)) for g in groups]
    group_index = {g: i for i, g in enumerate(groups)}

    # The Gram matrices are small (n*14 square); one BLAS thread avoids oversubscription, which on a
    # busy 2-core machine made this step 5-10x slower. threadpoolctl comes with scikit-learn.
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        _accumulate(Z, y, n_classes, max_length, feats, per_group, group_index, weights)
    return Candidates(np.concatenate(blocks), np.concatenate(per_group), total)


def _accumulate(Z, y, n_classes, max_length, feats, per_group, group_index, weights=None) -> None:
    """Fill beta (per_group) class by class from the Gram matrices of the class's memberships.

    With pattern weights the right-hand factor of every product carries them (WV = w x V), so
    beta sums weight x compatibility.
    """
    nu = feats.size
    for h in range(n_classes):
        rows = np.ascontiguousarray(Z[y == h][:, feats])
        if rows.shape[0] == 0:
            continue
        V = _membership_matrix(rows)
        WV = V if weights is None else V * np.asarray(weights, dtype=np.float64)[y == h][:, None]
        ones = WV.sum(axis=0)
        for i in range(nu):
            per_group[group_index[(i,)]][:, h] = ones[i * N_SETS:(i + 1) * N_SETS]
        if max_length >= 2 and nu >= 2:
            G = V.T @ WV
            for i, j in combinations(range(nu), 2):
                per_group[group_index[(i, j)]][:, h] = G[i * N_SETS:(i + 1) * N_SETS,
                                                         j * N_SETS:(j + 1) * N_SETS].ravel()
        if max_length >= 3 and nu >= 3:
            for i, j in combinations(range(nu), 2):
                if j + 1 >= nu:
                    continue
                W = (V[:, i * N_SETS:(i + 1) * N_SETS, None] * V[:, None, j * N_SETS:(j + 1) * N_SETS])
                prod = W.reshape(rows.shape[0], N_SETS * N_SETS).T @ WV[:, (j + 1) * N_SETS:]
                for kk, k in enumerate(range(j + 1, nu)):
                    per_group[group_index[(i, j, k)]][:, h] = prod[:, kk * N_SETS:(kk + 1) * N_SETS].ravel()


def _membership_matrix(rows: np.ndarray) -> np.ndarray:
    """`membership_tensor(rows)` as (m, n*14) float64: one compiled pass when the kernels are compiled
    (`_kernels.triangles`, the same operations), else numpy's."""
    from soccerdecide.learn.fuzzy import _kernels

    if _kernels.available():
        out = np.empty((rows.shape[0], rows.shape[1] * N_SETS))
        _kernels.triangles(np.ascontiguousarray(rows, dtype=np.float64), SET_PEAK[1:].copy(),
                           1.0 / SET_HALFWIDTH[1:], out)
        return out
    return membership_tensor(rows).reshape(rows.shape[0], rows.shape[1] * N_SETS)


def consequents_and_confidence(beta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Consequent class (argmax confidence), the confidences (C, M) and a validity mask.

    A candidate is invalid when no pattern is compatible (beta = 0) or when two classes share the
    largest confidence (no rule, as in MoFGBML; spec §3).
    """
    total = beta.sum(axis=1)
    valid = total > 0
    conf = np.divide(beta, total[:, None], out=np.zeros_like(beta), where=valid[:, None])
    cons = np.argmax(beta, axis=1)
    top = beta[np.arange(beta.shape[0]), cons]
    near = beta >= (top - TIE_RTOL * total)[:, None]
    valid &= near.sum(axis=1) == 1
    return cons, conf, valid


def heuristic_weights(conf: np.ndarray, cons: np.ndarray, method: str) -> np.ndarray:
    """Rule weight from the confidences (spec §3): CF_I = c_h, CF_II = c_h - mean of the others,
    CF_III = c_h - max of the others, CF_IV = c_h - sum of the others = 2 c_h - 1, none = 1."""
    n_rules, n_classes = conf.shape
    c_h = conf[np.arange(n_rules), cons]
    if method == "none":
        return np.ones(n_rules)
    if method == "CF_I":
        return c_h.copy()
    if method == "CF_II":
        return c_h - (1.0 - c_h) / (n_classes - 1)
    if method == "CF_III":
        others = conf.copy()
        others[np.arange(n_rules), cons] = -np.inf
        return c_h - others.max(axis=1)
    if method == "CF_IV":
        return 2.0 * c_h - 1.0
    raise ValueError(f"unknown rule weight {method!r}; choose one of {', '.join(RULE_WEIGHTS)}")


def criterion_values(beta: np.ndarray, cons: np.ndarray, n_patterns: float, criterion: str) -> np.ndarray:
    """Rule evaluation criterion (spec §4.2): support s_h, confidence c_h, product s_h*c_h, and the
    seed's e(R) = sum of mu over the consequent class minus the sum over the others, divided by m."""
    idx = np.arange(beta.shape[0])
    b_h = beta[idx, cons]
    total = beta.sum(axis=1)
    if criterion == "e":
        return (2.0 * b_h - total) / n_patterns
    if criterion == "support":
        return b_h / n_patterns
    safe = np.where(total > 0, total, 1.0)
    if criterion == "confidence":
        return b_h / safe
    if criterion == "product":
        return (b_h / n_patterns) * (b_h / safe)
    raise ValueError(f"unknown criterion {criterion!r}; choose one of {', '.join(CRITERIA)}")


def select_rules(cand: Candidates, *, rules_per_class: int, rule_weight: str, criterion: str,
                 min_support: float = 0.0, min_confidence: float = 0.0) -> RuleBase:
    """Keep the best `rules_per_class` rules of every class (spec §4.3).

    Rules need a unique consequent, a positive heuristic weight (except with rule_weight="none"),
    support >= min_support and confidence >= min_confidence. Ranking: criterion descending, ties by
    generation order (shorter rule first, then attributes and sets ascending). The result is
    ordered by class, then by rank.
    """
    beta = cand.beta
    n_classes = beta.shape[1]
    cons, conf, valid = consequents_and_confidence(beta)
    idx = np.arange(beta.shape[0])
    c_h = conf[idx, cons]
    s_h = beta[idx, cons] / cand.n_patterns
    cf = heuristic_weights(conf, cons, rule_weight)
    valid &= s_h >= min_support
    valid &= c_h >= min_confidence
    if rule_weight != "none":
        valid &= cf > 0
    crit = criterion_values(beta, cons, cand.n_patterns, criterion)
    chosen: list[np.ndarray] = []
    for h in range(n_classes):
        mine = np.flatnonzero(valid & (cons == h))
        order = np.lexsort((mine, -crit[mine]))
        chosen.append(mine[order[:rules_per_class]])
    keep = np.concatenate(chosen) if chosen else np.zeros(0, dtype=np.int64)
    return RuleBase(cand.antecedents[keep].copy(), cons[keep].astype(np.int64), cf[keep].astype(np.float64),
                    c_h[keep], s_h[keep], crit[keep])
