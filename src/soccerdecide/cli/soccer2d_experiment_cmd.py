"""`soccerdecide soccer2d experiment --out results/`: seed B's evaluation from the shell.

Added to the `soccer2d` group by `soccer2d_cmd` (one call, like `play` and `label`); the work is in
`experiments/soccer2d_experiment.py`.
"""

from __future__ import annotations

import argparse

from soccerdecide.cli.cluster_option import add_cluster_option

_DESCRIPTION = (
    "Play seeded games of the scheme team against the base team, label their kickable-ball situations with the "
    "supervision scheme (or read an examples file), learn C4.5 trees from training sets of several sizes and "
    "random draws (Tables 1 and 2), play test games with each tree and classify their situations by the scheme "
    "(Table 3: accuracy, balanced accuracy, macro-F1 beside two chance baselines; Figure 6 over the draws), play "
    "the largest tree against base and head to head against its teacher, the scheme team (Table "
    "4: goal differences with confidence intervals and paired tests), print the tree (Figure 4), compare FRBCS and "
    "an MLP on the same examples, and write report.md, CSVs, results.json, PNGs.")


def add_experiment_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("experiment", help="seed B's evaluation: trees from labelled games, Tables 1-4, report",
                       description=_DESCRIPTION)
    p.add_argument("--out", default="results", help="output folder (default results/)")
    p.add_argument("--games", type=int, default=4,
                   help="training games, scheme vs base (default 4, about 3,500 examples each at full length)")
    p.add_argument("--cycles", type=int, default=6000, help="length of a training game in cycles (default 6000)")
    p.add_argument("--examples", metavar="FILE", default=None,
                   help="use this examples file (any labeller: supervisor, scheme, observed) instead of playing "
                        "training games")
    p.add_argument("--label-sides", choices=("both", "scheme"), default="both",
                   help="label the ball holders of both teams (default) or only the scheme team's")
    p.add_argument("--sizes", default="500,1000,1500,2000,2500,3000",
                   help="training-set sizes, comma-separated (default 500,1000,...,3000 as seed B)")
    p.add_argument("--draws", type=int, default=3, help="random draws per size (default 3)")
    p.add_argument("--test-draws", type=int, default=1,
                   help="draws per size whose trees play test games (default 1)")
    p.add_argument("--test-games", type=int, default=1, help="test games per tree and variant (default 1)")
    p.add_argument("--test-cycles", type=int, default=6000, help="length of a test game (default 6000)")
    p.add_argument("--match-games", type=int, default=20,
                   help="Table 4 games (seeds) per team and opponent (default 20; fewer is a reduced run)")
    p.add_argument("--match-cycles", type=int, default=6000, help="length of a Table 4 game (default 6000)")
    p.add_argument("--opponents", default="base,scheme",
                   help="Table 4's opponents, comma-separated (default base,scheme: the tree against base and "
                        "against its teacher, the scheme team; helios adds the tree and the teacher against HELIOS-base "
                        "on the real rcssserver)")
    p.add_argument("--attributes", default="seedb,seedb+lanes",
                   help="attribute sets whose trees are evaluated, comma-separated (default seedb,seedb+lanes): "
                        "seedb is seed B's 35 attributes (Tables 1-4, always); seedb+lanes the extension with "
                        "team-mates' freedom and pass/shot lanes, in its own rows (docs/experiment2d.md)")
    p.add_argument("--match-logs", action="store_true", help="write the Table 4 games' logs too (default: not)")
    p.add_argument("--no-compare", action="store_true", help="skip FRBCS and the MLP")
    p.add_argument("--seed", type=int, default=0, help="master seed of games, draws and learners (default 0)")
    p.add_argument("--jobs", type=int, default=1,
                   help="worker processes for games and fits (joblib); results are identical for any N")
    add_cluster_option(p)
    p.add_argument("--kick-off-wait", type=int, default=None,
                   help="cycles before the automatic kick-off (default: the server's kick_off_wait)")
    p.add_argument("--plain-logs", action="store_true", help="write .rcg/.rcl uncompressed (default: gzip)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=run_experiment_cmd)


def parse_sizes(text: str) -> tuple[int, ...]:
    from soccerdecide.errors import SoccerdecideError

    try:
        return tuple(int(v) for v in text.split(","))
    except ValueError:
        raise SoccerdecideError(f"--sizes must be comma-separated whole numbers (got '{text}')") from None


def experiment_config(args: argparse.Namespace):
    """The parsed `soccer2d experiment` options as the experiment's config."""
    from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig

    return Soccer2dExperimentConfig(
        games=args.games, cycles=args.cycles, examples=args.examples, label_sides=args.label_sides,
        sizes=parse_sizes(args.sizes), draws=args.draws, test_draws=args.test_draws, test_games=args.test_games,
        test_cycles=args.test_cycles, match_games=args.match_games, match_cycles=args.match_cycles,
        opponents=tuple(v.strip() for v in args.opponents.split(",") if v.strip()), match_logs=args.match_logs,
        compare=not args.no_compare, seed=args.seed, jobs=args.jobs, kick_off_wait=args.kick_off_wait,
        gzip_logs=not args.plain_logs,
        attributes=tuple(v.strip() for v in args.attributes.split(",") if v.strip()))


def run_experiment_cmd(args: argparse.Namespace) -> int:
    from soccerdecide.experiments.soccer2d_experiment import run_experiment
    from soccerdecide.experiments.soccer2d_report import printed_summary

    res = run_experiment(experiment_config(args), args.out, show_progress=not args.no_progress)
    r = res.results
    print("\n".join(printed_summary(r)))
    print(f"\nreport: {res.report.resolve()} (wall time {r['timings_s']['total']:.0f} s)")
    return 0
