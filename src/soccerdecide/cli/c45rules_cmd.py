"""`soccerdecide c45rules`: rule sets from the trees `c45` saved, printed as R8's c4.5rules prints them."""

from __future__ import annotations

import argparse

from soccerdecide.cli.c45_cmd import _Ordered


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "c45rules", help="turn the trees a c45 run saved (STEM.unpruned) into C4.5 rules, printed as c4.5rules does",
        description="Reads STEM.names, STEM.data and the trees `soccerdecide c45 -f STEM` saved in "
                    "STEM.unpruned (and STEM.test with -u) and prints the original c4.5rules program's "
                    "report: the final rules of each tree, the default class, and the evaluation tables.")
    p.add_argument("-f", dest="stem", required=True, action=_Ordered, metavar="STEM",
                   help="file stem: reads STEM.names, STEM.data and STEM.unpruned")
    p.add_argument("-u", dest="unseens", nargs=0, action=_Ordered, default=False,
                   help="also evaluate on STEM.test")
    p.add_argument("-c", dest="cf", type=float, action=_Ordered, default=25.0, metavar="CF",
                   help="confidence level in percent for the pessimistic rule error (default 25)")
    p.add_argument("-r", dest="redundancy", type=float, action=_Ordered, default=1.0, metavar="R",
                   help="redundancy factor: how much redundancy and irrelevance the attributes hold (default 1)")
    p.add_argument("-F", dest="sig", type=float, action=_Ordered, default=None, metavar="SIG",
                   help="also drop conditions that Fisher's exact test finds not significant at SIG percent")
    p.add_argument("-a", dest="anneal", nargs=0, action=_Ordered, default=False,
                   help="simulated annealing (instead of greedy search) for classes with more than 10 rules")
    p.add_argument("--date", default=None, metavar="TEXT",
                   help="date text for the header line instead of now, for reproducible output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.learn.c45.report import RulesOption, run_rules_report

    if not 0 <= args.cf <= 100:
        raise SoccerdecideError(f"-c must be a percentage in [0, 100], got {args.cf:g}")
    if not 0 <= args.redundancy <= 10000:
        raise SoccerdecideError(f"-r must be in [0, 10000], got {args.redundancy:g}")
    if args.sig is not None and not 0 <= args.sig <= 100:
        raise SoccerdecideError(f"-F must be a percentage in [0, 100], got {args.sig:g}")
    flags = {"stem": "f", "unseens": "u", "cf": "c", "redundancy": "r", "sig": "F", "anneal": "a"}
    options = [RulesOption(flags[dest], None if isinstance(value, list) else str(value))
               for dest, value in getattr(args, "c45_order", []) or []]
    result = run_rules_report(args.stem, options, unseens=bool(args.unseens), cf=args.cf,
                              redundancy=args.redundancy, sig_threshold=args.sig, anneal=bool(args.anneal),
                              date=args.date)
    print(result.text, end="")
    return 0
