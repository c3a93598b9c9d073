"""Temporal consistency of a decision engine: a decision that behaves like a chosen action.

A classifier consulted every cycle flips between labels near its decision boundaries; a robot that
alternates skills falls. Seed A's wording is that "the agent will perform the specified action as
chosen". Two domain-free options make an engine's answers behave like that:

* **hold k**: a new answer replaces the current decision only after it has won `k` consecutive
  consultations (k = 1: every answer is taken at once, the per-cycle engine);
* **period p**: the model is consulted only on every p-th step (p = 1: every step); between
  consultations the current decision stands and the model is not called at all.

Both together: the model is asked every p steps and a new answer must win k of those consultations
in a row. The very first answer after `reset()` is taken at once (there is nothing to hold).

* **confirm c** (1 <= c <= p; default p): while a new answer is pending (it won some but not yet k
  consultations in a row), the model is asked again after c steps instead of p. A skill in force is
  still re-examined only every p steps (the period's stability: after a switch the new decision
  stands for at least p steps), but a change, once seen, is confirmed in (k - 1) * c steps instead
  of (k - 1) * p. With c = p it is exactly the hold-and-period filter above; with k = 1 there is
  never a pending answer and c changes nothing. After the pending answer wins or loses, the period
  counts again from that consultation.

`Consistency` is the configuration (a frozen dataclass stored with an experiment's engine config,
`as_dict` / `from_dict`); `DecisionFilter` is the per-stream state (one robot, one player): a few
integer comparisons per step, nothing else. It knows no domain: labels are ints, the model is any
`decide(x) -> int`, and the features are computed by a callable only when the model is consulted.

```python
from soccerdecide.engine import Consistency
filt = Consistency(hold=5).new_filter()
filt.reset()
code = filt.step(lambda: features(state), engine.decide)   # once per cycle
```
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

from soccerdecide.errors import SoccerdecideError

X = TypeVar("X")


@dataclass(frozen=True)
class Consistency:
    """hold: consecutive wins a new decision needs (>= 1); period: consult the model every p steps (>= 1);
    confirm: steps to the next consultation while a new answer is pending (1..period; None: the period)."""

    hold: int = 1
    period: int = 1
    confirm: int | None = None

    def __post_init__(self) -> None:
        for name in ("hold", "period"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise SoccerdecideError(f"engine {name} must be a whole number >= 1 (got {v!r})")
        c = self.confirm
        if c is None:
            object.__setattr__(self, "confirm", self.period)
        elif isinstance(c, bool) or not isinstance(c, int) or not 1 <= c <= self.period:
            raise SoccerdecideError(f"engine confirm must be a whole number from 1 to the period "
                                    f"({self.period}) (got {c!r})")

    @property
    def per_cycle(self) -> bool:
        """True when every answer of the model is taken at once on every step (hold 1, period 1)."""
        return self.hold == 1 and self.period == 1

    def new_filter(self) -> DecisionFilter:
        return DecisionFilter(self)

    @property
    def confirms_sooner(self) -> bool:
        """True when a pending answer is re-examined sooner than the period (confirm < period, hold > 1)."""
        return self.hold > 1 and self.confirm < self.period  # type: ignore[operator]

    def as_dict(self) -> dict[str, int]:
        """hold and period, and confirm only where it differs from the period (older files stay the same)."""
        d = {"hold": self.hold, "period": self.period}
        if self.confirm != self.period:
            d["confirm"] = int(self.confirm)  # type: ignore[arg-type]
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Consistency:
        confirm = d.get("confirm")
        return cls(hold=int(d.get("hold", 1)), period=int(d.get("period", 1)),
                   confirm=None if confirm is None else int(confirm))

    def describe(self) -> str:
        if self.per_cycle:
            return "per cycle (hold 1, period 1)"
        text = f"hold {self.hold}, period {self.period}"
        return text + (f", confirm {self.confirm}" if self.confirm != self.period else "")


class DecisionFilter:
    """The state of one decision stream under a `Consistency` (see the module docstring)."""

    __slots__ = ("hold", "period", "confirm", "current", "_candidate", "_wins", "_phase", "_pending_phase",
                 "consultations")

    def __init__(self, consistency: Consistency | None = None) -> None:
        consistency = consistency or Consistency()
        self.hold = consistency.hold
        self.period = consistency.period
        self.confirm = int(consistency.confirm)  # type: ignore[arg-type]
        # the phase that makes `due()` come back after `confirm` steps (due() has already advanced it once)
        self._pending_phase = (1 - self.confirm) % self.period
        self.reset()

    def reset(self) -> None:
        """Forget the current decision (a new episode): the next answer is taken at once."""
        self.current = -1
        self._candidate = -1
        self._wins = 0
        self._phase = 0
        self.consultations = 0

    def offer(self, answer: int) -> int:
        """Feed one model answer (a consultation); returns the decision in force afterwards."""
        self.consultations += 1
        if self.current < 0 or answer == self.current:
            if self.current < 0:
                self.current = answer
            self._candidate, self._wins = -1, 0
            return self.current
        if answer == self._candidate:
            self._wins += 1
        else:
            self._candidate, self._wins = answer, 1
        if self._wins >= self.hold:
            self.current, self._candidate, self._wins = answer, -1, 0
        elif self.confirm != self.period:  # pending: ask again after `confirm` steps
            self._phase = self._pending_phase
        return self.current

    def due(self) -> bool:
        """Whether this step consults the model (advances the period counter)."""
        due = self._phase == 0 or self.current < 0
        self._phase = (self._phase + 1) % self.period
        return due

    def step(self, features: Callable[[], X], decide: Callable[[X], int]) -> int:
        """One step: consult `decide(features())` if due, and return the decision in force."""
        if self.due():
            return self.offer(decide(features()))
        return self.current


def filtered(answers: list[int], consistency: Consistency) -> list[int]:
    """The decisions a stream of per-step model answers turns into (for tests and offline analysis)."""
    f = consistency.new_filter()
    out = []
    for a in answers:
        out.append(f.offer(a) if f.due() else f.current)
    return out
