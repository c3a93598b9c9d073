"""Declarative parameter constraints for the project's estimators, checked at `fit`.

Both learners declare `_parameter_constraints = {"name": [constraint, ...]}` in the shape
scikit-learn's own estimators use, and call `validate_params(self)` at the start of `fit` (never
in `__init__`, as the estimator contract asks). Written here rather than imported because
scikit-learn's implementation lives in a private module (`sklearn.utils._param_validation`) that
may change without notice; this one is small and uses only public Python.

A parameter passes when it satisfies any one of its constraints; otherwise `InvalidParameterError`
(a `ValueError` and a `TypeError`, like scikit-learn's, and a `SoccerdecideError`, so the CLI prints
it as one line) names the estimator, the parameter, what it accepts and what it got.
`from_sklearn` turns scikit-learn's own `InvalidParameterError` (raised by an estimator we wrap, e.g.
the MLP's `MLPClassifier`) into this one, with the parameter named, so every learner's refusal reads
the same and a command line can name its option.
"""

from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from soccerdecide.errors import SoccerdecideError


class InvalidParameterError(SoccerdecideError, ValueError, TypeError):
    """A constructor parameter has a value the estimator does not accept (raised by `fit`); `parameter`
    names it (a command line maps it to its option)."""

    def __init__(self, message: str, parameter: str | None = None) -> None:
        super().__init__(message)
        self.parameter = parameter


@dataclass(frozen=True)
class Interval:
    """A number of type `kind` (numbers.Integral or numbers.Real) in [left, right] (None = unbounded).

    `closed` is "both", "left", "right" or "neither". Booleans are never numbers here.
    """

    kind: type
    left: float | None
    right: float | None
    closed: str = "both"

    def accepts(self, value: Any) -> bool:
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, self.kind):
            return False
        if isinstance(value, numbers.Real) and math.isnan(float(value)):
            return False
        v = float(value)
        too_low = self.left is not None and (v < self.left or (v == self.left and self.closed in ("right", "neither")))
        too_high = self.right is not None and (v > self.right
                                               or (v == self.right and self.closed in ("left", "neither")))
        return not (too_low or too_high)

    def __str__(self) -> str:
        what = "an int" if self.kind is numbers.Integral else "a number"
        lo = "-inf" if self.left is None else f"{self.left:g}"
        hi = "inf" if self.right is None else f"{self.right:g}"
        lb = "[" if self.closed in ("both", "left") and self.left is not None else "("
        rb = "]" if self.closed in ("both", "right") and self.right is not None else ")"
        return f"{what} in {lb}{lo}, {hi}{rb}"


@dataclass(frozen=True)
class StrOptions:
    """One of a fixed set of strings."""

    values: tuple[str, ...]

    def accepts(self, value: Any) -> bool:
        return isinstance(value, str) and value in self.values

    def __str__(self) -> str:
        return "one of " + ", ".join(repr(v) for v in self.values)


@dataclass(frozen=True)
class Boolean:
    """True or False (numpy booleans too)."""

    def accepts(self, value: Any) -> bool:
        return isinstance(value, (bool, np.bool_))

    def __str__(self) -> str:
        return "a bool"


@dataclass(frozen=True)
class NoneValue:
    def accepts(self, value: Any) -> bool:
        return value is None

    def __str__(self) -> str:
        return "None"


@dataclass(frozen=True)
class InstanceOf:
    """An instance of one of `types` (e.g. dict, list)."""

    types: tuple
    name: str

    def accepts(self, value: Any) -> bool:
        return isinstance(value, self.types) and not isinstance(value, (bool, np.bool_))

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class SequenceOf:
    """A non-empty tuple or list whose every item satisfies `item` (e.g. layer sizes)."""

    item: Interval

    def accepts(self, value: Any) -> bool:
        return isinstance(value, (tuple, list)) and len(value) > 0 and all(self.item.accepts(v) for v in value)

    def __str__(self) -> str:
        return f"a non-empty tuple, each item {self.item}"


NO_VALIDATION = "no_validation"


def validate_params(estimator: Any) -> None:
    """Check every parameter of `estimator` against its class's `_parameter_constraints`."""
    constraints: dict = type(estimator)._parameter_constraints
    params = estimator.get_params(deep=False)
    for name, allowed in constraints.items():
        if allowed == NO_VALIDATION:
            continue
        value = params[name]
        if any(c.accepts(value) for c in allowed):
            continue
        wants = " or ".join(str(c) for c in allowed)
        raise InvalidParameterError(f"{type(estimator).__name__}: parameter {name} must be {wants}, "
                                    f"got {value!r}", parameter=name)


_SKLEARN_MESSAGE = re.compile(r"The '(?P<name>\w+)' parameter of (?P<owner>\w+) must be (?P<wants>.*)\. "
                              r"Got (?P<got>.*) instead\.$", re.DOTALL)


def from_sklearn(exc: BaseException, estimator: Any) -> InvalidParameterError | None:
    """scikit-learn's `InvalidParameterError` (its message "The 'p' parameter of E must be ... Got v
    instead.") as ours, on behalf of `estimator` (whose parameter of that name it is); None for any
    other error. Matched by class name: scikit-learn keeps the class in a private module."""
    if type(exc).__name__ != "InvalidParameterError" or not isinstance(exc, ValueError):
        return None
    m = _SKLEARN_MESSAGE.match(" ".join(str(exc).split()))
    if m is None:
        return InvalidParameterError(f"{type(estimator).__name__}: {' '.join(str(exc).split())}")
    return InvalidParameterError(f"{type(estimator).__name__}: parameter {m['name']} must be {m['wants']}, "
                                 f"got {m['got']}", parameter=m["name"])
