"""`soccerdecide c45`: run C4.5 Release 8 on STEM.names/.data(/.test) and print what c4.5 prints."""

from __future__ import annotations

import argparse


class _Ordered(argparse.Action):
    """Store the value and remember the option's position (the C program echoes options in order)."""

    def __call__(self, parser, namespace, values, option_string=None):
        order = list(getattr(namespace, "c45_order", None) or [])
        order.append((self.dest, values))
        namespace.c45_order = order
        setattr(namespace, self.dest, True if self.nargs == 0 else values)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "c45", help="grow and prune a C4.5 (Release 8) tree from STEM.names/.data, printed as c4.5 prints it",
        description="Reads STEM.names and STEM.data (and STEM.test with -u) and prints the original c4.5 "
                    "program's report: options, the decision tree, the simplified (pruned) tree, and the "
                    "evaluation tables, so it can be diffed against old C4.5 runs.")
    p.add_argument("-f", dest="stem", required=True, action=_Ordered, metavar="STEM",
                   help="file stem: reads STEM.names and STEM.data")
    p.add_argument("-u", dest="unseens", nargs=0, action=_Ordered, default=False,
                   help="also evaluate on STEM.test (with a confusion matrix)")
    p.add_argument("-m", dest="min_objs", type=int, action=_Ordered, default=2, metavar="N",
                   help="a test needs 2 branches with >= N cases (default 2)")
    p.add_argument("-c", dest="cf", type=float, action=_Ordered, default=25.0, metavar="CF",
                   help="pruning confidence level in percent (default 25)")
    p.add_argument("-s", dest="subset", nargs=0, action=_Ordered, default=False,
                   help="tests on groups of values of discrete attributes")
    p.add_argument("-g", dest="gain", nargs=0, action=_Ordered, default=False,
                   help="use the gain criterion instead of the gain ratio")
    p.add_argument("-t", dest="trials", type=int, action=_Ordered, default=None, metavar="N",
                   help="windowing with N trials (each grows a tree from a growing window of the cases)")
    p.add_argument("-w", dest="window", type=int, action=_Ordered, default=0, metavar="N",
                   help="initial window size for windowing (default: max(20%%, 2 x sqrt) of the cases)")
    p.add_argument("-i", dest="increment", type=int, action=_Ordered, default=0, metavar="N",
                   help="largest window increment per cycle (default: 20%% of the window)")
    p.add_argument("-p", dest="probthresh", nargs=0, action=_Ordered, default=False,
                   help="soft thresholds: print a [lower,upper] band for every cut of the saved tree")
    p.add_argument("-o", "--model", dest="model", default=None, metavar="MODEL.json",
                   help="also save the fitted model as a versioned JSON model file")
    p.add_argument("--date", default=None, metavar="TEXT",
                   help="date text for the header line instead of now (e.g. 'Sun Dec 13 15:40:07 2026'), "
                        "for reproducible output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.learn.c45.report import Option, run_report

    if args.min_objs < 1:
        raise SoccerdecideError(f"-m must be at least 1, got {args.min_objs}")
    if not 0.001 <= args.cf <= 100:
        raise SoccerdecideError(f"-c must be a percentage in [0.001, 100], got {args.cf:g}")
    for flag, value, high in (("-t", args.trials, 10000), ("-w", args.window, 1000000),
                              ("-i", args.increment, 1000000)):
        if value is not None and value != 0 and not 1 <= value <= high:
            raise SoccerdecideError(f"{flag} must be in [1, {high}], got {value}")
    if args.trials == 0:
        raise SoccerdecideError("-t must be in [1, 10000], got 0")
    flags = {"stem": "f", "unseens": "u", "min_objs": "m", "cf": "c", "subset": "s", "gain": "g", "trials": "t",
             "window": "w", "increment": "i", "probthresh": "p"}
    options = []
    for dest, value in getattr(args, "c45_order", []) or []:
        options.append(Option(flags[dest], None if isinstance(value, list) else str(value)))
    result = run_report(args.stem, options, unseens=bool(args.unseens), min_objs=args.min_objs, cf=args.cf,
                        subset=bool(args.subset), gain_ratio=not args.gain, trials=args.trials,
                        window=args.window, increment=args.increment, probthresh=bool(args.probthresh),
                        date=args.date)
    print(result.text, end="")
    if args.model:
        result.save_model(args.model)
    return 0
