"""A dataset made fit for a model the decision engine will run in a domain (what `train --domain` needs).

The engine refuses a model whose features are not its domain's, in the domain's order
(`DecisionEngine.load(feature_names=...)`), so a dataset meant for a domain is checked against the same
names before anything is learned (`check_domain_features`). The 2D model team fills the unknown values
of players it does not see before it asks a learner that takes no unknown values (FRBCS, the MLP;
`engine.soccer2d.ModelSelector`), so such a learner is trained on the same filling
(`fill_unseen_players`).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from soccerdecide.errors import SoccerdecideError

DOMAINS = ("humanoid", "soccer2d")


def domain_feature_names(domain: str) -> list[str]:
    """The features the decision engine gives a model of `domain`, in its order."""
    if domain == "soccer2d":
        from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES as names
    elif domain == "humanoid":
        from soccerdecide.humanoid.features import FEATURE_NAMES as names
    else:
        raise SoccerdecideError(f"unknown domain '{domain}' (expected one of: {', '.join(DOMAINS)})")
    return list(names)


def check_domain_features(names: list[str], domain: str, data: str) -> None:
    """A model file saying domain D must take D's features in D's order, or the decision engine refuses
    it later (at `match --left model:...` or `humanoid run --model`): refuse the dataset `data` now."""
    expected = domain_feature_names(domain)
    if names != expected:
        pairs = enumerate(zip(names, expected, strict=False))
        at = next((i for i, (a, b) in pairs if a != b), min(len(names), len(expected)))
        got = repr(names[at]) if at < len(names) else "nothing"
        want = repr(expected[at]) if at < len(expected) else "nothing"
        raise SoccerdecideError(f"{data}: its {len(names)} features are not the {domain} domain's {len(expected)} "
                                f"(position {at}: {got}, expected {want}); leave out --domain or give a {domain} "
                                "dataset")


def unseen_distance() -> float:
    """The distance (m) the 2D model team gives a player it does not see."""
    from soccerdecide.soccer2d.team.attributes import UNSEEN_DISTANCE

    return float(UNSEEN_DISTANCE)


def fill_unseen_players(ds: Any) -> tuple[Any, int]:
    """Seed B examples for a learner without unknown values: every unknown value filled as the
    `model:PATH` team fills it when it consults the model; (dataset, number of values filled)."""
    from soccerdecide.soccer2d.team.attributes import impute_unknowns

    n = int(np.isnan(ds.X).sum())
    if not n:
        return ds, 0
    return dataclasses.replace(ds, X=impute_unknowns(ds.X, list(ds.feature_names))), n
