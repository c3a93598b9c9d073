"""Rule-weight learning with critical patterns (Zolghadri Jahromi & Taheri 2008; seed A "Rule Weighting").

Spec `frbcs.md` §6.2. Fix every weight except w_i (rule i, class h). As w_i goes from 0 to infinity
a training pattern can only switch once, between its decision at w_i = 0 and class h. Patterns whose
correctness differs between the two ends are the rule's CRITICAL patterns; each has a SCORE, the
weight at which it switches:

* single winner: score = (best firing strength among the other rules) / mu_i(x)      (seed Formula 6-7)
* weighted vote: score = (best other class sum - own class sum without rule i) / mu_i(x)   (Formula 8-10)

The candidates are 0, the midpoints of consecutive sorted scores and max(score) + eps; the one
that classifies the most critical patterns correctly wins (ties: the smallest, so deletion when
it is no worse). A rule without critical patterns gets weight 0. Rules are visited in order
(coordinate ascent, each visit sees the latest weights) for several passes (default 3, as seed A);
a visit never lowers training accuracy.

Efficiency (spec §6.2 notes): single winner keeps, per pattern and class, the best firing strength,
its rule and the second best, so a visit costs O(|patterns the rule fires on| * M) instead of
O(R * m); only patterns whose best or second best was the visited rule and went down are
recomputed from the class's rules. Weighted vote keeps per-class sums, recomputed on the rule's
patterns in a fixed order (so they equal the sums `predict` computes, bit for bit). The hot loops
run as numba kernels (`_kernels.py`); the numpy code here is the reference (`use_numba=False`).
Written by hand: no library implements this weight-learning method.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Relative margin above the largest score for the "max + eps" candidate.
EPS_REL = 1e-6


def best_threshold(pos_scores: np.ndarray, neg_scores: np.ndarray, eps_rel: float = EPS_REL,
                   pos_weights: np.ndarray | None = None, neg_weights: np.ndarray | None = None):
    """The weight that classifies the most critical patterns correctly, and that count.

    pos_scores: scores of critical patterns of the rule's class (correct once w > score);
    neg_scores: scores of critical patterns of other classes (correct while w < score).
    Candidates: 0, midpoints of consecutive distinct sorted scores, max + eps (eps relative to max,
    or 1 when every score is 0). Ties go to the smallest candidate. With pattern weights the
    count is the weight of the patterns classified correctly (an int without weights).
    """
    pos_scores = np.asarray(pos_scores, dtype=np.float64)
    neg_scores = np.asarray(neg_scores, dtype=np.float64)
    po, no = np.argsort(pos_scores, kind="stable"), np.argsort(neg_scores, kind="stable")
    pos, neg = pos_scores[po], neg_scores[no]
    all_s = np.unique(np.concatenate([pos, neg]))
    if all_s.size == 0:
        return 0.0, 0
    s_max = float(all_s[-1])
    top = s_max * (1.0 + eps_rel) if s_max > 0 else 1.0
    cands = np.concatenate([[0.0], (all_s[:-1] + all_s[1:]) / 2.0, [top]])
    lo_pos = np.searchsorted(pos, cands, side="left")
    hi_neg = np.searchsorted(neg, cands, side="right")
    if pos_weights is None and neg_weights is None:
        gain = lo_pos + (neg.size - hi_neg)
        j = int(np.argmax(gain))
        return float(cands[j]), int(gain[j])
    pw = np.ones(pos.size) if pos_weights is None else np.asarray(pos_weights, dtype=np.float64)[po]
    nw = np.ones(neg.size) if neg_weights is None else np.asarray(neg_weights, dtype=np.float64)[no]
    cp = np.concatenate([[0.0], np.cumsum(pw)])
    cn = np.concatenate([[0.0], np.cumsum(nw)])
    gain = cp[lo_pos] + (cn[-1] - cn[hi_neg])
    j = int(np.argmax(gain))
    return float(cands[j]), float(gain[j])


@dataclass
class PassReport:
    """What one pass over the rules did."""

    changed: int
    removed: int  # rules whose weight is 0 after the pass
    train_correct: int


@dataclass
class WeightLearner:
    """Coordinate-ascent weight learning over a fixed rule base.

    mu: (U+1, m) float32 memberships of the m training patterns in the U used conditions (the
    last row is all ones, for "don't care"); cond: (R, L) rows of mu whose product is a rule's
    compatibility (as `CompiledRules`); classes: (R,) consequent codes, sorted ascending (rules of
    one class contiguous); y: (m,) training class codes; weights: (R,) initial weights (copied).
    `WeightLearner.from_dense` takes a ready (R, m) compatibility matrix instead.
    """

    mu: np.ndarray
    cond: np.ndarray
    classes: np.ndarray
    y: np.ndarray
    n_classes: int
    weights: np.ndarray
    reasoning: str = "single_winner"
    pattern_weights: np.ndarray | None = None  # (m,) weight of each training pattern; None = 1 each
    eps_rel: float = EPS_REL
    use_numba: bool | None = None  # None: the compiled kernels when they can be had (`_kernels.available`)
    history: list[PassReport] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.weights = np.array(self.weights, dtype=np.float64)
        self.mu = np.ascontiguousarray(self.mu, dtype=np.float32)
        self.cond = np.ascontiguousarray(self.cond, dtype=np.int64)
        self.y = np.ascontiguousarray(self.y, dtype=np.int64)
        if np.any(np.diff(self.classes) < 0):
            raise ValueError("rules must be sorted by class for weight learning")
        if self.reasoning not in ("single_winner", "weighted_vote"):
            raise ValueError(f"unknown reasoning {self.reasoning!r}")
        self.m = int(self.y.shape[0])
        from soccerdecide.learn.fuzzy import _kernels

        if self.use_numba is None:
            numba_on = _kernels.available()
        else:  # asked for: compiled when it can be had, else the same kernels run as plain Python
            numba_on = bool(self.use_numba)
            if numba_on:
                _kernels.available()
        self._fast = self.reasoning == "single_winner" and numba_on
        self._fast_wv = self.reasoning == "weighted_vote" and numba_on
        if self._fast or self._fast_wv:
            self._buf = _kernels.empty_buffers(self.m)
            self._P = np.empty(self.m, np.int64)
            self._own = np.empty(self.m, np.float64)
        if self._fast:
            # where each membership row is > 0, and per rule its condition with the fewest such
            # patterns: a visit looks at the patterns the rule can fire on, not at all m of them
            self._nz_start, self._nz_idx = _kernels.nonzero_lists(self.mu)
            nnz = np.diff(self._nz_start)
            self._lead = np.argmin(nnz[self.cond], axis=1).astype(np.int64) if self.cond.size else \
                np.zeros(len(self.cond), np.int64)
            self._lead_nnz = nnz[self.cond[np.arange(len(self.cond)), self._lead]] if self.cond.size else \
                np.zeros(len(self.cond), np.int64)
            # every rule's firing list once (rule-major for visits, pattern-major per class for the
            # best/second-best recomputations); a weight change leaves them valid
            (self._fire_start, self._fire_idx, self._fire_u, self._pat_start, self._pat_rule,
             self._pat_u) = _kernels.firing_lists(self.mu, self.cond, self._lead, self._nz_start, self._nz_idx,
                                                  np.ascontiguousarray(self.classes, dtype=np.int64),
                                                  int(self.n_classes))
            del self._nz_start, self._nz_idx
        self.span: dict[int, tuple[int, int]] = {}
        for c in np.unique(self.classes):
            idx = np.flatnonzero(self.classes == c)
            self.span[int(c)] = (int(idx[0]), int(idx[-1]) + 1)
        self._init_state()

    @classmethod
    def from_dense(cls, act: np.ndarray, classes: np.ndarray, y: np.ndarray, n_classes: int,
                   weights: np.ndarray, reasoning: str = "single_winner", **kw) -> WeightLearner:
        """From a (R, m) compatibility matrix: each rule is one "condition", its own row."""
        R = act.shape[0]
        mu = np.vstack([np.asarray(act, np.float32), np.ones((1, act.shape[1]), np.float32)])
        return cls(mu, np.arange(R)[:, None], classes, y, n_classes, weights, reasoning, **kw)

    # ---- compatibilities (same float32 products as CompiledRules.activations) -----------------
    def block(self, a: int, b: int, cols: np.ndarray) -> np.ndarray:
        """Compatibilities (b-a, len(cols)) float32 of rules a..b-1 at patterns cols."""
        out = self.mu[self.cond[a:b, 0][:, None], cols[None, :]]
        for k in range(1, self.cond.shape[1]):
            out *= self.mu[self.cond[a:b, k][:, None], cols[None, :]]
        return out

    def fire(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Patterns where rule i fires (mu > 0) and its compatibility there (float64)."""
        act = self.mu[self.cond[i, 0]].copy()
        for k in range(1, self.cond.shape[1]):
            act *= self.mu[self.cond[i, k]]
        P = np.flatnonzero(act > 0)
        return P, act[P].astype(np.float64)

    # ---- state -------------------------------------------------------------------------------
    def _strengths(self, a: int, b: int, cols: np.ndarray) -> np.ndarray:
        block = self.block(a, b, cols).astype(np.float64)
        block *= self.weights[a:b, None]
        return block

    def _top2(self, c: int, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        a, b = self.span[c]
        S = self._strengths(a, b, cols)
        am = S.argmax(axis=0)
        ar = np.arange(S.shape[1])
        a1 = S[am, ar]
        if b - a > 1:
            S[am, ar] = -1.0
            a2 = np.maximum(S.max(axis=0), 0.0)
        else:
            a2 = np.zeros_like(a1)
        return a1, a + am, a2

    def _top2_fast(self, c: int, cols: np.ndarray) -> None:
        """`_top2` for class c at `cols` from the pattern-major firing lists (`sw_top2_lists`)."""
        from soccerdecide.learn.fuzzy._kernels import sw_top2_lists

        a, b = self.span[c]
        on = np.flatnonzero(self.weights[a:b] != 0.0)
        first = a + int(on[0]) if on.size else -1
        sw_top2_lists(self._pat_start, self._pat_rule, self._pat_u, self.weights, first,
                      np.ascontiguousarray(cols, dtype=np.int64), self.a1, self.r1, self.a2, self.g1, self.gc,
                      self.gtie, c)

    def _class_sum(self, c: int, cols: np.ndarray, skip: int = -1) -> np.ndarray:
        a, b = self.span[c]
        block = self.block(a, b, cols)
        acc = np.zeros(block.shape[1])
        for k in range(b - a):
            if a + k == skip:
                continue
            acc += block[k].astype(np.float64) * self.weights[a + k]
        return acc

    def _init_state(self) -> None:
        m, M = self.m, self.n_classes
        if self.reasoning == "single_winner":
            # per class (rows) and pattern (columns): best strength, its rule, second best;
            # and per pattern the overall best class value, its class and whether classes tie
            self.a1 = np.zeros((M, m))
            self.a2 = np.zeros((M, m))
            self.r1 = np.full((M, m), -1, dtype=np.int64)
            self.g1 = np.zeros(m)
            self.gc = np.zeros(m, dtype=np.int64)
            self.gtie = np.ones(m, dtype=np.bool_)
            for c in self.span:
                if self._fast:
                    self._top2_fast(c, np.arange(m))
                    continue
                for lo in range(0, m, 65536):
                    cols = np.arange(lo, min(m, lo + 65536))
                    self.a1[c, cols], self.r1[c, cols], self.a2[c, cols] = self._top2(c, cols)
        else:
            self.S = np.zeros((m, M))
            for c in self.span:
                for lo in range(0, m, 65536):
                    cols = np.arange(lo, min(m, lo + 65536))
                    self.S[cols, c] = self._class_sum(c, cols)

    def values(self) -> np.ndarray:
        """Current per-class values (m, M): best firing strength (SW) or class sum (WV)."""
        return self.a1.T.copy() if self.reasoning == "single_winner" else self.S.copy()

    def correct(self) -> np.ndarray:
        """Which training patterns the current weights classify correctly (rejects are errors)."""
        if self._fast:  # the kept overall best (g1, its class gc, ties gtie): decide_from_values' answer
            return (self.g1 > 0.0) & ~self.gtie & (self.gc == self.y)
        from soccerdecide.learn.fuzzy.reasoning import decide_from_values

        return decide_from_values(self.values()) == self.y

    # ---- one visit -----------------------------------------------------------------------------
    def critical(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Critical patterns of rule i: (pattern indices, scores, is-own-class mask, mu_i there)."""
        h = int(self.classes[i])
        if self._fast:
            from soccerdecide.learn.fuzzy._kernels import sw_critical

            idx, sc, own_b, uu = self._buf[:4]
            fire_idx, fire_u = self._fire(i)
            k = sw_critical(self.y, self.a1, self.r1, self.a2, self.g1, self.gc, self.gtie, i, h, fire_idx,
                            fire_u, fire_idx.shape[0], idx, sc, own_b, uu)
            return idx[:k].copy(), sc[:k].copy(), own_b[:k].copy(), uu[:k].copy()
        if self._fast_wv:
            from soccerdecide.learn.fuzzy._kernels import wv_critical

            idx, sc, own_b, uu, urow = self._buf[:5]
            k = wv_critical(self.mu, self.cond, i, self.y, self.S, self.weights, self._active(h), h, idx, sc,
                            own_b, uu, urow, self._P, self._own)
            self._urow_of = i
            return idx[:k].copy(), sc[:k].copy(), own_b[:k].copy(), uu[:k].copy()
        P, u = self.fire(i)
        yP = self.y[P]
        if self.reasoning == "single_winner":
            comp = self.a1[:, P].T.copy()
            mine = self.r1[h, P] == i
            comp[mine, h] = self.a2[h, P[mine]]
            B = comp.max(axis=1)
            c0 = comp.argmax(axis=1)
            tie = (comp == B[:, None]).sum(axis=1) > 1
            correct0 = (c0 == yP) & (B > 0) & ~tie
            num = B
        else:
            comp = self.S[P]
            if self.weights[i] != 0.0:
                comp[:, h] = self._class_sum(h, P, skip=i)
            best = comp.max(axis=1)
            c0 = comp.argmax(axis=1)
            tie = (comp == best[:, None]).sum(axis=1) > 1
            correct0 = (c0 == yP) & (best > 0) & ~tie
            others = comp.copy()
            others[:, h] = -np.inf
            num = np.maximum(others.max(axis=1), 0.0) - comp[:, h] if self.n_classes > 1 else -comp[:, h]
        own = yP == h
        crit = correct0 != own
        scores = np.maximum(num[crit], 0.0) / u[crit]
        return P[crit], scores, own[crit], u[crit]

    def visit(self, i: int) -> bool:
        """Learn the weight of rule i given all others; True when it changed."""
        idx, scores, own, _ = self.critical(i)
        if not scores.size:
            new = 0.0
        elif self.pattern_weights is None and self._fast:
            from soccerdecide.learn.fuzzy._kernels import best_threshold_counts

            new, _ = best_threshold_counts(scores, own, self.eps_rel)
        elif self.pattern_weights is None:
            new, _ = best_threshold(scores[own], scores[~own], self.eps_rel)
        else:
            pw = self.pattern_weights[idx]
            new, _ = best_threshold(scores[own], scores[~own], self.eps_rel, pw[own], pw[~own])
        old = float(self.weights[i])
        if new == old:
            return False
        if self.reasoning != "weighted_vote":
            self._set_weight(i, old, new)
            return True
        # weighted vote: a score is a difference of class sums, so near a tie the switch it promises can
        # be lost to rounding (own sum + w * mu rounds back onto the other class's sum: a tie, a reject).
        # Only the critical patterns can change (a class sum is monotone in w, rounding included); where
        # the new weight classifies fewer of them correctly than the old one, the old weight stays (a
        # visit never lowers accuracy).
        before = self._correct_weight_at(idx)
        self._set_weight(i, old, new)
        if self._correct_weight_at(idx) < before:
            self._set_weight(i, new, old)  # the class sums are a function of the weights: restored exactly
            return False
        return True

    def _correct_weight_at(self, P: np.ndarray) -> float:
        """How much of patterns P the current weighted-vote sums classify correctly (pattern weights)."""
        from soccerdecide.learn.fuzzy.reasoning import decide_from_values

        ok = decide_from_values(self.S[P]) == self.y[P]
        return float(ok.sum()) if self.pattern_weights is None else float(self.pattern_weights[P][ok].sum())

    def _fire(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Where rule i fires (ascending) and its compatibility there (`_kernels.firing_lists`)."""
        lo, hi = int(self._fire_start[i]), int(self._fire_start[i + 1])
        return self._fire_idx[lo:hi], self._fire_u[lo:hi]

    def _active(self, c: int) -> np.ndarray:
        a, b = self.span[c]
        return a + np.flatnonzero(self.weights[a:b] != 0.0)

    def _set_weight(self, i: int, old: float, new: float) -> None:
        h = int(self.classes[i])
        self.weights[i] = new
        if self._fast_wv:
            from soccerdecide.learn.fuzzy._kernels import _rule_row, wv_update

            urow = self._buf[4]
            if getattr(self, "_urow_of", None) != i:
                _rule_row(self.mu, self.cond, i, urow)
                self._urow_of = i
            wv_update(self.mu, self.cond, i, h, self.S, self.weights, self._active(h), urow, self._P, self._own)
            return
        if self._fast:
            from soccerdecide.learn.fuzzy._kernels import sw_update

            hard_buf = self._buf[0]
            fire_idx, fire_u = self._fire(i)
            nh = sw_update(i, h, old, new, self.a1, self.r1, self.a2, self.g1, self.gc, self.gtie, hard_buf,
                           fire_idx, fire_u, fire_idx.shape[0])
            if nh:
                self._top2_fast(h, hard_buf[:nh].copy())
            return
        P, u = self.fire(i)
        if self.reasoning == "weighted_vote":
            self.S[P, h] = self._class_sum(h, P)
            return
        v, ov = new * u, old * u
        a1, r1, a2 = self.a1[h, P], self.r1[h, P], self.a2[h, P]
        top = r1 == i
        hard = top & (v < a2)
        keep_top = top & ~hard
        a1[keep_top] = v[keep_top]
        rest = ~top
        promote = rest & (v > a1)
        a2[promote] = a1[promote]
        a1[promote] = v[promote]
        r1[promote] = i
        second = rest & ~promote & (v > a2)
        a2[second] = v[second]
        hard |= rest & ~promote & ~second & (ov == a2) & (v < ov)
        self.a1[h, P], self.r1[h, P], self.a2[h, P] = a1, r1, a2
        if hard.any():
            Ph = P[hard]
            self.a1[h, Ph], self.r1[h, Ph], self.a2[h, Ph] = self._top2(h, Ph)

    # ---- passes -------------------------------------------------------------------------------
    def run_pass(self) -> PassReport:
        if self._fast and self.pattern_weights is None:
            changed = self._run_pass_fast()
        else:
            changed = sum(self.visit(i) for i in range(len(self.weights)))
        report = PassReport(changed=int(changed), removed=int((self.weights == 0).sum()),
                            train_correct=int(self.correct().sum()))
        self.history.append(report)
        return report

    def _run_pass_fast(self) -> int:
        """`visit` for every rule in order, in one compiled call (`_kernels.sw_pass`): the same steps."""
        from soccerdecide.learn.fuzzy import _kernels

        if not hasattr(self, "_spans"):
            start = np.zeros(self.n_classes, np.int64)
            end = np.zeros(self.n_classes, np.int64)
            for c, (a, b) in self.span.items():
                start[c], end[c] = a, b
            self._spans = (np.ascontiguousarray(self.classes, dtype=np.int64), start, end)
            # the labels as bytes: the pass reads y at every firing pattern, 1/8 of the cache lines
            self._y_small = self.y.astype(np.int8) if self.n_classes <= 127 else self.y
        idx, sc, own_b, uu = self._buf[:4]
        return int(_kernels.sw_pass(self._y_small, self.a1, self.r1, self.a2, self.g1, self.gc, self.gtie, self.weights,
                                    *self._spans, self._fire_start, self._fire_idx, self._fire_u, self._pat_start,
                                    self._pat_rule, self._pat_u, float(self.eps_rel), idx, sc, own_b, uu,
                                    self._buf[5]))

    def run(self, passes: int) -> np.ndarray:
        """Up to `passes` passes, stopping early when a pass changes no weight; returns the weights."""
        for _ in range(passes):
            if self.run_pass().changed == 0:
                break
        return self.weights.copy()
