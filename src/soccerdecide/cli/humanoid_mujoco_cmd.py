"""The real (mujoco) humanoid world on the command line: `soccerdecide humanoid calibrate`, and
`--policy` / `--server` for every `humanoid` sub-command that takes `--world`.

`cli/humanoid_cmd.py` calls `add_commands(sub)` once its own sub-commands exist. For each of them with
a `--world` option this module adds `--policy PATH` and `--server HOST:PORT`, makes `--field` default
to the world's own field (rcsssmj's for `mujoco`, SimSpark's otherwise), and wraps the handler so
that those settings reach `worlds.make_world("mujoco")`, in worker processes too. Heavy imports
(numpy policy, rcsssmj, MuJoCo) stay inside the handlers.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

POLICY_HELP = (
    "the T1 walking policy (locomotion_nn.pth from the RCSSServerMJ repository, example/nn_client/); "
    "default: $SOCCERDECIDE_T1_POLICY"
)
SERVER_HELP = (
    "drive a running `rcssservermj --sync` over TCP at HOST:AGENT_PORT[:MONITOR_PORT] (monitor port "
    "default: agent port + 1) instead of simulating in-process; default: $SOCCERDECIDE_RCSSSMJ_SERVER"
)


def add_world_options(parser: argparse.ArgumentParser) -> None:
    """`--policy` and `--server`, shared by every sub-command that can run the mujoco world."""
    parser.add_argument("--policy", metavar="PATH", help=POLICY_HELP)
    parser.add_argument("--server", metavar="HOST:PORT", help=SERVER_HELP)


def apply_world_options(args: argparse.Namespace) -> None:
    """Make `--policy` / `--server` visible to `worlds.make_world("mujoco")` (and worker processes)."""
    from soccerdecide.humanoid.mujoco import SERVER_ENV
    from soccerdecide.humanoid.policy import POLICY_ENV

    if getattr(args, "policy", None):
        os.environ[POLICY_ENV] = str(args.policy)
    if getattr(args, "server", None):
        os.environ[SERVER_ENV] = str(args.server)


def _with_world_options(func: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    def handler(args: argparse.Namespace) -> int:
        from soccerdecide.errors import SoccerdecideError

        if getattr(args, "field", "") is None:
            args.field = "rcsssmj" if args.world == "mujoco" else "simspark"
        if args.world == "mujoco" and (args.server or os.environ.get("SOCCERDECIDE_RCSSSMJ_SERVER")) \
                and (getattr(args, "jobs", 1) > 1 or getattr(args, "cluster", None)):
            raise SoccerdecideError("--jobs must be 1 with --server, and --cluster is not for it (one robot per "
                                    "connection to the server)")
        apply_world_options(args)
        return func(args)

    handler.__doc__ = func.__doc__
    return handler


def add_commands(humanoid_subparsers: argparse._SubParsersAction) -> None:
    """Add `calibrate` to the `humanoid` group; give every sub-command with `--world` the mujoco options."""
    for parser in list(humanoid_subparsers.choices.values()):
        actions = {opt: a for a in parser._actions for opt in a.option_strings}
        if "--world" not in actions or "--policy" in actions:
            continue
        add_world_options(parser)
        if "--field" in actions:
            actions["--field"].default = None
            actions["--field"].help = ("field geometry: simspark (30 x 20 m) or rcsssmj (55 x 36 m); default: the "
                                       "world's own (rcsssmj for --world mujoco, simspark otherwise)")
        func = parser.get_default("func")
        if func is not None:
            parser.set_defaults(func=_with_world_options(func))
    cal = humanoid_subparsers.add_parser(
        "calibrate",
        help="measure the real world's skills and write the kinematic world's profile",
        description="Run the calibration experiments (skill runs, ramp-down, random switching, ball) in the "
        "mujoco world and write a kinematic profile (JSON) plus a report of every measurement.",
    )
    cal.add_argument("--world", choices=["mujoco"], default="mujoco", help="the world to measure (default: mujoco)")
    cal.add_argument("-o", "--output", required=True, metavar="PROFILE.json", help="profile file to write")
    cal.add_argument("--report", metavar="PATH", help="measurement report (default: <output stem>.report.json)")
    cal.add_argument("--name", default="t1", help="profile name written into the file (default: t1)")
    cal.add_argument("--seed", type=int, default=0, help="seed of the switching sequence and placements")
    cal.add_argument("--quick", action="store_true",
                     help="a short plan (1 repeat, 30 s of switching; about 30 s of computing): for a smoke test")
    cal.add_argument("--switch-minutes", type=float, metavar="MIN",
                     help="minutes of random skill switching for the fall rates (default 20; --quick 0.5)")
    cal.add_argument("--repeats", type=int, metavar="N", help="headings per skill run (default 3; --quick 1)")
    add_world_options(cal)
    cal.set_defaults(func=run_calibrate)

def run_calibrate(args: argparse.Namespace) -> int:
    from dataclasses import replace
    from pathlib import Path

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.humanoid.calibrate import CalibrationPlan, calibrate, write_profile, write_report
    from soccerdecide.humanoid.mujoco import make_mujoco_world

    plan = CalibrationPlan.quick(args.seed) if args.quick else CalibrationPlan(seed=args.seed)
    if args.switch_minutes is not None:
        if not args.switch_minutes > 0:
            raise SoccerdecideError(f"--switch-minutes must be positive (got {args.switch_minutes})")
        plan = replace(plan, switch_minutes=args.switch_minutes)
    if args.repeats is not None:
        if args.repeats < 1:
            raise SoccerdecideError(f"--repeats must be at least 1 (got {args.repeats})")
        plan = replace(plan, repeats=args.repeats)
    out = Path(args.output)
    report_path = Path(args.report) if args.report else out.with_name(out.stem + ".report.json")
    if out.parent and not out.parent.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with make_mujoco_world(policy=args.policy, server=args.server) as world:
        profile, report = calibrate(world, plan, name=args.name, log=lambda m: print(m, flush=True))
        cycles = world.sim_cycles
    write_profile(profile, out)
    write_report(report, report_path)
    wall = time.perf_counter() - t0
    print(f"wrote {out} and {report_path} ({cycles} cycles = {cycles * 0.02 / 60:.1f} simulated min "
          f"in {wall:.0f} s)")
    return 0
