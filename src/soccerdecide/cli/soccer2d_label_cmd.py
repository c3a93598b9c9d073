"""`soccerdecide soccer2d label`: label the situations of game logs automatically (seed B examples)."""

from __future__ import annotations

import argparse

from soccerdecide.cli.cluster_option import add_cluster_option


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
    keep = p.add_mutually_exclusive_group()
    keep.add_argument("--append", action="store_true",
                      help="keep the examples already in the file (e.g. labelled by hand in the supervisor) and "
                      "add these; a situation already in it keeps its label")
    keep.add_argument("--overwrite", action="store_true",
                      help="replace a file that holds examples of another labeller (default: refuse)")
    p.add_argument("--jobs", type=int, default=1,
                   help="worker processes, one log per task; the examples are identical for any N")
    add_cluster_option(p)
    p.set_defaults(func=run_label)


def existing_examples(out: str, by: str, *, append: bool, overwrite: bool) -> list:
    """The examples already in `out` that must be kept; refuse (one line) to overwrite other labellers' work."""
    from pathlib import Path

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.labels.examples import read_examples

    if overwrite or not Path(out).exists():
        return []
    old = read_examples(out)  # a file of another kind is one line here, before any work
    if append:
        return old
    others = sorted({e.labeller for e in old} - {by})
    if others:
        raise SoccerdecideError(f"{out} already holds {len(old)} examples, some labelled by {', '.join(others)}: "
                                "--append adds to them, --overwrite replaces the file")
    return []


def run_label(args: argparse.Namespace) -> int:
    from collections import Counter

    from soccerdecide.soccer2d.labels.examples import write_examples
    from soccerdecide.soccer2d.labels.labelling import label_logs
    from soccerdecide.soccer2d.labels.replay import SIDES

    kept = existing_examples(args.out, args.by, append=args.append, overwrite=args.overwrite)
    sides = SIDES if args.side == "both" else (args.side,)
    modes = None if args.all_modes else ("play_on",)
    stats = None
    if args.by == "observed":
        from soccerdecide.soccer2d.labels.observed import ObservedStats

        stats = ObservedStats()
    if args.jobs < 1:
        from soccerdecide.errors import SoccerdecideError

        raise SoccerdecideError(f"--jobs must be at least 1 (got {args.jobs})")
    examples = label_logs(args.logs, args.by, sides=sides, playmodes=modes, jobs=args.jobs, stats=stats)
    known = {e.key for e in kept}
    added = [e for e in examples if e.key not in known]
    write_examples([*kept, *added], args.out)
    counts = Counter(e.action.name for e in examples)
    print(f"{len(examples)} examples from {len(args.logs)} log(s), labelled by {args.by} -> {args.out}")
    if args.append:
        print(f"  appended {len(added)} to the {len(kept)} already there "
              f"({len(examples) - len(added)} situation(s) already labelled kept their label)")
    for name, n in counts.most_common():
        print(f"  {name:<24} {n:6d}")
    for line in stats.lines() if stats is not None else ():
        print(line)
    return 0
