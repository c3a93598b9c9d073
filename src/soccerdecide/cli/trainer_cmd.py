"""`soccerdecide trainer`: serve the Trainer (seed A's Toolkit Trainer) for the humanoid world."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "trainer", help="serve the Trainer web page: drive the humanoid by hand, log data, run trials",
        description="Serve the Trainer: Connect, Drop Ball, drive the robot with six actions and STOP "
        "(buttons or keyboard), log one row per cycle while an action is active, and run timed trials "
        "on the automated trials' placement list. Open the printed address in a browser.")
    p.add_argument("--world", default="kinematic", choices=("kinematic", "mujoco"),
                   help="the humanoid world to drive (default: kinematic)")
    p.add_argument("--profile", default="t1",
                   help="kinematic world profile: a shipped name (t1, nao2012) or a JSON path (default: t1)")
    p.add_argument("--field", default="simspark", choices=("simspark", "rcsssmj"),
                   help="field geometry (default: simspark, 30 x 20 m)")
    p.add_argument("--data-dir", default="trainer-data",
                   help="folder for datasets and trial files; created if missing; nothing is written "
                   "outside it (default: ./trainer-data)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default: 127.0.0.1, this machine only)")
    p.add_argument("--port", type=int, default=8000, help="port to listen on (default: 8000)")
    p.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                   help="also accept requests naming this host (e.g. the machine's name when --host is not "
                   "loopback); repeatable. Other Host and Origin headers are refused (403)")
    p.add_argument("--seed", type=int, default=0,
                   help="seed of the trial placement list and of random drops (default: 0)")
    p.add_argument("--trials", type=int, default=100, help="length of the trial placement list (default: 100)")
    p.add_argument("--trial-timeout", type=float, default=120.0,
                   help="seconds of world time after which a trial ends (default: 120)")
    p.set_defaults(func=run_trainer)


def run_trainer(args: argparse.Namespace) -> int:
    from pathlib import Path

    import uvicorn

    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.humanoid.worlds import make_world
    from soccerdecide.web.guard import MAX_BODY_BYTES, allowed_hosts
    from soccerdecide.web.session import TrainerConfig, TrainerSession
    from soccerdecide.web.trainer_app import create_app

    if not 0 < args.port < 65536:
        raise SoccerdecideError(f"--port must be 1-65535 (got {args.port})")
    data_dir = Path(args.data_dir)
    if data_dir.exists() and not data_dir.is_dir():
        raise SoccerdecideError(f"--data-dir '{data_dir}' is a file, not a folder")
    if args.trials < 1:
        raise SoccerdecideError(f"--trials must be at least 1 (got {args.trials})")
    if not args.trial_timeout > 0:
        raise SoccerdecideError(f"--trial-timeout must be positive (got {args.trial_timeout})")
    make_world(args.world, args.profile, args.field).close()  # a bad world/profile fails before serving
    _check_port_free(args.host, args.port)
    try:
        data_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SoccerdecideError(f"cannot create data folder '{data_dir}' ({exc.strerror})") from None
    config = TrainerConfig(data_dir=data_dir, world=args.world, profile=args.profile, field=args.field,
                           seed=args.seed, trials=args.trials, trial_timeout_s=args.trial_timeout)
    session = TrainerSession(config)
    app = create_app(session, hosts=allowed_hosts(args.host, args.allow_host), port=args.port)
    host = "[" + args.host + "]" if ":" in args.host else args.host
    print(f"soccerdecide trainer: world {args.world}, data folder {data_dir.resolve()}", flush=True)
    print(f"soccerdecide trainer: open http://{host}:{args.port}/ (Ctrl-C stops and writes the data file)",
          flush=True)
    if not _is_loopback(args.host):
        print(f"soccerdecide trainer: warning: listening on {args.host}: anyone who can reach this machine "
              "can drive the robot and write files into the data folder", flush=True)
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning", ws="websockets-sansio",
                ws_max_size=MAX_BODY_BYTES, **SERVER_LIMITS)
    written = session.finished_files
    trials = session.trials_written
    print(f"soccerdecide trainer: stopped; {len(written)} data file(s) written"
          + (f" ({', '.join(written)})" if written else "")
          + f", {trials} trial(s) saved under {data_dir / 'trials'}", flush=True)
    return 0


#: uvicorn's bounds for both web apps: open connections (beyond: 503), and keep-alive idle time.
SERVER_LIMITS = {"limit_concurrency": 64, "timeout_keep_alive": 5}


def _is_loopback(host: str) -> bool:
    import ipaddress

    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _check_port_free(host: str, port: int) -> None:
    """One clear line instead of a server log when the address is taken or not ours."""
    import socket

    from soccerdecide.errors import SoccerdecideError

    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as exc:
        raise SoccerdecideError(f"--host '{host}' is not a usable address ({exc.strerror})") from None
    family, _, _, _, addr = infos[0]
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(addr)
        except OSError as exc:
            raise SoccerdecideError(f"cannot listen on {host}:{port} ({exc.strerror}): choose another --port "
                                    "or stop the program using it") from None
