"""`soccerdecide supervisor LOG`: serve seed B's supervisor monitor to label a game log by hand."""

from __future__ import annotations

import argparse

DEFAULT_PORT = 8001  # the Trainer uses 8000: both can run at once


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "supervisor", help="serve the supervisor web page: replay a 2D game log and label its situations by hand",
        description="Replay a .rcg game log (ours or the real server's), stop at every situation where a player "
        "can kick the ball, show his 35 attributes (from his own egocentric world model) and the supervision "
        "scheme's suggestion, and record your choice among the 15 actions (buttons or keys) as a seed B "
        "example (labeller 'human'). Every label and undo is saved at once; a restart resumes from the file. "
        "Open the printed address in a browser.")
    p.add_argument("log", metavar="LOG", help="game log (.rcg or .rcg.gz)")
    p.add_argument("--examples", metavar="FILE",
                   help="examples file to write (.csv, .parquet, .arff or .names); default: "
                   "<log name>.examples.csv next to the log, or in --folder; resumed if it exists")
    p.add_argument("--folder", metavar="DIR",
                   help="folder for the examples file (created if missing); --examples is then a name inside it")
    p.add_argument("--side", choices=("l", "r", "both"), default="both",
                   help="label the left team, the right team or both (default both)")
    p.add_argument("--all-modes", action="store_true",
                   help="also situations in set plays (default: play_on only, as the team consults its model)")
    p.add_argument("--model", metavar="MODEL.json", default=None,
                   help="a 2D model file (e.g. a tree team's): its decision is shown beside the scheme's "
                   "suggestion and stored with each label in EXAMPLES.decisions.csv")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default: 127.0.0.1, this machine only)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"port to listen on (default: {DEFAULT_PORT})")
    p.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                   help="also accept requests naming this host (e.g. the machine's name when --host is not "
                   "loopback); repeatable. Other Host and Origin headers are refused (403)")
    p.set_defaults(func=run_supervisor)


def examples_path(args: argparse.Namespace):
    """Where the examples go (checked: a known file type, in a folder that exists or can be made)."""
    import os
    from pathlib import Path

    from soccerdecide.data.io import FORMATS
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.web.paths import resolve_in_folder
    from soccerdecide.web.supervisor_session import default_examples_path

    log = Path(args.log)
    if args.folder is not None:
        folder = Path(args.folder)
        if folder.exists() and not folder.is_dir():
            raise SoccerdecideError(f"--folder '{folder}' is a file, not a folder")
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SoccerdecideError(f"cannot create folder '{folder}' ({exc.strerror})") from None
        path = resolve_in_folder(folder, args.examples) if args.examples else default_examples_path(log, folder)
    else:
        path = Path(args.examples) if args.examples else default_examples_path(log)
    if path.suffix.lower() not in FORMATS:
        raise SoccerdecideError(f"examples file '{path}': unknown file type '{path.suffix or '(none)'}' "
                                f"(known: {', '.join(FORMATS)})")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise SoccerdecideError(f"examples file '{path}': folder '{parent}' does not exist")
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        where = "next to the log" if args.examples is None and args.folder is None else "there"
        raise SoccerdecideError(f"examples file '{path}': cannot write {where} (read-only); "
                                "give --examples FILE or --folder DIR")
    return path


def run_supervisor(args: argparse.Namespace) -> int:
    from pathlib import Path

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.labels.replay import SIDES
    from soccerdecide.web.supervisor_session import SupervisorSession, open_replay

    if not 0 < args.port < 65536:
        raise SoccerdecideError(f"--port must be 1-65535 (got {args.port})")
    log = Path(args.log)
    replay = open_replay(log)
    path = examples_path(args)
    sides = SIDES if args.side == "both" else (args.side,)
    playmodes = None if args.all_modes else ("play_on",)
    # the examples file is locked from here until the server stops: a second supervisor on it is one line
    model = Path(args.model) if args.model else None
    with SupervisorSession(replay, path, sides=sides, playmodes=playmodes, log_path=log, model=model) as session:
        return _serve(args, session, log, path)


def _serve(args: argparse.Namespace, session, log, path) -> int:
    import uvicorn

    from soccerdecide.cli.trainer_cmd import SERVER_LIMITS, _check_port_free, _is_loopback
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.web.guard import allowed_hosts
    from soccerdecide.web.supervisor_app import create_app

    replay = session.replay
    modes = "all play modes" if args.all_modes else "play_on"
    who = "both sides" if args.side == "both" else f"side {args.side}"
    if not session.refs:
        hint = "" if args.all_modes and args.side == "both" else "; try --all-modes or --side both"
        raise SoccerdecideError(f"{log}: nothing to label: no field player can kick the ball ({modes}, {who}){hint}")
    _check_port_free(args.host, args.port)
    app = create_app(session, hosts=allowed_hosts(args.host, args.allow_host), port=args.port)
    host = "[" + args.host + "]" if ":" in args.host else args.host
    left, right = replay.log.team_names
    print(f"soccerdecide supervisor: {replay.name} ({left} vs {right}): {len(replay)} frames, "
          f"{len(session.refs)} situations ({modes}, {who}, no goalies)", flush=True)
    status = (f"{session.loaded} example(s) read, {session.labelled} of these situations labelled"
              if path.exists() else "new file")
    print(f"soccerdecide supervisor: examples file {path.resolve()} ({status})", flush=True)
    print(f"soccerdecide supervisor: open http://{host}:{args.port}/ (every label is saved at once; Ctrl-C stops)",
          flush=True)
    if not _is_loopback(args.host):
        print(f"soccerdecide supervisor: warning: listening on {args.host}: anyone who can reach this machine "
              "can label and overwrite the examples file", flush=True)
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning", ws="none", **SERVER_LIMITS)
    print(f"soccerdecide supervisor: stopped; {len(session.examples)} example(s) in {path.resolve()} "
          f"({session.labelled} of {len(session.refs)} situations labelled)", flush=True)
    return 0
