"""`soccerdecide soccer2d server`: the embedded simulator as a UDP soccer server (rcssserver's protocol).

Also `embedded_stack(real)`: the shared real stack with our server in place of rcssserver, so that
`realgame.play_game` (and `soccer2d realgame --engine embedded`) plays any pairing in our server.
"""

from __future__ import annotations

import argparse
import shlex
import stat
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

OPTION_PREFIXES = ("server::", "player::", "CSVSaver::")


def add_server_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("server", help="serve the embedded simulator over UDP, like rcssserver (any team plays)",
                       description="Run the embedded 2D simulator behind rcssserver's UDP protocol: players on "
                       "server::port (6000), the trainer on server::coach_port (6001, with server::coach=true), "
                       "online coaches on server::olcoach_port (6002). Options are spelled as rcssserver's "
                       "(server::synch_mode=true, server::half_time=30, player::random_seed=5, ...). Binds "
                       "127.0.0.1 unless --host. Writes the .rcg/.rcl logs like rcssserver and exits at time over.")
    p.add_argument("options", nargs="*", metavar="server::NAME=VALUE",
                   help="server and player parameters as on rcssserver's command line")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1, loopback only)")
    p.add_argument("--seed", type=int, default=0, help="seed of the noise, the player order and the types "
                   "(default 0; player::random_seed or server::random_seed set it too, the first winning)")
    p.add_argument("--no-noise", action="store_true", help="switch ball, player and kick noise off")
    p.add_argument("--server-conf", default=None, help="read server parameters from a server.conf first")
    p.add_argument("--player-conf", default=None, help="read player parameters from a player.conf first")
    p.add_argument("--max-seconds", type=float, default=None,
                   help="stop (exit 1) after this many seconds of wall time even if the game is not over")
    p.set_defaults(func=run_server)


def parse_options(options: list[str], server_conf: str | None = None, player_conf: str | None = None):
    """(ServerParams, PlayerParams) from conf files and `prefix::name=value` options (one-line errors)."""
    from soccerdecide.errors import SoccerdecideError
    from soccerdecide.soccer2d.server.params import PlayerParams, ServerParams

    sp = ServerParams.from_file(server_conf) if server_conf else ServerParams()
    pp = PlayerParams.from_file(player_conf) if player_conf else PlayerParams()
    cleaned = []
    for option in options:
        opt = option.lstrip("-")
        if not opt.startswith(OPTION_PREFIXES) or "=" not in opt:
            raise SoccerdecideError(f"option {option!r}: expected server::NAME=VALUE or player::NAME=VALUE")
        cleaned.append(opt)
    sp.apply_options(cleaned)
    pp.apply_options(cleaned)
    return sp, pp


def without_server_seed(options: list[str]) -> tuple[list[str], int | None]:
    """The options without `server::random_seed=N`, and N (None if absent or negative). rcssserver's `Stadium`
    seeds its noise with it (its command line does not take it: the parameter is not registered);
    ours does, so that a game through the UDP server can be repeated (it is not a server_param)."""
    from soccerdecide.errors import SoccerdecideError

    rest, seed = [], None
    for option in options:
        name, _, value = option.lstrip("-").partition("=")
        if name != "server::random_seed":
            rest.append(option)
            continue
        try:
            seed = int(value)
        except ValueError:
            raise SoccerdecideError(f"option {option!r}: server::random_seed takes an integer") from None
        if seed < 0:  # rcssserver's -1: no seed (ours then keeps --seed)
            seed = None
    return rest, seed


def run_server(args: argparse.Namespace) -> int:
    from soccerdecide.soccer2d.server.udp.server import UdpServer

    options, server_seed = without_server_seed(args.options)
    sp, pp = parse_options(options, args.server_conf, args.player_conf)
    seed = int(pp.random_seed) if any(o.lstrip("-").startswith("player::random_seed=") for o in options) \
        else server_seed if server_seed is not None else args.seed
    server = UdpServer(sp, pp, host=args.host, seed=seed, noise=not args.no_noise)
    return server.run(max_wall_seconds=args.max_seconds)


def server_wrapper(folder: str | Path | None = None) -> Path:
    """An executable that runs `soccerdecide soccer2d server` with its arguments (for runners that
    start 'an rcssserver binary')."""
    folder = Path(folder) if folder is not None else Path(tempfile.mkdtemp(prefix="soccerdecide-server-"))
    path = folder / "soccerdecide-server"
    import soccerdecide

    package_root = Path(soccerdecide.__file__).resolve().parents[1]  # the same code as the caller's
    path.write_text(f"#!/bin/sh\nPYTHONPATH={shlex.quote(str(package_root))}${{PYTHONPATH:+:$PYTHONPATH}} "
                    f"exec {shlex.quote(sys.executable)} -m soccerdecide soccer2d server \"$@\"\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return path


@dataclass(frozen=True)
class EmbeddedStack:
    """The real stack (HELIOS-base, log tools) with our server as its `rcssserver`."""

    real: object
    wrapper: Path

    @property
    def rcssserver(self) -> Path:
        return self.wrapper

    def __getattr__(self, name: str):
        return getattr(self.real, name)


def embedded_stack(real=None, folder: str | Path | None = None) -> EmbeddedStack:
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    return EmbeddedStack(real if real is not None else find_stack(), server_wrapper(folder))
