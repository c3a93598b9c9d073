"""The c4.5 program's run report (R8 c4.5.c main, besttree.c Evaluate, confmat.c), line for line.

`run_report` reads STEM.names / STEM.data (and STEM.test with `unseens`), grows and prunes the
tree with the given options and returns the text the original program prints, so old C4.5 runs can
be diffed against ours. Only the date in the header differs; pass `date` to fix it.

It works on the cases as read (`internal_matrix`), not through `C45Classifier`: the estimator
would import scikit-learn and pandas, which cost a process more than C4.5 takes on a file of a
few hundred cases. The model file it writes (STEM.tree) is the one `C45Classifier.save` writes
for the same fit (`C45Classifier.load` reads it).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soccerdecide.data.c45names import Cases, NamesFile, read_cases, read_names
from soccerdecide.errors import DataError
from soccerdecide.learn.c45.split import F32
from soccerdecide.learn.c45.tree import Attribute, Node

TITLE = "C4.5 [release 8] decision tree generator"


def ctime_text(epoch: float | None = None) -> str:
    """C's ctime() text without the newline, e.g. 'Sun Dec 13 15:40:07 2026'."""
    t = time.localtime(epoch)
    return time.strftime("%a %b ", t) + f"{t.tm_mday:2d}" + time.strftime(" %H:%M:%S %Y", t)


def header(date: str) -> str:
    return f"\n{TITLE}\t{date}\n" + "-" * len(TITLE) + "\n"


@dataclass
class Option:
    """One option as the C program echoes it, in command-line order."""

    flag: str
    value: str | None = None

    def text(self) -> str:
        if self.flag == "f":
            return f"\tFile stem <{self.value}>\n"
        if self.flag == "u":
            return "\tTrees evaluated on unseen cases\n"
        if self.flag == "s":
            return "\tTests on discrete attribute groups\n"
        if self.flag == "g":
            return "\tGain criterion used\n"
        if self.flag == "m":
            return f"\tSensible test requires 2 branches with >={int(self.value)} cases\n"
        if self.flag == "c":
            return f"\tPruning confidence level {float(F32(float(self.value))):g}%\n"
        if self.flag == "t":
            return f"\tWindowing enabled with {int(self.value)} trials\n"
        if self.flag == "w":
            return f"\tInitial window size of {int(self.value)} items\n"
        if self.flag == "i":
            return f"\tMaximum window increment of {int(self.value)} items\n"
        if self.flag == "p":
            return "\tProbability thresholds used\n"
        raise ValueError(f"unknown option {self.flag}")


def cases_frame(names: NamesFile, cases: Cases):
    """The cases as a DataFrame: float columns and pandas Categoricals with the declared values."""
    import pandas as pd

    data = {}
    for a, col in zip(names.used, cases.columns, strict=True):
        if a.kind == "continuous":
            data[a.name] = col
        else:
            data[a.name] = pd.Categorical.from_codes(col - 1, categories=pd.Index(list(a.values), dtype=object))
    return pd.DataFrame(data)


def evaluation_table(pairs: list[tuple[Node, Node]], Z: np.ndarray, y_codes: np.ndarray, saved: int,
                     confusion: bool, class_names: list[str], max_code: int) -> str:
    """Evaluate(): per trial the before/after pruning table (a "Trial" column when there are
    several), and with `confusion` the confusion matrix of the saved tree."""
    from soccerdecide.learn.c45.rules import confusion_text
    from soccerdecide.learn.c45.window import category

    n = len(y_codes)
    k = len(class_names)
    many = len(pairs) > 1
    out = ["\n"]
    if many:
        out.append("Trial\t Before Pruning           After Pruning\n"
                   "-----\t----------------   ---------------------------\n")
    else:
        out.append("\t Before Pruning           After Pruning\n\t----------------   ---------------------------\n")
    out.append("\tSize      Errors   Size      Errors   Estimate\n\n")
    denom = n + 0.0 if n else 1.0
    mat = np.zeros((k, k), dtype=np.int64)
    for t, (raw, pruned) in enumerate(pairs):
        raw_pred = category(raw, Z, k, max_code)
        pruned_pred = category(pruned, Z, k, max_code)
        raw_err = int((raw_pred != y_codes).sum())
        pr_err = int((pruned_pred != y_codes).sum())
        if t == saved:
            np.add.at(mat, (y_codes, pruned_pred), 1)
        estimate = float(F32(F32(100 * F32(pruned.errors)) / F32(pruned.items))) if pruned.items else 0.0
        out.append(("%4d" % t if many else "")  # noqa: UP031 - R8's format
                   + "\t%4d  %3d(%4.1f%%)   %4d  %3d(%4.1f%%)    (%4.1f%%)%s\n" % (  # noqa: UP031
                       raw.size(), raw_err, 100.0 * raw_err / denom, pruned.size(), pr_err, 100.0 * pr_err / denom,
                       estimate, "   <<" if t == saved else ""))
    if confusion:
        out.append(confusion_text(mat, class_names))
    return "".join(out)


def internal_matrix(names: NamesFile, cases: Cases, n_values: list[int] | None = None) -> np.ndarray:
    """The cases as the tree code reads them (what `C45Classifier` makes of `cases_frame`):
    continuous values (NaN unknown) and discrete codes 1..V (0 unknown). `n_values`: per used
    attribute, the number of values the tree knows; codes past it (values a test file added to a
    `discrete N` attribute) become unknown, as the estimator encodes unseen values."""
    cols = []
    for j, (a, col) in enumerate(zip(names.used, cases.columns, strict=True)):
        if a.kind == "continuous":
            cols.append(col)
            continue
        codes = col.astype(np.float64)
        if n_values is not None:
            codes[col > n_values[j]] = 0.0
        cols.append(codes)
    return np.column_stack(cols) if cols else np.zeros((len(cases.y), 0))


@dataclass
class RunResult:
    """The report's text and what the saved tree's model file (STEM.tree) is made of."""

    text: str
    head: dict  # the model file payload without its node lists (`export.payload_head`)
    pruned: Node  # the saved tree, pruned
    unpruned: Node  # ... and unpruned
    attributes: list[Attribute]
    class_names: list[str]

    @property
    def payload(self) -> dict:
        """The saved tree's model-file payload (what STEM.tree holds under "model")."""
        from soccerdecide.learn.c45.export import tree_to_json

        return {**self.head, "pruned_tree": tree_to_json(self.pruned), "unpruned_tree": tree_to_json(self.unpruned)}

    def save_model(self, path: str | Path) -> Path:
        """Write the model file the run saved as STEM.tree to `path` too."""
        from soccerdecide.learn.c45.export import write_tree_model_nodes

        return write_tree_model_nodes(path, self.head, self.pruned, self.unpruned, self.attributes, self.class_names)


def run_report(stem: str, options: list[Option], *, unseens: bool = False, min_objs: int = 2, cf: float = 25.0,
               subset: bool = False, gain_ratio: bool = True, trials: int | None = None, window: int = 0,
               increment: int = 0, probthresh: bool = False, date: str | None = None) -> RunResult:
    """What `c4.5 -f STEM [options]` prints, and the saved tree's model file.

    `trials`/`window`/`increment` turn windowing on (R8's -t/-w/-i; 10 trials unless given),
    `probthresh` soft thresholds (-p). Writes STEM.unpruned (every trial's tree, for c45rules) and
    STEM.tree (the saved pruned tree, a model file) as the C program writes its tree files.

    Python's cyclic garbage collector is paused meanwhile: the run makes no reference cycles, and on
    a big file its collections, each walking every node and case made so far, cost a sixth or more
    of the run.
    """
    import gc

    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _run_report(stem, options, unseens=unseens, min_objs=min_objs, cf=cf, subset=subset,
                           gain_ratio=gain_ratio, trials=trials, window=window, increment=increment,
                           probthresh=probthresh, date=date)
    finally:
        if was_enabled:
            gc.enable()


def _run_report(stem: str, options: list[Option], *, unseens: bool, min_objs: int, cf: float, subset: bool,
                gain_ratio: bool, trials: int | None, window: int, increment: int, probthresh: bool,
                date: str | None) -> RunResult:
    from soccerdecide.learn.c45.export import payload_head, print_tree, write_tree_model_nodes
    from soccerdecide.learn.c45.prune import prune_tree
    from soccerdecide.learn.c45.tree import C45Tree, GrowOptions, grow_tree
    from soccerdecide.learn.c45.treefile import save_trees
    from soccerdecide.learn.c45.window import Softener, Windowing

    out = [header(date if date is not None else ctime_text())]
    if options:
        out.append("\n    Options:\n")
        out.extend(o.text() for o in options)
    from soccerdecide.learn.c45.fastread import read_cases as read_cases_fast

    names = read_names(f"{stem}.names")
    cases = read_cases_fast(f"{stem}.data", names)
    if not len(cases.y):
        raise DataError("no cases (the file holds no data line): nothing to learn from", file=f"{stem}.data")
    out.append(f"\nRead {len(cases.y)} cases ({len(names.attributes)} attributes) from {stem}.data\n")
    attributes = tree_attributes(names)
    class_names = list(names.class_names)
    Z = internal_matrix(names, cases)
    cf_fraction = float(F32(cf)) / 100.0
    opts = GrowOptions(min_objs=int(min_objs), subset=bool(subset), gain_ratio=bool(gain_ratio))
    batch = trials is None and not window and not increment
    if batch:
        unpruned = grow_tree(Z, cases.y, attributes, class_names, opts)
        pruned, changed = prune_tree(unpruned, Z, cases.y, cf_fraction, subset=bool(subset))
        out.append("\n")
        out.append(print_tree(unpruned))
        if changed:
            out.append("\nSimplified ")
            out.append(print_tree(pruned))
        pairs = [(unpruned.root, pruned.root)]
        best = 0
        items = None
    else:
        win = Windowing(Z, cases.y, attributes, class_names, opts, cf_fraction,
                        10 if trials is None else trials, window, increment)
        found, best = win.run(out)
        pairs = [(t.raw, t.pruned) for t in found]
        changed = found[best].changed
        items = win.items
    if probthresh:
        out.append("Softening thresholds" + ("" if batch else f" for best tree from trial {best}") + "\n")
        Softener(Z, cases.y, len(class_names), attributes, items).soften(pairs[best][1], out)
        out.append("\n")
        out.append(print_tree(C45Tree(pairs[best][1], list(attributes), class_names)))
    # R8 saves the unpruned tree(s) for c4.5rules and the pruned one ("Tree saved"); ours are JSON
    save_trees(f"{stem}.unpruned", [raw for raw, _ in pairs], attributes, class_names)
    head = payload_head(attributes, [list(a.values) if a.kind != "continuous" else None for a in names.used],
                        class_names, "dataframe", {"min_objs": min_objs, "cf": cf_fraction, "subset": subset,
                                                   "gain_ratio": gain_ratio, "prune": True}, changed)
    write_tree_model_nodes(f"{stem}.tree", head, pairs[best][1], pairs[best][0], attributes, class_names)
    out.append("\nTree saved\n" if len(pairs) == 1 else f"\nBest tree from trial {best} saved\n")
    max_code = max([len(a.values) for a in attributes if a.is_discrete] or [0])
    out.append(f"\n\nEvaluation on training data ({len(cases.y)} items):\n")
    out.append(evaluation_table(pairs, Z, cases.y, best, False, class_names, max_code))
    if unseens:
        known = [len(a.values) for a in attributes]
        test = read_cases_fast(f"{stem}.test", names)
        out.append(f"\nEvaluation on test data ({len(test.y)} items):\n")
        out.append(evaluation_table(pairs, internal_matrix(names, test, known), test.y, best, True, class_names,
                                    max_code))
    return RunResult("".join(out), head, pairs[best][1], pairs[best][0], attributes, class_names)


def stem_path(stem: str | Path) -> str:
    return str(stem)


# -- c4.5rules -----------------------------------------------------------------------------------------
RULES_TITLE = "C4.5 [release 8] rule generator"


class RulesOption(Option):
    """One c4.5rules option as the C program echoes it (the shared ones as c4.5 echoes them)."""

    def text(self) -> str:
        if self.flag == "u":
            return "\tRulesets evaluated on unseen cases\n"
        if self.flag == "r":
            return f"\tRedundancy factor {float(F32(float(self.value))):g}\n"
        if self.flag == "F":
            return f"\tSignificance test in rule pruning, threshold {float(F32(float(self.value))):g}%\n"
        if self.flag == "a":
            return "\tSimulated annealing for selecting rules\n"
        return super().text()


def cases_matrix(cases: Cases) -> np.ndarray:
    """The cases in the estimator's internal encoding: floats (NaN = ?) and value codes (0 = ?)."""
    return np.column_stack([c.astype(np.float64) for c in cases.columns]) if cases.columns else \
        np.zeros((len(cases.y), 0))


def tree_attributes(names: NamesFile) -> list[Attribute]:
    """The used attributes as the tree code describes them."""
    return [Attribute(a.name, "continuous") if a.kind == "continuous" else Attribute(a.name, "discrete", tuple(a.values))
            for a in names.used]


@dataclass
class RulesResult:
    text: str
    rulesets: list  # RuleSet per tree, then the composite one when there are several trees


def run_rules_report(stem: str, options: list[RulesOption], *, unseens: bool = False, cf: float = 25.0,
                     redundancy: float = 1.0, sig_threshold: float | None = None, anneal: bool = False,
                     date: str | None = None) -> RulesResult:
    """What `c4.5rules -f STEM [options]` prints after a `c4.5 -f STEM` run saved STEM.unpruned."""
    from soccerdecide.learn.c45.rules import RuleBuilder, RuleOptions, evaluate_rulesets
    from soccerdecide.learn.c45.treefile import load_trees

    d = date if date is not None else ctime_text()
    out = [f"\n{RULES_TITLE}\t{d}\n" + "-" * len(RULES_TITLE) + "\n"]
    if options:
        out.append("\n    Options:\n")
        out.extend(o.text() for o in options)
    names = read_names(f"{stem}.names")
    cases = read_cases(f"{stem}.data", names)
    out.append(f"\nRead {len(cases.y)} cases ({len(names.attributes)} attributes) from {stem}\n")
    attributes = tree_attributes(names)
    trees = load_trees(f"{stem}.unpruned", attributes, names.class_names)
    X = cases_matrix(cases)
    opts = RuleOptions(cf=float(F32(F32(cf) / F32(100.0))),
                       redundancy=float(F32(redundancy)),
                       sig_threshold=None if sig_threshold is None else float(F32(F32(sig_threshold) / F32(100.0))),
                       anneal=anneal)
    builder = RuleBuilder(X, cases.y, attributes, list(names.class_names), opts)
    rulesets = []
    for t, tree in enumerate(trees):
        out.append(f"\n------------------\nProcessing tree {t}\n")
        rs = builder.ruleset_from_tree(tree, t)
        out.append(f"\nFinal rules from tree {t}:\n")
        out.append(rs.text())
        rulesets.append(rs)
    if len(rulesets) > 1:
        comp = builder.composite(rulesets)
        out.append("\nComposite ruleset:\n")
        out.append(comp.text())
        rulesets.append(comp)
    out.append(f"\n\nEvaluation on training data ({len(cases.y)} items):\n")
    out.append(evaluate_rulesets(rulesets, X, cases.y, True))
    if unseens:
        test = read_cases(f"{stem}.test", names)
        out.append(f"\nEvaluation on test data ({len(test.y)} items):\n")
        out.append(evaluate_rulesets(rulesets, cases_matrix(test), test.y, False))
    return RulesResult("".join(out), rulesets)
