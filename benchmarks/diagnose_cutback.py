"""How HELIOS-base's goals against our left team came, read from real-server game logs (issue 18, ninth round).

    python benchmarks/diagnose_cutback.py RCG...

Per game and over all games, with our team on the left (as `bench_realgame` plays it):

* each HELIOS goal: the shot (HELIOS's last kick before the goal), the pass before it (HELIOS's kick
  before that by another player, within 40 cycles), whether the pass came from the cut-back zone
  (`teams/cutback.in_cutback_zone`: x < -36, |y| > 9), the receiver's nearest of ours at the pass, the
  shooter's nearest of ours and the goalie's distance from his line at the shot;
* the cycles (play on) with the ball in the cut-back zone and a HELIOS player nearest to it: in how many
  one of our field players stood within 1.5 m of the `cutback` team's lane point, the goalie's median
  depth, and how often a HELIOS player in front of our goal (`in_receiving_zone`, more than 3 m from the
  ball) had one of ours within 2.5 m.

Kicks are read from the players' kick counters in the shows (as the earlier rounds' readings did).
Not a benchmark (not run by `make bench`); docs/rcss2d.md ("The ninth round") has its output.
"""

from __future__ import annotations

import math
import statistics
import sys
from pathlib import Path

from soccerdecide.soccer2d.server.logs.reader import read_rcg
from soccerdecide.soccer2d.team.teams.cutback import in_cutback_zone, in_receiving_zone, lane_point

PASS_WINDOW = 40  # cycles: the pass counted before a shot
LANE_NEAR = 1.5  # m: one of ours "in the lane"
MARKED = 2.5  # m: a receiver "marked"


def _median(values: list[float]) -> float:
    return statistics.median(values) if values else math.nan


def _nearest(players, x: float, y: float, field_only: bool = False) -> float:
    return min(math.hypot(q.x - x, q.y - y) for q in players if q.side == "l" and not (field_only and q.unum == 1))


def read_game(path: str | Path) -> tuple[list[dict], dict]:
    """(one dict per HELIOS goal, the game's cut-back-zone counts) of one .rcg."""
    log = read_rcg(path)
    prev: dict[tuple[str, int], int] = {}
    kicks: list[tuple[int, int, float, float]] = []  # HELIOS kicks: time, unum, ball x, y
    shows = {}
    goals: list[dict] = []
    zone = {"cycles": 0, "lane": 0, "depth": [], "receivers": 0, "marked": 0}
    seen_goal = -100
    for s in log.shows:
        if s.time in shows:
            continue
        shows[s.time] = s
        bx, by = s.ball[0], s.ball[1]
        for p in s.players:
            key = (p.side, p.unum)
            if p.counts:
                if key in prev and p.counts[0] > prev[key] and s.playmode == "play_on" and p.side == "r":
                    kicks.append((s.time, p.unum, bx, by))
                prev[key] = p.counts[0]
        theirs = [q for q in s.players if q.side == "r"]
        if s.playmode == "play_on" and in_cutback_zone(bx, by) and \
                min(math.hypot(q.x - bx, q.y - by) for q in theirs) < _nearest(s.players, bx, by, True):
            zone["cycles"] += 1
            lx, ly = lane_point(bx, by)
            zone["lane"] += _nearest(s.players, lx, ly, True) <= LANE_NEAR
            zone["depth"].append([q for q in s.players if q.side == "l" and q.unum == 1][0].x + 52.5)
            for o in theirs:
                if in_receiving_zone(o.x, o.y) and math.hypot(o.x - bx, o.y - by) > 3.0:
                    zone["receivers"] += 1
                    zone["marked"] += _nearest(s.players, o.x, o.y, True) <= MARKED
        if s.playmode.startswith("goal_r") and s.time - seen_goal > 20 and kicks:
            seen_goal = s.time
            shot = kicks[-1]
            shot_show = shows[shot[0]]
            shooter = [q for q in shot_show.players if q.side == "r" and q.unum == shot[1]][0]
            goalie = [q for q in shot_show.players if q.side == "l" and q.unum == 1][0]
            goal = {"time": s.time, "shot": (shot[2], shot[3]), "distance": math.hypot(shot[2] + 52.5, shot[3]),
                    "near_shot": _nearest(shot_show.players, shooter.x, shooter.y),
                    "goalie_out": goalie.x + 52.5}
            passes = [k for k in kicks[:-1] if k[1] != shot[1] and shot[0] - k[0] <= PASS_WINDOW]
            if passes:
                ps = passes[-1]
                receiver = [q for q in shows[ps[0]].players if q.side == "r" and q.unum == shot[1]][0]
                goal.update({"pass": (ps[2], ps[3]), "from_zone": in_cutback_zone(ps[2], ps[3]),
                             "near_pass": _nearest(shows[ps[0]].players, receiver.x, receiver.y),
                             "pass_to_shot": shot[0] - ps[0]})
            goals.append(goal)
    return goals, zone


def main(paths: list[str]) -> None:
    every: list[dict] = []
    for path in paths:
        goals, zone = read_game(path)
        every += goals
        n = max(zone["cycles"], 1)
        print(f"{Path(path).name}: {len(goals)} goals; ball deep and wide with HELIOS nearest {zone['cycles']} cycles,"
              f" one of ours within {LANE_NEAR} m of the lane point in {100 * zone['lane'] / n:.0f} %, goalie"
              f" {_median(zone['depth']):.1f} m out (median); receivers in front of our goal marked (within"
              f" {MARKED} m) in {100 * zone['marked'] / max(zone['receivers'], 1):.0f} %")
        for g in goals:
            how = (f"pass from ({g['pass'][0]:.1f}, {g['pass'][1]:.1f}) {g['pass_to_shot']} cycles before"
                   f" ({'cut-back zone' if g['from_zone'] else 'elsewhere'}), receiver's nearest {g['near_pass']:.1f} m"
                   if "pass" in g else "no pass")
            print(f"  goal at {g['time']}: shot from ({g['shot'][0]:.1f}, {g['shot'][1]:.1f}), {g['distance']:.1f} m;"
                  f" shooter's nearest {g['near_shot']:.1f} m; goalie {g['goalie_out']:.1f} m out; {how}")
    if not every:
        return
    with_pass = [g for g in every if "pass" in g]
    from_zone = [g for g in with_pass if g["from_zone"]]
    print(f"all {len(every)} goals: shot distance median {_median([g['distance'] for g in every]):.1f} m,"
          f" within 16 m {sum(g['distance'] <= 16 for g in every)}, from the middle (|y| <= 10)"
          f" {sum(abs(g['shot'][1]) <= 10 for g in every)}; after a pass from the cut-back zone {len(from_zone)}"
          f" (receiver's nearest median {_median([g['near_pass'] for g in from_zone]):.1f} m); at any last pass the"
          f" receiver's nearest median {_median([g['near_pass'] for g in with_pass]):.1f} m"
          f" ({sum(g['near_pass'] <= 3 for g in with_pass)} of {len(with_pass)} within 3 m), pass to shot"
          f" {_median([g['pass_to_shot'] for g in with_pass]):.0f} cycles; shooter's nearest at the shot"
          f" {_median([g['near_shot'] for g in every]):.1f} m; goalie out {_median([g['goalie_out'] for g in every]):.1f} m"
          f" ({sum(g['goalie_out'] > 3 for g in every)} more than 3 m)")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python benchmarks/diagnose_cutback.py RCG...")
    main(sys.argv[1:])
