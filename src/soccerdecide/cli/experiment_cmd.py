"""`soccerdecide humanoid experiment` and `soccerdecide humanoid run`: seed A's evaluation from the shell.

These two actions join the `humanoid` group that `humanoid_cmd` registers (this module is listed
after it in `COMMAND_MODULES`), so the humanoid world's own commands stay in their module. The
`experiment` group lists the papers' experiments by domain (`soccerdecide experiment humanoid` is
the same command as `soccerdecide humanoid experiment`).
"""

from __future__ import annotations

import argparse


def _humanoid_actions(subparsers: argparse._SubParsersAction) -> argparse._SubParsersAction:
    parser = subparsers.choices.get("humanoid")
    if parser is None:  # pragma: no cover - humanoid_cmd is always registered first
        parser = subparsers.add_parser("humanoid", help="humanoid world (RoboCup 3D)")
        return parser.add_subparsers(dest="humanoid_command", metavar="ACTION", required=True)
    return next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))


def _world_options(q: argparse.ArgumentParser) -> None:
    q.add_argument("--world", default="kinematic", help="world: kinematic (default) or mujoco")
    q.add_argument("--profile", default="t1", help="kinematic-world profile: t1 (default), nao2012 or a .json path")
    q.add_argument("--field", default="simspark", help="field: simspark (30 x 20 m, default) or rcsssmj (55 x 36 m)")


def _trial_options(q: argparse.ArgumentParser) -> None:
    q.add_argument("--seed", type=int, default=0, help="master seed (placements, worlds, learners; default 0)")
    q.add_argument("--jobs", type=int, default=1,
                   help="worker processes for folds and trials (joblib); results are identical for any N")
    q.add_argument("--timeout", type=float, default=120.0, help="trial timeout in seconds (default 120)")
    q.add_argument("--reach-radius", type=float, default=0.5,
                   help="robot-ball distance that counts as reaching the ball, m (default 0.5)")
    q.add_argument("--straight-tolerance", type=float, default=15.0,
                   help="|straight| that counts as lined up behind the ball, deg (default 15)")


_EXPERIMENT_HELP = "seed A's evaluation: 10-fold CV table and 100 trials per controller, as a report"
_EXPERIMENT_DESCRIPTION = (
    "Collect (or load) the dataset, select critical rows, cross-validate FRBCS, MLP and C4.5 on the same folds "
    "(Table 2), train the final models, run the engines, the simulated operators and the naive controller on the "
    "same placements (Tables 4 and 5), and write report.md, CSVs and PNGs.")


def register(subparsers: argparse._SubParsersAction) -> None:
    sub = _humanoid_actions(subparsers)
    _experiment_options(sub.add_parser("experiment", help=_EXPERIMENT_HELP, description=_EXPERIMENT_DESCRIPTION))
    group = subparsers.add_parser("experiment", help="the papers' experiments end to end (humanoid: seed A)",
                                  description="Run a paper's evaluation end to end and write its report.")
    domains = group.add_subparsers(dest="experiment_domain", metavar="DOMAIN", required=True)
    _experiment_options(domains.add_parser("humanoid", help=_EXPERIMENT_HELP, description=_EXPERIMENT_DESCRIPTION))
    _run_options(sub.add_parser(
        "run", help="run one controller (a model file or a simulated operator) on the trial placements",
        description="Run one controller on the first N trial placements of --seed (the same list the "
        "experiment and the Trainer's trial mode use) and print its Table 4 and Table 5 rows."))


def _experiment_options(exp: argparse.ArgumentParser) -> None:
    exp.add_argument("--rows", type=int, default=256_000, help="rows to collect (default 256000, as seed A)")
    exp.add_argument("--alpha", type=int, default=10,
                     help="critical rows kept before and after each skill change (default 10)")
    exp.add_argument("--trials", type=int, default=100, help="trials (placements) per controller (default 100)")
    exp.add_argument("--folds", type=int, default=10, help="cross-validation folds (default 10)")
    exp.add_argument("--operator", default="expert",
                     help="simulated operator whose decisions are collected: expert (default), footballer, regular")
    exp.add_argument("--data", default=None, metavar="FILE",
                     help="use this humanoid dataset instead of collecting one (--rows is then ignored)")
    exp.add_argument("--out", default="results", help="output folder (default results/)")
    exp.add_argument("--no-progress", action="store_true", help="no progress bars")
    _trial_options(exp)
    _world_options(exp)
    exp.set_defaults(func=run_experiment_cmd)


def _run_options(run: argparse.ArgumentParser) -> None:
    who = run.add_mutually_exclusive_group(required=True)
    who.add_argument("--model", metavar="MODEL.json", help="model file (frbcs, c45 or mlp) to use as the engine")
    who.add_argument("--operator", help="a simulated operator instead: expert, footballer, regular or naive")
    run.add_argument("--placements", type=int, default=100, metavar="N", help="number of placements (default 100)")
    run.add_argument("--csv", metavar="FILE", help="also write every trial as a CSV row")
    _trial_options(run)
    _world_options(run)
    run.set_defaults(func=run_controller_cmd)


def _thresholds(args: argparse.Namespace):
    from soccerdecide.humanoid.trials import TrialThresholds

    return TrialThresholds(reach_radius=args.reach_radius, straight_tolerance_deg=args.straight_tolerance,
                           timeout_s=args.timeout)


def run_experiment_cmd(args: argparse.Namespace) -> int:
    from soccerdecide.experiments.humanoid_experiment import ExperimentConfig, run_experiment
    from soccerdecide.experiments.humanoid_report import claim_paragraph, table2, table4, table5

    cfg = ExperimentConfig(rows=args.rows, alpha=args.alpha, trials=args.trials, seed=args.seed, world=args.world,
                           profile=args.profile, field=args.field, operator=args.operator, folds=args.folds,
                           jobs=args.jobs, data=args.data, thresholds=_thresholds(args))
    res = run_experiment(cfg, args.out, show_progress=not args.no_progress)
    r = res.results
    print("Table 2 (cross-validation):")
    print("\n".join(table2(r)))
    print("\nTable 4 (time and angle):")
    print("\n".join(table4(r)))
    print("\nTable 5 (action changes and falls):")
    print("\n".join(table5(r)))
    print("\n" + claim_paragraph(r))
    print(f"\nreport: {res.report.resolve()} (wall time {r['timings_s']['total']:.0f} s)")
    return 0


def run_controller_cmd(args: argparse.Namespace) -> int:
    import csv

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from soccerdecide.atomicio import atomic_write
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.experiments.humanoid_experiment import summarise_trials
    from soccerdecide.humanoid.trials import OperatorSpec, WorldSpec, run_trials

    if args.placements < 1:
        raise SoccerdecideError(f"--placements must be at least 1 (got {args.placements})")
    th = _thresholds(args)
    if args.model:
        from soccerdecide.engine.humanoid import EngineSpec

        spec = EngineSpec.from_file(args.model)
    else:
        from soccerdecide.humanoid.operators import get_operator_profile

        if args.operator != "naive":
            get_operator_profile(args.operator)  # one-line error for an unknown name
        spec = OperatorSpec(args.operator)
    with Progress(TextColumn(f"trials of {spec.label}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("trials", total=args.placements)
        out = run_trials([spec], args.placements, args.seed, world=WorldSpec(args.world, args.profile, args.field),
                         thresholds=th, jobs=args.jobs, progress=lambda name, n: bar.advance(task, n))[spec.name]
    s = summarise_trials(out.results)

    def ms(name: str, digits: int) -> str:
        d = s[name]
        if d["n"] == 0:
            return "n/a"
        tail = f" (n={d['n']})" if d["n"] < s["trials"] else ""
        return f"{d['mean']:.{digits}f} ± {d['std']:.{digits}f}{tail}"

    count = f"{args.placements} placement{'s' if args.placements != 1 else ''}"
    print(f"{spec.label}: {count} (seed {args.seed}), {args.world} world, field {args.field}")
    print("| Examiner | Time total (s) | Angle (deg) | Time dis (s) | Success |")
    print("|---|---:|---:|---:|---:|")
    print(f"| {spec.label} | {ms('time_total', 1)} | {ms('angle', 0)} | {ms('time_dis', 1)} | "
          f"{s['successes']}/{s['trials']} |")
    print("| Examiner | Action changes | Falls |")
    print("|---|---:|---:|")
    print(f"| {spec.label} | {ms('action_changes', 1)} | {ms('falls', 2)} |")
    print(th.describe())
    if out.latencies_ns.size:
        import numpy as np

        us = out.latencies_ns / 1000.0
        print(f"decision latency: median {np.median(us):.1f} us, p99 {np.percentile(us, 99):.1f} us "
              f"over {us.size} decisions")
    if args.csv:
        rows = [r.row() for r in out.results]
        with atomic_write(args.csv) as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {args.csv}")
    return 0
