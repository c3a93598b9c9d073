"""`sample_weight` and `class_weight` turned into one vector of case weights, for both learners.

The contract is scikit-learn's: a weight of k counts a case k times (fitting with integer weights
equals fitting on repeated rows, zero weight equals removing the row), `class_weight` multiplies
the weights of a class ("balanced": n / (n_classes · count(class)), counted with the sample
weights, as scikit-learn's trees do). Validated here with one-line messages; the class-weight
arithmetic is scikit-learn's public `compute_class_weight`.
"""

from __future__ import annotations

import numbers

import numpy as np

from soccerdecide.errors import DataError


def check_sample_weight(sample_weight, n_rows: int) -> np.ndarray:
    """A float64 copy of `sample_weight` (None = all ones): 1-D, n_rows long, finite, >= 0, not all 0."""
    if sample_weight is None:
        return np.ones(n_rows)
    if isinstance(sample_weight, numbers.Number):
        w = np.full(n_rows, float(sample_weight))
    else:
        try:
            w = np.array(sample_weight, dtype=np.float64)
        except (TypeError, ValueError):
            raise DataError("sample_weight must hold numbers") from None
    if w.ndim != 1 or w.shape[0] != n_rows:
        raise DataError(f"sample_weight has shape {w.shape}, expected ({n_rows},): one weight per row of X")
    if not np.isfinite(w).all():
        raise DataError(f"sample_weight is not finite at row {int(np.flatnonzero(~np.isfinite(w))[0])}")
    if (w < 0).any():
        raise DataError(f"sample_weight is negative at row {int(np.flatnonzero(w < 0)[0])}")
    if not (w > 0).any():
        raise DataError("sample weights are all zero: at least one row needs a non-zero weight")
    return w


def class_weight_factors(class_weight, classes: np.ndarray, codes: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Per-class multipliers (len(classes),) for `class_weight` (None, "balanced" or {label: weight})."""
    if class_weight is None:
        return np.ones(len(classes))
    if isinstance(class_weight, str):  # "balanced" (the parameter constraints allow nothing else)
        totals = np.bincount(codes, weights=w, minlength=len(classes))
        present = totals > 0
        out = np.ones(len(classes))
        out[present] = totals.sum() / (present.sum() * totals[present])
        return out
    out = np.ones(len(classes))
    labels = classes.tolist()
    for key, value in class_weight.items():
        if key not in labels:
            raise DataError(f"class_weight names class {key!r}, which is not among the classes {labels}")
        if not isinstance(value, numbers.Real) or isinstance(value, bool) or not np.isfinite(value) or value < 0:
            raise DataError(f"class_weight for class {key!r} must be a finite number >= 0, got {value!r}")
        out[labels.index(key)] = float(value)
    return out


def case_weights(sample_weight, class_weight, classes: np.ndarray, codes: np.ndarray) -> np.ndarray:
    """The weight of every case: sample weight × its class's class weight."""
    w = check_sample_weight(sample_weight, len(codes))
    factors = class_weight_factors(class_weight, classes, codes, w)
    out = w * factors[codes]
    if not (out > 0).any():
        raise DataError("sample weights are all zero after class_weight: at least one row needs a non-zero weight")
    return out
