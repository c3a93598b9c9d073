"""`soccerdecide humanoid experiment` and `soccerdecide humanoid run`: seed A's evaluation from the shell.

These two actions join the `humanoid` group that `humanoid_cmd` registers (this module is listed
after it in `COMMAND_MODULES`), so the humanoid world's own commands stay in their module. The
`experiment` group lists the papers' experiments by domain (`soccerdecide experiment humanoid` is
the same command as `soccerdecide humanoid experiment`).
"""

from __future__ import annotations

import argparse

from soccerdecide.cli.cluster_option import add_cluster_option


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
    add_cluster_option(q)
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
    exp.add_argument("--validation-trials", type=int, default=30, metavar="N",
                     help="validation placements the engine options are chosen on (default 30; a seed namespace "
                     "of their own, never a test placement)")
    exp.add_argument("--candidates", default=None, metavar="HxP[cC],...",
                     help="engine options tried on the validation placements, hold x period, optionally c confirm "
                     "(e.g. 2x25c5) (default 1x1,3x1,8x1,1x10,2x10,1x25,2x25)")
    exp.add_argument("--extensions", default="rows-every,rows-every-ego", metavar="SET,...",
                     help="FRBCS engines beyond seed A's configuration, each in its own rows: on other training rows "
                     "(rows-every: critical + every N-th row; rows-every-ego: the same on the ego inputs) or on other "
                     "input sets (ego, skill, ego+skill, ego-only, ego-frame) (default rows-every,rows-every-ego; "
                     "'' for none)")
    exp.add_argument("--rows-every", default=None, metavar="N,...",
                     help="rows-every(-ego) extensions: the N tried on the training episodes (default 2,4,8; one "
                     "value: that N, no choice)")
    exp.add_argument("--rows-candidates", default=None, metavar="HxP[cC],...",
                     help="rows-every(-ego) extensions: their engines' options tried on the validation placements, hold x "
                     "period, optionally c confirm (default: rows_every.DEFAULT_CANDIDATES, in docs/experiment.md)")
    exp.add_argument("--no-search", action="store_true",
                     help="use the learners' default settings instead of the nested search on training folds")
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
    _engine_options(run)
    run.add_argument("--csv", metavar="FILE", help="also write every trial as a CSV row")
    _trial_options(run)
    _world_options(run)
    run.set_defaults(func=run_controller_cmd)


def _engine_options(q: argparse.ArgumentParser) -> None:
    q.add_argument("--hold", type=int, default=1, metavar="K",
                   help="engine: a new decision must win K consecutive consultations before it replaces the "
                   "current one (default 1: every answer is taken)")
    q.add_argument("--period", type=int, default=1, metavar="P",
                   help="engine: consult the model every P cycles (default 1: every 20 ms cycle)")
    q.add_argument("--confirm", type=int, default=None, metavar="C",
                   help="engine: while a new decision is pending (it has not yet won K consultations), consult "
                   "again after C cycles instead of P (1..P; default P)")


def parse_candidates(text: str | None, option: str = "--candidates") -> tuple[tuple[int, ...], ...] | None:
    """'1x1,3x1,2x10,2x25c5' -> ((1, 1), (3, 1), (2, 10), (2, 25, 5)): hold x period, optionally c confirm;
    one-line error (naming `option`) for anything else."""
    from soccerdecide.errors import SoccerdecideError

    if text is None:
        return None
    out: list[tuple[int, ...]] = []
    for part in (p.strip() for p in text.split(",") if p.strip()):
        h, sep, rest = part.lower().partition("x")
        p, csep, c = rest.partition("c")
        if (not sep or not h.strip().isdigit() or not p.strip().isdigit()
                or (csep and not c.strip().isdigit())):
            raise SoccerdecideError(f"{option}: '{part}' is not HOLDxPERIOD or HOLDxPERIODcCONFIRM "
                                    "(e.g. 3x1, 2x10 or 2x25c5)")
        out.append((int(h), int(p), int(c)) if csep else (int(h), int(p)))
    if not out:
        raise SoccerdecideError(f"{option} needs at least one hold x period pair")
    return tuple(out)


def parse_every(text: str | None) -> tuple[int, ...] | None:
    """'2,4,8' -> (2, 4, 8); one-line error for anything that is not a whole number >= 1."""
    from soccerdecide.errors import SoccerdecideError

    if text is None:
        return None
    out = []
    for part in (p.strip() for p in text.split(",") if p.strip()):
        if not part.isdigit() or int(part) < 1:
            raise SoccerdecideError(f"--rows-every: '{part}' is not a whole number >= 1 (e.g. 2,4,8)")
        out.append(int(part))
    if not out:
        raise SoccerdecideError("--rows-every needs at least one N (e.g. 2,4,8)")
    return tuple(out)


def _thresholds(args: argparse.Namespace):
    from soccerdecide.humanoid.trials import TrialThresholds

    return TrialThresholds(reach_radius=args.reach_radius, straight_tolerance_deg=args.straight_tolerance,
                           timeout_s=args.timeout)


def experiment_config(args: argparse.Namespace):
    """The parsed `humanoid experiment` options as the experiment's config."""
    from soccerdecide.experiments import rows_every
    from soccerdecide.experiments.humanoid_experiment import DEFAULT_CANDIDATES, ExperimentConfig

    cands = parse_candidates(args.candidates) or DEFAULT_CANDIDATES
    rows_cands = parse_candidates(args.rows_candidates, "--rows-candidates") or rows_every.DEFAULT_CANDIDATES
    extensions = tuple(e.strip() for e in args.extensions.split(",") if e.strip())
    return ExperimentConfig(rows=args.rows, alpha=args.alpha, trials=args.trials, seed=args.seed, world=args.world,
                            profile=args.profile, field=args.field, operator=args.operator, folds=args.folds,
                            jobs=args.jobs, data=args.data, thresholds=_thresholds(args),
                            validation_trials=args.validation_trials, consistency_candidates=cands,
                            extensions=extensions, search=not args.no_search,
                            rows_every=parse_every(args.rows_every) or rows_every.DEFAULT_EVERY,
                            rows_candidates=rows_cands)


def run_experiment_cmd(args: argparse.Namespace) -> int:
    from soccerdecide.experiments.humanoid_experiment import run_experiment
    from soccerdecide.experiments.humanoid_report import printed_summary

    res = run_experiment(experiment_config(args), args.out, show_progress=not args.no_progress)
    r = res.results
    print("\n".join(printed_summary(r)))
    print(f"\nreport: {res.report.resolve()} (wall time {r['timings_s']['total']:.0f} s)")
    return 0


def run_controller_cmd(args: argparse.Namespace) -> int:
    import csv

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from soccerdecide.atomicio import atomic_write
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.experiments.humanoid_experiment import summarise_trials
    from soccerdecide.experiments.humanoid_report import controller_tables
    from soccerdecide.humanoid.trials import OperatorSpec, WorldSpec, run_trials

    if args.placements < 1:
        raise SoccerdecideError(f"--placements must be at least 1 (got {args.placements})")
    th = _thresholds(args)
    if args.model:
        from soccerdecide.engine.consistency import Consistency
        from soccerdecide.engine.humanoid import EngineSpec

        consistency = Consistency(hold=args.hold, period=args.period, confirm=args.confirm)
        spec = EngineSpec.from_file(args.model, consistency=consistency)
        if not consistency.per_cycle:
            spec = EngineSpec(spec.name, f"{spec.label} ({consistency.describe()})", spec.model_path, consistency,
                              spec.features)
    else:
        if args.hold != 1 or args.period != 1 or args.confirm is not None:
            raise SoccerdecideError("--hold, --period and --confirm apply to an engine (--model), not to --operator")
        from soccerdecide.humanoid.operators import get_operator_profile

        if args.operator != "naive":
            get_operator_profile(args.operator)  # one-line error for an unknown name
        spec = OperatorSpec(args.operator)
    with Progress(TextColumn(f"trials of {spec.label}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("trials", total=args.placements)
        out = run_trials([spec], args.placements, args.seed, world=WorldSpec(args.world, args.profile, args.field),
                         thresholds=th, jobs=args.jobs, progress=lambda name, n: bar.advance(task, n))[spec.name]
    table_4, table_5 = controller_tables(spec.label, summarise_trials(out.results))
    count = f"{args.placements} placement{'s' if args.placements != 1 else ''}"
    print(f"{spec.label}: {count} (seed {args.seed}), {args.world} world, field {args.field}")
    print("\n".join(table_4))
    print("\n".join(table_5))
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
