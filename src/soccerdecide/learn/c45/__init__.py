"""Quinlan's C4.5 Release 8 decision trees, tree for tree (domain-free).

Modules follow R8's source files: `split` (info.c, discr.c, contin.c, subset.c), `tree` (build.c),
`prune` (prune.c, stats.c), `classify` (classify.c), `export` (trees.c: the printed tree; JSON model
files; a plot), `names` (getnames.c, getdata.c), `classifier` (the scikit-learn estimator),
`report` (the c4.5 program's run report: header, evaluation tables, confusion matrix).
"""

__all__ = ["C45Classifier", "load_model", "save_model"]


def __getattr__(name: str):
    """The estimator and model-file functions, imported on first use (PEP 562): the kernels, the
    reader and the printer load without scikit-learn."""
    if name == "C45Classifier":
        from soccerdecide.learn.c45.classifier import C45Classifier

        return C45Classifier
    if name in ("load_model", "save_model"):
        from soccerdecide.learn.c45 import export

        return getattr(export, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
