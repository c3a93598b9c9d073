"""Record a noise-free trace from the real rcssserver 19: scripted players, exact states, the game log.

`python -m tests.serverudp.rcss_trace SPEC.json OUT.jsonl` (inside `unshare --net`; the tests start it
so): brings loopback up, starts the server (synch mode, noise off, `server::fullstate_l=true`, game
log on, the spec's extra options), connects the spec's v19 players (team `PROBE` on the left, `EBORP`
on the right, goalies as asked) and the trainer, moves the players (`(move x y)`), lets the trainer
set the scene (`(move (ball) x y 0 vx vy)`, the spec's `setup` commands, e.g. a player's body and
velocity), changes to play_on, then each cycle sends the spec's commands and records the first
player's `fullstate` (ball and every player: position, velocity, body, neck, stamina, effort,
recovery, capacity) and the game log's show line of that cycle (`show`, the server's bytes).

A spec's `script` is one entry a cycle: a list of commands for a one-player spec (`start`), or a
list of such lists, one per player, for a spec with `players`. `trainer_script` (one list a cycle)
sends trainer commands first, each answered before the players' commands go; `noise: true` keeps the
server's noise on; `keep_every: N` keeps the values of every Nth cycle only; `show: false` drops the
show lines. `rcssserver` may be an argv list (our `soccer2d server` runs through the same recorder). Written for issue 24 (exhausted dash,
backward and side dashes, collisions, tackles, catches, ...); the replay is test_real_traces.py.
"""

from __future__ import annotations

import gzip
import json
import os
import re
import select
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

NOISE_OFF = ["server::synch_mode=true", "server::auto_mode=false", "server::coach=true",
             "server::fullstate_l=true", "server::ball_rand=0", "server::player_rand=0", "server::kick_rand=0",
             "server::wind_none=true", "server::wind_force=0", "server::wind_rand=0", "server::game_logging=false",
             "server::text_logging=false", "server::team_actuator_noise=false"]
NOISE_OFF.append("server::fullstate_r=true")  # every player's cycles are counted on its own fullstates
NOISE_ON = [o for o in NOISE_OFF if not o.split("=")[0].endswith(("_rand", "wind_none", "actuator_noise"))]
TEAMS = {"l": "PROBE", "r": "EBORP"}
_FS_BALL = re.compile(r"\(\(b\) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+)\)")
_FS_PLAYER = re.compile(r"\(\(p ([lr]) (\d+)(?: g)? \d+\) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+)"
                        r" .*?\(stamina ([^ ()]+) ([^ ()]+) ([^ ()]+) ([^ ()]+)\)")
SHOW_PART = re.compile(r"\(\((?:b|[lr] \d+)\)[^()]*(?:\([^()]*\)[^()]*)*\)")
PLAYER_KEYS = ("x", "y", "vx", "vy", "body", "neck", "stamina", "effort", "recovery", "capacity")


def _sock() -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(5.0)
    return s


def _send(s: socket.socket, addr, text: str) -> None:
    s.sendto(text.encode() + b"\x00", addr)


def _recv(s: socket.socket) -> tuple[str, tuple]:
    data, addr = s.recvfrom(65536)
    return data.split(b"\x00", 1)[0].decode(), addr


def _connect(s: socket.socket, port: int, init: str) -> tuple:
    """Send `init` until the server answers (it may still be starting): the client's server address."""
    s.settimeout(2.0)
    for _ in range(15):
        _send(s, ("127.0.0.1", port), init)
        try:
            _, addr = _recv(s)
        except TimeoutError:
            continue
        s.settimeout(5.0)
        return addr
    raise TimeoutError(f"no server answered on port {port}")


def _fence(s: socket.socket, addr) -> None:
    """Wait until the server has executed what this player sent: `(score)` is answered on the same
    socket after the commands before it. So the next player's commands of the cycle come after this
    player's (a tackle's foul before the fouled player's dash, as in the stored trace): the server
    reads different clients in no fixed order. What else arrives meanwhile (see, hear) is not used."""
    _send(s, addr, "(score)")
    while not _recv(s)[0].startswith("(score"):
        pass


def _trainer(s: socket.socket, addr, commands: list[str]) -> None:
    """The trainer's commands, each answered before the players' commands of the cycle are sent."""
    s.setblocking(False)
    try:
        while True:
            s.recvfrom(65536)  # earlier answers (setup, change_mode) still waiting
    except BlockingIOError:
        pass
    s.settimeout(5.0)
    for cmd in commands:
        _send(s, addr, cmd)
        while True:
            text, _ = _recv(s)
            if text.startswith(("(ok", "(error")):
                break


def players_of(spec: dict) -> list[dict]:
    """The spec's players: `players` ([{side, start, goalie}]) or the one-player `start`."""
    if "players" in spec:
        return [{"side": p.get("side", "l"), "start": p["start"], "goalie": bool(p.get("goalie", False))}
                for p in spec["players"]]
    return [{"side": "l", "start": spec["start"], "goalie": False}]


def script_of(spec: dict) -> list[list[list[str]]]:
    """Per cycle, per player, the commands (a one-player script lifted to one list a cycle)."""
    if "players" in spec:
        return [list(map(list, cycle)) for cycle in spec["script"]]
    return [[list(cycle)] for cycle in spec["script"]]


def parse_fullstate(text: str) -> tuple[list[float], dict[str, dict]]:
    ball = [float(v) for v in _FS_BALL.search(text).groups()]
    players = {}
    for m in _FS_PLAYER.finditer(text):
        side, unum, *vals = m.groups()
        players[f"{side}{unum}"] = dict(zip(PLAYER_KEYS, map(float, vals), strict=True))
    return ball, players


def _show_lines(log_dir: Path) -> dict[int, str]:
    """The last show line of each cycle of the game log (the shows during play_on)."""
    shows: dict[int, str] = {}
    for path in log_dir.glob("*.rcg"):
        for line in path.read_text().splitlines():
            if line.startswith("(show "):
                shows[int(line.split()[1])] = line
    return shows


def _connected_parts(line: str, players: dict) -> list[str]:
    """The ball's and the connected players' parts of a show line (the rest is the absent players)."""
    want = {"b"} | {f"{k[0]} {k[1:]}" for k in players}
    return [m.group(0) for m in SHOW_PART.finditer(line) if m.group(0)[2:m.group(0).index(")")] in want]


def _expected_places(players: list[dict]) -> dict[str, tuple[float, float]]:
    """Where each player's `(move)` puts him (global frame): `l1`, `l2`, ... and `r1`, ... in the
    order they connected (the right team's `(move -x -y)` is (x, y) on the pitch)."""
    places: dict[str, tuple[float, float]] = {}
    count = {"l": 0, "r": 0}
    for p in players:
        count[p["side"]] += 1
        places[f"{p['side']}{count[p['side']]}"] = (float(p["start"][0]), float(p["start"][1]))
    return places


def _place_players(socks: list[socket.socket], addrs: list, players: list[dict]) -> None:
    """Each player moves to his start at his first `(think)` and answers it `(done)`; return once a
    `fullstate` shows everyone there (within 0.5 m: a move onto the ball is pushed off it).

    No sleeps and no reliance on the server's synch-mode timeout (1.25 s for a missing `(done)`):
    the moves are confirmed by what the server reports, so a loaded machine only makes it slower;
    the trainer's scene then cannot overtake a move (the server reads its clients in random order)."""
    want = _expected_places(players)
    moved = [False] * len(players)
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        ready, _, _ = select.select(socks, [], [], 5.0)
        for k, s in enumerate(socks):
            if s not in ready:
                continue
            text, _ = _recv(s)
            if text == "(think)":
                if not moved[k]:
                    x, y = players[k]["start"]
                    _send(s, addrs[k], f"(move {x} {y})" if players[k]["side"] == "l" else f"(move {-x} {-y})")
                    moved[k] = True
                _send(s, addrs[k], "(done)")
            elif k == 0 and all(moved) and text.startswith("(fullstate "):
                _, state = parse_fullstate(text)
                if all(key in state and abs(state[key]["x"] - x) < 0.5 and abs(state[key]["y"] - y) < 0.5
                       for key, (x, y) in want.items()):
                    return
    raise TimeoutError("the players' moves did not show in a fullstate within 60 s")


def record(spec: dict, out: Path) -> None:
    from soccerdecide.soccer2d.team.rcss.netns_game import loopback_up

    loopback_up()
    players = players_of(spec)
    script = script_of(spec)
    log_dir = Path(tempfile.mkdtemp(prefix="rcss_trace_"))
    base = NOISE_ON if spec.get("noise") else NOISE_OFF
    options = [o for o in base if not o.startswith("server::game_logging")] + [
        "server::game_logging=true", f"server::game_log_dir={log_dir}", "server::game_log_fixed=true",
        "server::game_log_compression=0", *spec.get("options", [])]
    env = dict(os.environ)
    env["RCSS_CONF_DIR"] = str(log_dir)
    command = spec["rcssserver"] if isinstance(spec["rcssserver"], list) else [spec["rcssserver"]]
    server = subprocess.Popen([*command, *options], env=env, cwd=str(log_dir),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        socks, addrs = [], []
        for p in players:
            s = _sock()
            addrs.append(_connect(s, 6000, f"(init {TEAMS[p['side']]} (version 19)"
                                           f"{' (goalie)' if p['goalie'] else ''})"))
            socks.append(s)
        trainer = _sock()
        t_addr = _connect(trainer, 6001, "(init (version 19))")
        _place_players(socks, addrs, players)
        bx, by, bvx, bvy = (list(spec.get("ball", [30, -30])) + [0.0, 0.0])[:4]
        # each trainer command answered before the next: play_on only after the whole scene is set
        _trainer(trainer, t_addr, [f"(move (ball) {bx} {by} 0 {bvx} {bvy})", *spec.get("setup", []),
                                   "(change_mode play_on)"])
        rows: list[dict] = []
        t0 = None
        # Which row a player's (think) belongs to, counted on the player's own socket: every player gets a
        # fullstate each cycle (`NOISE_OFF` has fullstate_l and fullstate_r) before that cycle's (think);
        # row j is the j-th fullstate since the player's first play_on one. Times cannot say it: during a
        # stopped clock (foul_charge) several cycles have one time, and a think that overtook player 0's
        # fullstate of its cycle was given the previous cycle's commands again (one dash too many).
        row_of = [None] * len(players)  # the row of the player's latest fullstate (None: before play_on)
        pending: list[tuple[int, int | None]] = []
        while len(rows) <= len(script):
            ready, _, _ = select.select(socks, [], [], 5.0)
            if not ready:
                raise TimeoutError("the server sent nothing for 5 s")
            for k, s in enumerate(socks):
                if s not in ready:
                    continue
                text, _ = _recv(s)
                if text.startswith("(fullstate "):
                    if row_of[k] is not None:
                        row_of[k] += 1
                    elif "(pmode play_on)" in text:
                        row_of[k] = 0
                    if k == 0 and row_of[0] is not None:
                        fs_time = int(text.split()[1])
                        t0 = fs_time if t0 is None else t0
                        ball, state = parse_fullstate(text)
                        trainer_cmds = spec.get("trainer_script", [])
                        if len(rows) < len(trainer_cmds) and trainer_cmds[len(rows)]:
                            _trainer(trainer, t_addr, trainer_cmds[len(rows)])
                        rows.append({"t": fs_time - t0, "time": fs_time, "ball": ball, "players": state,
                                     "pmode": re.search(r"\(pmode (\w+)\)", text).group(1), "fullstate": text})
                elif text == "(think)":
                    pending.append((k, row_of[k]))
            for k, n in [p for p in pending if p[1] is None]:  # before play_on: nothing to send
                pending.remove((k, n))
                _send(socks[k], addrs[k], "(done)")
            # a row's commands go once every player's think of that cycle is in and player 0's row is
            # recorded (its trainer commands sent first), player by player in order
            n = min((p[1] for p in pending), default=None)
            everyone = sorted(k for k, m in pending if m == n) == list(range(len(socks)))
            if n is not None and n < len(rows) and everyone:
                pending = [p for p in pending if p[1] != n]
                todo = [k for k in range(len(socks)) if n < len(script) and script[n][k]]
                for k in range(len(socks)):
                    if n < len(script):
                        for cmd in script[n][k]:
                            _send(socks[k], addrs[k], cmd)
                        rows[n].setdefault("cmds", [[] for _ in players])[k] = list(script[n][k])
                    if k in todo[:-1]:
                        _fence(socks[k], addrs[k])
                for k in range(len(socks)):
                    _send(socks[k], addrs[k], "(done)")
    finally:
        server.terminate()
        server.wait(10)
    shows = _show_lines(log_dir)
    every = int(spec.get("keep_every", 1))
    last_of_time = {row["time"]: n for n, row in enumerate(rows)}
    for n, row in enumerate(rows):
        # a stopped clock logs several shows with one time: only the last is known to be this row's
        if row["time"] in shows and spec.get("show", True) and last_of_time[row["time"]] == n:
            row["show"] = " ".join(_connected_parts(shows[row["time"]], row["players"]))
        del row["fullstate"]
        if row["t"] % every and row["t"] != len(rows) - 1:
            for key in ("ball", "players", "show"):
                row.pop(key, None)
    header = {"type": "header", "name": spec["name"], "server_options": base + spec.get("options", []),
              "trainer_script": spec.get("trainer_script", []),
              "players": players, "ball": spec.get("ball", [30, -30]), "setup": spec.get("setup", []),
              "recorded_with": "tests/serverudp/rcss_trace.py (rcssserver 19)"}
    text = "\n".join(json.dumps(r) for r in [header, *rows]) + "\n"
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_bytes(gzip.compress(text.encode(), mtime=0) if out.suffix == ".gz" else text.encode())
    tmp.replace(out)


def read_trace(path: Path) -> tuple[dict, list[dict]]:
    """A recorded trace: its header and its rows (`.jsonl` or `.jsonl.gz`)."""
    data = path.read_bytes()
    lines = (gzip.decompress(data) if path.suffix == ".gz" else data).decode().splitlines()
    return json.loads(lines[0]), [json.loads(x) for x in lines[1:]]


if __name__ == "__main__":
    record(json.loads(Path(sys.argv[1]).read_text()), Path(sys.argv[2]))
