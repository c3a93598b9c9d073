"""The kick-in return staged: the same attacking-third kick-ins, many times, in rcssserver 19 and in ours
(issue 24, session 11).

    python benchmarks/diagnose_kickin_return.py run OUT 300   # the experiment: 300 trials, blocks of 25, real then ours
    python benchmarks/diagnose_kickin_return.py analyse OUT/real OUT/ours benchmarks/results/kickin_return_trials.jsonl
    python benchmarks/diagnose_kickin_return.py scenes RCG... > benchmarks/results/kickin_scenes.json
    python benchmarks/diagnose_kickin_return.py play real|ours OUT FIRST COUNT   # trials FIRST..FIRST+COUNT-1
    python benchmarks/diagnose_kickin_return.py analyse OUT_REAL OUT_OURS [JSONL]
    python benchmarks/diagnose_kickin_return.py cycles OUT_REAL OUT_OURS TRIAL    # one trial, cycle by cycle
    python benchmarks/diagnose_kickin_return.py outs RCG...   # natural games: kick-ins near the corner and why

Why: 4 of the 6 offsides rcssserver called in 25 natural HELIOS-vs-HELIOS games were one move (a kick-in
in the attacking third, a team mate receives, passes back to the taker, who stands beyond the offside
line); in ours the situation arose too rarely to tell. So it is staged: a trainer (port 6001, coach mode
with the referees on) places the ball for a kick-in of the left team (HELIOS_A) and all 22 players,
restores their stamina, calls `kick_in_l` and lets HELIOS vs HELIOS play `PERIOD` cycles; then the next
trial. One game (one server process, synch mode, one normal half long enough for COUNT trials) runs
a block of trials, started by `realgame.play_game(..., trainer=...)` in `unshare --net`; the first
trial 20 cycles after the kick-off (rcssserver gives the heterogeneous player types at the time-0
kick-off: a kick-in called before it leaves every player the default type).

The trial list is seeded (`trial_list`): trial k takes scene k mod S of `kickin_scenes.json` (the
positions of every player and the ball at the first cycle of each kick-in whose ball was in the
kicking side's attacking third, x from 20 to 52.5 (the two real kick-in returns of session 10 were
taken at x = 52.0 and 50.6), read from session 10's 15 + 15 games of seeds 10-24 in both servers,
mirrored so that the left team kicks: 24 scenes, 15 from rcssserver's games), moves the ball along the touch line by U(-3, 3) m
(kept in 20..52), puts it on the other touch line (y mirrored) with probability 1/2, and shakes every
player by N(0, 1.5 m) per axis. The same list in both servers.

Per trial, from the game's .rcg (touches from the players' state flags, the offside line and marks as
`diagnose_offsides` replays rcssserver's `setOffsideMark`): who took the kick-in and when, his x minus
the offside line each cycle for the 30 cycles after his kick, who touched next, whether the ball came
back to the taker (his next touch after a team mate's, no opponent between), whether a team mate's
touch marked him, the marks, and the offside calls (the log's play modes). `analyse` writes one JSON
row per trial and compares the servers: per binary outcome the rate with a 95 % Clopper-Pearson
interval, McNemar's exact test on the paired trials (same trial in both servers) and Fisher's exact
test on the totals; for the taker's cycles beyond the line the Wilcoxon signed-rank test on the pairs.
`cycles` prints one trial cycle by cycle in both servers (the taker's commands and the referee's
messages from the .rcl); `outs` counts, over natural games' logs, where the kick-ins near the corners
come from.
Not a benchmark (not run by `make bench`); docs/soccer2d.md ("Session 11, offsides") has its output.
"""

from __future__ import annotations

import importlib.util
import json
import math
import random
import socket
import sys
import time
from pathlib import Path

from soccerdecide.soccer2d.server.physics import TACKLE

PERIOD = 150  # cycles per trial: HELIOS takes a staged kick-in ~65-70 cycles after it is called, then ~80 of play
FIRST_AT = 20  # the first trial's cycle (the clock runs from the kick-off)
AFTER_KICK = 30  # cycles after the kick-in's kick over which the taker's x is followed
SEED = 24
BLOCK = 25  # trials per game (one server process)
SCENES = Path(__file__).with_name("results") / "kickin_scenes.json"
TEAMS = ("HELIOS_A", "HELIOS_B")


def _offsides_module():
    spec = importlib.util.spec_from_file_location("diagnose_offsides", Path(__file__).with_name("diagnose_offsides.py"))
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # its dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


# ------------------------------------------------------------------ scenes and the trial list

def scenes(paths: list[str]) -> list[dict]:
    """Every attacking-third kick-in's first cycle in the logs, mirrored so that the left side kicks."""
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    out = []
    for path in paths:
        log = read_rcg(path)
        prev = None
        for s in log.shows:
            if s.playmode.startswith("kick_in_") and (prev is None or prev.playmode != s.playmode):
                sign = 1.0 if s.playmode.endswith("_l") else -1.0
                if 20.0 <= s.ball[0] * sign <= 52.5:
                    kicker = "l" if sign > 0 else "r"
                    players = [{"side": "l" if p.side == kicker else "r", "unum": p.unum, "x": round(p.x * sign, 2),
                                "y": round(p.y * sign, 2), "body": round(p.body if sign > 0 else
                                                                         (p.body + 360.0) % 360.0 - 180.0, 1)}
                               for p in s.players]
                    out.append({"log": "/".join(Path(path).parts[-3:]), "time": s.time, "mode": s.playmode,
                                "ball": [round(s.ball[0] * sign, 2), round(s.ball[1] * sign, 2)], "players": players})
            prev = s
    return out


def trial_list(scene_list: list[dict], n: int, seed: int = SEED) -> list[dict]:
    """`n` trials (see the module docstring); trial k depends only on (seed, k) and the scenes."""
    trials = []
    for k in range(n):
        rng = random.Random(f"{seed}:{k}")
        sc = scene_list[k % len(scene_list)]
        flip = -1.0 if rng.random() < 0.5 else 1.0
        bx = min(52.0, max(20.0, sc["ball"][0] + rng.uniform(-3.0, 3.0)))
        by = math.copysign(34.0, sc["ball"][1]) * flip
        players = []
        for p in sc["players"]:
            x = min(52.0, max(-52.0, p["x"] + rng.gauss(0.0, 1.5)))
            y = min(33.5, max(-33.5, p["y"] * flip + rng.gauss(0.0, 1.5)))
            body = p["body"] * flip
            players.append({"side": p["side"], "unum": p["unum"], "x": round(x, 2), "y": round(y, 2),
                            "body": round(body, 1)})
        trials.append({"trial": k, "scene": k % len(scene_list), "ball": [round(bx, 2), by], "players": players})
    return trials


def trainer_commands(trial: dict) -> list[str]:
    """The trainer's commands that stage one trial, in order."""
    cmds = [f"(move (ball) {trial['ball'][0]} {trial['ball'][1]} 0 0 0)"]
    for p in trial["players"]:
        team = TEAMS[0] if p["side"] == "l" else TEAMS[1]
        cmds.append(f"(move (player {team} {p['unum']}) {p['x']} {p['y']} {p['body']} 0 0)")
    return cmds + ["(recover)", "(change_mode kick_in_l)"]


# ------------------------------------------------------------------ the trainer (inside the namespace)

def run_trainer(trials_path: Path, log_path: Path, period: int, host: str = "127.0.0.1", port: int = 6001) -> None:
    """Connect as the trainer (eye on: it gets the global view and takes part in synch mode), wait until
    all 22 players are on the field, then stage one trial every `period` cycles, logging when."""
    trials = json.loads(trials_path.read_text())
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((host, 0))
    s.settimeout(2.0)
    addr = None
    for _ in range(30):
        s.sendto(b"(init (version 19))\x00", (host, port))
        try:
            _, addr = s.recvfrom(65536)
            break
        except TimeoutError:
            continue
    if addr is None:
        raise SystemExit("trainer: no server on port 6001")

    def send(text: str) -> None:
        s.sendto(text.encode() + b"\x00", addr)

    def answers(expected: int) -> list[str]:
        got = []
        while len(got) < expected:
            msg = s.recvfrom(65536)[0].split(b"\x00", 1)[0].decode()
            if msg.startswith(("(ok ", "(error", "(warning")):
                got.append(msg)
        return got

    send("(eye on)")
    answers(1)
    now, seen, nxt, heard = -1, 0, 0, time.monotonic()
    with log_path.open("a") as log:
        while True:
            try:
                msg = s.recvfrom(65536)[0].split(b"\x00", 1)[0].decode()
                heard = time.monotonic()
            except TimeoutError:
                if nxt >= len(trials) or time.monotonic() - heard > 60.0:
                    return  # the server has gone (time over), or never started the clock
                continue
            if msg.startswith("(see_global "):
                now = int(msg.split()[1].rstrip(")"))
                seen = msg.count("((p ")
                continue
            if msg != "(think)":
                continue
            # the first trial FIRST_AT cycles after the kick-off: rcssserver gives the players their
            # heterogeneous types at the time-0 kick-off, which a kick-in called before it skips
            if nxt < len(trials) and seen >= 22 and now >= trials[nxt].get("start", FIRST_AT):
                cmds = trainer_commands(trials[nxt])
                for c in cmds:
                    send(c)
                bad = [a for a in answers(len(cmds)) if not a.startswith("(ok ")]
                log.write(json.dumps({"trial": trials[nxt]["trial"], "start": now, "period": period,
                                      "refused": bad}) + "\n")
                log.flush()
                if nxt + 1 < len(trials):
                    trials[nxt + 1]["start"] = now + period
                nxt += 1
            send("(done)")


# ------------------------------------------------------------------ one block of trials in one server

def play(server: str, out: Path, first: int, count: int, period: int = PERIOD) -> None:
    """Trials first..first+count-1 of the seeded list in one game of `server` (real | ours)."""
    from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, play_game, program
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    out = out / f"{first:04d}"
    out.mkdir(parents=True, exist_ok=True)
    trials = trial_list(json.loads(SCENES.read_text()), first + count)[first:]
    (out / "trials.json").write_text(json.dumps(trials))
    real = find_stack()
    stack = real if server == "real" else embedded_stack(real, out)
    cycles = 20 * math.ceil((period * count + 40) / 20)
    options = ServerOptions(cycles=cycles, player_seed=SEED + first, extra={
        "server::coach": True, "server::coach_w_referee": True, "server::nr_normal_halfs": 1,
        "server::half_time": cycles // 10})
    trainer = program("trainer", [sys.executable, str(Path(__file__).resolve()), "trainer",
                                  str(out / "trials.json"), str(out / "trainer.jsonl"), str(period)], players=0)
    game = play_game(helios(TEAMS[0]), helios(TEAMS[1]), out_dir=out, name=server, stack=stack, options=options,
                     trainer=trainer)
    print(f"  {server} trials {first}-{first + count - 1}: {game.summary()}", flush=True)


# ------------------------------------------------------------------ per-trial measures from the log

def measure(shows: list, start: int, period: int, calls: list[dict], off) -> dict:
    """One trial's measures from its shows (time in start+1 .. start+period) and the offside calls
    `diagnose_offsides.trace` found in them (each with its offender)."""
    win = [s for s in shows if start < s.time <= start + period]
    row: dict = {"taken": False, "taker": None, "kick_time": None, "beyond": [], "next": None, "receiver": None,
                 "returned": False, "taker_marked": False, "marks": 0, "taker_offside": False,
                 "calls": [{"time": c["cycle"], "call": c["call"], "offender": c["offender"]} for c in calls],
                 "first_mode": win[0].playmode if win else None,
                 "types": [p.type_id for p in win[0].players] if win else []}
    touches: list[tuple[int, str, int]] = []  # (time, side, unum) in order, the kick-in's kick first
    for prev, show in zip(win, win[1:], strict=False):
        tt = off.touches(show)
        mode = prev.playmode
        if not row["taken"]:
            kicks = [(sd, u) for sd, u, kind in tt if kind == "kick"]
            if mode == "kick_in_l" and show.playmode == "play_on" and kicks:
                row.update(taken=kicks[0][0] == "l", taker=kicks[0][1], kick_time=prev.time)
                if kicks[0][0] != "l":
                    row["next"] = "opponent took it"
                    break
                touches.append((prev.time, "l", kicks[0][1]))
            elif mode != "kick_in_l" and row["next"] is None:
                row["next"] = f"mode {mode} before the kick"
                break
            continue
        if show.time != prev.time and prev.time <= row["kick_time"] + AFTER_KICK:
            line, _ = off.line_and_marked(prev, "l", -1)
            row["beyond"].append(round(prev.player("l", row["taker"]).x - line, 2))
        if not tt:
            continue
        if len({(sd, u) for sd, u, _ in tt}) == 1 and mode == "play_on":
            side, unum, _ = tt[0]
            touches.append((prev.time, side, unum))
            if side == "l":
                _, marked = off.line_and_marked(prev, side, unum)
                if marked:
                    row["marks"] += 1
                    if row["taker"] in marked and unum != row["taker"]:
                        row["taker_marked"] = True
        else:  # two players at once, or a touch in a set play: each toucher, nobody marked here
            touches += [(prev.time, sd, u) for sd, u, _ in tt]
    if row["taken"]:
        after = touches[1:]
        if after:
            _t, side, unum = after[0]
            row["next"] = "self" if (side, unum) == ("l", row["taker"]) else "mate" if side == "l" else "opponent"
            row["receiver"] = f"{side}{unum}"
        else:
            row["next"] = "none"
        mate_seen = False
        for _t, side, unum in after:
            if side != "l":
                break
            if unum != row["taker"]:
                mate_seen = True
            elif mate_seen:
                row["returned"] = True
                break
    row["taker_offside"] = any(c["offender"] == f"l{row['taker']}" for c in row["calls"])
    row["beyond_cycles"] = sum(1 for b in row["beyond"] if b > 0)
    row["beyond_max"] = max(row["beyond"]) if row["beyond"] else None
    return row


def analyse_dir(out: Path, server: str) -> list[dict]:
    """Every trial of every block under OUT (OUT/FIRST/SERVER.rcg + trainer.jsonl)."""
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    off = _offsides_module()
    rows = []
    for block in sorted(p for p in out.iterdir() if p.is_dir()):
        rcg = block / f"{server}.rcg"
        if not rcg.is_file() or not (block / "trainer.jsonl").is_file():
            continue
        log = read_rcg(rcg)
        shows = log.shows
        traced = off.trace(rcg)
        starts = [json.loads(line) for line in (block / "trainer.jsonl").read_text().splitlines() if line.strip()]
        last = shows[-1].time if shows else 0
        for i, st in enumerate(starts):
            end = min(starts[i + 1]["start"] if i + 1 < len(starts) else last, st["start"] + st.get("period", PERIOD))
            if end - st["start"] < st.get("period", PERIOD) - 1:
                continue  # the game ended inside the trial
            calls = [c for c in traced["calls"] if st["start"] < c["cycle"] <= end]
            row = measure(shows, st["start"], end - st["start"], calls, off)
            rows.append({"server": server, "trial": st["trial"], "start": st["start"], "refused": st["refused"],
                         **row})
    return rows


def clopper_pearson(k: int, n: int, alpha: float = 0.05) -> tuple[float, float]:
    from scipy.stats import beta

    lo = 0.0 if k == 0 else float(beta.ppf(alpha / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - alpha / 2, k + 1, n - k))
    return lo, hi


def compare(real: list[dict], ours: list[dict]) -> list[dict]:
    """Per outcome: both rates with intervals, McNemar's exact test on the pairs, Fisher's on the totals."""
    from scipy.stats import binomtest, fisher_exact, wilcoxon

    by_r = {r["trial"]: r for r in real}
    by_o = {r["trial"]: r for r in ours}
    both = sorted(set(by_r) & set(by_o))
    outcomes = {
        "kick-in taken": lambda r: r["taken"],
        "a mate received": lambda r: r["next"] == "mate",
        "the taker beyond the line at any of the 30 cycles": lambda r: r["beyond_cycles"] > 0,
        "the ball came back to the taker": lambda r: r["returned"],
        "the taker marked at a mate's touch": lambda r: r["taker_marked"],
        "an offside call (any)": lambda r: bool(r["calls"]),
        "offside_l called on the taker": lambda r: r["taker_offside"],
    }
    table = []
    for name, f in outcomes.items():
        a = [bool(f(by_r[t])) for t in both]
        b = [bool(f(by_o[t])) for t in both]
        ka, kb, n = sum(a), sum(b), len(both)
        only_r = sum(1 for x, y in zip(a, b, strict=True) if x and not y)
        only_o = sum(1 for x, y in zip(a, b, strict=True) if y and not x)
        mcnemar = binomtest(only_r, only_r + only_o, 0.5).pvalue if only_r + only_o else 1.0
        fisher = fisher_exact([[ka, n - ka], [kb, n - kb]]).pvalue
        table.append({"outcome": name, "trials": n, "real": ka, "ours": kb,
                      "real 95%": [round(v, 3) for v in clopper_pearson(ka, n)],
                      "ours 95%": [round(v, 3) for v in clopper_pearson(kb, n)],
                      "only real": only_r, "only ours": only_o, "McNemar p": round(mcnemar, 4),
                      "Fisher p": round(float(fisher), 4)})
    xa = [by_r[t]["beyond_cycles"] for t in both if by_r[t]["taken"] and by_o[t]["taken"]]
    xb = [by_o[t]["beyond_cycles"] for t in both if by_r[t]["taken"] and by_o[t]["taken"]]
    diffs = [x - y for x, y in zip(xa, xb, strict=True)]
    w = wilcoxon(xa, xb).pvalue if any(diffs) else 1.0
    table.append({"outcome": "taker's cycles beyond the line (of 30), both taken", "trials": len(xa),
                  "real": round(sum(xa) / max(len(xa), 1), 2), "ours": round(sum(xb) / max(len(xb), 1), 2),
                  "Wilcoxon p": round(float(w), 4)})
    pairs = [(by_r[t], by_o[t]) for t in both if by_r[t]["taken"] and by_o[t]["taken"]]
    da = [a["kick_time"] - a["start"] for a, _ in pairs]
    db = [b["kick_time"] - b["start"] for _, b in pairs]
    w = wilcoxon(da, db).pvalue if any(x != y for x, y in zip(da, db, strict=True)) else 1.0
    table.append({"outcome": "cycles from the staging to the kick, both taken", "trials": len(pairs),
                  "real": round(sum(da) / max(len(da), 1), 1), "ours": round(sum(db) / max(len(db), 1), 1),
                  "Wilcoxon p": round(float(w), 4)})
    same = sum(1 for a, b in pairs if a["taker"] == b["taker"])
    table.append({"outcome": "the same player took the kick-in in both", "trials": len(pairs), "count": same})
    return table


def cycles(out_real: Path, out_ours: Path, trial: int, before: int = 3, after: int = 30) -> None:
    """One trial cycle by cycle in both servers, from the kick-in's kick - `before` to + `after`: the
    play mode, the ball, the taker's position against the offside line, the touches, the taker's
    commands and the referee's messages (the .rcl)."""
    from soccerdecide.soccer2d.server.logs.rcl import read_rcl
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    off = _offsides_module()
    for server, out in (("real", out_real), ("ours", out_ours)):
        block = out / f"{trial // BLOCK * BLOCK:04d}"
        st = next(json.loads(line) for line in (block / "trainer.jsonl").read_text().splitlines()
                  if json.loads(line)["trial"] == trial)
        shows = read_rcg(block / f"{server}.rcg").shows
        calls = [c for c in off.trace(block / f"{server}.rcg")["calls"]
                 if st["start"] < c["cycle"] <= st["start"] + st["period"]]
        row = measure(shows, st["start"], st["period"], calls, off)
        print(f"== {server}, trial {trial}: staged at {st['start']}, taker l{row['taker']} kicked at "
              f"{row['kick_time']} (+{(row['kick_time'] or 0) - st['start']}), next {row['next']} "
              f"{row['receiver']}, returned {row['returned']}, calls {row['calls']}")
        if not row["taken"]:
            continue
        t0, a, b = row["kick_time"], row["kick_time"] - before, row["kick_time"] + after
        said: dict[int, list[str]] = {}
        for e in read_rcl(block / f"{server}.rcl"):
            if a <= e.time <= b and (e.kind == "referee" or (e.kind == "player" and e.team == TEAMS[0]
                                                             and e.unum == row["taker"])):
                said.setdefault(e.time, []).append(e.text if e.kind == "player" else f"referee {e.text}")
        seen = set()
        for prev in shows:
            if not a <= prev.time <= b or prev.time in seen:
                continue
            seen.add(prev.time)
            line, _ = off.line_and_marked(prev, "l", -1)
            p = prev.player("l", row["taker"])
            nxt = next((s for s in shows if s.time == prev.time + 1), None)
            tt = off.touches(nxt) if nxt is not None else []
            print(f"{prev.time - t0:+4d} {prev.playmode:10s} ball ({prev.ball[0]:6.2f},{prev.ball[1]:6.2f}) "
                  f"v ({prev.ball[2]:5.2f},{prev.ball[3]:5.2f})  taker ({p.x:6.2f},{p.y:6.2f}) body {p.body:5.0f} "
                  f"line {line:6.2f} beyond {p.x - line:+6.2f}  touch {','.join(f'{s}{u} {k}' for s, u, k in tt) or '-':14s}"
                  f" | {' '.join(said.get(prev.time, []))}")


def outs(paths: list[str]) -> dict:
    """Where natural games' set plays near the corners come from, counted over the logs: kick-ins by
    the ball's x (mirrored for the kicking side: its attacking third 20..45, near the corner >= 45),
    corner kicks, and the cycles in play in which an attacker and a defender both kicked or tackled
    the ball (a tackle counted in its first cycle: the flag stays on for the tackle cycles) with what
    came straight after them when the next thing was the ball going out (no touch between)."""
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    off = _offsides_module()
    c: dict = {"games": 0, "cycles": 0}
    for path in paths:
        shows = read_rcg(path).shows
        c["games"] += 1
        c["cycles"] += shows[-1].time if shows else 0
        both_touched = False
        for prev, show in zip(shows, shows[1:], strict=False):
            if show.playmode != prev.playmode:
                kind = show.playmode.rsplit("_", 1)[0]
                if kind == "kick_in":
                    x = show.ball[0] * (1.0 if show.playmode.endswith("_l") else -1.0)
                    zone = "x >= 45" if x >= 45.0 else "20 <= x < 45" if x >= 20.0 else "x < 20"
                    c[f"kick-ins, {zone}"] = c.get(f"kick-ins, {zone}", 0) + 1
                elif kind == "corner_kick":
                    c["corner kicks"] = c.get("corner kicks", 0) + 1
                if both_touched and kind in ("kick_in", "corner_kick", "goal_kick"):
                    key = f"attacker and defender touched, then straight out: {kind}"
                    c[key] = c.get(key, 0) + 1
                both_touched = False
            fresh = [(sd, u) for sd, u, kind in off.touches(show)
                     if kind == "kick" or (kind == "tackle" and not prev.player(sd, u).state & TACKLE)]
            if fresh:
                both_touched = prev.playmode == "play_on" and len({sd for sd, _ in fresh}) == 2
                if both_touched:
                    c["cycles an attacker and a defender touched"] = c.get("cycles an attacker and a defender touched",
                                                                            0) + 1
    return c


def main(argv: list[str]) -> None:
    if argv[:1] == ["run"] and len(argv) == 3:
        for first in range(0, int(argv[2]), BLOCK):
            for server in ("real", "ours"):  # one game at a time, the two servers alternating
                play(server, Path(argv[1]) / server, first, min(BLOCK, int(argv[2]) - first))
        return
    if argv[:1] == ["outs"] and len(argv) >= 2:
        print(json.dumps(outs(argv[1:])))
        return
    if argv[:1] == ["scenes"] and len(argv) >= 2:
        print(json.dumps(scenes(argv[1:]), indent=0))
        return
    if argv[:1] == ["trainer"] and len(argv) == 4:
        run_trainer(Path(argv[1]), Path(argv[2]), int(argv[3]))
        return
    if argv[:1] == ["play"] and len(argv) == 5 and argv[1] in ("real", "ours"):
        play(argv[1], Path(argv[2]), int(argv[3]), int(argv[4]))
        return
    if argv[:1] == ["analyse"] and len(argv) in (3, 4):
        real, ours = analyse_dir(Path(argv[1]), "real"), analyse_dir(Path(argv[2]), "ours")
        if len(argv) == 4:
            with Path(argv[3]).open("w") as f:
                for r in real + ours:
                    f.write(json.dumps(r) + "\n")
        for row in compare(real, ours):
            print(json.dumps(row))
        return
    if argv[:1] == ["cycles"] and len(argv) == 4:
        cycles(Path(argv[1]), Path(argv[2]), int(argv[3]))
        return
    raise SystemExit("usage: diagnose_kickin_return.py run OUT N | scenes RCG... | play real|ours OUT FIRST COUNT | outs RCG... | "
                     "analyse OUT_REAL OUT_OURS [JSONL] | cycles OUT_REAL OUT_OURS TRIAL")


if __name__ == "__main__":
    main(sys.argv[1:])
