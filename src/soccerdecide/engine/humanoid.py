"""The decision engine as a humanoid controller: world model -> features -> model -> skill.

`EngineController` implements the `Controller` protocol of `humanoid/operators.py`: on each 20 ms
cycle it computes the model's inputs from the robot's world model (believed pose, last seen ball;
`humanoid/feature_sets.py`), never from ground truth, and asks a `DecisionEngine` for the skill,
through a `Consistency` (hold k, period p; `engine/consistency.py`): with the default (hold 1,
period 1) the model is consulted every cycle and its answer is the skill, as seed A specifies.
`load_humanoid_engine` loads a model file and checks that it was trained on a humanoid feature set
and the skills. `EngineSpec` is the picklable recipe the trial runner's worker processes build it from;
`engine_config()` is what an experiment stores with each engine (hold, period, features).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.engine.consistency import Consistency
from soccerdecide.engine.engine import DecisionEngine, first_difference
from soccerdecide.errors import ModelFileError, SoccerdecideError
from soccerdecide.humanoid.feature_sets import FEATURE_SETS, feature_row, feature_set_of
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.skills import SKILL_NAMES, Skill
from soccerdecide.humanoid.world import State

DOMAIN = "humanoid"
KIND_LABELS = {"frbcs": "FRBCS engine", "c45": "C4.5 engine", "mlp": "MLP engine"}
PER_CYCLE = Consistency()  # hold 1, period 1: every answer of the model is the skill


def load_humanoid_engine(path: str | Path) -> DecisionEngine:
    """A model file as an engine for the humanoid domain (one-line ModelFileError if it does not fit)."""
    engine = DecisionEngine.load(path, domain=DOMAIN)
    try:
        feature_set_of(engine.feature_names, str(path))
    except SoccerdecideError as exc:
        raise ModelFileError(str(exc)) from None
    if engine.label_names != list(SKILL_NAMES):
        raise ModelFileError(f"{path}: model labels do not match the domain's "
                             f"({first_difference(engine.label_names, list(SKILL_NAMES))})")
    return engine


class EngineController:
    """Consults `engine` with the features of the world model, through `consistency`."""

    def __init__(self, engine: DecisionEngine, name: str | None = None, label: str | None = None,
                 consistency: Consistency = PER_CYCLE) -> None:
        self.engine = engine
        self.features = feature_set_of(engine.feature_names, engine.source)
        self._names = FEATURE_SETS[self.features]
        self.consistency = consistency
        self.name = name or f"{engine.kind}_engine"
        self.label = label or KIND_LABELS.get(engine.kind, f"{engine.kind} engine")
        self._goal: tuple[float, float] | None = None
        self._skills = tuple(Skill)
        self._filter = consistency.new_filter()

    def reset(self, seed: int, field: Field) -> None:
        self._goal = field.opp_goal
        self._filter.reset()

    def act(self, state: State) -> Skill:
        if self._goal is None:
            raise RuntimeError("reset() the controller before act()")
        filt = self._filter
        if filt.due():
            return self._skills[filt.offer(self.engine.decide(feature_row(state, self._goal, self._names)))]
        return self._skills[filt.current]

    def engine_config(self) -> dict[str, Any]:
        return {**self.consistency.as_dict(), "features": self.features}

    def latencies_ns(self) -> np.ndarray:
        return self.engine.latencies_ns()


@dataclass(frozen=True)
class EngineSpec:
    """Recipe for an `EngineController` from a model file (workers load their own copy)."""

    name: str
    label: str
    model_path: str
    consistency: Consistency = field(default_factory=Consistency)
    features: str = "seed"

    def build(self) -> EngineController:
        return EngineController(load_humanoid_engine(self.model_path), self.name, self.label, self.consistency)

    def engine_config(self) -> dict[str, Any]:
        """What an experiment stores with this engine: hold, period, features (the input set's name)."""
        return {**self.consistency.as_dict(), "features": self.features}

    @classmethod
    def from_file(cls, path: str | Path, name: str | None = None, label: str | None = None,
                  consistency: Consistency = PER_CYCLE) -> EngineSpec:
        engine = load_humanoid_engine(path)  # validates now, in the parent, with one clear line
        features = feature_set_of(engine.feature_names, str(path))
        return cls(name or f"{engine.kind}_engine", label or KIND_LABELS.get(engine.kind, f"{engine.kind} engine"),
                   str(path), consistency, features)
