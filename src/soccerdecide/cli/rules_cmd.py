"""`soccerdecide rules MODEL.json`: print a fuzzy rule model in words (and optionally plot it)."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("rules", help="print the rules of a fuzzy rule model file in words",
                              description="Print the rules of a fuzzy rule model (kind 'frbcs') in words, "
                              "with their weight, support and confidence.")
    p.add_argument("model", metavar="MODEL.json", help="model file written by `soccerdecide train frbcs`")
    p.add_argument("--class", dest="only_class", metavar="NAME", help="only the rules of this class")
    p.add_argument("--plot", metavar="PNG", help="also save a plot of the fuzzy partitions and the rules")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.learn.fuzzy.export import load_model, plot_partitions

    clf = load_model(args.model)
    text = clf.describe()
    if args.only_class is not None:
        names = clf.display_class_names_
        if args.only_class not in names:
            raise SoccerdecideError(f"--class '{args.only_class}' is not one of the classes ({', '.join(names)})")
        lines = text.splitlines()
        text = "\n".join([lines[0]] + [ln for ln in lines[1:] if ln.endswith("]")
                                       and f" THEN {args.only_class} [" in ln])
    print(text)
    if args.plot:
        plot_partitions(clf, args.plot)
        print(f"wrote {args.plot}")
    return 0
