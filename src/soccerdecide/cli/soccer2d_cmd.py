"""`soccerdecide soccer2d ...`: play games in the embedded 2D simulator and draw their logs."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("soccer2d", help="embedded 2D soccer simulator (the soccer server's rules)",
                              description="Play games with the soccer server's physics and referee, "
                              "write .rcg/.rcl logs like rcssserver, and draw them.")
    sub = p.add_subparsers(dest="soccer2d_command", metavar="COMMAND", required=True)

    m = sub.add_parser("match", help="play a game between two teams and write its logs",
                       description="Play a game (6000 cycles unless --cycles) and print the final score.")
    m.add_argument("--left", default="simple", help="left team by name (default: simple; registered: simple)")
    m.add_argument("--right", default="simple", help="right team by name (default: simple)")
    m.add_argument("--seed", type=int, default=0, help="random seed of the noise and the referee (default 0)")
    m.add_argument("--log", metavar="GAME.rcg", default=None,
                   help="write the game log here (.rcg, or .rcg.gz to compress); the command log goes "
                        "next to it with the .rcl suffix")
    m.add_argument("--log-version", type=int, choices=(5, 6), default=6, help="rcg text format (default 6)")
    m.add_argument("--cycles", type=int, default=None, help="stop at this game time (default: full game)")
    m.add_argument("--no-noise", action="store_true", help="switch all noise off (ball, player and kick rand)")
    m.add_argument("--server-conf", default=None, help="read server parameters from a server.conf file")
    m.add_argument("--player-conf", default=None, help="read player parameters from a player.conf file")
    m.add_argument("--view-cone", action="store_true", help="agents see only their view cone")
    m.add_argument("--quiet", action="store_true", help="no progress bar")
    m.set_defaults(func=run_match)

    r = sub.add_parser("render", help="draw a cycle of a game log as PNG, or a stretch as GIF",
                       description="Draw a .rcg (ours or the real server's, plain or gzip).")
    r.add_argument("log", help="the .rcg file")
    r.add_argument("--cycle", type=int, default=1, help="cycle to draw (the GIF starts here)")
    r.add_argument("-o", "--out", required=True, help="output file (.png, or .gif with --gif)")
    r.add_argument("--gif", action="store_true", help="write an animation instead of a snapshot")
    r.add_argument("--frames", type=int, default=50, help="GIF frames (default 50)")
    r.add_argument("--step", type=int, default=1, help="GIF: every STEP-th show (default 1)")
    r.add_argument("--fps", type=int, default=10, help="GIF frames per second (default 10, real time)")
    r.set_defaults(func=run_render)

    i = sub.add_parser("log-info", help="summarise game logs: teams, score, cycles, repeats, gaps, unknown lines",
                       description="Read each .rcg (text 4/5/6 or binary 3, plain or gzip) and print what it "
                       "holds; a command log (.rcl) gets its own summary. Unknown or malformed lines are "
                       "reported, not fatal (exit 0); a file that is not a log at all is an error (exit 2).")
    i.add_argument("logs", nargs="+", metavar="LOG", help="log files (.rcg, .rcl, optionally .gz)")
    i.set_defaults(func=run_log_info)

    from soccerdecide.cli.soccer2d_play_cmd import add_play_command

    add_play_command(sub)

    from soccerdecide.cli.soccer2d_realgame_cmd import add_realgame_command

    add_realgame_command(sub)

    from soccerdecide.cli.soccer2d_server_cmd import add_server_command

    add_server_command(sub)

    from soccerdecide.cli.soccer2d_label_cmd import add_label_command

    add_label_command(sub)

    from soccerdecide.cli.soccer2d_experiment_cmd import add_experiment_command

    add_experiment_command(sub)


def run_match(args: argparse.Namespace) -> int:
    from pathlib import Path

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    import soccerdecide.engine.soccer2d  # noqa: F401  (registers the model:PATH team)
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.server.params import PlayerParams, ServerParams
    from soccerdecide.soccer2d.team.teams import make_teams

    if args.cycles is not None and args.cycles <= 0:
        raise SoccerdecideError(f"--cycles must be positive, got {args.cycles}")
    sp = ServerParams.from_file(args.server_conf) if args.server_conf else None
    pp = PlayerParams.from_file(args.player_conf) if args.player_conf else None
    left, right = make_teams(args.left, args.right)
    rcg = rcl = None
    if args.log:
        rcg = Path(args.log)
        name = rcg.name
        base = name[:-len(".rcg.gz")] if name.endswith(".rcg.gz") else name[:-4] if name.endswith(".rcg") else name
        rcl = rcg.with_name(base + (".rcl.gz" if name.endswith(".gz") else ".rcl"))
    match = Match(left, right, seed=args.seed, noise=not args.no_noise, server_params=sp, player_params=pp,
                  rcg=rcg, rcl=rcl, log_version=args.log_version, view_cone=args.view_cone)
    total = args.cycles or match.sp.half_time_cycles * int(match.sp.nr_normal_halfs)
    console = Console(stderr=True)
    if args.quiet:
        result = match.run(args.cycles)
    else:
        with Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                      TextColumn("{task.fields[score]}"), TimeElapsedColumn(), console=console) as bar:
            task = bar.add_task(f"{left.name} vs {right.name}", total=total, score="0-0")

            def progress(t: int) -> None:
                bar.update(task, completed=min(t, total), score=f"{match.score[0]}-{match.score[1]}")

            result = match.run(args.cycles, progress=progress)
    bad = result.commands.by_kind()
    print(f"{result.left} {result.score[0]} - {result.score[1]} {result.right}  "
          f"(cycle {result.time}, {result.wall_seconds:.1f} s, seed {args.seed})")
    print("bad commands: " + ", ".join(f"{k} {v}" for k, v in bad.items())
          + f"; agent errors {result.agent_errors}")
    if rcg is not None:
        print(f"logs: {rcg} {rcl}")
    return 0


def run_log_info(args: argparse.Namespace) -> int:
    from soccerdecide.soccer2d.server.logs.summary import describe

    for k, path in enumerate(args.logs):
        if k:
            print()
        print(describe(path))
    return 0


def run_render(args: argparse.Namespace) -> int:
    from soccerdecide.soccer2d.server.render import render_gif, render_png

    if args.gif:
        out = render_gif(args.log, args.cycle, args.frames, args.out, fps=args.fps, step=args.step)
    else:
        out = render_png(args.log, args.cycle, args.out)
    print(f"wrote {out}")
    return 0
