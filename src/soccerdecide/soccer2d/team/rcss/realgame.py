"""Play a game on the real rcssserver: our team, HELIOS-base or any program, in a private network.

```python
from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, ours, play_game

game = play_game(ours("base"), helios(), out_dir="games/g1", options=ServerOptions(cycles=600))
print(game.score, game.stats.possession_share, game.rcg)
```

`play_game(left, right, out_dir=..., options=...)` starts rcssserver (from `stack.find_stack()`)
inside `unshare --net` (loopback only: the server binds every interface), starts the left
client's players and waits until the server has seen them all connect (so that it plays on the
left), then the right client's, waits for the game to end, and returns a `RealGame`: the score,
the logs (`out_dir/NAME.rcg`, `.rcl`, text, uncompressed), `GameStats` read from them
(possession, kicks, shots, passes, body commands and their turn share, illegal commands), per
client the CPU seconds of its processes (`wait4`) and, for our team, each player's report
(messages received, `(error ...)` / `(warning ...)` replies, unparsed messages, cycles played).

Clients: `ours(policy)` (our `soccer2d play` in its own process, 11 players, the first the goalie;
`coach=True` adds our online coach), `helios()` (11 HELIOS-base `sample_player` processes, as
`start-helios.sh` starts them; `coach=True` adds HELIOS-base's `sample_coach`, as its own start.sh does),
`program(team, argv)` (any command; `{host}`, `{port}`, `{team}` in argv are filled in).
`play_game(..., trainer=program("trainer", argv, players=0))` starts one more program after both teams
have connected, e.g. a trainer on port 6001 that stages situations (needs `server::coach=true` and,
for the referee to keep judging, `server::coach_w_referee=true` in `options.extra`).

A failure (no stack, no namespace, a client that does not connect, a game that does not end in
time) raises `RealGameError` with one line; the logs written so far stay in `out_dir`.
Real games are not reproducible bit for bit: rcssserver 19 seeds its noise from the clock (its
`random_seed` option is disabled) and UDP timing differs; `options.player_seed` fixes the
heterogeneous player types.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.gamestats import GameStats, game_stats
from soccerdecide.soccer2d.team.rcss.stack import RealStack, find_stack, namespace_prefix

HOST, PORT = "127.0.0.1", 6000
OLCOACH_PORT = PORT + 2  # rcssserver's online coach port (server::olcoach_port 6002)
LOG_NAME = "rcssserver"


CONNECT_WAIT_CYCLES = 100_000_000


class RealGameError(SoccerdecideError):
    """A real game could not be played (one line: what failed, where its logs are)."""


@dataclass(frozen=True)
class Client:
    """One side of a game: `players` players of team `team`, started by `argvs` (one argv per process)."""

    team: str
    kind: str  # ours | helios | program
    argvs: tuple[tuple[str, ...], ...] = ()
    players: int = 11
    policy: str | None = None
    cwd: str | None = None
    stagger: float = 0.0  # seconds between starting two processes of the client
    extra_args: tuple[str, ...] = ()
    coach: bool = False  # helios: start HELIOS-base's online coach after its players (ours: `--coach`)


def ours(policy: str = "base", team: str | None = None, *, record: bool = False, use_fullstate: bool = True,
         coach: bool = False, extra_args: tuple[str, ...] = (), oracle: tuple[str, ...] = (),
         talk: str | None = None) -> Client:
    """Our team (`soccerdecide soccer2d play --policy POLICY --goalie`), one process, 11 players.

    `record=True` keeps every message each player received and sent (`out_dir/TEAM-sessions/`), for
    replaying the world model offline; `use_fullstate=False` makes the players build their world
    from see/sense_body even when the server sends fullstate (to compare the two); `coach=True` adds our
    online coach (heterogeneous types by role before the kick-off, `rcss/coach.py`); `oracle`: parts of
    the world the players take from fullstate (a diagnostic; `--oracle`, needs `ServerOptions.fullstate`);
    `talk`: what the players say, `--talk ball|players` (None: the team kind's own).
    """
    name = team or policy.partition(":")[0]
    args = tuple(extra_args) + (("--record", "{out}/" + name + "-sessions") if record else ()) \
        + (() if use_fullstate else ("--ignore-fullstate",)) + (("--coach",) if coach else ()) \
        + (("--oracle", ",".join(oracle)) if oracle else ()) + (("--talk", talk) if talk else ())
    return Client(team=name, kind="ours", policy=policy, extra_args=args, coach=coach)


def helios(team: str = "HELIOS", *, coach: bool = False) -> Client:
    """HELIOS-base from the shared stack: 11 `sample_player` processes, the first the goalie, as
    `start-helios.sh` starts them; `coach=True` adds its `sample_coach` (as helios-base's own start.sh
    does), which gives the players the fastest types by role before the kick-off."""
    return Client(team=team, kind="helios", stagger=0.05, coach=coach)


def program(team: str, argv: list[str] | tuple[str, ...], players: int = 11) -> Client:
    """Any client program; `{host}`, `{port}`, `{team}` in its arguments are filled in."""
    return Client(team=team, kind="program", argvs=(tuple(argv),), players=players)


@dataclass(frozen=True)
class ServerOptions:
    """The server's game options. `cycles` per game (two halves; a multiple of 20), synch mode by
    default; `fullstate` sends exact states to (left, right) players; `extra` any `server::name`
    -> value (or `player::name`)."""

    cycles: int = 6000
    synch: bool = True
    fullstate: tuple[bool, bool] = (False, False)
    player_seed: int | None = None
    extra: dict[str, str] = field(default_factory=dict)

    def argv(self, server: Path, log_dir: Path) -> list[str]:
        if self.cycles <= 0 or self.cycles % 20:
            raise SoccerdecideError(f"cycles must be a positive multiple of 20 (two halves of whole seconds), "
                                    f"got {self.cycles}")
        opts = {"server::synch_mode": self.synch, "server::auto_mode": True,
                "server::half_time": self.cycles // 20, "server::nr_extra_halfs": 0,
                "server::penalty_shoot_outs": False, "server::game_log_dir": log_dir,
                "server::text_log_dir": log_dir, "server::game_log_compression": 0,
                "server::text_log_compression": 0, "server::game_log_fixed": True,
                "server::text_log_fixed": True, "server::game_log_fixed_name": LOG_NAME,
                "server::text_log_fixed_name": LOG_NAME, "server::fullstate_l": self.fullstate[0],
                # auto mode kicks off after connect_wait cycles even with nobody there, and in synch mode an
                # empty server runs them in seconds: a slow-starting team (our Python process on a busy
                # machine) found the game over. The runner's connect_timeout decides how long to wait.
                "server::connect_wait": CONNECT_WAIT_CYCLES,
                "server::fullstate_r": self.fullstate[1], "server::game_log_version": 6}
        if self.player_seed is not None:
            opts["player::random_seed"] = int(self.player_seed)
        opts.update(self.extra)
        out = [str(server)]
        for k, v in opts.items():
            if not k.startswith(("server::", "player::", "CSVSaver::")):
                raise SoccerdecideError(f"server option {k!r} must start with server:: or player::")
            out.append(f"{k}={str(v).lower() if isinstance(v, bool) else v}")
        return out


@dataclass
class ClientReport:
    team: str
    kind: str
    side: str
    connected: int
    cpu_seconds: float
    exit_codes: list[int | None]
    players: dict[int, dict] = field(default_factory=dict)  # our team: per-player report
    coach: dict | None = None  # our team's coach: {"side", "assigned", "answers", "error"} (play --coach)

    @property
    def server_errors(self) -> int:
        return sum(sum(p.get("errors", {}).values()) for p in self.players.values())

    @property
    def server_warnings(self) -> int:
        return sum(sum(p.get("warnings", {}).values()) for p in self.players.values())


@dataclass
class RealGame:
    left: ClientReport
    right: ClientReport
    rcg: Path
    rcl: Path
    stats: GameStats
    wall_seconds: float
    server_lines: list[str]
    result_line: str | None
    missed_cycles: int = 0  # "Someone missed a cycle": a client did not answer (done) within 1.25 s

    @property
    def score(self) -> tuple[int, int]:
        return self.stats.score

    @property
    def cycles(self) -> int:
        return self.stats.cycles

    def side_of(self, team: str) -> str:
        if self.left.team == team:
            return "l"
        if self.right.team == team:
            return "r"
        raise KeyError(team)

    def lost_server(self) -> str | None:
        """One line when a client of ours did not play the game to its end, else None.

        Our players stop as designed when the server sends nothing for 2 s (`ServerLost`: "... it has
        gone away"); under heavy load that happened in the middle of a full game and the other team
        scored into an empty field (0-22), a result that says nothing about strength. Read from each
        player's report (its result is not "the game is over") and our process's exit code (not the
        runner's SIGTERM after every player saw the game end: under load the process sometimes takes
        longer than the runner's 5 s to leave)."""
        for rep in (self.left, self.right):
            if rep.kind != "ours":
                continue
            early = {u: p for u, p in rep.players.items() if "time_over" not in str(p.get("result") or "")}
            if early:
                first = min(early.items(), key=lambda kv: kv[1].get("cycles", 0))
                reason = first[1].get("result") or first[1].get("error") or "no result"
                return (f"{len(early)} of {len(rep.players)} players of {rep.team} stopped before the end "
                        f"(player {first[0]} after {first[1].get('cycles', '?')} cycles: {reason})")
            if not rep.players:
                return f"{rep.team} wrote no player report"
            # every player reported the game over: the runner's own SIGTERM (its 5 s for leaving ran
            # out on a loaded machine) ended a game that was played to its end
            bad = [c for c in rep.exit_codes if c not in (0, None, -signal.SIGTERM)]
            if bad:
                return f"{rep.team}'s process exited with {bad[0]}"
        return None

    def cpu_per_cycle_ms(self, side: str) -> float:
        rep = self.left if side == "l" else self.right
        return 1000.0 * rep.cpu_seconds / max(self.cycles, 1)

    def summary(self) -> str:
        s = self.stats
        pl, pr = s.possession_share
        return (f"{self.left.team} {s.score[0]} - {s.score[1]} {self.right.team}  ({s.cycles} cycles, "
                f"{self.wall_seconds:.0f} s; possession {pl:.0%}-{pr:.0%}, shots {s.left.shots}-{s.right.shots}, "
                f"passes {s.left.passes}-{s.right.passes}, turn share {s.left.turn_share:.0%}-"
                f"{s.right.turn_share:.0%}, CPU/cycle {self.cpu_per_cycle_ms('l'):.1f}-"
                f"{self.cpu_per_cycle_ms('r'):.1f} ms"
                + (f"; {self.missed_cycles} cycles a client missed" if self.missed_cycles else "") + ")")


def _argvs(client: Client, stack: RealStack, out_dir: Path) -> tuple[list[list[str]], str | None]:
    fill = {"host": HOST, "port": str(PORT), "team": client.team, "out": str(out_dir)}
    if client.kind == "helios":
        argvs = [stack.helios_player_argv(client.team, HOST, PORT, goalie=k == 0) for k in range(client.players)]
        if client.coach:  # after its players, as start.sh; it is not a player, so not counted as one
            argvs.append(stack.helios_coach_argv(client.team, HOST, OLCOACH_PORT))
        return argvs, str(stack.helios_dir)
    if client.kind == "ours":
        argv = [sys.executable, "-m", "soccerdecide", "soccer2d", "play", "--server", f"{HOST}:{PORT}",
                "--team", client.team, "--policy", client.policy or "base", "--goalie",
                "--players", str(client.players), "--report", str(out_dir / f"{client.team}-report.json")]
        return [argv + [a.format(**fill) for a in client.extra_args]], None
    return [[a.format(**fill) for a in argv] for argv in client.argvs], client.cwd


def absolute_pythonpath(env: dict[str, str]) -> None:
    """Make `env`'s PYTHONPATH entries absolute (from the current folder), in place.

    Our players run in the game's own folder: a relative entry (`PYTHONPATH=src`) would point nowhere
    there, and they would import another installed copy of the package instead of the caller's.
    """
    if env.get("PYTHONPATH"):
        env["PYTHONPATH"] = os.pathsep.join(str(Path(e).resolve()) for e in env["PYTHONPATH"].split(os.pathsep) if e)


def play_game(left: Client, right: Client, *, out_dir: str | Path, options: ServerOptions | None = None,
              name: str | None = None, stack: RealStack | None = None, connect_timeout: float = 90.0,
              game_timeout: float | None = None, trainer: Client | None = None) -> RealGame:
    """Play one game on the real server (see the module docstring); the logs go to `out_dir`.

    `trainer`: a program started after both teams have connected (no players; its output goes to
    `out_dir/NAME.TEAM.out`)."""
    if left.team == right.team:
        raise SoccerdecideError(f"both teams are called {left.team!r}: give one another name (team=...)")
    options = options or ServerOptions()
    stack = stack or find_stack()
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    name = name or f"{left.team}-vs-{right.team}"
    work = Path(tempfile.mkdtemp(prefix="game-", dir=out))
    env = stack.env()
    absolute_pythonpath(env)
    env["RCSS_CONF_DIR"] = str(work / "conf")  # else the server writes its conf files into ~/.rcssserver/
    env.setdefault("PYTHONUNBUFFERED", "1")
    (work / "conf").mkdir()
    clients = []
    for c in (left, right) + ((trainer,) if trainer is not None else ()):
        argvs, cwd = _argvs(c, stack, out)
        clients.append({"label": c.team, "team": c.team, "players": c.players, "argvs": argvs, "cwd": cwd,
                        "stagger": c.stagger})
    game_timeout = game_timeout if game_timeout is not None else 60.0 + 0.25 * options.cycles
    spec = {"out_dir": str(work), "env": env, "server_argv": options.argv(stack.rcssserver, work),
            "clients": clients, "connect_timeout": connect_timeout, "game_timeout": game_timeout,
            "leave_timeout": 5.0}
    spec_path = work / "spec.json"
    spec_path.write_text(json.dumps(spec, indent=1))
    started = time.monotonic()
    cmd = namespace_prefix() + [sys.executable, "-m", "soccerdecide.soccer2d.team.rcss.netns_game", str(spec_path)]
    try:
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True,
                              timeout=game_timeout + connect_timeout * 2 + 30.0)
    except subprocess.TimeoutExpired:
        raise RealGameError(f"the game runner did not finish in time; what was written is in {work}") from None
    outcome_path = work / "outcome.json"
    if not outcome_path.is_file():
        why = (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[-1]
        raise RealGameError(f"`{' '.join(namespace_prefix())}` could not run the game ({why}); see {work}")
    outcome = json.loads(outcome_path.read_text())
    rcg, rcl = out / f"{name}.rcg", out / f"{name}.rcl"
    for src, dst in ((work / f"{LOG_NAME}.rcg", rcg), (work / f"{LOG_NAME}.rcl", rcl)):
        if src.is_file():
            src.replace(dst)
    for extra in work.iterdir():
        if extra.suffix == ".out" or extra.name.endswith("-report.json"):
            extra.replace(out / f"{name}.{extra.name}")
    if outcome.get("error"):
        raise RealGameError(f"{outcome['error']} (logs and outputs in {out}, run files in {work})")
    if not rcg.is_file():
        raise RealGameError(f"the server wrote no game log (outputs in {work})")
    stats = game_stats(rcg, rcl if rcl.is_file() else None)
    reports = []
    for side, c, o in zip("lr", (left, right), outcome["clients"][:2], strict=True):
        rep = ClientReport(team=c.team, kind=c.kind, side=side, connected=int(o.get("connected_total", 0)),
                           cpu_seconds=float(o.get("cpu_seconds", 0.0)), exit_codes=o.get("exit_codes", []))
        report = out / f"{c.team}-report.json"
        if c.kind == "ours" and report.is_file():
            doc = json.loads(report.read_text())
            rep.players = {int(k): v for k, v in doc.get("players", {}).items()}
            rep.coach = doc.get("coach")
            report.replace(out / f"{name}.{c.team}-report.json")
        reports.append(rep)
    lines = outcome.get("server", {}).get("lines", [])
    server_out = out / f"{name}.server.out"
    missed = server_out.read_text(errors="replace").count("missed a cycle") if server_out.is_file() else 0
    result_line = _result_line(rcg)
    shutil.rmtree(work, ignore_errors=True)
    return RealGame(reports[0], reports[1], rcg, rcl, stats, time.monotonic() - started, lines, result_line,
                    missed)


def _result_line(rcg: Path) -> str | None:
    """The `(msg T 1 "(result STAMP L_n-vs-R_m)")` line the server writes at the end of the game."""
    with rcg.open("rb") as f:
        f.seek(max(0, rcg.stat().st_size - 4096))
        for line in f.read().decode("utf-8", "replace").splitlines():
            if '"(result ' in line:
                return line
    return None
