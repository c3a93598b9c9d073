"""The team's plan on our players' own worlds against the plan on the server's true world, read from
recorded real-server sessions (issue 18, thirteenth round).

    python benchmarks/diagnose_plan.py [--team KIND ...] SESSION.session.gz ...

Record the sessions with the server's fullstate on and our players ignoring it:
`soccerdecide soccer2d realgame --fullstate left --record --ignore-fullstate --player-seed 100`
(`TEAM-sessions/` beside the logs). For each team kind (default `base` and `wary`) it prints, over
the play_on decision cycles of all the sessions (`rcss.plan_replay.replay_plan`): how often the plan
on the player's own world agrees with the base plan on the true world about `defending` (and the
shares missed and wrongly claimed), `opp_control` and whether the player is the chaser, and the
opponents' first intercept cycle's bias (own - true, on the cycles nobody had the ball), per band of
the player's distance to the ball.

Not a benchmark (not run by `make bench`); docs/rcss2d.md ("The thirteenth round") has its output.
"""

from __future__ import annotations

import argparse

from soccerdecide.soccer2d.team.rcss.plan_replay import replay_plan, summarise

BANDS = (("all", 0.0, 1e9), ("< 10 m", 0.0, 10.0), ("10-25 m", 10.0, 25.0), ("> 25 m", 25.0, 1e9))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--team", action="append", default=None, help="team kind whose plan is replayed (repeatable)")
    ap.add_argument("sessions", nargs="+")
    args = ap.parse_args(argv)
    teams = args.team or ["base", "wary"]
    print("| team | ball at | cycles | defending agrees | missed | wrongly claimed | opp_control agrees | "
          "chaser agrees | opponents' first cycle, own - true |")
    print("|---|---|---|---|---|---|---|---|---|")
    for team in teams:
        rows = [r for path in args.sessions for r in replay_plan(path, team)]
        for band, lo, hi in BANDS:
            part = [r for r in rows if lo <= r.ball_dist < hi]
            if not part:
                continue
            s = summarise(part)
            print(f"| {team} | {band} | {int(s['cycles'])} | {s['defending_agree']:.1%} | {s['defending_missed']:.1%} | "
                  f"{s['defending_false']:.1%} | {s['opp_control_agree']:.1%} | {s['chaser_agree']:.1%} | "
                  f"{s['opp_first_bias']:+.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
