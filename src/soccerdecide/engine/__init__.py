"""The decision engine: a trained model consulted once per cycle by a robot or a player.

`DecisionEngine.load(path, feature_names=..., label_names=..., domain=...)` reads any model file
(FRBCS, C4.5, MLP: all in the versioned JSON envelope, never pickle), checks that the model was trained
on the domain's features and labels, and `decide(x)` answers one label code per call through the
model's fast path, measuring its own latency. `Consistency(hold, period)` makes a stream of answers
behave like chosen actions (a new answer must win `hold` consultations in a row; the model is asked
every `period` steps); `DecisionFilter` is its per-stream state (`engine/consistency.py`).
"""

from soccerdecide.engine.consistency import Consistency, DecisionFilter
from soccerdecide.engine.engine import DecisionEngine, LatencySummary

__all__ = ["Consistency", "DecisionEngine", "DecisionFilter", "LatencySummary"]
