"""`soccerdecide humanoid dagger`: teach by correcting (the engine drives, the operator labels, retrain).

A helper of the `humanoid` group: `humanoid_cmd.register` calls `add_commands` (no `register` here, so
this module adds no top-level command).
"""

from __future__ import annotations

import argparse

from soccerdecide.cli.cluster_option import add_cluster_option

_DESCRIPTION = (
    "DAgger rounds: round 0 trains the engine on the operator's own episodes; each further round lets the "
    "engine drive E episodes while the operator labels every visited state with the skill it would choose, "
    "appends those rows (with their round) to the dataset, retrains, and evaluates on the fixed test "
    "placements. Writes results.json, dataset.parquet, models/round<r>.json, trials.csv, dagger.md, dagger.png.")


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `dagger` to the humanoid group's actions `sub`."""
    p = sub.add_parser("dagger", help="teach by correcting: the engine drives, the operator labels, retrain (DAgger)",
                       description=_DESCRIPTION)
    p.add_argument("--learner", default="frbcs", choices=("frbcs", "c45", "mlp"), help="learner (default frbcs)")
    p.add_argument("--rounds", type=int, default=3, help="DAgger rounds after round 0 (default 3)")
    p.add_argument("--episodes", type=int, default=20, help="engine episodes per round (default 20)")
    p.add_argument("--initial-episodes", type=int, default=None,
                   help="operator episodes of round 0 (default: --episodes)")
    p.add_argument("--operator", default="expert", help="simulated operator: expert (default), footballer, regular")
    p.add_argument("--mixing", default="1",
                   help="the engine's share of the driving per round: 1 (default: the engine always drives), "
                   "0.5,0.75,1 (round 1, 2, ...; the last repeats) or decay:P (round r: 1 - P^r)")
    p.add_argument("--hold", type=int, default=5,
                   help="engine hold k (engine.Consistency; default 5, chosen on validation placements)")
    p.add_argument("--period", type=int, default=1, help="engine period p (default 1: consulted every cycle)")
    p.add_argument("--alpha", type=int, default=0,
                   help="train on every row (0, default, chosen on validation placements) or on seed A's critical "
                   "rows, alpha before and after each label change")
    p.add_argument("--label-memory", action="store_true",
                   help="the operator's labels keep its planner's hysteresis around the skill being executed "
                   "(default: the label depends on the state alone)")
    p.add_argument("--trials", type=int, default=100, help="fixed test placements per round (default 100)")
    p.add_argument("--placements", default="trial", choices=("trial", "validation"),
                   help="evaluate on the test placements (default) or the validation list (to compare settings)")
    p.add_argument("--seed", type=int, default=0, help="master seed (default 0)")
    p.add_argument("--timeout", type=float, default=120.0, help="episode and trial timeout, s (default 120)")
    p.add_argument("--jobs", type=int, default=1, help="worker processes; results are identical for any N")
    add_cluster_option(p)
    p.add_argument("--data", default=None, help="round 0 from this humanoid dataset instead of simulated episodes")
    p.add_argument("--corrections", nargs="+", default=(), metavar="FILE",
                   help="correction files of the Trainer: their rows are the rounds (no simulated rounds)")
    p.add_argument("--world", default="kinematic", help="world: kinematic (default) or mujoco")
    p.add_argument("--profile", default="t1", help="kinematic-world profile (default t1)")
    p.add_argument("--field", default="simspark", help="field geometry (default simspark)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--overwrite", action="store_true", help="replace the dataset of an earlier run in --out")
    p.set_defaults(func=run_dagger_cmd)


def run_dagger_cmd(args: argparse.Namespace) -> int:
    from rich.console import Console

    from soccerdecide.experiments.dagger import DaggerConfig, parse_mixing, run_dagger
    from soccerdecide.experiments.dagger_report import print_table

    cfg = DaggerConfig(learner=args.learner, rounds=args.rounds, episodes=args.episodes,
                       initial_episodes=args.initial_episodes, operator=args.operator,
                       mixing=parse_mixing(args.mixing), hold=args.hold, period=args.period, alpha=args.alpha,
                       trials=args.trials, seed=args.seed, world=args.world, profile=args.profile, field=args.field,
                       timeout_s=args.timeout, jobs=args.jobs, data=args.data, corrections=tuple(args.corrections),
                       placements=args.placements, label_memory=args.label_memory)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    cfg.check()
    tasks: dict[str, int] = {}
    with Progress(TextColumn("{task.description:<28}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True, highlight=False), transient=False) as bar:

        def progress(phase: str, done: int, total: int) -> None:
            if phase not in tasks:
                tasks[phase] = bar.add_task(phase, total=total)
            bar.update(tasks[phase], completed=done)

        result = run_dagger(cfg, args.out, progress=progress, overwrite=args.overwrite)
    print_table(result.results, Console(highlight=False))
    print(f"wrote {result.out}/results.json, dataset.parquet, dagger.md, dagger.png, models/")
    return 0
