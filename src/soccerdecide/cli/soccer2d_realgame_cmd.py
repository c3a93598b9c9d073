"""`soccerdecide soccer2d realgame`: one game on the real rcssserver (added to the `soccer2d` group)."""

from __future__ import annotations

import argparse


def add_realgame_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("realgame", help="play a game on the real rcssserver (shared stack, private network)",
                       description="Start rcssserver 19 inside `unshare --net` (loopback only), connect two "
                       "teams (ours: base, scheme, formation, cutback, keeper, calib, talk, eager, wary, model:PATH; or helios: HELIOS-base), play, and print the "
                       "score and the game's statistics. The logs go to --out.")
    p.add_argument("--left", default="base", help="left team: base, scheme, formation, cutback, keeper, calib, talk, eager, wary, model:PATH, simple or helios "
                   "(default: base)")
    p.add_argument("--right", default="helios", help="right team (default: helios)")
    p.add_argument("--cycles", type=int, default=6000, help="game length in cycles, a multiple of 20 (default 6000)")
    p.add_argument("--out", default="realgames", help="folder for the .rcg/.rcl and outputs (default realgames/)")
    p.add_argument("--name", default=None, help="log file name without suffix (default LEFT-vs-RIGHT)")
    p.add_argument("--fullstate", choices=("none", "left", "right", "both"), default="none",
                   help="the server sends exact states to these players (our world model then uses them)")
    p.add_argument("--record", action="store_true", help="record every message of our players (TEAM-sessions/)")
    p.add_argument("--ignore-fullstate", action="store_true",
                   help="our players build their world from see/sense_body even with --fullstate (to compare)")
    p.add_argument("--oracle", metavar="PARTS", default="",
                   help="a diagnostic: our players take these parts of the world (comma-separated: ball, mates, "
                        "opponents, self, types) from the server's fullstate and build the rest, or make these "
                        "decisions on the true world: plan, hold, defend (see soccer2d play --oracle); needs "
                        "--fullstate for our side")
    p.add_argument("--talk", choices=("ball", "players"), default=None,
                   help="what our players tell each other (default: the team kind's own; see soccer2d play --talk)")
    p.add_argument("--player-seed", type=int, default=None, help="player::random_seed: the heterogeneous types")
    p.add_argument("--coach", choices=("none", "left", "right", "both"), default="none",
                   help="which teams bring their online coach (ours: types by role; helios: its sample_coach, "
                        "which start-helios.sh does not start; default none)")
    p.add_argument("--server-option", action="append", default=[], metavar="server::NAME=VALUE",
                   help="any further server option (repeatable)")
    p.add_argument("--json", metavar="FILE", default=None, help="also write the statistics as JSON here")
    p.add_argument("--engine", choices=("rcssserver", "embedded"), default="rcssserver",
                   help="the server: the real rcssserver 19, or our embedded simulator behind the same UDP "
                   "protocol (`soccer2d server`) (default rcssserver)")
    p.set_defaults(func=run_realgame)


def client_for(spec: str, team: str | None = None, *, record: bool = False, use_fullstate: bool = True,
               coach: bool = False, oracle: tuple[str, ...] = (), talk: str | None = None):
    """A `realgame` client from a CLI team spec: `helios` or one of our team kinds (with its coach)."""
    import soccerdecide.engine.soccer2d  # noqa: F401  (registers the model:PATH team)
    from soccerdecide.soccer2d.team.rcss.realgame import helios, ours
    from soccerdecide.soccer2d.team.teams import make_team

    if spec == "helios":
        return helios(team or "HELIOS", coach=coach)
    make_team(spec, team)  # an unknown kind or a bad model file: one line before anything starts
    return ours(spec, team, record=record, use_fullstate=use_fullstate, coach=coach, oracle=oracle, talk=talk)


def run_realgame(args: argparse.Namespace) -> int:
    import json

    from soccerdecide.atomicio import atomic_write
    from soccerdecide.cli.soccer2d_play_cmd import parse_oracle
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, play_game

    extra = {}
    for item in args.server_option:
        key, sep, value = item.partition("=")
        if not sep or not key.startswith(("server::", "player::")):
            raise SoccerdecideError(f"--server-option must be server::NAME=VALUE, got {item!r}")
        extra[key] = value
    lk, rk = args.left.partition(":")[0], args.right.partition(":")[0]
    same = lk == rk
    fs_ok = not args.ignore_fullstate
    oracle = tuple(sorted(parse_oracle(args.oracle)))
    if oracle and args.fullstate == "none":
        raise SoccerdecideError("--oracle needs the server's fullstate for our side (--fullstate left|right|both)")
    left = client_for(args.left, f"{lk}_A" if same else None, record=args.record, use_fullstate=fs_ok,
                      coach=args.coach in ("left", "both"), oracle=oracle, talk=args.talk)
    right = client_for(args.right, f"{rk}_B" if same else None, record=args.record, use_fullstate=fs_ok,
                       coach=args.coach in ("right", "both"), oracle=oracle, talk=args.talk)
    fs = {"none": (False, False), "left": (True, False), "right": (False, True), "both": (True, True)}[args.fullstate]
    options = ServerOptions(cycles=args.cycles, fullstate=fs, player_seed=args.player_seed, extra=extra)
    stack = None
    if args.engine == "embedded":
        import tempfile

        from soccerdecide.cli.soccer2d_server_cmd import embedded_stack

        stack = embedded_stack(folder=tempfile.mkdtemp(prefix="soccerdecide-server-"))
    game = play_game(left, right, out_dir=args.out, options=options, name=args.name, stack=stack)
    print(game.summary())
    for side, rep in (("l", game.left), ("r", game.right)):
        st = game.stats.side(side)
        print(f"  {rep.team:10s} connected {rep.connected}, kicks {st.kicks}, shots {st.shots}, passes {st.passes}, "
              f"possession {st.possession} cycles, body commands {dict(st.body_commands)}, illegal {st.illegal}, "
              f"most body commands in one step {st.max_body_per_step}"
              + (f", server errors {rep.server_errors}, warnings {rep.server_warnings}" if rep.kind == "ours" else ""))
        if rep.coach is not None:
            from soccerdecide.soccer2d.team.rcss.coach import coach_line

            print(f"  {'':10s} {coach_line(rep.coach)}")
    print(f"logs: {game.rcg} {game.rcl}")
    if game.result_line:
        print(f"result line: {game.result_line}")
    if args.json:
        payload = {"stats": game.stats.as_dict(), "wall_seconds": game.wall_seconds,
                   "cpu_per_cycle_ms": {"l": game.cpu_per_cycle_ms("l"), "r": game.cpu_per_cycle_ms("r")},
                   "rcg": str(game.rcg), "rcl": str(game.rcl), "result_line": game.result_line}
        with atomic_write(args.json) as f:
            f.write(json.dumps(payload, indent=1))
    return 0
