"""Fouls and free kicks of our `base` team against HELIOS-base, in rcssserver 19 and in ours: play the
games, then list every tackle, every foul call and every free kick from the game logs (issue 24,
session 12).

    python benchmarks/diagnose_fouls.py play OUT SEED...           # per seed: a real game, then ours
    python benchmarks/diagnose_fouls.py play real|ours OUT SEED... # one server only (a pair cut short)
    python benchmarks/diagnose_fouls.py trace OUT JSONL            # every seed of OUT played in both servers
    python benchmarks/diagnose_fouls.py types OUT                  # player types per unum, both servers
    python benchmarks/diagnose_fouls.py context OUT                # shots, catches, long holds, drop balls
    python benchmarks/diagnose_fouls.py record OUT SEED            # a 400-cycle game per server, messages kept
    python benchmarks/diagnose_fouls.py messages OUT               # what each server sent our players

`play` runs the equivalence benchmark's pairing (`EQUIV_LEFT=base`: our `base` team left, HELIOS-base
right, 2000 cycles, synch mode, `player::random_seed=SEED`, `realgame.play_game` in `unshare --net`),
one game at a time, the two servers alternating as the benchmark does; the logs stay in OUT/SEED/
(real.rcg/.rcl, ours.rcg/.rcl) and the benchmark's per-game measures
(`bench_serverudp_equivalence.measures`) are appended to OUT/games.jsonl as each game ends.

`trace` reads each game's .rcl (the commands in the order the server received them) and .rcg (the
positions, bodies and state flags in the show of the cycle the command came in: where the server had
the players when it ran it; the tackle's outcome from the flags of the show after the step). One row
per tackle command (kind "tackle"), per foul call (`foul_charge_l/r`: kind "foul", with the tackle(s)
that caused it) and per free kick (`free_kick_l/r`, `indirect_free_kick_l/r`: kind "free_kick", with
the play mode or referee message before it), written to JSONL; a summary per server on stdout.
Per tackle: the tackler (side, unum, type, `foul_detect_probability`), the command as sent
(`(tackle P)` or `(tackle P on)`), its x, y, whether in a penalty area, the play mode, the ball's
distance to the tackler in his body frame and the tackle's failure probability (`Player::tackle`),
the outcome (success or failed from the flags; ignored: the tackler's body was still busy; no flag:
no show after it, at half time), every opponent who had the ball kickable
(`ballKickable`: distance to the ball <= player size + ball size + kickable margin of his type),
whether he dashed this or the last cycle (`dashed()`: a dash in the previous cycle's commands or one
that came in before the tackle), whether he stood between the tackler and the ball facing it (the
geometry of `Referee::checkFoul`), and whether he is a goalie. `types`: the heterogeneous type of every
player at cycle 1 in both servers. `context`: `game_context` (shots on target, catches, long holds,
drop balls, intentional fouls on a player just out of reach). `record` / `messages`: what our players
received from each server, compared message for message before the first sense_body.
Not a benchmark (not run by `make bench`); docs/soccer2d.md ("Session 12: fouls with our base team")
has its output.
"""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from collections import Counter, defaultdict
from pathlib import Path

from soccerdecide.soccer2d.server.physics import FOUL_CHARGED, GOALIE, TACKLE, TACKLE_FAULT

CYCLES = 2000
SERVERS = {"real": "rcssserver 19", "ours": "soccerdecide soccer2d server"}
FREE_KICKS = ("free_kick_l", "free_kick_r", "indirect_free_kick_l", "indirect_free_kick_r")
BODY = ("dash", "turn", "kick", "catch", "move", "tackle")
# play modes in which a successful tackle does not move the ball (`Player::tackle`)
NO_TACKLE = {"before_kick_off", "goal_l", "goal_r", "offside_l", "offside_r", "illegal_defense_l",
             "illegal_defense_r", "foul_charge_l", "foul_charge_r", "foul_push_l", "foul_push_r",
             "back_pass_l", "back_pass_r", "free_kick_fault_l", "free_kick_fault_r", "time_over"}


def _equiv():
    """The equivalence benchmark's module (its `measures`)."""
    spec = importlib.util.spec_from_file_location("equiv", Path(__file__).with_name("bench_serverudp_equivalence.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def play(out: Path, seeds: list[int], servers: tuple[str, ...] = ("real", "ours")) -> None:
    """Per seed, one game in each of `servers` (real, then ours), the logs kept in OUT/SEED/."""
    from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
    from soccerdecide.soccer2d.team.rcss.realgame import RealGameError, ServerOptions, helios, ours, play_game
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    equiv = _equiv()
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    real = find_stack()
    stacks = {"real": real, "ours": embedded_stack(real, out)}
    for k in seeds:
        for server in servers:
            for attempt in range(3):  # a game the server gave up on (a client starved by other jobs): again
                try:
                    game = play_game(ours("base"), helios("HELIOS_B"), out_dir=out / str(k), name=server,
                                     stack=stacks[server], options=ServerOptions(cycles=CYCLES, player_seed=k))
                except RealGameError as e:
                    print(f"  {SERVERS[server]} game {k}, attempt {attempt + 1} failed: {e}", flush=True)
                    continue
                if game.cycles >= CYCLES - 1 and game.lost_server() is None:
                    break
                print(f"  {SERVERS[server]} game {k}, attempt {attempt + 1} cut short: {game.summary()}", flush=True)
            else:
                raise SystemExit(f"game {k} in {server}: three attempts failed")
            row = equiv.measures(game, CYCLES // 2)
            print(f"  {SERVERS[server]} game {k}: {game.summary()}; fouls {row['fouls']:.0f}, "
                  f"free kicks {row['free kicks']:.0f}", flush=True)
            with (out / "games.jsonl").open("a") as f:
                f.write(json.dumps({"server": SERVERS[server], "game": k,
                                    "score": f"{game.score[0]}-{game.score[1]}",
                                    "missed_cycles": game.missed_cycles, **row}) + "\n")
                f.flush()


def _type_param(log, type_id: int, name: str) -> float:
    """A heterogeneous type's parameter from the log's `player_type` lines (else the server's)."""
    for t in log.player_types:
        if int(t.get("id", -1)) == type_id and name in t:
            return float(t[name])
    return float(log.server_param[name])


def in_penalty_area(x: float, y: float) -> str:
    """"l" / "r" when (x, y) is in that side's penalty area, else ""."""
    if abs(y) > 20.16 or abs(x) < 52.5 - 16.5:
        return ""
    return "l" if x < 0 else "r"


def _norm(a: float) -> float:
    while a > math.pi:
        a -= 2 * math.pi
    while a < -math.pi:
        a += 2 * math.pi
    return a


def trace_game(rcg: Path, rcl: Path, server: str, game: int) -> list[dict]:
    """The rows of one game: every tackle command, every foul call, every free kick (module docstring)."""
    from soccerdecide.soccer2d.server.logs.rcg import read_rcg
    from soccerdecide.soccer2d.server.logs.rcl import read_rcl

    log = read_rcg(rcg)
    entries = read_rcl(rcl)
    left_team = log.team_names[0]
    sp = log.server_param
    ball_size = float(sp.get("ball_size", 0.085))
    tdist, tback, twidth = float(sp["tackle_dist"]), float(sp["tackle_back_dist"]), float(sp["tackle_width"])
    texp, fexp = float(sp["tackle_exponent"]), float(sp["foul_exponent"])
    index = {(s.time, s.stoppage): i for i, s in enumerate(log.shows)}
    rows: list[dict] = []
    frame = None
    dashed_prev: set[tuple[str, int]] = set()
    dashed_now: set[tuple[str, int]] = set()
    body_done: set[tuple[str, int]] = set()
    busy: dict[tuple[str, int], int] = defaultdict(int)  # tackle / foul cycles left (body commands ignored)
    last_mode, last_mode_at = "before_kick_off", (0, 0)
    mode = "before_kick_off"
    tackles_now: list[dict] = []
    for e in entries:
        if (e.time, e.stoppage) != frame:
            if frame is not None:
                dashed_prev, dashed_now, body_done, tackles_now = dashed_now, set(), set(), []
                for k in list(busy):
                    busy[k] -= 1
                    if busy[k] <= 0:
                        del busy[k]
            frame = (e.time, e.stoppage)
        if e.kind == "referee":
            msg = e.text
            if msg.startswith(("foul_charge_", "yellow_card_", "red_card_")):
                side = msg.split("_")[2][0]
                cause = [t for t in tackles_now if t["tackler"]["side"] == side and t["outcome"] == "success"]
                rows.append({"server": server, "game": game, "kind": "foul" if msg.startswith("foul") else "card",
                             "cycle": e.time, "stoppage": e.stoppage, "call": msg,
                             "tackles": [t["id"] for t in cause],
                             "intentional": [t["command"].endswith(" on)") for t in cause]})
            if msg.startswith(FREE_KICKS):
                show = log.shows[index[frame]] if frame in index else log.show_at(e.time)
                rows.append({"server": server, "game": game, "kind": "free_kick", "cycle": e.time,
                             "stoppage": e.stoppage, "call": msg, "after": last_mode,
                             "after_cycle": last_mode_at[0],
                             "ball": [round(show.ball[0], 2), round(show.ball[1], 2)] if show else None})
            if not msg.startswith(("yellow_card", "red_card")):
                if msg != "play_on" or mode != "play_on":
                    last_mode, last_mode_at = msg, frame
                mode = msg.split()[0]
            continue
        if e.kind != "player" or e.unum is None:
            continue
        who = ("l" if e.team == left_team else "r", int(e.unum))
        for cmd in e.commands:
            name = cmd.strip("()").split(" ", 1)[0]
            if name not in BODY:
                continue
            first = who not in body_done and who not in busy
            body_done.add(who)
            if name == "dash" and first:
                dashed_now.add(who)
            if name != "tackle":
                continue
            i = index.get(frame)
            if i is None or i + 1 >= len(log.shows):
                continue
            row = tackle_row(log, log.shows[i], log.shows[i + 1], who, cmd, mode, dashed_prev | dashed_now,
                             ball_size, (tdist, tback, twidth, texp, fexp))
            row.update({"server": server, "game": game, "cycle": e.time, "stoppage": e.stoppage,
                        "id": f"{server}-{game}-{len(rows)}", "ignored": not first})
            if not first:
                row["outcome"] = "ignored"
            elif row["outcome"] == "success" and row["command"].endswith(" on)") and row["victims"]:
                busy[who] = 0
                for v in row["victims"]:
                    busy[(v["side"], v["unum"])] = int(float(sp.get("foul_cycles", 5)))
            else:
                busy[who] = int(float(sp.get("tackle_cycles", 10)))
            tackles_now.append(row)
            rows.append(row)
    return rows


def tackle_row(log, show, after, who: tuple[str, int], cmd: str, mode: str, dashed: set, ball_size: float,
               tparams: tuple[float, float, float, float, float]) -> dict:
    """One tackle command: the situation in `show` (where the server had everyone when it ran the
    command), the outcome from the tackler's flags in `after`, and `Referee::checkFoul`'s geometry
    for each opponent who had the ball kickable."""
    tdist, tback, twidth, texp, fexp = tparams
    side, unum = who
    me = show.player(side, unum)
    bx, by = show.ball[0], show.ball[1]
    body = math.radians(me.body)
    rx, ry = bx - me.x, by - me.y
    c, s = math.cos(-body), math.sin(-body)
    lx, ly = rx * c - ry * s, rx * s + ry * c
    size_me = _type_param(log, me.type_id, "player_size")
    victims = []
    ball_dist2 = rx * rx + ry * ry
    ball_angle = math.atan2(ry, rx)
    for p in show.players:
        if p.side == side or p.state & 0x1 == 0:
            continue
        area = _type_param(log, p.type_id, "player_size") + ball_size + _type_param(log, p.type_id, "kickable_margin")
        d = math.hypot(p.x - bx, p.y - by)
        if d > area:
            continue
        px, py = p.x - me.x, p.y - me.y
        further = px * px + py * py > ball_dist2
        ca, sa = math.cos(-ball_angle), math.sin(-ball_angle)
        qx, qy = px * ca - py * sa, px * sa + py * ca
        between = not further and qx >= 0.0 and abs(qy) <= _type_param(log, p.type_id, "player_size") + size_me
        facing = abs(_norm(math.radians(p.body) - ball_angle)) <= math.pi * 0.5
        victims.append({"side": p.side, "unum": p.unum, "type": p.type_id, "ball_dist": round(d, 3),
                        "kickable_area": round(area, 3), "dashed": (p.side, p.unum) in dashed,
                        "between": between, "facing": facing,
                        "goalie": bool(p.state & GOALIE), "foul_charged": bool(p.state & FOUL_CHARGED),
                        "charge_geometry": (p.side, p.unum) in dashed and between and facing})
    intentional = cmd.strip().endswith(" on)")
    dist = tdist if lx > 0.0 else tback
    exponent = fexp if intentional and victims else texp
    prob = math.inf if abs(dist) <= 1e-5 else (abs(lx) / dist) ** exponent + (abs(ly) / twidth) ** exponent
    st = after.player(side, unum).state
    outcome = "failed" if st & TACKLE_FAULT else "success" if st & TACKLE else "no flag"
    return {"kind": "tackle", "tackler": {"side": side, "unum": unum, "type": me.type_id,
                                          "goalie": bool(me.state & GOALIE),
                                          "foul_detect_probability": _type_param(log, me.type_id,
                                                                                 "foul_detect_probability")},
            "command": cmd.strip(), "x": round(me.x, 2), "y": round(me.y, 2),
            "penalty_area": in_penalty_area(me.x, me.y), "mode": mode,
            "ball_rel": [round(lx, 3), round(ly, 3)], "fail_prob": round(min(prob, 9.99), 4),
            "outcome": outcome, "victims": victims, "ball_moves": mode not in NO_TACKLE}


def trace(out: Path, jsonl: Path) -> None:
    """Every game in OUT/SEED/ of both servers: the rows to `jsonl` (replaced), a summary on stdout."""
    rows = []
    for d in _pairs(out):  # only the seeds played in both servers
        for server in ("real", "ours"):
            rows += trace_game(d / f"{server}.rcg", d / f"{server}.rcl", server, int(d.name))
    tmp = jsonl.with_suffix(".tmp")
    tmp.write_text("".join(json.dumps(r) + "\n" for r in rows))
    tmp.replace(jsonl)
    summarise(rows)


def summarise(rows: list[dict]) -> None:
    """Per server and side: tackles and how they went, calls, free kicks and their causes."""
    for server in ("real", "ours"):
        mine = [r for r in rows if r["server"] == server]
        games = sorted({r["game"] for r in mine})
        print(f"== {SERVERS[server]}: games {games}")
        for side in ("l", "r"):
            t = [r for r in mine if r["kind"] == "tackle" and r["tackler"]["side"] == side]
            c = Counter()
            for r in t:
                on = "on" if r["command"].endswith(" on)") else "plain"
                c[f"{on}"] += 1
                c[f"{on} {r['outcome']}"] += 1
                if r["outcome"] == "success" and r["ball_moves"]:
                    if r["victims"]:
                        c[f"{on} success, opponent kickable"] += 1
                    if any(v["charge_geometry"] for v in r["victims"]):
                        c[f"{on} success, charge geometry"] += 1
            fouls = [r for r in mine if r["kind"] == "foul" and r["call"].endswith("_" + side)]
            c["calls"] = len(fouls)
            c["calls after an intentional foul"] = sum(any(f["intentional"]) for f in fouls)
            print(f"  side {side}: {len(t)} tackle commands; {json.dumps(dict(sorted(c.items())))}")
        fk = Counter((r["call"], r["after"].split()[0]) for r in mine if r["kind"] == "free_kick")
        print(f"  free kicks (call, after): {json.dumps({f'{a} after {b}': n for (a, b), n in sorted(fk.items())})}")
        sit = Counter(situation(r) for r in mine if r["kind"] == "tackle")
        print("  tackles by situation:")
        for k, n in sorted(sit.items()):
            print(f"    {n:4d}  {k}")
    print("the call rate per chargeable tackle (a successful tackle that moved the ball, with a kickable "
          "opponent: for (tackle P on) any, for (tackle P) one in the charge geometry):")
    for side in ("l", "r"):
        cells = []
        for server in ("real", "ours"):
            mine = [r for r in rows if r["server"] == server]
            called = {t for r in mine if r["kind"] == "foul" for t in r["tackles"]}
            ch = [r for r in mine if r["kind"] == "tackle" and r["tackler"]["side"] == side and chargeable(r)]
            n_called = sum(r["id"] in called for r in ch)
            cells.append((n_called, len(ch)))
            print(f"  side {side}, {SERVERS[server]}: {n_called} called of {len(ch)}")
        from scipy.stats import fisher_exact

        (a, n), (b, m) = cells
        if n and m:
            print(f"  side {side}: Fisher exact p {fisher_exact([[a, n - a], [b, m - b]]).pvalue:.2f}")


def chargeable(r: dict) -> bool:
    """A tackle the foul referee judges with `foul_detect_probability` (`Referee::checkFoul`)."""
    if r["outcome"] != "success" or not r["ball_moves"] or not r["victims"]:
        return False
    return r["command"].endswith(" on)") or any(v["charge_geometry"] for v in r["victims"])


def situation(r: dict) -> str:
    """A tackle's situation, as a short key (side, command, outcome, where, victim)."""
    on = "on" if r["command"].endswith(" on)") else "plain"
    where = f"in {r['penalty_area']}'s penalty area" if r["penalty_area"] else "outside the penalty areas"
    if not r["victims"]:
        victim = "no opponent kickable"
    else:
        v = r["victims"][0]
        victim = ("goalie " if v["goalie"] else "") + ("charge geometry" if v["charge_geometry"] else
                                                      "kickable, no charge geometry")
    mode = "" if r["mode"] == "play_on" else f", in {r['mode']}"
    return f"{r['tackler']['side']} {on:5s} {r['outcome']:8s} {where}, {victim}{mode}"


def types(out: Path) -> None:
    """Each game's heterogeneous type per player (the show of cycle 1), in both servers, and whether the
    two servers gave every player the same type (and the same 18 `player_type` lines)."""
    from soccerdecide.soccer2d.server.logs.rcg import read_rcg

    for d in sorted((p for p in out.iterdir() if p.is_dir() and p.name.isdigit()), key=lambda p: int(p.name)):
        found = {}
        for server in ("real", "ours"):
            if (d / f"{server}.rcg").is_file():
                log = read_rcg(d / f"{server}.rcg")
                show = log.show_at(1)
                found[server] = ({(p.side, p.unum): p.type_id for p in show.players}, log.player_types)
        for server, (t, _) in found.items():
            print(f"game {d.name} {server}: l {[t[('l', u)] for u in range(1, 12)]} r {[t[('r', u)] for u in range(1, 12)]}")
        if len(found) == 2:
            print(f"game {d.name}: same types per player {found['real'][0] == found['ours'][0]}, "
                  f"same player_type lines {found['real'][1] == found['ours'][1]}")


def record(out: Path, seed: int, cycles: int = 400) -> None:
    """One short game per server with every message our players received and sent kept
    (`ours(..., record=True)`: OUT/SERVER/base-sessions/), for `messages`."""
    from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, ours, play_game
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    real = find_stack()
    for server, stack in (("real", real), ("ours", embedded_stack(real, out))):
        game = play_game(ours("base", record=True), helios("HELIOS_B"), out_dir=out / server, name=server,
                         stack=stack, options=ServerOptions(cycles=cycles, player_seed=seed))
        print(f"  {SERVERS[server]}: {game.summary()}", flush=True)


def _kind(text: str) -> str:
    """A received message's kind: its head word, `(see`/`(sense_body`/`(hear ... referee` etc."""
    head = text[1:].split(" ", 2)
    if head[0] == "hear" and len(head) > 2:
        return "hear " + ("referee" if head[2].startswith("referee") else "self" if head[2].startswith("self")
                          else "our" if head[2].startswith("our") else "opp" if head[2].startswith("opp") else "other")
    return head[0]


def messages(out: Path) -> None:
    """What each server sent our players: the messages before the first sense_body compared text for
    text (init reply, server_param, player_param, player_type, ok), the change_player_type and
    referee messages, and per kind the count over the recorded game."""
    from soccerdecide.soccer2d.team.rcss.session import read_session

    got: dict[str, dict[str, list[str]]] = {}
    for server in ("real", "ours"):
        got[server] = {}
        for f in sorted((out / server).rglob("*.session*")):
            got[server][f.name] = [t for k, t in read_session(f) if k == "r"]
    for name in sorted(set(got["real"]) & set(got["ours"])):
        a, b = got["real"][name], got["ours"][name]
        ia = next(i for i, t in enumerate(a) if t.startswith("(sense_body"))
        ib = next(i for i, t in enumerate(b) if t.startswith("(sense_body"))
        pre_a, pre_b = Counter(a[:ia]), Counter(b[:ib])
        print(f"{name}: before the first sense_body real {ia}, ours {ib} messages, "
              f"{sum((pre_a & pre_b).values())} identical (in any order)")
        only_a, only_b = list((pre_a - pre_b).elements()), list((pre_b - pre_a).elements())
        for x in list(only_a):
            y = next((m for m in only_b if _kind(m) == _kind(x)), None)
            if y is None:
                continue
            only_a.remove(x)
            only_b.remove(y)
            words = zip(x.replace(")", " )").split(" "), y.replace(")", " )").split(" "), strict=False)
            print(f"   {_kind(x)} differs: {[(u, v) for u, v in words if u != v][:8]}")
        for label, extra in (("real", only_a), ("ours", only_b)):
            if extra:
                print(f"   only in {label}: {[m[:40] for m in extra]}")
        for label, sel in (("change_player_type", lambda t: t.startswith("(change_player_type")),
                           ("referee", lambda t: t.startswith("(hear") and " referee " in t)):
            ra = [t for t in a if sel(t)]
            rb = [t for t in b if sel(t)]
            print(f"   {label}: real {ra[:14]}\n   {' ' * len(label)}  ours {rb[:14]}")
        ka, kb = Counter(_kind(t) for t in a), Counter(_kind(t) for t in b)
        print(f"   kinds: real {dict(sorted(ka.items()))}\n          ours {dict(sorted(kb.items()))}")


def _pairs(out: Path) -> list[Path]:
    """The seed folders of OUT with both servers' logs."""
    return [d for d in sorted((p for p in out.iterdir() if p.is_dir() and p.name.isdigit()), key=lambda p: int(p.name))
            if all((d / f"{s}.{e}").is_file() for s in ("real", "ours") for e in ("rcg", "rcl"))]


def game_context(rcg: Path, rcl: Path) -> Counter:
    """The play around the free kicks and fouls in one game (`context`): HELIOS's shots on target
    (a kick in play on whose path, at the ball's decay, crosses our goal line within the posts + 0.5 m)
    and how they ended (a goal, our goalie's catch, anything else first), our ball holder's long holds
    (20+ consecutive play-on cycles in which one of ours kicked), drop balls, and HELIOS's
    `(tackle P on)` commands with our nearest player 0-0.12 m beyond his kickable area."""
    from soccerdecide.soccer2d.server.logs.rcg import read_rcg
    from soccerdecide.soccer2d.server.logs.rcl import read_rcl

    log = read_rcg(rcg, lazy_shows=True)
    c: Counter = Counter()
    shows = log.shows
    decay = float(log.server_param.get("ball_decay", 0.94))
    run = 0
    for i, s in enumerate(shows):
        bx, by, ps = s.positions()
        ours_kick = s.playmode == "play_on" and any(side == "l" and st & 0x2 and not st & 0x4
                                                     for side, _, _, st, _, _ in ps)
        if ours_kick:
            run += 1
        else:
            if run >= 20:
                c["holds of 20+ cycles"] += 1
                c["cycles in them"] += run
            run = 0
        if s.playmode != "play_on" or not any(side == "r" and st & 0x2 and not st & 0x4 for side, _, _, st, _, _ in ps):
            continue
        x, y, ux, uy = bx, by, s.ball[2], s.ball[3]
        if ux >= 0.0:
            continue
        for _ in range(60):
            x, y, ux, uy = x + ux, y + uy, ux * decay, uy * decay
            if x <= -52.5:
                break
        if x > -52.5 or abs(y) > 7.01 + 0.5:
            continue
        c["shots on target"] += 1
        end = "other"
        for t in shows[i + 1:i + 60]:
            if t.playmode.startswith("goal_r"):
                end = "goal"
                break
            if t.playmode.startswith("free_kick_l"):
                end = "caught"
                break
            if t.playmode != "play_on" or any((st & 0x2 and not st & 0x4) or (st & TACKLE and not st & TACKLE_FAULT)
                                             for _, _, _, st, _, _ in t.positions()[2]):
                break  # someone played the ball first
        c[f"shots on target: {end}"] += 1
    left = log.team_names[0]
    for e in read_rcl(rcl):
        if e.kind == "referee" and e.text == "drop_ball":
            c["drop balls"] += 1
        if e.kind == "referee" and e.text == "goalie_catch_ball_l":
            c["our goalie's catches"] += 1
        if e.kind == "player" and e.team != left and any(cmd.strip().startswith("(tackle") and cmd.strip().endswith(" on)")
                                                         for cmd in e.commands):
            try:
                s = log.frame(e.time, e.stoppage).show()
            except Exception:  # noqa: BLE001 - a command of a cycle without a show (half time): not counted
                continue
            bx, by = s.ball[0], s.ball[1]
            margin = min(math.hypot(p.x - bx, p.y - by) - _type_param(log, p.type_id, "player_size")
                         - float(log.server_param.get("ball_size", 0.085)) - _type_param(log, p.type_id, "kickable_margin")
                         for p in s.players if p.side == "l")
            c["HELIOS (tackle P on)"] += 1
            c["... ours 0-0.12 m beyond kickable"] += 0.0 < margin <= 0.12
    return c


def context(out: Path) -> None:
    """`game_context` summed over the pairs of OUT, per server."""
    for server in ("real", "ours"):
        total: Counter = Counter()
        for d in _pairs(out):
            total.update(game_context(d / f"{server}.rcg", d / f"{server}.rcl"))
        print(f"{SERVERS[server]} ({len(_pairs(out))} games): {json.dumps(dict(sorted(total.items())))}")


def main(argv: list[str]) -> None:
    if len(argv) == 2 and argv[0] == "context":
        context(Path(argv[1]))
        return
    if len(argv) == 3 and argv[0] == "record":
        record(Path(argv[1]), int(argv[2]))
        return
    if len(argv) == 2 and argv[0] == "messages":
        messages(Path(argv[1]))
        return
    if len(argv) == 2 and argv[0] == "types":
        types(Path(argv[1]))
        return
    if len(argv) == 3 and argv[0] == "trace":
        trace(Path(argv[1]), Path(argv[2]))
        return
    if len(argv) >= 4 and argv[0] == "play" and argv[1] in ("real", "ours"):  # one server only
        play(Path(argv[2]), [int(s) for s in argv[3:]], (argv[1],))
        return
    if len(argv) >= 3 and argv[0] == "play":
        play(Path(argv[1]), [int(s) for s in argv[2:]])
        return
    raise SystemExit("usage: diagnose_fouls.py play [real|ours] OUT SEED... | trace OUT JSONL | types OUT | context OUT | "
                     "record OUT SEED | messages OUT")


if __name__ == "__main__":
    main(sys.argv[1:])
