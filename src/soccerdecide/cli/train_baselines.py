"""`soccerdecide train c45` and `soccerdecide train mlp`: the other two learners of seed A's Table 2.

Entries of `train_cmd.LEARNERS` (options + run); the saved files are the model files the decision
engine loads, with the dataset's feature names and readable label names.
"""

from __future__ import annotations

import argparse


def c45_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("-m", "--min-objs", type=int, default=2,
                   help="C4.5's -m: a test needs two branches with at least this many cases (default 2)")
    p.add_argument("-c", "--cf", type=float, default=25.0,
                   help="C4.5's -c: pruning confidence in percent (default 25)")
    p.add_argument("--unpruned", action="store_true", help="decide with the unpruned tree")


def c45_run(args: argparse.Namespace, ds) -> list[str]:
    from soccerdecide.cli.train_cmd import fit_with_options
    from soccerdecide.learn.c45.classifier import C45Classifier
    from soccerdecide.learn.kinds import save_model

    model = fit_with_options(C45Classifier(min_objs=args.min_objs, cf=args.cf / 100.0, prune=not args.unpruned,
                                           classes=list(range(len(ds.classes)))), ds.X, ds.y,
                             {"min_objs": "--min-objs", "cf": "--cf (given in percent)"})
    save_model("c45", model, args.output, feature_names=ds.feature_names, label_names=list(ds.class_names),
               domain=args.domain)
    acc = model.score(ds.X, ds.y)
    return [f"tree: {model.tree_.size()} nodes ({'unpruned' if args.unpruned else 'pruned'}; "
            f"unpruned {model.tree_unpruned_.size()})", f"training accuracy: {acc:.4f}"]


def mlp_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--hidden", default="64,32", help="hidden layer sizes, comma-separated (default 64,32)")
    p.add_argument("--l2", type=float, default=1e-4, help="L2 penalty (scikit-learn's alpha, default 1e-4)")
    p.add_argument("--max-iter", type=int, default=200, help="training epochs at most (default 200)")
    p.add_argument("--seed", type=int, default=0, help="seed of the initial weights and shuffling (default 0)")


def mlp_run(args: argparse.Namespace, ds) -> list[str]:
    import warnings

    import numpy as np

    from soccerdecide.cli.train_cmd import fit_with_options
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.learn.baselines import MLPBaseline
    from soccerdecide.learn.kinds import model_size, save_model

    try:
        hidden = tuple(int(v) for v in args.hidden.split(","))
    except ValueError:
        raise SoccerdecideError(f"--hidden must be comma-separated integers (got '{args.hidden}')") from None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # convergence warnings: the epochs used are printed below
        model = fit_with_options(MLPBaseline(hidden_layer_sizes=hidden, alpha=args.l2, max_iter=args.max_iter,
                                             random_state=args.seed), ds.X, ds.y,
                                 {"hidden_layer_sizes": "--hidden", "alpha": "--l2", "max_iter": "--max-iter",
                                  "random_state": "--seed"})
    save_model("mlp", model, args.output, feature_names=ds.feature_names, label_names=list(ds.class_names),
               domain=args.domain)
    acc = float(np.mean(model.predict(ds.X) == ds.y))
    return [f"network: {len(ds.feature_names)} -> {' -> '.join(map(str, hidden))} -> {len(model.classes_)} "
            f"({model_size('mlp', model)} weights), {model.n_iter_} epochs", f"training accuracy: {acc:.4f}"]
