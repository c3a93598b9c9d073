"""A 2D team whose ball holder consults a trained model (seed B, section 3.4): `model:PATH`.

Whenever one of its players can kick the ball, the 35 attributes of its egocentric world model (and,
for a model of the `seedb+lanes` extension, the lane columns its feature names list, `team.lanes`) go to
a `DecisionEngine` (any model file: C4.5, FRBCS, MLP) and the answer is one of the 15 meta-level
actions; otherwise the player plays the base team's behaviour ("move to strategic position",
"search ball", interception, set plays). The model's labels may be the action numbers (as in seed
B's printed tree, "11") or the action names ("SHOOT").

`ModelSelector(path, consistency=Consistency(hold=k))` gives each player (by uniform number) its own
`engine.DecisionFilter`: a new action must win k consecutive consultations of that player before it
replaces the player's current one (the default, hold 1, period 1, takes every answer: seed B's
protocol). The team built by `model:PATH` uses the default.

Importing this module registers the `model` kind in `soccer2d.team.teams` (the 2D domain never imports
the engine): the command-line tools that take a team spec import it first.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from soccerdecide.engine.consistency import Consistency, DecisionFilter
from soccerdecide.engine.engine import DecisionEngine, first_difference
from soccerdecide.errors import ModelFileError, SoccerdecideError
from soccerdecide.modelfile import read_model_file
from soccerdecide.soccer2d.team.actions import Action
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES, impute_unknowns
from soccerdecide.soccer2d.team.lanes import attribute_names_of, columns, full_row
from soccerdecide.soccer2d.team.teams import register_team
from soccerdecide.soccer2d.team.teams.base import BaseTeam
from soccerdecide.soccer2d.team.worldmodel import EgoWorld


def _action_numbers(label_names: list[str], source: str) -> np.ndarray:
    numbers = []
    for name in label_names:
        if name.isdigit() and 1 <= int(name) <= len(Action):
            numbers.append(int(name))
        elif name in Action.__members__:
            numbers.append(int(Action[name]))
        else:
            raise ModelFileError(f"{source}: label '{name}' is not a meta-level action (1..15 or its name)")
    return np.asarray(numbers, dtype=np.int64)


class ModelSelector:
    """attributes -> action number, through the decision engine's fast path."""

    def __init__(self, path: str | Path, consistency: Consistency | None = None) -> None:
        names = list(read_model_file(path)["feature_names"])  # checked before the model is rebuilt
        if names[:len(ATTRIBUTE_NAMES)] != list(ATTRIBUTE_NAMES):
            raise ModelFileError(f"{path}: model features do not match the domain's "
                                 f"({first_difference(names, list(ATTRIBUTE_NAMES))})")
        self.engine = DecisionEngine.load(path, feature_names=names, domain="soccer2d")
        # seed B's 35 attributes, or the `seedb+lanes` extension's: the extra columns the model names
        self.extra = attribute_names_of(self.engine.feature_names, str(path))
        self._lane_columns = columns(self.extra)
        self.consistency = consistency or Consistency()
        self._filters: dict[int, DecisionFilter] = {}
        self.actions = _action_numbers(self.engine.label_names, str(path))
        # only C4.5 knows unknown values; FRBCS and the MLP learned with unseen players imputed (the
        # experiment's `impute_unknowns`), and a NaN input would silently give their first class
        self.impute = self.engine.kind != "c45"

    def fresh(self) -> ModelSelector:
        """The same loaded model with no history (new per-player filters, no latencies): one model file read
        and rebuilt once per process, then one fresh selector per game (`soccer2d_matches.selector_for`)."""
        other = copy.copy(self)
        other.engine = self.engine.fresh()
        other._filters = {}
        return other

    def _decide(self, attributes: np.ndarray) -> int:
        x = np.asarray(attributes, dtype=np.float64)
        if self.impute and np.isnan(x).any():
            x = impute_unknowns(x, self.engine.feature_names)
        return self.engine.decide(x)

    def row(self, attributes: np.ndarray, ego: EgoWorld) -> np.ndarray:
        """The model's input row: the 35 attributes, and the extension's columns from the same ego view."""
        return full_row(ego, self._lane_columns, attributes) if self.extra else attributes

    def __call__(self, attributes: np.ndarray, ego: EgoWorld) -> int:
        if self.consistency.per_cycle:
            return int(self.actions[self._decide(self.row(attributes, ego))])
        filt = self._filters.get(ego.unum)
        if filt is None:
            filt = self._filters[ego.unum] = self.consistency.new_filter()
        # the lane columns only when the filter consults the model
        return int(self.actions[filt.step(lambda: self.row(attributes, ego), self._decide)])


def model_team(name: str, path: str | Path) -> BaseTeam:
    """The base team with a model-driven ball holder."""
    return BaseTeam(name, action_selector=ModelSelector(path))


def _model(name: str, arg: str | None) -> BaseTeam:
    if not arg:
        raise SoccerdecideError("team 'model' needs a model file: model:PATH")
    return model_team(name, arg)


register_team("model", _model)
