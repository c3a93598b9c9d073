"""`soccerdecide soccer2d play`: our team on a real rcssserver (added to the `soccer2d` group)."""

from __future__ import annotations

import argparse


def add_play_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("play", help="play a team of our agents on a real rcssserver (UDP)",
                       description="Connect players to a running rcssserver and play with a policy "
                       "from the team registry (base, scheme, model:PATH, ...).")
    p.add_argument("--server", default="127.0.0.1:6000", help="HOST:PORT of the server (default 127.0.0.1:6000)")
    p.add_argument("--team", required=True, help="team name sent in (init TEAM ...)")
    p.add_argument("--policy", default="base", help="team policy: a registered team kind (base, scheme, formation, model:PATH; default: base)")
    p.add_argument("--players", type=int, default=11, help="how many players to connect (1..11, default 11)")
    p.add_argument("--goalie", action="store_true", help="the first player connects as the goalie")
    p.add_argument("--version", type=int, default=19, help="client protocol version (15..19, default 19)")
    p.add_argument("--cycles", type=int, default=None, help="stop after this many cycles (default: game end)")
    p.add_argument("--report", metavar="FILE.json", default=None,
                   help="write what each player saw of the server (messages, errors, warnings) here at the end")
    p.add_argument("--record", metavar="DIR", default=None,
                   help="keep every message each player received and sent (DIR/TEAM_UNUM.session.gz)")
    p.add_argument("--ignore-fullstate", action="store_true",
                   help="build the world model from see and sense_body even when the server sends fullstate "
                        "(to compare the two)")
    p.add_argument("--oracle", metavar="PARTS", default="",
                   help="a diagnostic: take these parts of the world (comma-separated: ball, mates, opponents, "
                        "self, types) from the server's fullstate and build the rest from see and hear; or make "
                        "these decisions on the true world: plan (who has the ball, the races, chaser, pressers), "
                        "hold (the holder's kick) and defend (tackle, press, mark) with the true ball and "
                        "opponents; needs the server's fullstate on for our side")
    p.add_argument("--talk", choices=("ball", "players"), default=None,
                   help="what the players tell each other: the ball, or the ball and the players they see, each "
                        "field player in turn, the holder listening (comm.TeamTalk) (default: the team's own: "
                        "players for the talk team, ball for the others)")
    p.add_argument("--coach", action="store_true",
                   help="connect our online coach too: it gives the players heterogeneous types by role before "
                        "the kick-off (the fastest to the centre forward and centre backs first, as HELIOS-base's)")
    p.add_argument("--coach-port", type=int, default=None, help="the server's online coach port (default: PORT + 2)")
    p.set_defaults(func=run_play)


def run_play(args: argparse.Namespace) -> int:
    import soccerdecide.engine.soccer2d  # noqa: F401  (registers the model:PATH team)
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.team.rcss.play import play_team
    from soccerdecide.soccer2d.team.teams import make_team

    host, _, port = args.server.rpartition(":")
    if not host or not port.isdigit():
        raise SoccerdecideError(f"--server must be HOST:PORT, got '{args.server}'")
    if not 1 <= args.players <= 11:
        raise SoccerdecideError(f"--players must be 1..11, got {args.players}")
    if not 15 <= args.version <= 19:
        raise SoccerdecideError(f"--version must be 15..19, got {args.version}")
    make_team(args.policy, args.team)  # unknown policy: one clear line before connecting
    oracle = parse_oracle(args.oracle)
    try:
        run = play_team(host, int(port), args.team, args.policy, players=args.players, goalie=args.goalie,
                        version=args.version, max_cycles=args.cycles, record_dir=args.record,
                        use_fullstate=not args.ignore_fullstate, coach=args.coach, coach_port=args.coach_port,
                        oracle=oracle, talk=args.talk)
    except KeyboardInterrupt:
        print("interrupted: every player said (bye)")
        return 130
    if args.report:
        _write_report(args.report, args.team, run)
    if run.coach is not None:
        from soccerdecide.soccer2d.team.rcss.coach import coach_line

        print(coach_line(run.coach.as_dict()))
    for unum, result in sorted(run.results.items()):
        print(f"player {unum}: {result.cycles} cycles, {result.reason}")
    if run.errors:
        first = next(iter(sorted(run.errors.items())))
        raise SoccerdecideError(f"player {first[0]}: {first[1]}")
    lost = [r for r in run.results.values() if "gone away" in r.reason]
    if lost:
        raise SoccerdecideError(lost[0].reason)
    return 0


def _write_report(path: str, team: str, run) -> None:
    import json

    from soccerdecide.atomicio import atomic_write

    players = {}
    for unum, rep in sorted(run.reports.items()):
        result = run.results.get(unum)
        players[str(unum)] = dict(rep, result=result.reason if result else None, error=run.errors.get(unum))
    with atomic_write(path) as f:
        coach = None if run.coach is None else run.coach.as_dict()
        f.write(json.dumps({"team": team, "players": players, "errors": {str(k): v for k, v in run.errors.items()},
                            "coach": coach}, indent=1))


def parse_oracle(text: str) -> frozenset[str]:
    """`--oracle ball,opponents` -> its parts; an unknown part is one clear line."""
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.team.rcss.world import ORACLE_PARTS

    parts = frozenset(p.strip() for p in text.split(",") if p.strip())
    unknown = sorted(parts - set(ORACLE_PARTS))
    if unknown:
        raise SoccerdecideError(f"--oracle: unknown part {unknown[0]!r} (known: {', '.join(ORACLE_PARTS)})")
    return parts
