"""Fuzzy rule-based classification (seed A): domain-free, scikit-learn compatible.

Modules follow the method's steps: `partitions` (fuzzification), `rules` (generation, selection),
`weights` (rule-weight learning), `reasoning` (single winner, weighted vote), `classifier`
(`FuzzyRuleClassifier`), `export` (rules in words, JSON model files, plots).
"""

from soccerdecide.learn.fuzzy.classifier import FuzzyRuleClassifier

__all__ = ["FuzzyRuleClassifier"]
