"""Fuzzy reasoning: single winner and weighted vote, with explicit reject semantics.

Spec `frbcs.md` §5. For a pattern x and rule q with weight w_q, the firing strength is
w_q * mu_q(x) (product of the memberships of its conditions).

* Single winner (seed A's choice): the class of the rule with the largest firing strength.
* Weighted vote: the class with the largest sum of firing strengths of its rules.

A pattern is REJECTED (code -1) when no rule fires (the largest value is 0) or when two classes
share the largest value (a tie between rules of the same class is harmless). What a classifier
does with a rejected pattern (its fallback) is decided by `FuzzyRuleClassifier`, not here.

`CompiledRules` turns a rule base into flat arrays once, so that the batch path (`decide`) and the
single-row fast path (`decide_one`) are a handful of numpy calls. Both paths and the weight
learning (`weights.py`) compute memberships in float32 and firing strengths in float64 with the
same operations in the same order, so a training decision made during learning is bit-for-bit
the decision `predict` makes afterwards (ties and rejects included).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from soccerdecide.learn.fuzzy.options import REASONING
from soccerdecide.learn.fuzzy.partitions import SET_HALFWIDTH, SET_PEAK, MinMaxScaling
from soccerdecide.learn.fuzzy.rules import RuleBase

REJECT = -1
_CHUNK = 4096
_MU_CHUNK = 32768
_F8 = np.dtype(np.float64)


@dataclass
class CompiledRules:
    """A rule base as flat arrays; rules sorted (stably) by consequent class."""

    feat: np.ndarray  # (U,) attribute of each used (attribute, set) condition
    lo: np.ndarray  # (U,) float64 training minimum of that attribute
    inv_span: np.ndarray  # (U,) float64 1/(max-min) (0 for constant attributes)
    peak: np.ndarray  # (U,) float32 peak of the set
    slope: np.ndarray  # (U,) float32 1/halfwidth = K-1
    cond: np.ndarray  # (R, L) indices into the used memberships; U means "don't care" (1.0)
    weights: np.ndarray  # (R,) float64
    classes: np.ndarray  # (R,) int64 consequent class codes
    order: np.ndarray  # (R,) position of each compiled rule in the original rule base
    starts: np.ndarray  # (P,) first rule of each class that has rules
    present: np.ndarray  # (P,) those classes
    n_classes: int
    reasoning: str
    scaling_min: np.ndarray  # (n,) float64 training minimum of every attribute
    scaling_inv: np.ndarray  # (n,) float64 1/(max-min) of every attribute

    @classmethod
    def build(cls, rules: RuleBase, scaling: MinMaxScaling, n_classes: int, reasoning: str) -> CompiledRules:
        if reasoning not in REASONING:
            raise ValueError(f"unknown reasoning {reasoning!r}; choose one of {', '.join(REASONING)}")
        order = np.argsort(rules.consequents, kind="stable")
        ante = rules.antecedents[order]
        rr, ff = np.nonzero(ante)
        pairs = sorted({(int(f), int(ante[r, f])) for r, f in zip(rr, ff, strict=True)})
        index = {p: k for k, p in enumerate(pairs)}
        n_used = len(pairs)
        max_len = max(1, int((ante > 0).sum(axis=1).max())) if len(ante) else 1
        cond = np.full((len(ante), max_len), n_used, dtype=np.int64)
        for r in range(len(ante)):
            fs = np.flatnonzero(ante[r])
            for k, f in enumerate(fs):
                cond[r, k] = index[(int(f), int(ante[r, f]))]
        feat = np.array([p[0] for p in pairs], dtype=np.int64)
        sets = np.array([p[1] for p in pairs], dtype=np.int64)
        classes = rules.consequents[order].astype(np.int64)
        present, starts = np.unique(classes, return_index=True)
        return cls(feat=feat, lo=scaling.data_min[feat].astype(np.float64),
                   inv_span=scaling.inverse_span[feat].astype(np.float64),
                   peak=SET_PEAK[sets].astype(np.float32), slope=(1.0 / SET_HALFWIDTH[sets]).astype(np.float32),
                   cond=cond, weights=rules.weights[order].astype(np.float64), classes=classes, order=order,
                   starts=starts.astype(np.int64), present=present.astype(np.int64), n_classes=int(n_classes),
                   reasoning=reasoning, scaling_min=scaling.data_min.astype(np.float64),
                   scaling_inv=scaling.inverse_span.astype(np.float64))

    def __post_init__(self) -> None:
        from soccerdecide.learn.fuzzy import _kernels

        self._attrs = np.unique(self.feat).astype(np.int64)
        self._pos = np.searchsorted(self._attrs, self.feat).astype(np.int64)
        self._lo = self.scaling_min[self._attrs].astype(np.float64)
        self._inv = self.scaling_inv[self._attrs].astype(np.float64)
        self._ends = np.append(self.starts[1:], self.n_rules).astype(np.int64)
        self._weighted = self.reasoning == "weighted_vote"
        self._out1 = np.empty(1, np.int64)
        self.use_numba = _kernels.available()
        # decide_one's kernel and arguments, fixed here: the arrays above have the exported types, so
        # the per-call type guard of `_aot` is skipped (only the row is checked, in decide_one)
        self._decide1 = _kernels.raw("decide_rows") if self.use_numba else None
        self._args1 = self._kernel_args() + (self._out1,)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_decide1"], state["_args1"]  # compiled code does not pickle: looked up again on load
        return state

    def __setstate__(self, state: dict) -> None:
        from soccerdecide.learn.fuzzy import _kernels

        self.__dict__.update(state)
        self.use_numba = bool(self.use_numba) and _kernels.available()
        self._decide1 = _kernels.raw("decide_rows") if self.use_numba else None
        self._args1 = self._kernel_args() + (self._out1,)

    def _kernel_args(self) -> tuple:
        return (self._attrs, self._pos, self._lo, self._inv, self.peak, self.slope, self.cond, self.weights,
                self.starts, self._ends, self.present, self.n_classes, self._weighted)

    @property
    def n_rules(self) -> int:
        return int(self.classes.shape[0])

    # ---- memberships and activations (shared with weight learning) ---------------------------
    def memberships(self, X: np.ndarray) -> np.ndarray:
        """Memberships (U+1, m) float32 of raw rows in the used conditions; the last row is 1."""
        attrs = np.unique(self.feat)
        pos = np.searchsorted(attrs, self.feat)
        lo = self.scaling_min[attrs]
        inv = self.scaling_inv[attrs]
        Z = np.ascontiguousarray(((X[:, attrs] - lo) * inv).T)  # (attributes used, m) float64
        np.clip(Z, 0.0, 1.0, out=Z)
        Z32 = Z.astype(np.float32)
        mu = np.empty((self.feat.shape[0] + 1, X.shape[0]), np.float32)
        body = mu[:-1]
        np.take(Z32, pos, axis=0, out=body)
        body -= self.peak[:, None]
        np.abs(body, out=body)
        body *= self.slope[:, None]
        np.subtract(np.float32(1.0), body, out=body)
        np.maximum(body, np.float32(0.0), out=body)
        mu[-1] = 1.0
        return mu

    def memberships_into(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """`memberships` of validated raw rows X (m, n) written to `out` (U+1, m) float32 (one compiled
        pass when the kernels are compiled, else by numpy in chunks); returns `out`."""
        if self.use_numba:
            from soccerdecide.learn.fuzzy import _kernels

            _kernels.memberships_rows(np.ascontiguousarray(X, dtype=np.float64), self._attrs, self._pos, self._lo,
                                      self._inv, self.peak, self.slope, out)
            return out
        for a in range(0, X.shape[0], _MU_CHUNK):
            b = min(X.shape[0], a + _MU_CHUNK)
            out[:, a:b] = self.memberships(X[a:b])
        return out

    def activations(self, X: np.ndarray) -> np.ndarray:
        """Compatibility mu_q(x) (R, m) float32 of raw rows with every rule (weights not applied)."""
        mu = self.memberships(X)
        act = mu[self.cond[:, 0]]
        for k in range(1, self.cond.shape[1]):
            act *= mu[self.cond[:, k]]
        return act

    # ---- decisions ----------------------------------------------------------------------------
    def class_values(self, strengths: np.ndarray) -> np.ndarray:
        """Per-class value (M, m) from firing strengths (R, m): best rule (SW) or sum (WV)."""
        out = np.zeros((self.n_classes, strengths.shape[1]))
        if self.n_rules == 0:
            return out
        if self.reasoning == "single_winner":
            out[self.present] = np.maximum.reduceat(strengths, self.starts, axis=0)
        else:
            ends = list(self.starts[1:]) + [self.n_rules]
            for c, a, b in zip(self.present, self.starts, ends, strict=True):
                out[c] = sequential_sum(strengths[a:b])
        return out

    def decide_values(self, X: np.ndarray, want_values: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """Class codes (-1 = reject) and per-class values (m, M) for validated raw rows (m, n)."""
        m = X.shape[0]
        codes = np.empty(m, dtype=np.int64)
        values = np.empty((m, self.n_classes)) if want_values else None
        for a in range(0, m, _CHUNK):
            b = min(m, a + _CHUNK)
            strengths = self.activations(X[a:b]).astype(np.float64)
            strengths *= self.weights[:, None]
            v = self.class_values(strengths)
            codes[a:b] = decide_from_values(v, axis=0)
            if values is not None:
                values[a:b] = v.T
        return codes, values

    def decide(self, X: np.ndarray) -> np.ndarray:
        """Class codes (-1 = reject) for validated raw rows (m, n) float64.

        With numba installed this is one compiled loop over the rows (`_kernels.decide_rows`,
        the same arithmetic); otherwise the numpy path of `decide_values`.
        """
        if self.use_numba and self.n_rules:
            from soccerdecide.learn.fuzzy import _kernels

            out = np.empty(X.shape[0], np.int64)
            kernel = _kernels.parallel_kernel() if X.shape[0] >= 16384 else None
            (kernel or _kernels.decide_rows)(np.ascontiguousarray(X, dtype=np.float64), *self._kernel_args(), out)
            return out
        return self.decide_values(X, want_values=False)[0]

    def decide_one(self, x: np.ndarray) -> int:
        """Fast path for one already validated raw row (n,) float64: class code or -1 (reject).

        Same arithmetic as `decide`, without input checks or chunking (the decision engine's
        per-cycle call).
        """
        if self.n_rules == 0:
            return REJECT
        if self.use_numba:
            if x.dtype is _F8 and x.flags.c_contiguous:
                self._decide1(x.reshape(1, -1), *self._args1)
            else:
                from soccerdecide.learn.fuzzy import _kernels

                _kernels.decide_rows(x.reshape(1, -1), *self._args1)
            return int(self._out1[0])
        z = (x[self.feat] - self.lo) * self.inv_span
        np.clip(z, 0.0, 1.0, out=z)
        z32 = z.astype(np.float32)
        z32 -= self.peak
        np.abs(z32, out=z32)
        z32 *= self.slope
        mu = np.empty(z32.shape[0] + 1, np.float32)
        np.subtract(np.float32(1.0), z32, out=mu[:-1])
        np.maximum(mu, np.float32(0.0), out=mu)
        mu[-1] = 1.0
        act = mu[self.cond[:, 0]]
        for k in range(1, self.cond.shape[1]):
            act *= mu[self.cond[:, k]]
        strengths = act.astype(np.float64)
        strengths *= self.weights
        if self.reasoning == "single_winner":
            vals = np.maximum.reduceat(strengths, self.starts)
        else:
            s = strengths.tolist()
            ends = self.starts.tolist()[1:] + [self.n_rules]
            vals = []
            for a, b in zip(self.starts.tolist(), ends, strict=True):
                acc = 0.0
                for v in s[a:b]:
                    acc += v
                vals.append(acc)
            vals = np.array(vals)
        k = int(vals.argmax())
        best = vals[k]
        if best <= 0.0 or int((vals == best).sum()) > 1:
            return REJECT
        return int(self.present[k])


def sequential_sum(rows: np.ndarray) -> np.ndarray:
    """Sum of the rows of a (k, m) array added one after another (fixed order, so learning and
    prediction get identical sums); zeros when k == 0."""
    acc = np.zeros(rows.shape[1])
    for r in rows:
        acc += r
    return acc


def decide_from_values(values: np.ndarray, axis: int = 1) -> np.ndarray:
    """Winner class per row of per-class values (m, M) (or (M, m) with axis=0); -1 when the best
    value is 0 or shared by two classes."""
    if values.shape[axis] == 0:
        return np.full(values.shape[1 - axis], REJECT, dtype=np.int64)
    best = values.max(axis=axis)
    codes = values.argmax(axis=axis).astype(np.int64)
    tie = (values == np.expand_dims(best, axis)).sum(axis=axis) > 1
    codes[(best <= 0.0) | tie] = REJECT
    return codes
