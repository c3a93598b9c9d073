"""The Trainer's correction mode: a loaded engine drives, the person takes over, Retrain learns from it.

`CorrectionMode` holds what the session needs for it (no web code, no world):

* the **engine**: a model file from the data folder (`engine.humanoid.EngineController`, features
  from the robot's world model), consulted on every cycle while a ball is in play, whoever drives,
  so that its proposal can be logged beside the person's choice;
* the **round**: 1 for the loaded model; each Retrain makes the next round's engine;
* the **rows** the person gave while it was loaded (each with the engine's proposal: the
  correction file, `humanoid.corrections.correction_schema()`), kept in memory for retraining;
* the **base data** the model learned from (optional, a humanoid dataset in the data folder): its
  critical rows (seed A's alpha) are trained on again with every correction row. Correction rows
  are all kept: a takeover is itself the moment that matters, and a short one may hold no change.

Retrain is split for the web app: `retrain_job()` copies the rows and returns a function that fits
and writes the model (run it in a thread: the clock keeps running with the old engine); the
session's `finish_retrain(result)` then loads the new engine in place.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.engine.consistency import Consistency
from soccerdecide.engine.humanoid import EngineController, load_humanoid_engine
from soccerdecide.humanoid.skills import SKILL_NAMES, Skill

#: seed A's critical rows of the base data: alpha rows before and after each skill change
BASE_ALPHA = 10
#: the model text shown on the page is cut after this many lines
MAX_TEXT_LINES = 400


@dataclass
class RetrainResult:
    round: int
    path: Path
    rows: int
    base_rows: int
    correction_rows: int
    fit_s: float
    text: str


def model_text(kind: str, model: Any) -> str:
    """The readable form of a fitted model: the rule base (FRBCS), the printed tree (C4.5)."""
    if kind == "frbcs":
        text = model.describe()
    elif kind == "c45":
        text = model.print_tree()
    else:
        from soccerdecide.learn.kinds import model_size

        text = f"{kind}: {model_size(kind, model)} weights (no readable form; use FRBCS or C4.5 to read it)"
    lines = text.splitlines()
    if len(lines) > MAX_TEXT_LINES:
        lines = lines[:MAX_TEXT_LINES] + [f"... ({len(lines) - MAX_TEXT_LINES} more lines)"]
    return "\n".join(lines)


def model_file_text(path: Path) -> str:
    """`model_text` of a model file (the FRBCS rules or the C4.5 tree as loaded)."""
    engine = load_humanoid_engine(path)
    if engine.kind == "frbcs":
        from soccerdecide.learn.fuzzy.export import load_model

        return model_text("frbcs", load_model(path))
    if engine.kind == "c45":
        from soccerdecide.learn.c45.export import load_model as load_c45

        return model_text("c45", load_c45(path))
    return f"{engine.kind} model {path.name}"


class CorrectionMode:
    """Engine, round, correction rows and base data of one correction session (module docstring)."""

    def __init__(self, model_path: Path, models_dir: Path, base: Any | None = None,
                 consistency: Consistency | None = None) -> None:
        self.consistency = consistency or Consistency()
        self.model_path = model_path
        self.controller = self._controller(model_path)
        self.kind = self.controller.engine.kind
        self.round = 1
        self.models_dir = models_dir
        self.base = base  # a Dataset (humanoid schema) or None
        self.X: list[tuple[float, ...]] = []
        self.y: list[int] = []
        self.proposal: Skill | None = None
        self.text = model_file_text(model_path)
        self.last_retrain: RetrainResult | None = None
        self.busy = False
        self._field = None

    def _controller(self, path: Path) -> EngineController:
        return EngineController(load_humanoid_engine(path), consistency=self.consistency)

    def reset(self, seed: int, field) -> None:
        """A new episode (a drop): the engine's hold / period state starts again."""
        self._field = field
        self.controller.reset(seed, field)
        self.proposal = None

    def propose(self, state) -> Skill:
        """The engine's skill for `state` (consulted once per cycle)."""
        self.proposal = self.controller.act(state)
        return self.proposal

    def add_row(self, features: tuple[float, ...], label: int) -> None:
        self.X.append(tuple(features))
        self.y.append(int(label))

    def _training_rows(self) -> tuple[np.ndarray, np.ndarray, int]:
        from soccerdecide.data.critical import critical_mask

        parts_X = [np.asarray(self.X, dtype=np.float64).reshape(-1, 8)]
        parts_y = [np.asarray(self.y, dtype=np.int64)]
        base_rows = 0
        if self.base is not None:
            ep = np.asarray(self.base.meta["episode"]) if "episode" in self.base.meta else np.zeros(self.base.n_rows)
            mask = critical_mask(self.base.y, ep, BASE_ALPHA)
            parts_X.insert(0, self.base.X[mask])
            parts_y.insert(0, self.base.y[mask])
            base_rows = int(mask.sum())
        return np.concatenate(parts_X), np.concatenate(parts_y), base_rows

    def retrain_job(self, stem: str) -> Callable[[], RetrainResult]:
        """A function that fits the next round's model and writes it (pure: runs in a thread)."""
        X, y, base_rows = self._training_rows()
        n_corr = len(self.y)
        kind, new_round = self.kind, self.round + 1
        path = self.models_dir / f"{stem}-round{new_round}.json"
        if np.unique(y).size < 2:
            from soccerdecide.web.session import TrainerError

            raise TrainerError(f"nothing to retrain on: {y.size} rows hold fewer than 2 skills "
                               "(take over and correct the engine first)")

        def job() -> RetrainResult:
            from soccerdecide.engine.humanoid import DOMAIN
            from soccerdecide.humanoid.features import FEATURE_NAMES
            from soccerdecide.learn.kinds import make_learner, quiet_convergence, save_model

            t0 = time.perf_counter()
            model = make_learner(kind, 0, len(SKILL_NAMES))
            with quiet_convergence():
                model.fit(X, y)
            self.models_dir.mkdir(parents=True, exist_ok=True)
            save_model(kind, model, path, feature_names=list(FEATURE_NAMES), label_names=list(SKILL_NAMES),
                       domain=DOMAIN)
            fit_s = time.perf_counter() - t0
            # the text of the file as written: with the features' and skills' names
            return RetrainResult(new_round, path, int(y.size), base_rows, n_corr, fit_s, model_file_text(path))

        return job

    def finish_retrain(self, result: RetrainResult) -> None:
        """Load the new engine in place (the next cycle uses it)."""
        self.controller = self._controller(result.path)
        if self._field is not None:
            self.controller.reset(0, self._field)  # the engine knows no seed; its hold starts again
        self.model_path = result.path
        self.round = result.round
        self.text = result.text
        self.last_retrain = result
