"""The decision engine: a trained model consulted once per cycle by a robot or a player.

`DecisionEngine.load(path, feature_names=..., label_names=..., domain=...)` reads any model file
(FRBCS, C4.5, MLP: all in the versioned JSON envelope, never pickle), checks that the model was trained
on the domain's features and labels, and `decide(x)` answers one label code per call through the
model's fast path, measuring its own latency.
"""

from soccerdecide.engine.engine import DecisionEngine, LatencySummary

__all__ = ["DecisionEngine", "LatencySummary"]
