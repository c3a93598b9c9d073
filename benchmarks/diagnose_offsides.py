"""Offsides in HELIOS-base vs HELIOS-base games, in rcssserver 19 and in ours: play the games, then trace
every offside call and every offside mark from the game logs (issue 24, session 10).

    python benchmarks/diagnose_offsides.py play real|ours OUT SEED...   # one 3000-cycle game per seed
    python benchmarks/diagnose_offsides.py trace RCG...                 # the calls and the marks, tabulated

`play` runs the equivalence benchmark's game (`realgame.play_game`, HELIOS_A vs HELIOS_B, synch mode,
`player::random_seed=SEED`, `unshare --net`) one at a time, keeps the logs in OUT/SEED/ and appends the
benchmark's per-game measures (`bench_serverudp_equivalence.measures`) to OUT/games.jsonl as each game ends.

`trace` reads each .rcg and replays rcssserver's offside marking on it (`OffsideRef::setOffsideMark`: at
each kick, tackle, catch or ball collision, the toucher's team mates beyond the second-last opponent, the
ball and the half-way line are marked, except at a goal kick, kick-in or corner kick; a marked player
who touches the ball next is offside). Touches are read from the players' state flags in the show after
the command and positions from the show before it (where the server stood them when it ran the command;
a collision happens during the move, so its positions are a cycle early). Per offside call in the log:
the cycle, the marking touch (kicker, play mode then, the last set play before it), the marked player's
x against the line, the cycles between. Per mark in play on or at a free kick: what came next (the
marked player played the ball, a team mate, an opponent, or the play mode changed), whether the ball
left the kick heading to a marked player (within 3 m of its path, 40 m ahead), and the ball's closest
approach to a marked player. Not a benchmark (not run by `make bench`); docs/soccer2d.md
("Session 10, offsides") has its output.
"""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from soccerdecide.soccer2d.server.physics import (
    BALL_COLLIDE,
    CATCH,
    CATCH_FAULT,
    KICK,
    KICK_FAULT,
    TACKLE,
    TACKLE_FAULT,
)

# set plays at whose kick nobody is marked (`setOffsideMark`)
EXEMPT = ("goal_kick_", "kick_in_", "corner_kick_")


@dataclass
class Mark:
    """One touch that marked at least one player."""

    time: int
    side: str
    kicker: int
    mode: str  # play mode when the touch was made
    last_set_play: str  # the last mode other than play_on before it, and how many cycles before
    line: float  # the offside line, mirrored so that the marking side attacks +x
    marked: dict[int, float]  # unum -> his x minus the line (mirrored)
    aimed: list[int] = field(default_factory=list)  # marked players near the kicked ball's path
    closest: float = math.inf  # the ball's closest approach to a marked player before the next touch
    taker_marked: bool = False  # the taker of the last kick-in (within 60 cycles) is marked
    outcome: str = ""  # offside | self (the kicker again) | mate | opponent | mode change | end


def touches(show) -> list[tuple[str, int, str]]:
    """(side, unum, kind) of the players who touched the ball in the step before `show`."""
    out = []
    for p in show.players:
        st = p.state
        if st & KICK and not st & KICK_FAULT:
            out.append((p.side, p.unum, "kick"))
        elif st & TACKLE and not st & TACKLE_FAULT:
            out.append((p.side, p.unum, "tackle"))
        elif st & CATCH and not st & CATCH_FAULT:
            out.append((p.side, p.unum, "catch"))
        elif st & BALL_COLLIDE:
            out.append((p.side, p.unum, "collide"))
    return out


def failed(show) -> list[tuple[str, int]]:
    """Players whose kick or tackle failed in the step before `show` (`checkIntentionalAction`)."""
    return [(p.side, p.unum) for p in show.players if p.state & (KICK_FAULT | TACKLE_FAULT)]


def line_and_marked(prev, side: str, kicker: int) -> tuple[float, dict[int, float]]:
    """The offside line at a touch by (side, kicker) and the marked team mates (x minus line, mirrored)."""
    sign = 1.0 if side == "l" else -1.0
    first = second = 0.0
    for p in prev.players:
        if p.side != side and p.x * sign > second:
            second = p.x * sign
            if second > first:
                first, second = second, first
    line = max(second, prev.ball[0] * sign)
    return line, {p.unum: p.x * sign - line for p in prev.players
                  if p.side == side and p.unum != kicker and p.x * sign > line}


def heading_to(show, prev, side: str, marked: dict[int, float]) -> list[int]:
    """Marked players within 3 m of the kicked ball's path (up to 40 m ahead of it)."""
    bx, by, vx, vy = show.ball
    speed = math.hypot(vx, vy)
    if speed < 0.5:
        return []
    ux, uy = vx / speed, vy / speed
    out = []
    for p in prev.players:
        if p.side == side and p.unum in marked:
            along = (p.x - bx) * ux + (p.y - by) * uy
            across = abs(-(p.x - bx) * uy + (p.y - by) * ux)
            if 0.0 < along < 40.0 and across < 3.0:
                out.append(p.unum)
    return out


def trace(path: str | Path) -> dict:
    """The offside calls in the log and every mark (see the module docstring)."""
    from soccerdecide.soccer2d.server.logs.rcg import read_rcg

    log = read_rcg(path)
    shows = log.shows
    calls = [(t, m) for t, m in log.playmodes if m.startswith("offside_")]
    marks: list[Mark] = []
    current: Mark | None = None
    predicted: list[tuple[int, str, int]] = []
    last_set, last_set_time = "before_kick_off", 0
    taker: tuple[str, int, int] = ("", 0, -1000)  # the last kick-in's taker and when
    for prev, show in zip(shows, shows[1:], strict=False):
        mode = prev.playmode  # the mode in force when the touch's command ran
        if mode != "play_on" and not mode.startswith("offside_"):
            last_set, last_set_time = mode, prev.time
        if current is not None:
            for p in show.players:
                if p.side == current.side and p.unum in current.marked:
                    current.closest = min(current.closest, math.hypot(p.x - show.ball[0], p.y - show.ball[1]))
            for side, unum in failed(show):
                q = prev.player(side, unum)
                if side == current.side and unum in current.marked \
                        and math.hypot(q.x - prev.ball[0], q.y - prev.ball[1]) < 2.5:
                    current.outcome = "offside (failed kick)"
                    predicted.append((show.time, side, unum))
                    current = None
                    break
        tt = touches(show)
        if len({(s, u) for s, u, _ in tt}) > 1:
            # two players touched in one step: setOffsideMark's second call clears the marks
            if current is not None:
                current.outcome = "opponent" if any(s != current.side for s, _, _ in tt) else "mate"
            current = None
        elif tt:
            side, unum, _kind = tt[0]
            called = False
            if current is not None:
                called = side == current.side and unum in current.marked
                current.outcome = ("offside" if called else "self" if (side, unum) == (current.side, current.kicker)
                                   else "mate" if side == current.side else "opponent")
                if called:
                    predicted.append((show.time, side, unum))
                current = None
            if mode.startswith("kick_in_"):
                taker = (side, unum, prev.time)
            if not called and not mode.startswith(EXEMPT) and show.playmode == "play_on":
                line, marked = line_and_marked(prev, side, unum)
                if marked:
                    current = Mark(prev.time, side, unum, mode, f"{last_set} {prev.time - last_set_time} before",
                                   line, marked, heading_to(show, prev, side, marked))
                    current.taker_marked = (taker[0] == side and taker[1] in marked and taker[1] != unum
                                            and prev.time - taker[2] <= 60)
                    marks.append(current)
        if current is not None and show.playmode != "play_on":
            # OffsideRef::analyse / playModeChange: any mode but play on clears the marks
            current.outcome = "mode change"
            current = None
    if current is not None and not current.outcome:
        current.outcome = "end"
    rows = []
    for t, m in calls:
        offender = m[-1]
        mk = [k for k in marks if k.side == offender and k.time < t and k.outcome.startswith("offside")]
        mk = [k for k in mk if t - k.time < 200]
        k = mk[-1] if mk else None
        hit = [p for p in predicted if p[0] == t and p[1] == offender]
        rows.append({"cycle": t, "call": m, "offender": f"{offender}{hit[0][2]}" if hit else "?",
                     "marked at": k.time if k else None, "kicker": f"{k.side}{k.kicker}" if k else "?",
                     "mode at kick": k.mode if k else "?", "set play before": k.last_set_play if k else "?",
                     "line": round(k.line, 2) if k else None,
                     "beyond line (m)": round(k.marked[hit[0][2]], 2) if k and hit and hit[0][2] in k.marked else None,
                     "aimed": k.aimed if k else None})
    return {"path": str(path), "calls": rows, "predicted": len(predicted), "called": len(calls), "marks": marks}


def summary(marks: list[Mark]) -> dict:
    """Counts over the marks of one or more games."""
    c: Counter = Counter()
    for k in marks:
        c["marks"] += 1
        c["marked players"] += len(k.marked)
        c[f"mode {k.mode.split('_')[0] if k.mode != 'play_on' else 'play_on'}"] += 1
        c[f"next: {k.outcome}"] += 1
        if k.aimed:
            c["kicked towards a marked player"] += 1
            c[f"aimed, next: {k.outcome}"] += 1
        if k.closest < 2.5:
            c["ball within 2.5 m of a marked player"] += 1
        if k.last_set_play.startswith("kick_in") and int(k.last_set_play.split()[1]) <= 60:
            c["within 60 cycles of a kick-in"] += 1
            c[f"kick-in, next: {k.outcome}"] += 1
        if k.taker_marked:
            c["kick-in taker marked"] += 1
            c[f"taker marked, next: {k.outcome}"] += 1
        c["sum beyond (m)"] += sum(k.marked.values())
    return dict(sorted(c.items()))


def play(server: str, out: Path, seeds: list[int]) -> None:
    """One game per seed in `server` (real | ours), its logs kept in OUT/SEED/."""
    from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, play_game
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    spec = importlib.util.spec_from_file_location("equiv", Path(__file__).with_name("bench_serverudp_equivalence.py"))
    equiv = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(equiv)
    out.mkdir(parents=True, exist_ok=True)
    real = find_stack()
    stack = real if server == "real" else embedded_stack(real, out)
    name = "rcssserver 19" if server == "real" else "soccerdecide soccer2d server"
    for k in seeds:
        game = play_game(helios("HELIOS_A"), helios("HELIOS_B"), out_dir=out / str(k), name=server, stack=stack,
                         options=ServerOptions(cycles=3000, player_seed=k))
        row = equiv.measures(game, 1500)
        print(f"  {name} game {k}: {game.summary()}; offsides {row['offsides']:.0f}", flush=True)
        with (out / "games.jsonl").open("a") as f:
            f.write(json.dumps({"server": name, "game": k, "score": f"{game.score[0]}-{game.score[1]}", **row}) + "\n")
            f.flush()


def main(argv: list[str]) -> None:
    if len(argv) >= 4 and argv[0] == "play" and argv[1] in ("real", "ours"):
        play(argv[1], Path(argv[2]), [int(s) for s in argv[3:]])
        return
    if len(argv) >= 2 and argv[0] == "trace":
        every = []
        for p in argv[1:]:
            r = trace(p)
            every += r["marks"]
            print(f"{r['path']}: {r['called']} called, {r['predicted']} found by the marking rule; "
                  f"{json.dumps(summary(r['marks']))}")
            for row in r["calls"]:
                print("   ", json.dumps(row))
        print("all:", json.dumps(summary(every)))
        return
    raise SystemExit("usage: diagnose_offsides.py play real|ours OUT SEED... | trace RCG...")


if __name__ == "__main__":
    main(sys.argv[1:])
