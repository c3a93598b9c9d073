"""`soccerdecide humanoid collect|plot|episodes|walk`: the humanoid world of seed A from the shell."""

from __future__ import annotations

import argparse

from soccerdecide.cli.cluster_option import add_cluster_option


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("humanoid", help="humanoid world (RoboCup 3D): collect data, run, plot episodes",
                              description="The humanoid domain of seed A: a scripted operator drives a "
                              "walking robot behind the ball; collect its decisions, run episodes, plot them.")
    sub = p.add_subparsers(dest="humanoid_command", metavar="ACTION", required=True)

    def world_options(q: argparse.ArgumentParser) -> None:
        q.add_argument("--world", default="kinematic", help="world: kinematic (default) or mujoco")
        q.add_argument("--profile", default="t1",
                       help="kinematic-world profile: t1 (default), nao2012, or a path to a profile .json")
        q.add_argument("--field", default="simspark",
                       help="field geometry: simspark (30 x 20 m, default) or rcsssmj (55 x 36 m)")

    col = sub.add_parser("collect", help="let a simulated operator drive the robot and log one row per cycle",
                         description="Collect seed A's dataset: rows of the 8 world-model features and the "
                         "skill chosen by a scripted (simulated) operator, appended and flushed as they come.")
    col.add_argument("--rows", type=int, required=True, help="number of rows to log (seed A: 256000)")
    col.add_argument("--operator", default="expert",
                     help="expert (default), footballer, regular (simulated people) or naive (baseline)")
    col.add_argument("--seed", type=int, default=0, help="master seed; episode i uses a seed derived from it")
    col.add_argument("--timeout", type=float, default=120.0, help="episode timeout in seconds (default 120)")
    col.add_argument("--jobs", type=int, default=1, help="worker processes; output is identical for any N")
    add_cluster_option(col)
    col.add_argument("-o", "--output", required=True, help="dataset file (.parquet, .csv, .arff, .names)")
    again = col.add_mutually_exclusive_group()
    again.add_argument("--overwrite", action="store_true",
                       help="replace an existing output (and the journal of an interrupted run); by default "
                       "both are refused")
    again.add_argument("--resume", action="store_true",
                       help="continue the journal OUT.partial.csv an interrupted run (killed, disk full) left: "
                       "the same options give the file an uninterrupted run would have written")
    world_options(col)
    col.set_defaults(func=run_collect)

    plot = sub.add_parser("plot", help="draw one episode of a collected dataset on the field (PNG)")
    plot.add_argument("file", metavar="EPISODE_FILE", help="dataset written by `humanoid collect`")
    plot.add_argument("--episode", type=int, default=None, help="episode number (default: the first in the file)")
    plot.add_argument("--field", default=None, help="field geometry (default: the one in the file's provenance)")
    plot.add_argument("-o", "--output", required=True, help="PNG file to write")
    plot.set_defaults(func=run_plot)

    eps = sub.add_parser("episodes", help="run seeded episodes of a controller and print a summary",
                         description="Run N episodes (placements from --seed) and report success, time, "
                         "skill changes and falls.")
    eps.add_argument("--operator", default="expert", help="expert, footballer, regular or naive")
    eps.add_argument("-n", "--episodes", type=int, default=20, help="number of episodes (default 20)")
    eps.add_argument("--seed", type=int, default=0, help="master seed of the placements")
    eps.add_argument("--timeout", type=float, default=120.0, help="episode timeout in seconds (default 120)")
    world_options(eps)
    eps.set_defaults(func=run_episodes)

    walk = sub.add_parser("walk", help="execute one skill for some seconds and compare with the profile",
                          description="Execute one skill from a standstill and print the distance and "
                          "turn achieved next to what the profile's speeds and ramp predict.")
    walk.add_argument("--skill", required=True, help="skill number 0-5 or name (e.g. FORWARD_WALK)")
    walk.add_argument("--seconds", type=float, default=10.0, help="duration (default 10 s)")
    walk.add_argument("--seed", type=int, default=0, help="seed of the world's noise")
    world_options(walk)
    walk.set_defaults(func=run_walk)

    # The real (mujoco) world: `calibrate`, and --policy / --server on the sub-commands above.
    from soccerdecide.cli import humanoid_dagger_cmd, humanoid_mujoco_cmd

    humanoid_mujoco_cmd.add_commands(sub)
    humanoid_dagger_cmd.add_commands(sub)  # teach by correcting (issue 17)


def _stderr_console():
    from rich.console import Console

    return Console(stderr=True, highlight=False)


def _stop_on_sigterm() -> None:
    """Make `kill PID` (SIGTERM) stop a collection like Ctrl-C: the rows logged so far are kept."""
    import signal

    def handler(signum, frame):  # noqa: ARG001
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, handler)


def run_collect(args: argparse.Namespace) -> int:
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from soccerdecide.humanoid.collect import CollectConfig, Collection

    cfg = CollectConfig(rows=args.rows, operator=args.operator, seed=args.seed, world=args.world,
                        profile=args.profile, field=args.field, timeout_s=args.timeout, jobs=args.jobs)
    run = Collection(cfg, args.output, overwrite=args.overwrite, resume=args.resume)  # bad input fails here
    rec = run.recorder
    if args.resume:
        cut = f", {rec.dropped_rows} cut-off row dropped" if rec.dropped_rows else ""
        print(f"resuming {rec.journal}: {rec.resumed_rows} rows kept{cut}; continuing at episode "
              f"{run.first_episode}", flush=True)
    _stop_on_sigterm()
    con = _stderr_console()
    with Progress(TextColumn("collecting"), BarColumn(), MofNCompleteColumn(), TextColumn("rows"),
                  TextColumn("{task.fields[episodes]} episodes"), TimeElapsedColumn(), TimeRemainingColumn(),
                  console=con, transient=False) as bar:
        task = bar.add_task("collect", total=cfg.rows, episodes=0, completed=rec.rows)

        def progress(rows: int, episodes: int) -> None:
            bar.update(task, completed=rows, episodes=episodes)

        summary = run.run(progress)
    rate = summary.successes / summary.episodes if summary.episodes else 0.0
    if summary.interrupted:
        print(f"interrupted: kept {summary.rows} rows of {summary.episodes} episodes in {summary.output}")
        return 130
    kept = f"{rec.resumed_rows} from the journal, then " if args.resume else ""
    print(f"wrote {summary.rows} rows ({kept}{summary.episodes} episodes, {rate:.0%} reached behind the ball, "
          f"{summary.falls} falls) to {summary.output}")
    return 0


def run_plot(args: argparse.Namespace) -> int:
    from soccerdecide.data.io import read_dataset
    from soccerdecide.humanoid.field import get_field
    from soccerdecide.humanoid.plot import episode_path, plot_episode

    ds = read_dataset(args.file)
    field = get_field(args.field or ds.provenance.extra.get("field", "simspark"))
    path = episode_path(ds, args.episode, field)
    extra = ds.provenance.extra
    title = (f"{extra.get('operator_label', '?')}, {extra.get('world', '?')} world, "
             f"profile {extra.get('profile', '?')}, field {field.name}")
    out = plot_episode(path, field, args.output, title=title)
    print(f"wrote {out} (episode {path.episode}, {len(path.x)} rows)")
    return 0


def run_episodes(args: argparse.Namespace) -> int:
    import statistics

    from rich.console import Console
    from rich.table import Table

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.humanoid.collect import episode_seed
    from soccerdecide.humanoid.episode import run_episode
    from soccerdecide.humanoid.operators import make_controller
    from soccerdecide.humanoid.worlds import make_world

    if args.episodes < 1:
        raise SoccerdecideError(f"--episodes must be at least 1 (got {args.episodes})")
    world = make_world(args.world, args.profile, args.field)
    ctrl = make_controller(args.operator)
    results = [run_episode(world, ctrl, episode_seed(args.seed, i), timeout_s=args.timeout)
               for i in range(args.episodes)]
    ok = [r for r in results if r.success]

    def ms(values: list[float]) -> str:
        if not values:
            return "-"
        sd = statistics.stdev(values) if len(values) > 1 else 0.0
        return f"{statistics.fmean(values):.1f} ± {sd:.1f}"

    con = Console(highlight=False)
    print(f"{ctrl.label}; {world.name} world, profile {world.info().get('profile', '-')}, field {world.field.name}; "
          f"{args.episodes} episodes, seed {args.seed}, timeout {args.timeout:g} s")
    table = Table()
    for c in ("reached", "time (s), successful", "skill changes", "falls"):
        table.add_column(c, justify="right")
    table.add_row(f"{len(ok)}/{len(results)}", ms([r.time_s for r in ok]),
                  ms([float(r.action_changes) for r in results]), ms([float(r.falls) for r in results]))
    con.print(table)
    return 0


def run_walk(args: argparse.Namespace) -> int:
    import math

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.humanoid.skills import parse_skill
    from soccerdecide.humanoid.worlds import make_world

    skill = parse_skill(args.skill)
    if not args.seconds > 0:
        raise SoccerdecideError(f"--seconds must be positive (got {args.seconds})")
    world = make_world(args.world, args.profile, args.field)
    state = world.reset(args.seed, ball=(world.field.half_length - 0.5, world.field.half_width - 0.5),
                        robot=(-5.0, 0.0, 0.0))
    start = state.robot
    turn = 0.0  # unwrapped, deg
    for _ in range(int(round(args.seconds / world.dt))):
        before = state.robot.theta
        state = world.step(skill)
        turn += math.degrees(math.remainder(state.robot.theta - before, 2 * math.pi))
    end = state.robot
    dist = math.hypot(end.x - start.x, end.y - start.y)
    profile = world.info().get("profile")
    where = f"{world.name} world, profile {profile}" if profile else f"{world.name} world"
    print(f"{skill.name} for {args.seconds:g} s ({where}): "
          f"moved {dist:.2f} m, turned {turn:+.1f} deg, falls {state.falls}")
    prof = getattr(world, "profile", None)
    if prof is not None:
        from soccerdecide.humanoid.kinematic import expected_motion

        e_dist, e_turn = expected_motion(prof, skill, args.seconds)
        print(f"profile {prof.name} predicts: {e_dist:.2f} m, {e_turn:+.1f} deg "
              f"(tolerance ±{prof.speed_tolerance_rel:.0%})")
    return 0
