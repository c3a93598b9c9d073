"""How our left team lost the ball to HELIOS-base, read from real-server game logs (issue 18, tenth round).

    python benchmarks/diagnose_possession.py RCG...

Per game, with our team on the left (as `bench_realgame` plays it): the score, possession share, shots
and passes completed each side (`soccer2d.team.rcss.gamestats.game_stats`), our turnovers (the ball
went from one of ours' kickable area to an opponent's, `game_stats`'s holder rule) and, for each of
those, where the ball was when the opponent took it:

* in our half (x < 0);
* how far from where our last holder last had it: under 2 m (taken off the holder: a tackle or a steal
  while he shielded or dribbled), 2-8 m (a dribble's push or a short pass), over 8 m (a pass or clear
  an opponent reached first);
* the third of our last touch: our third (x < -17.5), midfield, their third.

The holder in each show is `game_stats`'s (`gamestats.ball_holder`).
Not a benchmark (not run by `make bench`); docs/rcss2d.md ("The tenth round") has its output.
"""

from __future__ import annotations

import math
import sys
from collections import Counter
from pathlib import Path

from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.team.rcss.gamestats import _kickable_areas, ball_holder, game_stats

THIRD = 52.5 / 3.0


def losses(log) -> dict[str, Counter]:
    """Our (left) turnovers by distance from our last touch, by its third, and the ones in our half."""
    areas = _kickable_areas(log)
    last, last_xy = None, (0.0, 0.0)
    out = {"distance": Counter(), "third": Counter(), "half": Counter()}
    for show in log.shows:
        if show.playmode != "play_on":
            last = None
            continue
        holder = ball_holder(show, areas)
        if holder is None:
            continue
        bx, by = show.ball[0], show.ball[1]
        if last is not None and last[0] == "l" and holder[0] != "l":
            d = math.hypot(bx - last_xy[0], by - last_xy[1])
            out["distance"]["under 2 m" if d < 2.0 else "2-8 m" if d < 8.0 else "over 8 m"] += 1
            x0 = last_xy[0]
            out["third"]["ours" if x0 < -THIRD else "midfield" if x0 < THIRD else "theirs"] += 1
            out["half"]["ours" if bx < 0.0 else "theirs"] += 1
        last, last_xy = holder, (bx, by)
    return out


def main(paths: list[str]) -> None:
    for path in paths:
        log = read_rcg(path)
        s = game_stats(log)
        lo = losses(log)
        print(f"{Path(path).name}: {s.score[0]}-{s.score[1]}, possession {s.possession_share[0]:.0%}, shots "
              f"{s.left.shots}-{s.right.shots}, passes {s.left.passes}-{s.right.passes}, our turnovers "
              f"{s.left.turnovers} ({lo['half']['ours']} in our half); by distance from our last touch "
              f"{dict(lo['distance'])}; by its third {dict(lo['third'])}", flush=True)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python benchmarks/diagnose_possession.py RCG...")
    main(sys.argv[1:])
