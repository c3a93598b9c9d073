"""Which module turns a model document of each kind into a fast decider.

A loader takes (model document, source name) and returns (decider, class codes), where
`decider.decide_one(x)` gives an index into the class codes for one validated float64 row, and the
class codes index the document's `label_names`. Loaders import their learner lazily.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from soccerdecide.errors import ModelFileError


class Decider(Protocol):
    def decide_one(self, x: np.ndarray) -> int: ...


Loader = Callable[[dict[str, Any], str], tuple[Decider, np.ndarray]]

# kind -> "module:function"
LOADERS: dict[str, str] = {
    "mlp": "soccerdecide.engine.registry:load_mlp",
    "frbcs": "soccerdecide.engine.registry:load_frbcs",
    "c45": "soccerdecide.learn.c45.export:engine_loader",
}

# Newest payload version per kind that the loaders read (each equals its learner's KIND_VERSION;
# a test keeps them in step without importing every learner here).
SUPPORTED_KIND_VERSIONS: dict[str, int] = {"mlp": 1, "frbcs": 1, "c45": 1}


def load_mlp(doc: dict[str, Any], source: str) -> tuple[Decider, np.ndarray]:
    from soccerdecide.learn.baselines import MLPBaseline

    model = MLPBaseline.from_payload(doc["model"], source)
    return model, np.asarray(model.classes_)


def load_frbcs(doc: dict[str, Any], source: str) -> tuple[Decider, np.ndarray]:
    from soccerdecide.learn.fuzzy.export import from_document

    clf = from_document(doc, source)
    return clf.code_decider(), np.asarray(clf.classes_)


def loader_for(kind: str, source: str) -> Loader:
    target = LOADERS.get(kind)
    if target is None:
        raise ModelFileError(f"{source}: unknown model kind '{kind}' (known: {', '.join(sorted(LOADERS))})")
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func)
