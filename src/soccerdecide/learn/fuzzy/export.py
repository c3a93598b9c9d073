"""Readable output of a fitted `FuzzyRuleClassifier`: rules in words, JSON model files, plots.

* `describe_rules`: one line per rule, e.g.
  "IF distance_to_ball is low (3) AND theta_to_ball is very high (5) THEN TURN_LEFT
  [w=0.73, support=0.0123, confidence=0.812]"; the number in brackets is the partition size K.
* `save_model` / `load_model`: the versioned JSON envelope of `soccerdecide.modelfile` with kind
  "frbcs"; the payload holds the parameters, the normalisation and the rules, with feature and
  class names so the rules read in words. Loading validates every field and fails with one line.
* `plot_partitions`: the 14 fuzzy sets per attribute, with the sets the rules use highlighted.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.errors import ModelFileError
from soccerdecide.learn.fuzzy.partitions import (
    N_SETS,
    PARTITION_SIZES,
    MinMaxScaling,
    set_label,
    set_triangle,
)
from soccerdecide.learn.fuzzy.rules import RuleBase
from soccerdecide.modelfile import is_label

KIND = "frbcs"
KIND_VERSION = 1
_PARAMS = ("max_length", "rules_per_class", "criterion", "rule_weight", "reasoning", "weight_passes",
           "min_support", "min_confidence", "reject_fallback")


def _names(clf, feature_names, class_names) -> tuple[list[str], list[str], list[str]]:
    """(feature names, label names for the model file, display name of each of classes_).

    `class_names` is either one name per entry of `classes_`, or (when the classes are integer
    codes, as in a soccerdecide Dataset) the names of the whole label set, indexed by the codes.
    """
    n = clf.n_features_in_
    if feature_names is None:
        feature_names = getattr(clf, "display_feature_names_", None)
    if feature_names is None and hasattr(clf, "feature_names_in_"):
        feature_names = list(clf.feature_names_in_)
    if feature_names is None:
        feature_names = [f"x{i}" for i in range(n)]
    feature_names = [str(f) for f in feature_names]
    if len(feature_names) != n:
        raise ValueError(f"{len(feature_names)} feature names for {n} features")
    classes = clf.classes_
    if class_names is None:
        label_names = getattr(clf, "display_label_names_", None) or [str(c) for c in classes]
    else:
        label_names = [str(c) for c in class_names]
    if classes.dtype.kind in "iu" and len(label_names) != len(classes):
        if classes.min() < 0 or classes.max() >= len(label_names):
            raise ValueError(f"class codes {list(classes)} do not index the {len(label_names)} label names")
        display = [label_names[int(c)] for c in classes]
    elif len(label_names) == len(classes):
        display = label_names  # one name per class (for codes 0..M-1 both readings agree)
    else:
        raise ValueError(f"{len(label_names)} class names for {len(classes)} classes")
    return feature_names, label_names, display


def rule_text(antecedent: np.ndarray, consequent: int, feature_names: list[str], class_names: list[str]) -> str:
    """"IF a is low (3) AND b is high (2) THEN C" for one rule."""
    conds = [f"{feature_names[f]} is {set_label(int(antecedent[f]))}" for f in np.flatnonzero(antecedent)]
    return f"IF {' AND '.join(conds)} THEN {class_names[consequent]}"


def describe_rules(clf, feature_names=None, class_names=None) -> str:
    """The rule base in words, one rule per line, in the order of `clf.rules_` (by class, then rank)."""
    fn, _, cn = _names(clf, feature_names, class_names)
    r = clf.rules_
    lines = [f"{len(r)} rules, {clf.reasoning.replace('_', ' ')} reasoning, "
             f"rejected patterns -> {cn[clf.fallback_code_]}"]
    width = len(str(len(r)))
    for q in range(len(r)):
        lines.append(f"R{q + 1:<{width}} {rule_text(r.antecedents[q], int(r.consequents[q]), fn, cn)} "
                     f"[w={r.weights[q]:.4g}, support={r.support[q]:.4g}, confidence={r.confidence[q]:.4g}]")
    return "\n".join(lines)


# ---- JSON ---------------------------------------------------------------------------------------------
def _label_json(v: Any) -> Any:
    return v.item() if isinstance(v, np.generic) else v


def model_payload(clf) -> dict[str, Any]:
    """The kind-specific part of the model file (see docs/frbcs.md for the fields)."""
    r = clf.rules_
    params = {k: _label_json(getattr(clf, k)) for k in _PARAMS}
    return {
        "params": params,
        "classes": [_label_json(c) for c in clf.classes_],
        "class_counts": [int(c) if float(c).is_integer() else float(c) for c in clf.class_counts_],
        "normalisation": {"min": [float(v) for v in clf.scaling_.data_min],
                          "max": [float(v) for v in clf.scaling_.data_max]},
        "training": {"n_candidates": int(clf.n_candidates_), "n_selected": int(clf.n_selected_),
                     "passes": [{"changed": h.changed, "removed": h.removed, "train_correct": h.train_correct}
                                for h in clf.weight_history_]},
        "rules": [
            {"if": [[int(f), int(r.antecedents[q, f])] for f in np.flatnonzero(r.antecedents[q])],
             "then": int(r.consequents[q]), "weight": float(r.weights[q]), "support": float(r.support[q]),
             "confidence": float(r.confidence[q]), "criterion": float(r.criterion[q])}
            for q in range(len(r))
        ],
    }


def save_model(clf, path: str | Path, *, feature_names=None, class_names=None, domain: str | None = None) -> Path:
    """Write a fitted classifier as a versioned JSON model file (atomic, deterministic bytes)."""
    from soccerdecide.modelfile import write_model_file

    fn, ln, _ = _names(clf, feature_names, class_names)
    return write_model_file(path, KIND, model_payload(clf), kind_version=KIND_VERSION,
                            feature_names=fn, label_names=ln, domain=domain)


def dumps(clf, *, feature_names=None, class_names=None, domain: str | None = None) -> str:
    """The model file's text (what `save_model` writes)."""
    from soccerdecide.modelfile import dumps_model, model_document

    fn, ln, _ = _names(clf, feature_names, class_names)
    return dumps_model(model_document(KIND, model_payload(clf), kind_version=KIND_VERSION,
                                      feature_names=fn, label_names=ln, domain=domain))


class _Check:
    """Field-by-field validation with messages naming the file and the field."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, msg: str) -> ModelFileError:
        return ModelFileError(f"{self.source}: model.{where}: {msg}")

    def get(self, d: dict, key: str, typ, where: str):
        if not isinstance(d, dict) or key not in d:
            raise self.fail(where, f"missing field '{key}'")
        v = d[key]
        ok = isinstance(v, typ) and not (typ in (int, (int, float)) and isinstance(v, bool))
        if not ok:
            name = typ.__name__ if isinstance(typ, type) else "number"
            raise self.fail(f"{where}.{key}", f"expected {name}, got {type(v).__name__}")
        return v


def from_document(doc: dict[str, Any], source: str):
    """Rebuild a fitted `FuzzyRuleClassifier` from a validated envelope (raises ModelFileError)."""
    from soccerdecide.learn.fuzzy.classifier import FuzzyRuleClassifier
    from soccerdecide.learn.fuzzy.weights import PassReport

    ck = _Check(source)
    m = doc["model"]
    num = (int, float)
    params = ck.get(m, "params", dict, "")
    kwargs = {}
    for k in _PARAMS:
        if k not in params:
            raise ck.fail("params", f"missing field '{k}'")
        kwargs[k] = params[k]
    clf = FuzzyRuleClassifier(**kwargs)
    from soccerdecide.learn.constraints import validate_params

    try:
        validate_params(clf)
    except (ValueError, TypeError) as exc:
        raise ck.fail("params", str(exc).splitlines()[0]) from None
    classes = ck.get(m, "classes", list, "")
    if not all(is_label(c) for c in classes):
        raise ck.fail("classes", "labels must be strings or numbers")
    if len(classes) < 2 or len(set(map(repr, classes))) != len(classes):
        raise ck.fail("classes", "needs at least 2 distinct labels")
    counts = ck.get(m, "class_counts", list, "")
    if len(counts) != len(classes) or not all(isinstance(c, num) and not isinstance(c, bool) and np.isfinite(c)
                                              and c >= 0 for c in counts):
        raise ck.fail("class_counts", f"expected {len(classes)} non-negative numbers (summed pattern weights)")
    norm = ck.get(m, "normalisation", dict, "")
    lo = ck.get(norm, "min", list, "normalisation")
    hi = ck.get(norm, "max", list, "normalisation")
    n = len(lo)
    if n == 0 or len(hi) != n or not all(isinstance(v, num) and not isinstance(v, bool) for v in lo + hi):
        raise ck.fail("normalisation", "min and max must be equal-length lists of numbers")
    if any(b < a for a, b in zip(lo, hi, strict=True)):
        raise ck.fail("normalisation", "a max is below its min")
    if len(doc["feature_names"]) != n:
        raise ModelFileError(f"{source}: {len(doc['feature_names'])} feature_names for {n} features")
    labels = [str(v) for v in doc["label_names"]]
    ints = all(isinstance(c, int) and not isinstance(c, bool) for c in classes)
    if len(labels) != len(classes) and not (ints and all(0 <= c < len(labels) for c in classes)):
        raise ModelFileError(f"{source}: classes {classes} do not match the {len(labels)} label_names")
    rules = ck.get(m, "rules", list, "")
    R = len(rules)
    ante = np.zeros((R, n), dtype=np.int8)
    cons = np.zeros(R, dtype=np.int64)
    cols = {k: np.zeros(R) for k in ("weight", "support", "confidence", "criterion")}
    for q, rule in enumerate(rules):
        w = f"rules[{q}]"
        conds = ck.get(rule, "if", list, w)
        if not 1 <= len(conds) <= 3:
            raise ck.fail(f"{w}.if", "a rule has 1 to 3 conditions")
        for c in conds:
            if (not isinstance(c, list) or len(c) != 2 or not all(isinstance(v, int) and not isinstance(v, bool) for v in c)
                    or not 0 <= c[0] < n or not 1 <= c[1] <= N_SETS or ante[q, c[0]] != 0):
                raise ck.fail(f"{w}.if", f"condition {c!r} is not [attribute 0..{n - 1}, set 1..{N_SETS}] "
                              "on a distinct attribute")
            ante[q, c[0]] = c[1]
        then = ck.get(rule, "then", int, w)
        if not 0 <= then < len(classes):
            raise ck.fail(f"{w}.then", f"class index {then} out of range 0..{len(classes) - 1}")
        cons[q] = then
        for k in cols:
            cols[k][q] = ck.get(rule, k, num, w)
        if not cols["weight"][q] > 0:
            raise ck.fail(f"{w}.weight", "must be positive")
    clf.classes_ = np.asarray(classes)
    clf.n_features_in_ = n
    clf.class_counts_ = np.asarray(counts, dtype=np.int64 if all(isinstance(c, int) for c in counts) else np.float64)
    clf.scaling_ = MinMaxScaling(np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64))
    try:
        clf.fallback_code_ = clf._fallback_code()
    except ValueError as exc:
        raise ck.fail("params.reject_fallback", str(exc)) from None
    training = m.get("training", {}) if isinstance(m.get("training"), dict) else {}
    clf.n_candidates_ = int(training.get("n_candidates", 0))
    clf.n_selected_ = int(training.get("n_selected", R))
    clf.weight_history_ = [PassReport(int(p["changed"]), int(p["removed"]), int(p["train_correct"]))
                           for p in training.get("passes", []) if isinstance(p, dict)]
    clf.fit_times_ = {}
    clf.fit_cpu_times_ = {}
    clf._set_rules(RuleBase(ante, cons, cols["weight"], cols["confidence"], cols["support"], cols["criterion"]))
    clf.display_feature_names_ = [str(s) for s in doc["feature_names"]]
    clf.display_label_names_ = labels
    clf.display_class_names_ = _names(clf, None, labels)[2]
    return clf


def load_model(path: str | Path):
    """Read and validate a "frbcs" model file; returns a fitted `FuzzyRuleClassifier`."""
    from soccerdecide.modelfile import read_model_file, rebuild

    doc = read_model_file(path, expected_kind=KIND, supported_kind_version=KIND_VERSION)
    return rebuild(from_document, doc, str(path))


def loads(text: str, source: str = "<string>"):
    """Like `load_model`, from the file's text."""
    from soccerdecide.modelfile import parse_model_document, rebuild

    doc = parse_model_document(text, source, expected_kind=KIND, supported_kind_version=KIND_VERSION)
    return rebuild(from_document, doc, source)


# ---- plot ---------------------------------------------------------------------------------------------
def plot_partitions(clf, path: str | Path, feature_names=None, class_names=None, max_features: int = 12) -> Path:
    """PNG of the fuzzy partitions of the attributes the rules use, one panel per attribute.

    Each panel stacks the four partitions (K = 2..5); every triangle is drawn in grey and the sets
    used by rules are filled in the colour of the rule's class, with the number of rules using them.
    The x axis shows the attribute in its own units (training min .. max).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from soccerdecide.atomicio import atomic_write_path

    fn, _, cn = _names(clf, feature_names, class_names)
    r = clf.rules_
    used = [f for f in range(clf.n_features_in_) if (r.antecedents[:, f] > 0).any()] or [0]
    used = used[:max_features]
    cols = min(3, len(used))
    rows = int(np.ceil(len(used) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.2 * rows), squeeze=False)
    cmap = plt.get_cmap("tab10")
    xs = np.linspace(0, 1, 201)
    for ax, f in zip(axes.ravel(), used, strict=False):
        lo, hi = clf.scaling_.data_min[f], clf.scaling_.data_max[f]
        for row, big_k in enumerate(PARTITION_SIZES):
            base = (len(PARTITION_SIZES) - 1 - row) * 1.2
            first = sum(PARTITION_SIZES[:row]) + 1
            for s in range(first, first + big_k):
                a, b, c = set_triangle(s)
                ys = np.maximum(0, 1 - np.abs(xs - b) / (b - a))
                ax.plot(lo + xs * (hi - lo), base + ys, color="0.75", lw=0.8)
                users = np.flatnonzero(r.antecedents[:, f] == s)
                if users.size:
                    cls = np.bincount(r.consequents[users], minlength=len(cn)).argmax()
                    ax.fill_between(lo + xs * (hi - lo), base, base + ys, color=cmap(cls % 10), alpha=0.55)
                    ax.text(lo + b * (hi - lo), base + 1.02, str(users.size), ha="center", va="bottom", fontsize=7)
            ax.text(lo - 0.02 * (hi - lo), base + 0.5, f"K={big_k}", ha="right", va="center", fontsize=7)
        ax.set_title(fn[f], fontsize=9)
        ax.set_yticks([])
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(used):]:
        ax.axis("off")
    handles = [plt.Rectangle((0, 0), 1, 1, color=cmap(c % 10), alpha=0.55) for c in range(len(cn))]
    fig.legend(handles, cn, loc="lower center", ncol=min(len(cn), 6), fontsize=8, frameon=False)
    fig.suptitle(f"Fuzzy partitions and the sets used by the {len(r)} rules (numbers: rules using a set)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    out = Path(path)
    with atomic_write_path(out) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return out
