"""Fuzzy rule-based classification (seed A): domain-free, scikit-learn compatible.

Modules follow the method's steps: `partitions` (fuzzification), `rules` (generation, selection),
`weights` (rule-weight learning), `reasoning` (single winner, weighted vote), `classifier`
(`FuzzyRuleClassifier`), `export` (rules in words, JSON model files, plots).

The package imports its estimator on first use (PEP 562), so that `soccerdecide.learn.fuzzy.options`
and other light modules load without scikit-learn.
"""

__all__ = ["FuzzyRuleClassifier"]


def __getattr__(name: str):
    if name == "FuzzyRuleClassifier":
        from soccerdecide.learn.fuzzy.classifier import FuzzyRuleClassifier

        return FuzzyRuleClassifier
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
