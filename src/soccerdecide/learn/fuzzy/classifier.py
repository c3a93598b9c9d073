"""`FuzzyRuleClassifier`: seed A's fuzzy rule-based classification system as a scikit-learn estimator.

The steps, each in its own module (spec `frbcs.md`, seed A §II "Decision Model"):
fuzzification (`partitions.py`) -> rule generation and prescreening (`rules.py`) -> rule-weight
learning (`weights.py`) -> classification (`reasoning.py`); `export.py` prints, saves and plots.

Rejected patterns (no rule fires, or two classes tie) are explicit: `predict_with_reject` returns
-1 for them. `predict` replaces them by the fallback `reject_fallback` ("majority": the most
frequent training class; or any training label), `predict_proba` gives them the class prior (or
the fallback label's one-hot), and `score` is scikit-learn's accuracy of `predict`.
`score_strict` counts rejected patterns as errors (the convention of Ishibuchi's papers).

There is no `decision_function`: per-class values are available from `class_values`, but for
rejected rows their argmax is not the fallback that `predict` returns, which would break
scikit-learn's contract (argmax of decision_function == predict).
"""

from __future__ import annotations

import time
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from soccerdecide.errors import DataError
from soccerdecide.learn.case_weights import check_sample_weight, class_weight_factors
from soccerdecide.learn.constraints import InstanceOf, Interval, NoneValue, StrOptions, validate_params
from soccerdecide.learn.fuzzy.partitions import MinMaxScaling
from soccerdecide.learn.fuzzy.reasoning import REASONING, REJECT, CompiledRules
from soccerdecide.learn.fuzzy.rules import CRITERIA, RULE_WEIGHTS, RuleBase, generate_candidates, select_rules
from soccerdecide.learn.fuzzy.weights import WeightLearner


class FuzzyRuleClassifier(ClassifierMixin, BaseEstimator):
    """Fuzzy rule-based classifier with the 14 triangular sets + don't care (Ishibuchi style).

    Parameters
    ----------
    max_length : int, default 2
        Longest antecedent (number of non-don't-care conditions), 1..3; seed A uses 1 and 2.
    rules_per_class : int, default 100
        Q, the number of candidate rules kept per class before weight learning.
    criterion : {"e", "support", "confidence", "product"}, default "e"
        Rule evaluation criterion for the selection; "e" is seed A's e(R) (Formula 5).
    rule_weight : {"CF_II", "CF_I", "CF_III", "CF_IV", "none"}, default "CF_II"
        Heuristic rule weight (certainty factor); the starting point of weight learning.
    reasoning : {"single_winner", "weighted_vote"}, default "single_winner"
        Fuzzy reasoning method (seed A uses single winner).
    weight_passes : int, default 3
        Passes of critical-pattern weight learning (0 keeps the heuristic weights); rules whose
        learned weight is 0 are removed.
    min_support, min_confidence : float, default 0.0
        Optional thresholds a candidate rule must reach.
    reject_fallback : "majority" or a training label, default "majority"
        What `predict` answers for a rejected pattern.
    class_weight : None, "balanced" or dict {label: weight}, default None
        Multiplies the weights of each class's patterns (with `fit`'s `sample_weight`): a
        pattern's weight scales its compatibility in beta (so in support, confidence, the
        heuristic rule weights and e(R)) and its vote in weight learning. A training-time
        setting: model files do not store it.

    Attributes
    ----------
    classes_ : (M,) labels; n_features_in_ : int; scaling_ : MinMaxScaling (training min/max);
    rules_ : RuleBase (sorted by class); compiled_ : CompiledRules (the fast decision path);
    n_candidates_ : int, candidates generated; n_selected_ : int, rules kept before learning;
    class_counts_ : (M,) training patterns per class (their summed weights when weighted); weight_history_ : list of PassReport;
    fit_times_, fit_cpu_times_ : dicts of wall and CPU seconds per step.
    """

    _parameter_constraints: dict = {
        "max_length": [Interval(Integral, 1, 3, closed="both")],
        "rules_per_class": [Interval(Integral, 1, None, closed="left")],
        "criterion": [StrOptions(tuple(CRITERIA))],
        "rule_weight": [StrOptions(tuple(RULE_WEIGHTS))],
        "reasoning": [StrOptions(tuple(REASONING))],
        "weight_passes": [Interval(Integral, 0, None, closed="left")],
        "min_support": [Interval(Real, 0, 1, closed="both")],
        "min_confidence": [Interval(Real, 0, 1, closed="both")],
        "reject_fallback": "no_validation",
        "class_weight": [NoneValue(), StrOptions(("balanced",)), InstanceOf((dict,), "a dict {label: weight}")],
    }

    def __init__(self, max_length: int = 2, rules_per_class: int = 100, criterion: str = "e",
                 rule_weight: str = "CF_II", reasoning: str = "single_winner", weight_passes: int = 3,
                 min_support: float = 0.0, min_confidence: float = 0.0, reject_fallback="majority",
                 class_weight=None):
        self.max_length = max_length
        self.rules_per_class = rules_per_class
        self.criterion = criterion
        self.rule_weight = rule_weight
        self.reasoning = reasoning
        self.weight_passes = weight_passes
        self.min_support = min_support
        self.min_confidence = min_confidence
        self.reject_fallback = reject_fallback
        self.class_weight = class_weight

    # ---- validation ------------------------------------------------------------------------------
    def _validate_X(self, X, *, reset: bool, y="no_validation"):
        """scikit-learn's checks (shape, NaN/inf, n_features), re-raised as one-line `DataError`s."""
        try:
            return validate_data(self, X, y, reset=reset, dtype=np.float64)
        except ValueError as exc:
            raise DataError(_one_line(exc)) from None

    def fit(self, X, y, sample_weight=None) -> FuzzyRuleClassifier:
        """Learn the rule base from X (m, n) and labels y (m,).

        `sample_weight` (m,) non-negative: a weight of k counts a pattern k times (weight 0
        leaves it out), multiplied by `class_weight`.
        """
        validate_params(self)
        clock = _Clock()
        X, y = self._validate_X(X, reset=True, y=y)
        try:
            check_classification_targets(y)
        except ValueError as exc:
            raise DataError(_one_line(exc)) from None
        weights = None
        if sample_weight is not None:
            weights = check_sample_weight(sample_weight, X.shape[0])
            keep = weights > 0
            X, y, weights = X[keep], y[keep], weights[keep]
        self.classes_, codes = np.unique(y, return_inverse=True)
        codes = codes.astype(np.int64)
        n_classes = len(self.classes_)
        if n_classes < 2:
            among = "" if sample_weight is None else " among the rows with a non-zero weight"
            raise DataError(f"y holds one class only ({self.classes_[0]}){among}; a classifier needs at least 2 classes")
        if self.class_weight is not None:
            base = np.ones(len(codes)) if weights is None else weights
            weights = base * class_weight_factors(self.class_weight, self.classes_, codes, base)[codes]
            keep = weights > 0
            if keep.sum() < 2 or len(np.unique(codes[keep])) < 2:
                raise DataError("class_weight leaves fewer than 2 classes with a non-zero weight")
            X, codes, weights = X[keep], codes[keep], weights[keep]
        if weights is not None and np.all(weights == 1.0):
            weights = None  # unweighted: the exact arithmetic of the unweighted method
        if weights is None:
            self.class_counts_ = np.bincount(codes, minlength=n_classes)
        else:
            self.class_counts_ = np.bincount(codes, weights=weights, minlength=n_classes)
        self.fallback_code_ = self._fallback_code()
        clock.lap("validate")
        self.scaling_ = MinMaxScaling.fit(X)
        Z = self.scaling_.transform(X)
        clock.lap("normalise")
        cand = generate_candidates(Z, codes, n_classes, self.max_length, usable=~self.scaling_.constant,
                                   weights=weights)
        del Z
        self.n_candidates_ = int(cand.antecedents.shape[0])
        clock.lap("generate")
        base = select_rules(cand, rules_per_class=self.rules_per_class, rule_weight=self.rule_weight,
                            criterion=self.criterion, min_support=self.min_support,
                            min_confidence=self.min_confidence)
        del cand
        self.n_selected_ = len(base)
        clock.lap("select")

        self.weight_history_ = []
        if self.weight_passes > 0 and len(base):
            compiled = CompiledRules.build(base, self.scaling_, n_classes, self.reasoning)
            base = base.subset(compiled.order)  # compiled order: sorted by class, stable
            mu = compiled.memberships_into(X, np.empty((compiled.feat.shape[0] + 1, X.shape[0]), dtype=np.float32))
            clock.lap("memberships")
            learner = WeightLearner(mu, compiled.cond, compiled.classes, codes, n_classes, base.weights,
                                    self.reasoning, pattern_weights=weights)
            weights = learner.run(self.weight_passes)
            del mu, learner.mu
            self.weight_history_ = learner.history
            base.weights = weights
            base = base.subset(weights > 0)
            clock.lap("learn_weights")
        self._set_rules(base)
        clock.lap("compile")
        self.fit_times_ = clock.wall
        self.fit_cpu_times_ = clock.cpu
        return self

    def _fallback_code(self) -> int:
        if isinstance(self.reject_fallback, str) and self.reject_fallback == "majority":
            return int(np.argmax(self.class_counts_))
        hits = np.flatnonzero(self.classes_ == self.reject_fallback)
        if hits.size == 0:
            raise DataError(f"reject_fallback {self.reject_fallback!r} is neither 'majority' nor a training "
                            f"label ({', '.join(map(str, self.classes_))})")
        return int(hits[0])

    def _set_rules(self, rules: RuleBase) -> None:
        """Install a rule base (sorted by class) and build its fast decision path."""
        self.rules_ = rules.subset(np.argsort(rules.consequents, kind="stable"))
        self.compiled_ = CompiledRules.build(self.rules_, self.scaling_, len(self.classes_), self.reasoning)
        labels = list(self.classes_)
        self._code_to_label = labels + [labels[self.fallback_code_]]  # index -1 = fallback

    # ---- prediction -------------------------------------------------------------------------------
    def predict_with_reject(self, X) -> np.ndarray:
        """Class codes (indices into classes_) per row; -1 where the pattern is rejected."""
        check_is_fitted(self)
        X = self._validate_X(X, reset=False)
        return self.compiled_.decide(X)

    def predict(self, X) -> np.ndarray:
        """Labels; rejected patterns get the `reject_fallback` label."""
        codes = self.predict_with_reject(X)
        codes[codes == REJECT] = self.fallback_code_
        return self.classes_[codes]

    def class_values(self, X) -> np.ndarray:
        """Per-class values (m, M): best firing strength (single winner) or sum of strengths (vote)."""
        check_is_fitted(self)
        X = self._validate_X(X, reset=False)
        return self.compiled_.decide_values(X)[1]

    def predict_proba(self, X) -> np.ndarray:
        """Single winner: one-hot of the winning rule's class; weighted vote: normalised class sums.

        Rejected rows get the training class prior ("majority") or the fallback label's one-hot.
        """
        check_is_fitted(self)
        X = self._validate_X(X, reset=False)
        codes, values = self.compiled_.decide_values(X)
        M = len(self.classes_)
        proba = np.zeros((X.shape[0], M))
        ok = codes != REJECT
        if self.reasoning == "single_winner":
            proba[np.flatnonzero(ok), codes[ok]] = 1.0
        else:
            proba[ok] = values[ok] / values[ok].sum(axis=1, keepdims=True)
        if isinstance(self.reject_fallback, str) and self.reject_fallback == "majority":
            proba[~ok] = self.class_counts_ / self.class_counts_.sum()
        else:
            proba[~ok] = 0.0
            proba[~ok, self.fallback_code_] = 1.0
        return proba

    def score_strict(self, X, y) -> float:
        """Accuracy that counts rejected patterns as errors (Ishibuchi's convention)."""
        codes = self.predict_with_reject(X)
        y = np.asarray(y)
        ok = codes != REJECT
        pred = np.empty(len(codes), dtype=object)
        pred[ok] = self.classes_[codes[ok]]
        return float(np.mean(ok & (pred == y)))

    def decide_one(self, x: np.ndarray):
        """Decision-engine fast path: the label for ONE already validated raw row.

        `x` must be a float64 numpy array of shape (n_features_in_,) without NaN/inf; nothing is
        checked (that is what makes it fast). Rejected patterns give the fallback label.
        """
        return self._code_to_label[self.compiled_.decide_one(x)]

    def code_decider(self) -> CodeDecider:
        """An object whose `decide_one(x)` returns the class index (fallback applied) for one
        validated row: the interface of `soccerdecide.engine`'s deciders."""
        check_is_fitted(self)
        return CodeDecider(self.compiled_, self.fallback_code_)

    # ---- readable output ---------------------------------------------------------------------
    @property
    def n_rules_(self) -> int:
        return len(self.rules_)

    def describe(self, feature_names=None, class_names=None) -> str:
        """The rule base in words, one rule per line (see `export.describe_rules`)."""
        from soccerdecide.learn.fuzzy.export import describe_rules

        return describe_rules(self, feature_names=feature_names, class_names=class_names)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = False
        return tags


class _Clock:
    """Wall and CPU seconds per step (CPU time is the fairer figure on a shared machine)."""

    def __init__(self) -> None:
        self.wall: dict[str, float] = {}
        self.cpu: dict[str, float] = {}
        self._t, self._c = time.perf_counter(), time.process_time()

    def lap(self, name: str) -> None:
        t, c = time.perf_counter(), time.process_time()
        self.wall[name], self.cpu[name] = t - self._t, c - self._c
        self._t, self._c = t, c


class CodeDecider:
    """Decision-engine adapter: class index for one validated row, rejects mapped to the fallback."""

    __slots__ = ("compiled", "fallback")

    def __init__(self, compiled: CompiledRules, fallback: int) -> None:
        self.compiled = compiled
        self.fallback = fallback

    def decide_one(self, x: np.ndarray) -> int:
        code = self.compiled.decide_one(x)
        return self.fallback if code < 0 else code


def _one_line(exc: Exception) -> str:
    return " ".join(line.strip() for line in str(exc).strip().splitlines() if line.strip())


