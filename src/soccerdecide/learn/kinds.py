"""The three learners of seed A's Table 2, by kind: build, measure, save as a model file.

`make_learner(kind, seed, n_classes, params)` gives a fresh estimator: FRBCS
(`FuzzyRuleClassifier` defaults: rules of length 1-2, 100 candidates per class, e(R) selection, 3
passes of weight learning, single winner: seed A's method as published), C4.5 (`C45Classifier`, the
class list fixed so every fold model knows all six skills) and the MLP baseline (2 hidden layers,
scaled inputs, seeded); `params` are the settings chosen by `experiments.search` on training data. `model_size` is what the table reports (rules, tree nodes, weights), and
`save_model` writes each kind through the shared versioned JSON envelope with the domain's names.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError
from soccerdecide.modelfile import write_model_file

KINDS: tuple[str, ...] = ("frbcs", "mlp", "c45")
TITLES = {"frbcs": "FRBCS (proposed)", "mlp": "MLP (2 layers)", "c45": "C4.5"}
SIZE_UNITS = {"frbcs": "rules", "mlp": "weights", "c45": "tree nodes"}


@contextmanager
def quiet_convergence() -> Iterator[None]:
    """Silence scikit-learn's ConvergenceWarning (the MLP's epoch cap; its effect is in the scores)."""
    from sklearn.exceptions import ConvergenceWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        yield


def make_learner(kind: str, seed: int, n_classes: int, params: dict[str, Any] | None = None) -> Any:
    """A fresh, unfitted estimator of `kind` (frbcs, mlp, c45); `params` override its defaults."""
    params = dict(params or {})
    if "hidden_layer_sizes" in params:
        params["hidden_layer_sizes"] = tuple(params["hidden_layer_sizes"])
    if kind == "frbcs":
        from soccerdecide.learn.fuzzy.classifier import FuzzyRuleClassifier

        return FuzzyRuleClassifier(**params)
    if kind == "c45":
        from soccerdecide.learn.c45.classifier import C45Classifier

        return C45Classifier(classes=list(range(n_classes)), **params)
    if kind == "mlp":
        from soccerdecide.learn.baselines import MLPBaseline

        return MLPBaseline(random_state=seed, **params)
    raise SoccerdecideError(f"unknown learner '{kind}' (expected one of: {', '.join(KINDS)})")


def model_size(kind: str, model: Any) -> int:
    """Rules (FRBCS), nodes of the pruned tree (C4.5) or weights + biases (MLP)."""
    if kind == "frbcs":
        return int(model.n_rules_)
    if kind == "c45":
        return int(model.tree_.size())
    if kind == "mlp":
        return int(sum(W.size + b.size for W, b in model._layers))
    raise SoccerdecideError(f"unknown learner '{kind}'")


def save_model(kind: str, model: Any, path: str | Path, *, feature_names: Sequence[str],
               label_names: Sequence[str], domain: str, tree: str = "default") -> Path:
    """Write a fitted model of `kind` as a model file the DecisionEngine reads (C4.5: `tree` chooses
    the pruned or unpruned tree for the file, without touching the fitted model)."""
    fn, ln = list(feature_names), list(label_names)
    if tree != "default" and kind != "c45":
        raise SoccerdecideError(f"learner '{kind}' has no choice of tree (tree={tree!r} is for c45)")
    if kind == "frbcs":
        from soccerdecide.learn.fuzzy.export import save_model as save_frbcs

        return save_frbcs(model, path, feature_names=fn, class_names=ln, domain=domain)
    if kind == "c45":
        from soccerdecide.learn.c45.export import KIND_VERSION, model_payload

        payload = model_payload(model, tree)
        for feat, name in zip(payload["features"], fn, strict=True):  # fitted on arrays: x0, x1, ...
            feat["name"] = name
        return write_model_file(path, "c45", payload, kind_version=KIND_VERSION, feature_names=fn,
                                label_names=ln, domain=domain)
    if kind == "mlp":
        from soccerdecide.learn.baselines import KIND_VERSION as MLP_VERSION

        return write_model_file(path, "mlp", model.to_payload(), kind_version=MLP_VERSION, feature_names=fn,
                                label_names=ln, domain=domain)
    raise SoccerdecideError(f"unknown learner '{kind}'")
