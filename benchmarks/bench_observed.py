"""The observed labeller (issue 11, way (c)) against known decisions, and its speed.

Three full seeded games (6000 cycles) of the scheme team (left) against the base team (right), two
at a time, every ball-holder decision of both teams recorded with the action really executed after
the actions' fallbacks (`observed_check.DecisionRecorder`; the base team chooses among SHOOT,
CLEAR_BALL, FORWARD_PASS and DRIBBLE, and plays in the mirrored frame). Each log is labelled by `label_observed` with its .rcl and
again without it (kick counters only); the confusion matrix of the chosen action against the
observed label is printed, with the agreement overall, per action and for groups (every pass one
group; dribble and outplay one group). Speed: seconds to label all situations of a full game (the
log read and the 35 attributes per situation timed apart), median of the three games.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from functools import partial

SEEDS = (1, 2, 3)
CYCLES = 6000
PASSES = ("DIRECT_PASS_ATTACK", "THROUGH_PASS", "LEADING_PASS", "DIRECT_PASS_BUILDUP", "BACK_PASS",
          "FORWARD_PASS", "CROSS", "SWITCH_WING")
GROUPS = {"pass": PASSES, "dribble": ("DRIBBLE", "OUTPLAY_OPPONENT")}


def _measure(rcg: str, truth, with_rcl: bool):
    from soccerdecide.soccer2d.labels.observed import ObservedStats, label_observed
    from soccerdecide.soccer2d.labels.observed_check import agreement
    from soccerdecide.soccer2d.labels.replay import Replay

    t0 = time.perf_counter()
    replay = Replay.open(rcg, find_rcl=with_rcl)
    t1 = time.perf_counter()
    situations = list(replay.situations())
    t2 = time.perf_counter()
    stats = ObservedStats()
    label_observed(replay, situations, stats=stats)
    t3 = time.perf_counter()
    per_side = {side: agreement(replay, truth, (side,)) for side in ("l", "r")}
    return agreement(replay, truth), stats, (t1 - t0, t2 - t1, t3 - t2), len(replay.frames), per_side


def _section(title: str, results) -> list[str]:
    from soccerdecide.soccer2d.labels.observed_check import Agreement

    total, teams = Agreement(), {"l": Agreement(), "r": Agreement()}
    for a, _, _, _, per_side in results:
        total.add(a)
        for side, part in per_side.items():
            teams[side].add(part)
    n_skip = total.total() - total.labelled()
    lines = [f"### {title}", "",
             f"{total.total()} decisions of both teams, {total.labelled()} labelled, {n_skip} skipped. "
             f"Agreement on the labelled: **{total.overall():.3f}** overall; "
             f"{total.grouped(GROUPS):.3f} with the passes as one group and dribble + outplay as another. "
             f"SHOOT: recall {total.recall('SHOOT'):.2f}, precision {total.precision('SHOOT'):.2f}. "
             f"Scheme team (left): {teams['l'].overall():.3f} on {teams['l'].labelled()} labelled; base team "
             f"(right, mirrored frame): {teams['r'].overall():.3f} on {teams['r'].labelled()}.", "",
             total.table(), ""]
    return lines


def main() -> str:
    from soccerdecide.soccer2d.labels.observed_check import play_recorded

    with tempfile.TemporaryDirectory() as tmp:
        with ProcessPoolExecutor(max_workers=2) as pool:
            games = list(pool.map(partial(play_recorded, cycles=CYCLES, folder=tmp), SEEDS))
        with_rcl = [_measure(str(rcg), rec.executed, True) for rcg, rec in games]
        without = [_measure(str(rcg), rec.executed, False) for rcg, rec in games]
    n_chosen = sum(len(rec.chosen) for _, rec in games)
    n_fell = sum(1 for _, rec in games for k, a in rec.chosen.items() if rec.executed.get(k) != a)
    label_s = statistics.median(r[2][2] for r in with_rcl)
    read_s = statistics.median(r[2][0] for r in with_rcl)
    attr_s = statistics.median(r[2][1] for r in with_rcl)
    frames = statistics.median(r[3] for r in with_rcl)
    out = ["## Observed labeller (what the player did next) against the teams' recorded decisions", "",
           f"Seeds {', '.join(map(str, SEEDS))}, {CYCLES} cycles each, scheme (left) against base (right), "
           "the decisions of both recorded. Rows: the action the team executed (the chosen one after the "
           f"actions' own fallbacks: {n_fell} of {n_chosen} decisions fell back, mostly the base team's "
           "FORWARD_PASS with nobody to pass to, which dribbles); columns: the observed label.", ""]
    out += _section("With the .rcl (intended kicks)", with_rcl)
    out += _section("Without the .rcl (kick counters only)", without)
    st = with_rcl[0][1]
    out += ["### Speed", "",
            f"A full game ({frames:.0f} frames): reading the log {read_s:.2f} s, world model + 35 attributes of "
            f"every situation {attr_s:.2f} s, **observed labelling {label_s:.2f} s** (median of "
            f"{len(SEEDS)} games).", "",
            "Summary of the first game's labelling (both teams):", "", "```", *st.lines(), "```", ""]
    return "\n".join(out)


if __name__ == "__main__":
    print(main())
