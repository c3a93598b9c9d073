"""Our turnovers in our own third, kick by kick, read from a real-server game's .rcg and .rcl (issue 18,
eleventh round).

    python benchmarks/diagnose_turnovers.py RCG [RCL] [--list]

For each turnover of our (left) team whose last touch was in our third (x < -17.5; the holder rule is
`gamestats.ball_holder`, as `diagnose_possession.py`): who held the ball, his last kick before the
loss (the .rcg's kick counter; its power and direction from the .rcl; the ball's first speed from the
next show's velocity, undone by one `ball_decay`), what the kick was, which HELIOS player took the ball
and how many cycles after the kick, and what the base planner's model (`offence.OPP_START` + distance
less `OPP_REACH` over the type's `player_speed_max`) gave that player to get there. The class:

* ``taken``: HELIOS took the ball within 2 m of where our holder last had it, or with no kick of ours
  in between (a tackle or a steal while he held or dribbled: class (c));
* ``pass``: the kick went within `PASS_ANGLE` of a team-mate or of a planner target ahead of him
  (`offence.PASS_LEADS`), intended receiver that team-mate (class (a)); for these the planner's race
  is replayed on the *true* positions of the kick's show (`offence._ball_path`, the receiver's and
  every opponent's reach times as `offence.Planner._race` computes them), so the margin the planner
  would have seen with a perfect world model is printed beside what happened;
* ``clear``: a kick of first speed >= `CLEAR_SPEED` aimed at nobody (class (b));
* ``dribble``: a slower kick aimed at nobody (the holder's own push; class (c) when lost later).

Not a benchmark (not run by `make bench`); docs/rcss2d.md ("The eleventh round") has its output.
"""

from __future__ import annotations

import math
import re
import sys
from collections import Counter
from dataclasses import dataclass

import numpy as np

from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.logs.rcl import read_rcl
from soccerdecide.soccer2d.team.rcss.gamestats import _kickable_areas, ball_holder
from soccerdecide.soccer2d.team.teams import offence as O

THIRD = -52.5 / 3.0
PASS_ANGLE = 8.0  # deg: a kick this near a team-mate's direction (or a planner target ahead of him) is a pass
CLEAR_SPEED = 2.0  # m/cycle: a faster kick aimed at nobody is a clearance
TAKEN = 2.0  # m


@dataclass
class Loss:
    time: int  # the cycle HELIOS had the ball
    holder: int
    x0: float
    y0: float
    kind: str  # taken, pass, clear, dribble
    kick_time: int | None = None
    kick_cmd: str = ""
    speed0: float = 0.0
    direction: float = 0.0
    receiver: int | None = None
    receiver_dist: float = math.nan  # kick point to the receiver
    target_err: float = math.nan  # deg off the receiver's (or a lead point's) direction
    interceptor: int = 0
    cycles: int = 0  # kick to HELIOS's possession
    opp_dist: float = math.nan  # the interceptor at the kick, to where he took the ball
    model_cycles: float = math.nan  # OPP_START + (dist - OPP_REACH) / speed
    margin_true: float = math.nan  # the planner's race margin on the true positions (passes)
    first_opp: int = 0  # who the race says reaches first
    ix: float = 0.0
    iy: float = 0.0
    lost_dist: float = 0.0  # from the holder's last place to where HELIOS took it
    past: float = math.nan  # passes: along the kick's line, where HELIOS took it less where the receiver stood


def _kicks_by_time(rcl_path: str | None, team: str) -> dict[tuple[int, int], str]:
    if rcl_path is None:
        return {}
    out = {}
    for e in read_rcl(rcl_path):
        if e.kind == "player" and e.team == team and "(kick" in e.text:
            m = re.search(r"\(kick [^)]*\)", e.text)
            if m:
                out[(e.time, int(e.unum or 0))] = m.group(0)
    return out


def _race_true(show, kx: float, ky: float, ux: float, uy: float, s0: float, decay: float, L: float,
               mate: tuple[float, float, float], opps: list[tuple[int, float, float, float, float]]):
    """The planner's `_race` on true positions: (margin, unum of the opponent with the least margin)."""
    pts, ts = O._ball_path(kx, ky, ux, uy, s0, decay, L, 0)
    received = O.receive_point(pts, ts, *mate)
    if received is None:
        return -math.inf, 0
    j, first = received
    best, who = math.inf, 0
    for unum, ox, oy, reach, speed in opps:
        dd = np.hypot(pts[: j + 1, 0] - ox, pts[: j + 1, 1] - oy)
        t = np.maximum(dd - reach, 0.0) / speed + O.OPP_START + (O.GOALIE_REACTION if unum == 1 else 0.0)
        m = float((t - first).min())
        if m < best:
            best, who = m, unum
    return best, who


def losses(rcg_path: str, rcl_path: str | None = None) -> list[Loss]:
    log = read_rcg(rcg_path)
    areas = _kickable_areas(log)
    decay = float(log.server_param.get("ball_decay", 0.94))
    speed_of = {int(t.get("id", 0)): float(t.get("player_speed_max", 1.05)) for t in log.player_types}
    left = log.team_names[0]
    kick_cmds = _kicks_by_time(rcl_path, left)
    shows = [s for s in log.shows]
    out: list[Loss] = []
    last, last_i = None, -1
    prev_counts: dict[tuple[str, int], int] = {}
    kick_at: dict[int, tuple[str, int]] = {}  # show index -> who of ours kicked in the step to it
    for i, show in enumerate(shows):
        for p in show.players:
            if p.counts:
                key = (p.side, p.unum)
                if key in prev_counts and p.counts[0] > prev_counts[key] and p.side == "l":
                    kick_at[i] = key
                prev_counts[key] = p.counts[0]
        if show.playmode != "play_on":
            last = None
            continue
        holder = ball_holder(show, areas)
        if holder is None:
            continue
        if last is not None and last[0] == "l" and holder[0] == "r" and shows[last_i].ball[0] < THIRD:
            out.append(_describe(shows, last, last_i, i, holder, kick_at, kick_cmds, decay, speed_of))
        last, last_i = holder, i
    return out


def _describe(shows, last, last_i, i, holder, kick_at, kick_cmds, decay, speed_of) -> Loss:
    h, show = shows[last_i], shows[i]
    x0, y0 = h.ball[0], h.ball[1]
    ix, iy = show.ball[0], show.ball[1]
    lost = math.hypot(ix - x0, iy - y0)
    loss = Loss(show.time, last[1], x0, y0, "taken", ix=ix, iy=iy, lost_dist=lost, interceptor=holder[1])
    # our last kick after the holder's last show with the ball (the kick acts in the step to the next show)
    k = next((j for j in range(i, last_i, -1) if j in kick_at), None)
    if k is None or lost < TAKEN:
        if k is not None:
            loss.kick_time = shows[k].time
        return loss
    ks = shows[k]
    kicker = kick_at[k][1]
    loss.kick_time = ks.time
    loss.kick_cmd = kick_cmds.get((ks.time - 1, kicker), "")
    kx, ky = shows[k - 1].ball[0], shows[k - 1].ball[1]
    vx, vy = ks.ball[2] / decay, ks.ball[3] / decay
    s0 = math.hypot(vx, vy)
    loss.speed0 = s0
    loss.direction = math.degrees(math.atan2(vy, vx))
    ux, uy = (vx / s0, vy / s0) if s0 > 1e-6 else (1.0, 0.0)
    loss.cycles = show.time - ks.time + 1
    opp = show.player("r", holder[1])  # (his type: the same in every show)
    at_kick = shows[k - 1]
    o0 = at_kick.player("r", holder[1])
    loss.opp_dist = math.hypot(o0.x - ix, o0.y - iy)
    loss.model_cycles = max(loss.opp_dist - O.OPP_REACH, 0.0) / speed_of.get(opp.type_id, 1.05) + O.OPP_START
    # the intended receiver: the team-mate (or a planner target ahead of him) nearest the kick's direction
    best = (math.inf, None, 0.0, 0.0)
    for p in at_kick.players:
        if p.side != "l" or p.unum in (kicker, 1):
            continue
        run = math.atan2(-p.y * 0.3, O.HALF_LENGTH - p.x)
        for lead in O.PASS_LEADS:
            tx, ty = p.x + lead * math.cos(run), p.y + lead * math.sin(run)
            ang = math.degrees(math.atan2(ty - ky, tx - kx))
            err = abs((ang - loss.direction + 180.0) % 360.0 - 180.0)
            if err < best[0]:
                best = (err, p, tx, ty)
    err, p, tx, ty = best
    if p is not None and err <= PASS_ANGLE:
        loss.kind = "pass"
        loss.receiver, loss.target_err = p.unum, err
        loss.receiver_dist = math.hypot(p.x - kx, p.y - ky)
        loss.past = (ix - kx) * ux + (iy - ky) * uy - ((p.x - kx) * ux + (p.y - ky) * uy)
        L = math.hypot(tx - kx, ty - ky)
        opps = [(q.unum, q.x, q.y, O.GOALIE_REACH if q.unum == 1 else O.OPP_REACH,
                 speed_of.get(q.type_id, 1.05)) for q in at_kick.players if q.side == "r"]
        loss.margin_true, loss.first_opp = _race_true(at_kick, kx, ky, ux, uy, s0, decay, L,
                                                      (p.x, p.y, speed_of.get(p.type_id, 1.05)), opps)
    else:
        loss.kind = "clear" if s0 >= CLEAR_SPEED else "dribble"
        if p is not None:
            loss.receiver, loss.target_err = p.unum, err
    return loss


def main(argv: list[str]) -> None:
    show_list = "--list" in argv
    paths = [a for a in argv if a != "--list"]
    rcg = paths[0]
    rcl = paths[1] if len(paths) > 1 else None
    ls = losses(rcg, rcl)
    kinds = Counter(x.kind for x in ls)
    print(f"{rcg}: {len(ls)} turnovers from our third; {dict(kinds)}")
    for kind in ("pass", "clear", "dribble", "taken"):
        sel = [x for x in ls if x.kind == kind]
        if not sel:
            continue
        lost = np.median([x.lost_dist for x in sel])
        line = f"  {kind}: {len(sel)}, lost a median {lost:.1f} m from the holder"
        if kind != "taken":
            line += (f", first speed {np.median([x.speed0 for x in sel]):.2f} m/cycle, HELIOS had it "
                     f"{np.median([x.cycles for x in sel]):.0f} cycles after the kick (model for that player "
                     f"{np.median([x.model_cycles for x in sel]):.1f}); sooner than the model: "
                     f"{sum(x.cycles < x.model_cycles for x in sel)}")
        if kind == "pass":
            mt = [x.margin_true for x in sel]
            line += (f"; receiver a median {np.median([x.receiver_dist for x in sel]):.1f} m away; true-state "
                     f"race margin >= {O.PASS_MARGIN:g} (safe): {sum(m >= O.PASS_MARGIN for m in mt)}, 0-1: "
                     f"{sum(0 <= m < O.PASS_MARGIN for m in mt)}, < 0: {sum(m < 0 for m in mt)}; the race's "
                     f"first opponent was the interceptor: {sum(x.first_opp == x.interceptor for x in sel)}; taken "
                     f"before the receiver (> 1 m short of him along the kick): {sum(x.past < -1.0 for x in sel)}, "
                     f"beside him: {sum(abs(x.past) <= 1.0 for x in sel)}, beyond him: {sum(x.past > 1.0 for x in sel)}")
        print(line)
    if show_list:
        for x in ls:
            print(f"  t={x.time} #{x.holder} ({x.x0:.1f},{x.y0:.1f}) {x.kind} {x.kick_cmd} s0={x.speed0:.2f} "
                  f"dir={x.direction:.0f} recv={x.receiver} d={x.receiver_dist:.1f} err={x.target_err:.1f} "
                  f"-> H#{x.interceptor} at ({x.ix:.1f},{x.iy:.1f}) lost {x.lost_dist:.1f} m after {x.cycles} "
                  f"cyc (opp {x.opp_dist:.1f} m, model {x.model_cycles:.1f}); race margin {x.margin_true:.1f} "
                  f"first H#{x.first_opp}; past the receiver {x.past:.1f} m")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python benchmarks/diagnose_turnovers.py RCG [RCL] [--list]")
    main(sys.argv[1:])
