"""`soccerdecide soccer2d label`: label the situations of game logs automatically (seed B examples)."""

from __future__ import annotations

import argparse


def add_label_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("label", help="label every kickable-ball situation of game logs into an examples file",
                       description="Replay .rcg logs (ours or the real server's), build the ball holder's "
                       "egocentric world model and 35 attributes wherever a player can kick the ball, and label "
                       "it: 'scheme' = the supervision scheme's choice, 'observed' = what the player did next "
                       "(needs the .rcl next to the .rcg). Writes one examples file (attributes + action + "
                       "log, cycle, stoppage, side, unum, labeller).")
    p.add_argument("logs", nargs="+", metavar="LOG.rcg", help="game logs (.rcg or .rcg.gz)")
    p.add_argument("--by", choices=("scheme", "observed"), default="scheme", help="labeller (default scheme)")
    p.add_argument("-o", "--out", required=True, help="examples file (.csv, .parquet, .arff or .names)")
    p.add_argument("--side", choices=("l", "r", "both"), default="both",
                   help="label the left team, the right team or both (default both)")
    p.add_argument("--all-modes", action="store_true",
                   help="also situations in set plays (default: play_on only, as the team consults its model)")
    p.set_defaults(func=run_label)


def run_label(args: argparse.Namespace) -> int:
    from collections import Counter

    from soccerdecide.soccer2d.examples import write_examples
    from soccerdecide.soccer2d.labelling import label_logs
    from soccerdecide.soccer2d.replay import SIDES

    sides = SIDES if args.side == "both" else (args.side,)
    modes = None if args.all_modes else ("play_on",)
    stats = None
    if args.by == "observed":
        from soccerdecide.soccer2d.observed import ObservedStats, label_logs_observed

        stats = ObservedStats()
        examples = label_logs_observed(args.logs, sides=sides, playmodes=modes, stats=stats)
    else:
        examples = label_logs(args.logs, args.by, sides=sides, playmodes=modes)
    write_examples(examples, args.out)
    counts = Counter(e.action.name for e in examples)
    print(f"{len(examples)} examples from {len(args.logs)} log(s), labelled by {args.by} -> {args.out}")
    for name, n in counts.most_common():
        print(f"  {name:<24} {n:6d}")
    for line in stats.lines() if stats is not None else ():
        print(line)
    return 0
