"""`DecisionEngine`: model file + domain check + per-cycle decisions with latency measurement."""

from __future__ import annotations

import copy
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soccerdecide.engine.registry import SUPPORTED_KIND_VERSIONS, Decider, loader_for
from soccerdecide.errors import ModelFileError
from soccerdecide.modelfile import read_model_file, rebuild


@dataclass(frozen=True)
class LatencySummary:
    decisions: int
    median_us: float
    p99_us: float
    max_us: float


def first_difference(a: Sequence[str], b: Sequence[str]) -> str:
    for i, (x, y) in enumerate(zip(a, b, strict=False)):
        if x != y:
            return f"position {i}: '{x}' vs '{y}'"
    return f"lengths {len(a)} vs {len(b)}"


class DecisionEngine:
    """One decision per call, as a code into `label_names`."""

    def __init__(self, decider: Decider, class_codes: np.ndarray, *, kind: str, feature_names: list[str],
                 label_names: list[str], domain: str | None = None, source: str = "model") -> None:
        self._decider = decider
        codes = np.asarray(class_codes)
        if codes.dtype.kind not in "iu":
            # classes stored as their label names or values: map them onto label positions
            lookup = {name: i for i, name in enumerate(label_names)}
            try:
                codes = np.array([lookup[str(c)] for c in codes], dtype=np.int64)
            except KeyError as exc:
                raise ModelFileError(f"{source}: class {exc} is not one of the label names") from None
        self._codes = codes.astype(np.int64)
        bad = self._codes[(self._codes < 0) | (self._codes >= len(label_names))]
        if bad.size:  # a decision must name a label: refuse the file, not the first decision
            raise ModelFileError(f"{source}: class code {int(bad[0])} is not one of the {len(label_names)} label names")
        self.kind = kind
        self.feature_names = list(feature_names)
        self.label_names = list(label_names)
        self.domain = domain
        self.source = source
        self._latencies_ns: list[int] = []

    @classmethod
    def load(cls, path: str | Path, *, feature_names: Sequence[str] | None = None,
             label_names: Sequence[str] | None = None, domain: str | None = None) -> DecisionEngine:
        """Load a model file; refuse it unless it matches the domain's features, labels and name."""
        source = str(path)
        doc = read_model_file(path)
        kind = doc["kind"]
        supported = SUPPORTED_KIND_VERSIONS.get(kind)
        if supported is not None and doc["kind_version"] > supported:
            raise ModelFileError(f"{source}: '{kind}' model version {doc['kind_version']} is newer than this "
                                 f"soccerdecide supports ({supported}); upgrade to read it")
        if domain is not None and doc.get("domain") not in (None, domain):
            raise ModelFileError(f"{source}: model is for the '{doc['domain']}' domain, not '{domain}'")
        if feature_names is not None and list(doc["feature_names"]) != list(feature_names):
            raise ModelFileError(f"{source}: model features do not match the domain's "
                                 f"({first_difference(doc['feature_names'], list(feature_names))})")
        if label_names is not None and list(doc["label_names"]) != list(label_names):
            raise ModelFileError(f"{source}: model labels do not match the domain's "
                                 f"({first_difference(doc['label_names'], list(label_names))})")
        decider, codes = rebuild(loader_for(kind, source), doc, source)
        return cls(decider, codes, kind=kind, feature_names=doc["feature_names"],
                   label_names=doc["label_names"], domain=doc.get("domain"), source=source)

    def decide(self, x: np.ndarray) -> int:
        """The label code for one feature row (float64, in `feature_names` order)."""
        t0 = time.perf_counter_ns()
        code = int(self._codes[self._decider.decide_one(x)])
        self._latencies_ns.append(time.perf_counter_ns() - t0)
        return code

    def fresh(self) -> DecisionEngine:
        """The same loaded model with no decision history (its latencies start empty): load once, play many games."""
        other = copy.copy(self)
        other._latencies_ns = []
        return other

    def decide_name(self, x: np.ndarray) -> str:
        return self.label_names[self.decide(x)]

    def latency(self) -> LatencySummary:
        """Median, p99 and max time per decision so far, in microseconds."""
        if not self._latencies_ns:
            return LatencySummary(0, float("nan"), float("nan"), float("nan"))
        a = np.asarray(self._latencies_ns, dtype=np.float64) / 1000.0
        return LatencySummary(a.size, float(np.median(a)), float(np.percentile(a, 99)), float(a.max()))

    def latencies_ns(self) -> np.ndarray:
        """Every decision's time so far, in nanoseconds (int64), in call order."""
        return np.asarray(self._latencies_ns, dtype=np.int64)

    def reset_latency(self) -> None:
        self._latencies_ns.clear()
