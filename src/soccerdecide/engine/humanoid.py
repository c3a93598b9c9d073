"""The decision engine as a humanoid controller: world model -> 8 features -> model -> skill, every cycle.

`EngineController` implements the `Controller` protocol of `humanoid/operators.py`: on every 20 ms
cycle it computes seed A's features from the robot's world model (believed pose, last seen ball;
`humanoid/features.py`), never from ground truth, and asks a `DecisionEngine` for the skill.
`load_humanoid_engine` loads a model file and checks that it was trained on the humanoid features and
skills. `EngineSpec` is the picklable recipe the trial runner's worker processes build it from.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soccerdecide.engine.engine import DecisionEngine
from soccerdecide.humanoid.features import FEATURE_NAMES, features_from_pose
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.skills import SKILL_NAMES, Skill
from soccerdecide.humanoid.world import State

DOMAIN = "humanoid"
KIND_LABELS = {"frbcs": "FRBCS engine", "c45": "C4.5 engine", "mlp": "MLP engine"}


def load_humanoid_engine(path: str | Path) -> DecisionEngine:
    """A model file as an engine for the humanoid domain (one-line ModelFileError if it does not fit)."""
    return DecisionEngine.load(path, feature_names=FEATURE_NAMES, label_names=SKILL_NAMES, domain=DOMAIN)


class EngineController:
    """Consults `engine` once per cycle with the features of the world model."""

    def __init__(self, engine: DecisionEngine, name: str | None = None, label: str | None = None) -> None:
        self.engine = engine
        self.name = name or f"{engine.kind}_engine"
        self.label = label or KIND_LABELS.get(engine.kind, f"{engine.kind} engine")
        self._goal: tuple[float, float] | None = None
        self._skills = tuple(Skill)

    def reset(self, seed: int, field: Field) -> None:
        self._goal = field.opp_goal

    def act(self, state: State) -> Skill:
        if self._goal is None:
            raise RuntimeError("reset() the controller before act()")
        x = np.array(features_from_pose(state.believed, state.seen_ball, self._goal), dtype=np.float64)
        return self._skills[self.engine.decide(x)]

    def latencies_ns(self) -> np.ndarray:
        return self.engine.latencies_ns()


@dataclass(frozen=True)
class EngineSpec:
    """Recipe for an `EngineController` from a model file (workers load their own copy)."""

    name: str
    label: str
    model_path: str

    def build(self) -> EngineController:
        return EngineController(load_humanoid_engine(self.model_path), self.name, self.label)

    @classmethod
    def from_file(cls, path: str | Path, name: str | None = None) -> EngineSpec:
        engine = load_humanoid_engine(path)  # validates now, in the parent, with one clear line
        return cls(name or f"{engine.kind}_engine", KIND_LABELS.get(engine.kind, f"{engine.kind} engine"), str(path))
