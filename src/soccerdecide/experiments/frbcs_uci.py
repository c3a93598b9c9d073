"""Accuracy sanity of `FuzzyRuleClassifier` on scikit-learn's iris and wine (stratified 10-fold).

`python -m soccerdecide.experiments.frbcs_uci` prints the Markdown table of docs/frbcs.md: mean and
standard deviation of the test accuracy over the folds of `soccerdecide.data.folds.stratified_folds`
(seed 0), next to a CART tree and the majority-class baseline. "strict" counts rejected patterns
as errors (Ishibuchi's convention); the other columns use the majority fallback.
"""

from __future__ import annotations

import numpy as np

from soccerdecide.experiments import markdown as md


def _models():
    from sklearn.dummy import DummyClassifier
    from sklearn.tree import DecisionTreeClassifier

    from soccerdecide.learn.fuzzy import FuzzyRuleClassifier

    return [
        ("FRBCS single winner, 3 passes (default)", lambda: FuzzyRuleClassifier(), True),
        ("FRBCS weighted vote, 3 passes", lambda: FuzzyRuleClassifier(reasoning="weighted_vote"), True),
        ("FRBCS single winner, CF_II only (no learning)", lambda: FuzzyRuleClassifier(weight_passes=0), True),
        ("CART (DecisionTreeClassifier)", lambda: DecisionTreeClassifier(random_state=0), False),
        ("majority class", lambda: DummyClassifier(strategy="most_frequent"), False),
    ]


def accuracy_table(n_splits: int = 10, seed: int = 0) -> str:
    from sklearn.datasets import load_iris, load_wine

    from soccerdecide.data.folds import stratified_folds

    sets = [("iris", load_iris(return_X_y=True)), ("wine", load_wine(return_X_y=True))]
    lines = md.table(["model", *(f"{name} {what}" for name, _ in sets for what in ("accuracy", "strict", "rules"))],
                     [], "l" * (1 + 3 * len(sets)))
    for label, make, fuzzy in _models():
        cells = []
        for _, (X, y) in sets:
            acc, strict, rules = [], [], []
            for train, test in stratified_folds(y, n_splits, seed=seed):
                model = make().fit(X[train], y[train])
                acc.append(model.score(X[test], y[test]))
                if fuzzy:
                    strict.append(model.score_strict(X[test], y[test]))
                    rules.append(model.n_rules_)
            cells.append(f"{np.mean(acc):.3f} ± {np.std(acc):.3f}")
            cells.append(f"{np.mean(strict):.3f} ± {np.std(strict):.3f}" if fuzzy else "")
            cells.append(f"{np.mean(rules):.1f}" if fuzzy else "")
        lines.append(md.row([label, *cells]))
    return "\n".join(lines)


if __name__ == "__main__":
    print(accuracy_table())
