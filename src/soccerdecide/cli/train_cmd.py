"""`soccerdecide train LEARNER DATA -o MODEL.json`: learn a model from a dataset file.

One sub-command per learner. A learner is a `Learner` entry in `LEARNERS`: its name, a help line,
a function adding its options and a function building the (unfitted) estimator from the parsed
options plus the one that saves it. Adding `train c45` or `train mlp` is one more entry.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from soccerdecide.cli import train_baselines as _baselines


@dataclass(frozen=True)
class Learner:
    name: str
    help: str
    add_options: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace, Any], list[str]]  # (args, dataset) -> lines to print; writes args.output
    takes_unknowns: bool = False  # NaN features (a player not seen) are C4.5's unknown values


def fit_with_options(estimator: Any, X: Any, y: Any, options: dict[str, str]) -> Any:
    """`estimator.fit(X, y)`; a parameter its constraints refuse is one line that names the option too
    (`options`: parameter -> command-line option). The estimator checks its parameters, not the CLI."""
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.learn.constraints import InvalidParameterError

    try:
        return estimator.fit(X, y)
    except InvalidParameterError as exc:
        option = options.get(exc.parameter or "")
        if option is None:
            raise
        raise SoccerdecideError(f"{option}: {exc}") from None


# ---- frbcs ---------------------------------------------------------------------------------------------
def _frbcs_options(p: argparse.ArgumentParser) -> None:
    from soccerdecide.learn.fuzzy.options import CRITERIA, REASONING, RULE_WEIGHTS

    p.add_argument("--max-length", type=int, default=2, choices=(1, 2, 3),
                   help="longest rule, in conditions (default: 2, as seed A)")
    p.add_argument("--rules-per-class", type=int, default=100, metavar="Q",
                   help="candidate rules kept per class before weight learning (default: 100)")
    p.add_argument("--criterion", default="e", choices=CRITERIA,
                   help="rule evaluation criterion for the selection; e is seed A's e(R) (default: e)")
    p.add_argument("--rule-weight", default="CF_II", choices=RULE_WEIGHTS,
                   help="heuristic rule weight, the start of weight learning (default: CF_II)")
    p.add_argument("--reasoning", default="single_winner", choices=REASONING,
                   help="fuzzy reasoning method (default: single_winner, as seed A)")
    p.add_argument("--passes", type=int, default=3,
                   help="passes of critical-pattern weight learning, 0 = none (default: 3, as seed A)")
    p.add_argument("--min-support", type=float, default=0.0, help="minimum support of a rule (default: 0)")
    p.add_argument("--min-confidence", type=float, default=0.0, help="minimum confidence of a rule (default: 0)")
    p.add_argument("--reject-fallback", default="majority", metavar="LABEL",
                   help="answer when no rule fires or classes tie: 'majority' or a class name (default: majority)")
    p.add_argument("--plot", metavar="PNG", help="also save a plot of the fuzzy partitions and the rules")


def _frbcs_run(args: argparse.Namespace, ds) -> list[str]:
    import numpy as np

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
    from soccerdecide.learn.fuzzy.export import plot_partitions, save_model

    fallback: Any = args.reject_fallback
    if fallback != "majority":
        names = list(ds.class_names)
        values = list(ds.classes)
        if fallback in names:
            fallback = names.index(fallback)
        elif fallback in values:
            fallback = values.index(fallback)
        else:
            raise SoccerdecideError(f"--reject-fallback '{fallback}' is not 'majority' or one of the classes "
                                    f"({', '.join(names)})")
    clf = FuzzyRuleClassifier(max_length=args.max_length, rules_per_class=args.rules_per_class,
                              criterion=args.criterion, rule_weight=args.rule_weight, reasoning=args.reasoning,
                              weight_passes=args.passes, min_support=args.min_support,
                              min_confidence=args.min_confidence, reject_fallback=fallback)
    present = np.unique(ds.y)
    fit_with_options(clf, ds.X, ds.y, {"rules_per_class": "--rules-per-class", "weight_passes": "--passes",
                                       "min_support": "--min-support", "min_confidence": "--min-confidence",
                                       "max_length": "--max-length"})
    # classes_ are the codes present in the data; the model file names the whole label set
    save_model(clf, args.output, feature_names=ds.feature_names, class_names=list(ds.class_names),
               domain=args.domain)
    codes = clf.predict_with_reject(ds.X)
    acc, strict = clf.score(ds.X, ds.y), clf.score_strict(ds.X, ds.y)
    times = ", ".join(f"{k} {v:.2f} s" for k, v in clf.fit_times_.items())
    lines = [
        f"classes present: {len(present)} of {len(ds.classes)}",
        f"candidates: {clf.n_candidates_}, selected: {clf.n_selected_} "
        f"({clf.rules_per_class} per class), after weight learning: {clf.n_rules_} rules",
        f"training accuracy: {acc:.4f} (rejected rows as errors: {strict:.4f}, "
        f"rejected: {np.mean(codes < 0):.2%})",
        f"steps: {times}",
    ]
    if args.plot:
        plot_partitions(clf, args.plot, feature_names=ds.feature_names, class_names=list(ds.class_names))
        lines.append(f"wrote {args.plot}")
    return lines


LEARNERS: list[Learner] = [
    Learner("frbcs", "fuzzy rule-based classifier (seed A): rules of 1..L conditions on 14 fuzzy sets",
            _frbcs_options, _frbcs_run),
    Learner("c45", "C4.5 Release 8 decision tree (seed B; seed A's Table 2 baseline)",
            _baselines.c45_options, _baselines.c45_run, takes_unknowns=True),
    Learner("mlp", "2-layer MLP on scaled inputs (seed A's Table 2 baseline)", _baselines.mlp_options,
            _baselines.mlp_run),
]


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("train", help="learn a model (fuzzy rules, ...) from a dataset file",
                              description="Learn a model from a dataset file and save it as a JSON model file.")
    sub = p.add_subparsers(dest="learner", metavar="LEARNER", required=True)
    for learner in LEARNERS:
        lp = sub.add_parser(learner.name, help=learner.help, description=learner.help)
        lp.add_argument("data", metavar="DATA", help="dataset file (.csv + .schema.json, .parquet, .arff, .names)")
        lp.add_argument("-o", "--output", required=True, metavar="MODEL.json", help="model file to write")
        lp.add_argument("--domain", choices=("humanoid", "soccer2d"), default=None,
                        help="domain recorded in the model file (checked by the decision engine)")
        learner.add_options(lp)
        lp.set_defaults(func=_runner(learner))


def _runner(learner: Learner) -> Callable[[argparse.Namespace], int]:
    def run(args: argparse.Namespace) -> int:
        from soccerdecide.data.io import read_dataset
        from soccerdecide.data.validate import refuse_unknowns
        from soccerdecide.engine.domains import check_domain_features, fill_unseen_players, unseen_distance

        ds = read_dataset(args.data)
        if ds.n_rows == 0:
            from soccerdecide.errors import DataError

            raise DataError("the dataset has no rows (only its header): nothing to learn from", file=args.data)
        if args.domain is not None:
            check_domain_features(list(ds.feature_names), args.domain, args.data)
        filled = 0
        if not learner.takes_unknowns and args.domain == "soccer2d":
            ds, filled = fill_unseen_players(ds)
        if not learner.takes_unknowns:
            refuse_unknowns(ds.X, ds.feature_names, args.data, learner.name,
                            "C4.5 (train c45) takes unknown values; for seed B examples give --domain soccer2d to "
                            "fill unseen players as the model:PATH team does")
        print(f"{args.data}: {ds.n_rows} rows, {len(ds.feature_names)} features, {len(ds.classes)} classes")
        if filled:
            print(f"filled {filled} unknown value(s) (players not seen: distance {unseen_distance():g} m, angle 0) "
                  "as the model:PATH team fills them when it consults this model")
        for line in learner.run(args, ds):
            print(line)
        print(f"wrote {args.output}")
        return 0

    return run
