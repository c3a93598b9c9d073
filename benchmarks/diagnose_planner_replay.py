"""What the ball holder's planner saw when it made the kicks that lost the ball in our third (issue 18,
eleventh round): replays a recorded real-server game's sessions of our kickers and, at each lost kick,
prints the planner's choice and its world model's picture of the HELIOS player who then took the ball,
beside the truth from the .rcg.

    python benchmarks/diagnose_planner_replay.py RCG RCL SESSIONS_DIR [POLICY]

The game must have been played with `ours(POLICY, record=True)` (`soccer2d play --record DIR`). The
losses are `diagnose_turnovers.losses` (our third); each kicker's session is replayed through
`rcss.replay` (the same code path as in the game: the world model, the agent, the planner) with
`offence.Planner.choose` wrapped to keep, for the decision cycle before the kick, the chosen option,
its race margin in the planner's own world (`Planner.pass_kicks` with no lower bound, the target
nearest the option's), and the interceptor's estimated position and confidence counter (cycles since
seen, `rcss.world`). A replay gives the same decisions as the game when the recording is complete
(`replay.replay_commands(path) == recorded_sends(path)`, checked and printed per kicker).

Not a benchmark (not run by `make bench`); docs/rcss2d.md ("The eleventh round") has its output.
"""

from __future__ import annotations

import math
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.team.rcss import replay
from soccerdecide.soccer2d.team.teams import offence as O

sys.path.insert(0, str(Path(__file__).resolve().parent))
from diagnose_turnovers import losses  # noqa: E402


def _probe(rec_path: Path, times: set[int], policy: str) -> tuple[dict[int, dict], bool]:
    """Replay one session; the planner's picture at each decision time in `times`."""
    seen: dict[int, dict] = {}
    original = O.Planner.choose

    def choose(self: O.Planner) -> O.Option:
        opt = original(self)
        v = self.w.view
        if v.time in times:
            counts = v.cache.get("counts")
            info = {"kind": opt.kind, "tx": opt.tx, "ty": opt.ty, "speed": opt.speed,
                    "opps": {int(k) - 10: (float(v.pos[k, 0]), float(v.pos[k, 1]),
                                           int(counts[k]) if counts is not None else -1)
                             for k in range(11, 22)},
                    "ball": (self.ball.x, self.ball.y), "margin": math.nan}
            if opt.kind == "pass":
                kicks = self.pass_kicks(min_margin=-math.inf)
                if kicks:
                    tx, ty, margin, *_ = min(kicks, key=lambda k: math.hypot(k[0] - opt.tx, k[1] - opt.ty))
                    info["margin"] = margin
            seen[v.time] = info
        return opt

    O.Planner.choose = choose
    try:
        rec = replay.load_recording(rec_path)
        sent = replay.replay_commands(rec, policy)
        same = sent == rec.sent
    finally:
        O.Planner.choose = original
    return seen, same


def main(argv: list[str]) -> None:
    rcg, rcl, sessions = argv[0], argv[1], Path(argv[2])
    policy = argv[3] if len(argv) > 3 else "base"
    log = read_rcg(rcg)
    team = log.team_names[0]
    ls = [x for x in losses(rcg, rcl) if x.kind != "taken" and x.kick_time is not None]
    by_kicker: dict[int, list] = defaultdict(list)
    for x in ls:
        by_kicker[x.holder].append(x)
    rows = []
    for unum, items in sorted(by_kicker.items()):
        path = sessions / f"{team}_{unum}.session.gz"
        seen, same = _probe(path, {x.kick_time - 1 for x in items}, policy)
        print(f"#{unum}: {len(items)} lost kicks, replay gives the recorded sends: {same}", flush=True)
        for x in items:
            info = seen.get(x.kick_time - 1)
            if info is None:
                rows.append((x, None))
                continue
            rows.append((x, info))
    n_unknown = n_off = 0
    for x, info in sorted(rows, key=lambda r: r[0].time):
        if info is None:
            print(f"  t={x.time} #{x.holder} {x.kind}: no planner decision at {x.kick_time - 1}")
            continue
        true = log.show_at(x.kick_time - 1).player("r", x.interceptor)
        ex, ey, cnt = info["opps"].get(x.interceptor, (math.nan, math.nan, -1))
        err = math.hypot(ex - true.x, ey - true.y) if np.isfinite(ex) else math.nan
        n_unknown += not np.isfinite(ex)
        n_off += bool(np.isfinite(err) and err > 3.0)
        print(f"  t={x.time} #{x.holder} {x.kind} (planner: {info['kind']} to ({info['tx']:.1f},{info['ty']:.1f}) "
              f"own margin {info['margin']:.1f}; true-state margin {x.margin_true:.1f}) -> H#{x.interceptor}: "
              f"true ({true.x:.1f},{true.y:.1f}), planner's ({ex:.1f},{ey:.1f}) seen {cnt} cycles ago, "
              f"off {err:.1f} m")
    print(f"interceptor unknown to the planner: {n_unknown} of {len(rows)}; known but > 3 m off: {n_off}")


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit("usage: python benchmarks/diagnose_planner_replay.py RCG RCL SESSIONS_DIR [POLICY]")
    main(sys.argv[1:])
