"""Small sample datasets for the README's tour and for trying the learners: iris, wine, golf.

iris and wine come from scikit-learn's bundled copies (no download), with the names C4.5's
reference runs use (`sepal_length`, ..., classes `setosa`.. / `class_0`..); golf is Quinlan's
14-case weather data of the C4.5 book, with a discrete outlook and windy, in the order of the
C program's reference run. `soccerdecide data sample NAME -o FILE` writes any of them in any
dataset format (by extension).
"""

from __future__ import annotations

import numpy as np

from soccerdecide.data.dataset import Dataset, make_provenance
from soccerdecide.data.schema import Feature, Schema
from soccerdecide.errors import SoccerdecideError

GOLF = [("sunny", 85, 85, "false", "Don't Play"), ("sunny", 80, 90, "true", "Don't Play"),
        ("overcast", 83, 78, "false", "Play"), ("rain", 70, 96, "false", "Play"),
        ("rain", 68, 80, "false", "Play"), ("rain", 65, 70, "true", "Don't Play"),
        ("overcast", 64, 65, "true", "Play"), ("sunny", 72, 95, "false", "Don't Play"),
        ("sunny", 69, 70, "false", "Play"), ("rain", 75, 80, "false", "Play"),
        ("sunny", 75, 70, "true", "Play"), ("overcast", 72, 90, "true", "Play"),
        ("overcast", 81, 75, "false", "Play"), ("rain", 71, 80, "true", "Don't Play")]


def _golf() -> Dataset:
    outlook, windy, classes = ("sunny", "overcast", "rain"), ("true", "false"), ("Play", "Don't Play")
    schema = Schema((Feature("outlook", kind="discrete", values=outlook), Feature("temperature", "degF"),
                     Feature("humidity", "%"), Feature("windy", kind="discrete", values=windy)),
                    "class", classes, name="golf")
    X = np.array([[outlook.index(o), t, h, windy.index(w)] for o, t, h, w, _ in GOLF], dtype=float)
    y = np.array([classes.index(c) for *_, c in GOLF])
    return Dataset(X, y, schema, {}, make_provenance("Quinlan (1993), C4.5: Programs for Machine Learning, "
                                                     "the golf (weather) data"))


def _sklearn(name: str) -> Dataset:
    from sklearn import datasets

    bunch = {"iris": datasets.load_iris, "wine": datasets.load_wine}[name]()
    units = "cm" if name == "iris" else ""
    names = [n.replace(" (cm)", "").replace(" ", "_").replace("/", "_") for n in bunch.feature_names]
    schema = Schema(tuple(Feature(n, units) for n in names), "class", tuple(str(c) for c in bunch.target_names),
                    name=name)
    return Dataset(bunch.data.astype(float), bunch.target, schema, {},
                   make_provenance(f"scikit-learn's bundled {name} data (sklearn.datasets.load_{name})"))


SAMPLES = {"iris": lambda: _sklearn("iris"), "wine": lambda: _sklearn("wine"), "golf": _golf}


def sample(name: str) -> Dataset:
    """The sample dataset `name` (one of SAMPLES)."""
    make = SAMPLES.get(name)
    if make is None:
        raise SoccerdecideError(f"unknown sample '{name}' (choose one of {', '.join(SAMPLES)})")
    return make()
