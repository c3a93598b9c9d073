"""The FRBCS's option names (reasoning methods, rule weights, selection criteria), free of numpy.

The command line offers them as choices when it builds its parser, which every `soccerdecide`
process does; keeping them here lets it do so without importing the learner (numpy, scikit-learn).
"""

REASONING = ("single_winner", "weighted_vote")
RULE_WEIGHTS = ("CF_I", "CF_II", "CF_III", "CF_IV", "none")
CRITERIA = ("e", "support", "confidence", "product")
