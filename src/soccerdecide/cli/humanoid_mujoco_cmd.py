"""`soccerdecide humanoid calibrate` and `soccerdecide humanoid walk`: the real (mujoco) humanoid world.

Registered into the `humanoid` command group by `cli/humanoid_cmd.py` through `add_commands`.
Heavy imports (numpy policy, rcsssmj, MuJoCo) stay inside the handlers.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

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


def add_commands(humanoid_subparsers: argparse._SubParsersAction) -> None:
    """Add `calibrate` and `walk` to the `humanoid` group."""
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

    walk = humanoid_subparsers.add_parser(
        "walk",
        help="run one skill for some seconds and print how far the robot went",
        description="Place the robot at the origin facing +x, run one skill, print displacement (body frame "
        "of the start), heading change, falls and the simulation speed.",
    )
    walk.add_argument("--world", choices=["kinematic", "mujoco"], default="mujoco", help="default: mujoco")
    walk.add_argument("--skill", default="FORWARD_WALK", help="skill name or number 0-5 (default FORWARD_WALK)")
    walk.add_argument("--seconds", type=float, default=10.0, help="how long (default 10)")
    walk.add_argument("--profile", default="t1", help="profile of the kinematic world (default t1)")
    add_world_options(walk)
    walk.set_defaults(func=run_walk)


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


def run_walk(args: argparse.Namespace) -> int:
    from soccerdecide.humanoid.skills import parse_skill

    skill = parse_skill(args.skill)
    if not args.seconds > 0:
        from soccerdecide.errors import SoccerdecideError

        raise SoccerdecideError(f"--seconds must be positive (got {args.seconds})")
    if args.world == "mujoco":
        from soccerdecide.humanoid.mujoco import make_mujoco_world

        world = make_mujoco_world(policy=args.policy, server=args.server)
    else:
        from soccerdecide.humanoid.field import RCSSSMJ_7V7
        from soccerdecide.humanoid.kinematic import KinematicWorld

        world = KinematicWorld(profile=args.profile, field=RCSSSMJ_7V7)
    try:
        start = world.reset(0, ball=(20.0, 14.0), robot=(0.0, 0.0, 0.0))
        n = round(args.seconds / world.dt)
        yaw = 0.0
        prev = start.robot.theta
        t0 = time.perf_counter()
        s = start
        for _ in range(n):
            s = world.step(skill)
            yaw += (s.robot.theta - prev + math.pi) % (2 * math.pi) - math.pi
            prev = s.robot.theta
        wall = time.perf_counter() - t0
        print(f"{world.name} {skill.name} for {args.seconds:g} s: forward {s.robot.x:+.2f} m, left "
              f"{s.robot.y:+.2f} m, heading {math.degrees(yaw):+.1f} deg, falls {s.falls}, "
              f"{n / wall:.0f} cycles/s", file=sys.stdout)
    finally:
        world.close()
    return 0
