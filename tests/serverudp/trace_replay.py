"""Replay a recorded real-server trace (`rcss_trace.py`) in our UDP server's `Match`, comparing as we go.

The match is set up as the UDP server sets up its own (two-legs dash; coach mode without
`coach_w_referee` has no referee, as in rcssserver), in the state of the trace's first row. Every
cycle the row's commands run, then one server step; every value the server printed in its
`fullstate` (ball and players, `%.6g`), its play mode and, where the trace has the game log's show
line, the ball's and each connected player's part of our own show line
(`logs.writer.show_from_physics` + `format_show`) are compared, the show byte for byte.
"""

from __future__ import annotations

import math

from soccerdecide.soccer2d.server.commands import parse_command
from soccerdecide.soccer2d.server.logs.lines import format_show
from soccerdecide.soccer2d.server.logs.writer import show_from_physics
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams
from soccerdecide.soccer2d.server.physics import GOALIE
from tests.serverudp.rcss_trace import SHOW_PART as _SEGMENT


def g6(value: float) -> str:
    return format(value, ".6g")


def index_of(key: str) -> int:
    """`l3` -> 2, `r1` -> 11."""
    return (0 if key[0] == "l" else 11) + int(key[1:]) - 1


def show_segments(line: str, keys: list[str]) -> dict[str, str]:
    """The ball's and the named players' parts of a show line (`((b) ...)`, `((l 1) ... (c ...))`)."""
    want = {"b"} | {f"{k[0]} {k[1:]}" for k in keys}
    out = {}
    for m in _SEGMENT.finditer(line):
        name = m.group(0)[2:m.group(0).index(")")]
        if name in want:
            out[name] = m.group(0)
    return out


def normalised(rows: list[dict]) -> list[dict]:
    """The first traces' one-player rows (`player`, `player_cmds`) in the many-player shape."""
    for row in rows:
        if "player" in row:
            row["players"] = {"l1": row.pop("player")}
            row["cmds"] = [row.pop("player_cmds", [])]
    return rows


def start_match(header: dict, first: dict) -> tuple[Match, list[str]]:
    """The UDP server's match (its physics and referee) in the state of the trace's first row."""
    sp = ServerParams(ball_rand=0.0, player_rand=0.0, kick_rand=0.0)
    sp.apply_options(header["server_options"])
    match = Match(_Remote("PROBE"), _Remote("EBORP"), noise=False, server_params=sp)
    if sp.coach and not sp.coach_w_referee:  # as rcssserver and our UDP server: no referee in coach mode
        match.ref.referees = ()
    phys = match.phys
    phys.two_legs = True  # as the UDP server
    phys.enabled[:] = False
    phys.goalie[:] = False
    keys = sorted(first["players"], key=index_of)
    goalies = _goalie_keys(header)
    for key in keys:
        i, p = index_of(key), first["players"][key]
        phys.enabled[i] = True
        phys.goalie[i] = key in goalies
        phys.pos[i] = (p["x"], p["y"])
        phys.vel[i] = (p["vx"], p["vy"])
        phys.body[i] = phys.body_next[i] = math.radians(p["body"])
        phys.neck[i] = phys.neck_next[i] = math.radians(p["neck"])
        phys.stamina[i], phys.effort[i] = p["stamina"], p["effort"]
        phys.recovery[i], phys.capacity[i] = p["recovery"], p["capacity"]
    phys.state[:] = 0
    if "show" in first:
        for key, seg in show_segments(first["show"], keys).items():
            if key == "b":
                continue
            tokens = seg.split()
            i = index_of(key.replace(" ", ""))
            phys.state[i] = int(tokens[3], 16) if tokens[3] != "0" else 0
            counts = seg[seg.index("(c ") + 3:-2].split()
            phys.counts[i, :len(counts)] = [int(c) for c in counts]
    else:
        phys.state[phys.enabled] = 1 | phys.goalie[phys.enabled] * GOALIE
    bx, by, bvx, bvy = first["ball"] if "ball" in first else (*header.get("ball", [30, -30])[:2], 0.0, 0.0)
    match.ref.change_play_mode(first.get("pmode", "play_on"))
    match.ref.time = int(first.get("time", 1))
    phys.place_ball(float(bx), float(by), float(bvx), float(bvy))
    return match, keys


class _Remote:
    def __init__(self, name: str) -> None:
        self.name = name

    def create_agents(self, side: str) -> list[None]:
        return [None] * 11


def connected_keys(header: dict) -> list[str]:
    """The trace's players in the order they connected (the order of a row's `cmds`): `l1`, `r1`, `l2`..."""
    seen = {"l": 0, "r": 0}
    keys = []
    for p in header.get("players", [{"side": "l"}]):
        seen[p["side"]] += 1
        keys.append(f"{p['side']}{seen[p['side']]}")
    return keys


def _goalie_keys(header: dict) -> set[str]:
    players = header.get("players", [])
    return {key for key, p in zip(connected_keys(header), players, strict=False) if p["goalie"]}


def trainer_command(match: Match, cmd: str) -> None:
    """A trainer's `(move (ball) x y [dir [vx vy]])` or `(move (player TEAM U) x y [body [vx vy]])`
    (`Coach::move`: the ball's velocity 0 unless given; a player's body and velocity kept unless
    given), as the UDP server's trainer does them; `(recover)`."""
    phys = match.phys
    if cmd == "(recover)":
        phys.recover_all()
        return
    body = cmd[len("(move "):-1]
    if body.startswith("(ball)"):
        values = [float(v) for v in body[len("(ball)"):].split()]
        vx, vy = values[3:5] if len(values) >= 5 else (0.0, 0.0)
        phys.place_ball(values[0], values[1], vx, vy)
        return
    who, rest = body[len("(player "):].split(")", 1)
    team, unum = who.split()
    values = [float(v) for v in rest.split()]
    i = (0 if team == "PROBE" else 11) + int(unum) - 1
    phys.trainer_move(i, values[0], values[1], values[2] if len(values) >= 3 else None,
                      (values[3], values[4]) if len(values) >= 5 else None)


def replay(header: dict, rows: list[dict]) -> int:
    """Replay `rows`; assert each printed value; return how many values (and show parts) were compared."""
    rows = normalised(rows)
    match, keys = start_match(header, rows[0])
    phys = match.phys
    reset_state = phys.reset_state
    name = header["name"]
    order = connected_keys(header)
    compared = 0
    for n, row in enumerate(rows):
        if "ball" in row:
            got_ball = [*phys.ball_pos, *phys.ball_vel]
            for k, want in enumerate(row["ball"]):
                assert g6(got_ball[k]) == g6(want), (name, row["t"], "ball", k, got_ball[k], want)
                compared += 1
        for key, want_p in row.get("players", {}).items():
            i = index_of(key)
            got = {"x": phys.pos[i, 0], "y": phys.pos[i, 1], "vx": phys.vel[i, 0], "vy": phys.vel[i, 1],
                   "body": math.degrees(phys.body[i]), "neck": math.degrees(phys.neck[i]),
                   "stamina": phys.stamina[i], "effort": phys.effort[i], "recovery": phys.recovery[i],
                   "capacity": phys.capacity[i]}
            for field, want in want_p.items():
                assert g6(got[field]) == g6(want), (name, row["t"], key, field, got[field], want)
                compared += 1
        if "show" in row and n > 0:
            ours = show_segments(format_show(show_from_physics(row["time"], phys, 6), 6), keys)
            for part, text in show_segments(row["show"], keys).items():
                assert ours[part] == text, (name, row["t"], part, ours[part], text)
                compared += 1
        if "pmode" in row:
            assert phys.playmode == row["pmode"], (name, row["t"], "playmode", phys.playmode, row["pmode"])
        reset_state()
        trainer = header.get("trainer_script", [])
        for cmd in trainer[n] if n < len(trainer) else []:
            trainer_command(match, cmd)
        for k, cmds in enumerate(row.get("cmds", [])):
            for cmd in cmds:
                cmd_name, args = parse_command(cmd)
                getattr(phys, cmd_name)(index_of(order[k]), *args)
        phys.reset_state = lambda: None  # the step's state bits stay for the comparison (as the log has them)
        match.step(auto_kick_off=False)
        phys.reset_state = reset_state
    return compared
