"""Quinlan's C4.5 Release 8 decision trees, tree for tree (domain-free).

Modules follow R8's source files: `split` (info.c, discr.c, contin.c, subset.c), `tree` (build.c),
`prune` (prune.c, stats.c), `classify` (classify.c), `export` (trees.c: the printed tree; JSON model
files; a plot), `names` (getnames.c, getdata.c), `classifier` (the scikit-learn estimator),
`report` (the c4.5 program's run report: header, evaluation tables, confusion matrix).
"""

from soccerdecide.learn.c45.classifier import C45Classifier
from soccerdecide.learn.c45.export import load_model, save_model

__all__ = ["C45Classifier", "load_model", "save_model"]
