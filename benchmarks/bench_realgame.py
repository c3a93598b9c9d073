"""Strength on the real rcssserver 19: our teams against HELIOS-base, full games in synch mode.

For each configuration N full games (`REALGAME_GAMES` for base, default 5, the others 3;
`REALGAME_CYCLES`, default 6000)
on the shared stack (`soccer2d.team.rcss.realgame.play_game`, private network namespace): goals for and
against per game with a 95 % t-interval, possession share, shots, passes completed, turn share and
CPU per cycle of each side. HELIOS vs HELIOS is the reference, and its games are also the teacher of
seed B's loop with a real team: their situations labelled `--by observed` (what the HELIOS player
did next), a C4.5 tree and FRBCS rules learned from the 35 attributes, and the tree played as the
`model:PATH` team against HELIOS and against our `base`. Games run one at a time (the machine has
two cores; a game of two teams already uses both). `REALGAME_CLUSTER=tcp://HOST:PORT` plays each
configuration's games side by side on a Dask cluster instead (`soccerdecide.cluster`; every worker
machine needs the shared real stack and root for `unshare`, docs/cluster.md), the same games in the
same order.

A game in which our clients lost the server (our players stop after 2 s without a message, as the
issue asks; under heavy load that once happened mid-game and ended 0-22) is dropped from the
statistics and named in its row's scores column (`RealGame.lost_server`).

`REALGAME_ONLY=base` re-measures only base vs HELIOS (`REALGAME_GAMES` games) and keeps the other
rows of the last full run (benchmarks/results/realgame.md), saying when each was measured: the full
run takes about 15 games, an hour and a half on this machine. `REALGAME_ONLY=KIND` does the same for
another of our team kinds (`formation`, the base team with HELIOS-base's formations; `cutback`, the base
team with a cut-back guard and a goalie who keeps his line; `scheme`, ...):
its row replaced, or added under the base row. `REALGAME_SEED=N` gives game k the
heterogeneous player types of seed N + k (the server's own noise is clock-seeded), so that two versions of
a team meet the same players. `REALGAME_PAIRED=OTHER` (with `REALGAME_ONLY=KIND`) plays KIND's game k and
then OTHER's game k on the same seed, alternating, and notes OTHER's games beside KIND's row with the
paired goal differences (a paired t-test and a sign test over the pairs both played to the end).
`REALGAME_COACH=1` gives our team its online coach (`rcss/coach.py`: the types by role before the
kick-off) and `REALGAME_HELIOS_COACH=1` HELIOS-base its `sample_coach` (which `start-helios.sh` does not
start); the row says so (`base + coach vs HELIOS + coach`).
"""

from __future__ import annotations

import math
import os
import re
import statistics
import tempfile
from collections import Counter
from pathlib import Path

GAMES = int(os.environ.get("REALGAME_GAMES", "5"))  # base vs HELIOS; the other teams play min(3, GAMES)
OTHER = min(3, GAMES)
CYCLES = int(os.environ.get("REALGAME_CYCLES", "6000"))
OUT = Path(os.environ.get("REALGAME_OUT", "") or tempfile.mkdtemp(prefix="realgame-bench-"))
CLUSTER = os.environ.get("REALGAME_CLUSTER", "")  # tcp://HOST:PORT or local:N: the games on a Dask cluster
# game k's heterogeneous player types from seed REALGAME_SEED + k (the server's own noise is clock-seeded),
# so that two versions of a team meet the same players; unset: the server's choice
SEED = os.environ.get("REALGAME_SEED", "")
OUR_COACH = os.environ.get("REALGAME_COACH", "") == "1"  # our online coach (types by role)
HELIOS_COACH = os.environ.get("REALGAME_HELIOS_COACH", "") == "1"  # HELIOS-base's sample_coach
# with REALGAME_ONLY=KIND: KIND's game k and then this team kind's game k on the same seed, alternating (a
# paired control played in the same hour); KIND's row is written, the control's games in a note with the
# paired goal differences
PAIRED = os.environ.get("REALGAME_PAIRED", "")


def _ci(values: list[float]) -> str:
    from scipy import stats

    m = statistics.fmean(values)
    if len(values) < 2:
        return f"{m:.2f}"
    half = stats.t.ppf(0.975, len(values) - 1) * statistics.stdev(values) / math.sqrt(len(values))
    return f"{m:.2f} ± {half:.2f}"


def _game(label: str, left, right, k: int, out: Path, cycles: int, seed: int | None = None):
    """Game k of a configuration (a task: locally, or on a cluster worker)."""
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, play_game

    return play_game(left, right, out_dir=out / label, name=f"{label}-{k}",
                     options=ServerOptions(cycles=cycles, player_seed=seed))


def _games(label: str, left, right, n: int) -> list:
    """n games, one at a time here, or side by side on the active cluster (REALGAME_CLUSTER)."""
    from soccerdecide.parallel import ordered_map

    games = []
    tasks = [(_game, (label, left, right, k, OUT, CYCLES, int(SEED) + k if SEED else None)) for k in range(n)]
    for k, game in enumerate(ordered_map(1, tasks)):
        lost = game.lost_server()
        print(f"  {label} {k}: {game.summary()}" + (f"  DROPPED: {lost}" if lost else ""), flush=True)
        games.append(game)
    return games


def _label(kind: str) -> str:
    """The games' folder and name: `base-helios`, `base-coach-helios-coach`, ..."""
    return f"{kind.replace(':', '_')}{'-coach' if OUR_COACH else ''}-helios{'-coach' if HELIOS_COACH else ''}"


def _paired_games(kind: str, other: str, n: int) -> tuple[list, list]:
    """Game k of `kind`, then game k of `other` on the same player seed, for k < n (one at a time)."""
    from soccerdecide.soccer2d.team.rcss.realgame import helios, ours

    first, second = [], []
    for k in range(n):
        seed = int(SEED) + k if SEED else None
        for team, out in ((kind, first), (other, second)):
            label = _label(team)
            game = _game(label, ours(team, coach=OUR_COACH), helios(coach=HELIOS_COACH), k, OUT, CYCLES, seed)
            lost = game.lost_server()
            print(f"  {label} {k}: {game.summary()}" + (f"  DROPPED: {lost}" if lost else ""), flush=True)
            out.append(game)
    return first, second


def _paired_note(kind: str, other: str, games: list, control: list) -> str:
    """The control's scores and the paired goal differences (kind - other) over the pairs both valid."""
    from scipy import stats

    diffs = [(a.score[0] - a.score[1]) - (b.score[0] - b.score[1]) for a, b in zip(games, control, strict=True)
             if not a.lost_server() and not b.lost_server()]
    scores = " ".join(f"{g.score[0]}-{g.score[1]}" + (" (dropped)" if g.lost_server() else "") for g in control)
    note = f"Paired control: {other} vs HELIOS on the same seeds, played alternately with {kind}: {scores}; "
    if not diffs:
        return note + "no pair with both games valid."
    up, down = sum(d > 0 for d in diffs), sum(d < 0 for d in diffs)
    sign_p = stats.binomtest(up, up + down, 0.5).pvalue if up + down else 1.0
    if len(diffs) > 1 and statistics.stdev(diffs) > 0:
        t = stats.ttest_1samp([float(d) for d in diffs], 0.0)
        ttxt = f"paired t = {t.statistic:.2f}, p = {t.pvalue:.2f}"
    else:
        ttxt = "paired t undefined (fewer than two pairs or no spread)"
    return (note + f"goal differences {kind} - {other} " + ", ".join(f"{d:+d}" for d in diffs)
            + f" (mean {statistics.fmean(diffs):+.2f}; {ttxt}; sign test {up} up, {down} down, p = {sign_p:.3f}).")


def _valid(games: list) -> tuple[list, list[str]]:
    """The games our clients played to the end, and one note per dropped game (`RealGame.lost_server`:
    our players stopped when the server went silent, so the score says nothing about strength)."""
    valid, notes = [], []
    for k, g in enumerate(games):
        lost = g.lost_server()
        if lost:
            notes.append(f"game {k} ({g.score[0]}-{g.score[1]}) dropped: {lost}")
        else:
            valid.append(g)
    return valid, notes


def _row(label: str, games: list, side: str = "l") -> str:
    """The table row of a configuration: the statistics over its valid games; dropped games are named
    in the scores column (and a configuration without a valid game says so)."""
    games, notes = _valid(games)
    dropped = f" ({'; '.join(notes)})" if notes else ""
    if not games:
        return f"| {label} | 0 | no valid game{dropped} |" + " |" * 9
    other = "r" if side == "l" else "l"
    gf = [g.score[0 if side == "l" else 1] for g in games]
    ga = [g.score[1 if side == "l" else 0] for g in games]
    diff = [a - b for a, b in zip(gf, ga, strict=True)]
    poss = statistics.fmean(g.stats.possession_share[0 if side == "l" else 1] for g in games)
    st = [g.stats.side(side) for g in games]
    so = [g.stats.side(other) for g in games]
    return (f"| {label} | {len(games)} | {' '.join(f'{a}-{b}' for a, b in zip(gf, ga, strict=True))}{dropped} | {_ci(gf)} | "
            f"{_ci(ga)} | {_ci(diff)} | {poss:.0%} | {statistics.fmean(s.shots for s in st):.1f} - "
            f"{statistics.fmean(s.shots for s in so):.1f} | {statistics.fmean(s.passes for s in st):.1f} - "
            f"{statistics.fmean(s.passes for s in so):.1f} | {statistics.fmean(s.turn_share for s in st):.0%} - "
            f"{statistics.fmean(s.turn_share for s in so):.0%} | "
            f"{statistics.median(g.cpu_per_cycle_ms(side) for g in games):.1f} - "
            f"{statistics.median(g.cpu_per_cycle_ms(other) for g in games):.1f} | "
            f"{statistics.median(g.wall_seconds for g in games):.0f} |")


def _learn(rcgs: list[Path]) -> tuple[list[str], dict[str, Path]]:
    """Label the HELIOS games `--by observed`, learn C4.5 and FRBCS with the CLI a user would use."""
    from soccerdecide.cli import main as cli
    from soccerdecide.soccer2d.labels.examples import read_examples
    from soccerdecide.soccer2d.team.actions import Action

    examples = OUT / "helios_observed.csv"
    assert cli(["soccer2d", "label", *map(str, rcgs), "--by", "observed", "-o", str(examples), "--overwrite"]) == 0
    models = {"c45": OUT / "helios_tree.json", "frbcs": OUT / "helios_rules.json"}
    assert cli(["train", "c45", str(examples), "-o", str(models["c45"]), "--domain", "soccer2d"]) == 0
    assert cli(["train", "frbcs", str(examples), "-o", str(models["frbcs"]), "--domain", "soccer2d"]) == 0
    ex = read_examples(examples)
    counts = Counter(Action(int(e.action)).name for e in ex)
    lines = [f"- {len(ex)} situations of {len(rcgs)} HELIOS vs HELIOS games labelled by what the player did next "
             f"(`soccerdecide soccer2d label ... --by observed`): "
             + ", ".join(f"{k} {v}" for k, v in counts.most_common(8))]
    lines.append(f"- models: `soccerdecide train c45 ... --domain soccer2d` ({_size(models['c45'])}), "
                 f"`soccerdecide train frbcs ...` ({_size(models['frbcs'])})")
    return lines, models


def _size(path: Path) -> str:
    """The model's size, as its learner counts it (tree nodes, rules)."""
    import json

    kind = json.loads(path.read_text()).get("kind")
    if kind == "c45":
        from soccerdecide.learn.c45.export import load_model

        return f"{load_model(path).tree_pruned_.size()} tree nodes"
    from soccerdecide.learn.fuzzy.export import load_model

    return f"{len(load_model(path).rules_.consequents)} rules"


def _one_row(kind: str = "base") -> str:
    """Play base (or another of our team kinds) vs HELIOS again; the previous section with that row
    replaced, or a new row under the base row for a kind the full run does not play (module docstring)."""
    import time

    from soccerdecide.soccer2d.team.rcss.realgame import helios, ours

    previous = (Path(__file__).resolve().parent / "results" / "realgame.md").read_text()
    body = previous.split("\n", 1)[1].rsplit("\n_Measured ", 1)
    old_date = body[1].split(" on ", 1)[0] if len(body) > 1 else "an earlier run"
    earlier = re.search(r"the other rows are from the full run of ([^.]+UTC)", body[0])
    if earlier:  # a re-measure of a re-measure: the other rows are still from that full run
        old_date = earlier.group(1)
    label = f"{kind}{' + coach' if OUR_COACH else ''} vs HELIOS{' + coach' if HELIOS_COACH else ''}"
    lines = []
    for ln in body[0].rstrip().split("\n"):
        if ln.startswith((f"Re-measured: the {label} row", f"Paired control: {PAIRED or '-'} vs HELIOS on the same "
                                                           f"seeds, played alternately with {kind}:")):
            continue  # the other rows' notes stay
        if not ln and lines and not lines[-1]:
            continue  # the blank line that followed it
        lines.append(ln)
    print(f"real games into {OUT}", flush=True)
    if PAIRED:
        games, control = _paired_games(kind, PAIRED, GAMES)
    else:
        games = _games(_label(kind), ours(kind, coach=OUR_COACH), helios(coach=HELIOS_COACH), GAMES)
    row = _row(label, games)
    now = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    if any(ln.startswith(f"| {label} |") for ln in lines):
        lines = [row if ln.startswith(f"| {label} |") else ln for ln in lines]
    else:  # a kind the full run does not play: its row under the base row
        lines.insert(next(k for k, ln in enumerate(lines) if ln.startswith("| base vs HELIOS |")) + 1, row)
    at = next(k for k, ln in enumerate(lines) if ln.startswith("| HELIOS vs HELIOS"))
    lines.insert(at + 1, "")
    seeds = (f" REALGAME_SEED={SEED}" if SEED else "") + (f" REALGAME_GAMES={GAMES}" if GAMES != 5 else "") \
        + (f" REALGAME_PAIRED={PAIRED}" if PAIRED else "") + (" REALGAME_COACH=1" if OUR_COACH else "") \
        + (" REALGAME_HELIOS_COACH=1" if HELIOS_COACH else "")
    lines.insert(at + 2, f"Re-measured: the {label} row at {now} (`REALGAME_ONLY={kind}{seeds} make bench "
                         f"ONLY=realgame`, logs in `{OUT}`); the other rows are from the full run of {old_date}"
                         + (" unless a note here says otherwise." if label != "base vs HELIOS" else "."))
    if PAIRED:
        lines.insert(at + 3, "")
        lines.insert(at + 4, _paired_note(kind, PAIRED, games, control))
    return "\n".join(lines)


def main() -> str:
    import contextlib

    from soccerdecide.cluster import use_cluster

    with use_cluster(CLUSTER) if CLUSTER else contextlib.nullcontext():
        return _main()


def _main() -> str:
    from soccerdecide.soccer2d.team.rcss.realgame import helios, ours

    only = os.environ.get("REALGAME_ONLY", "")
    if only:
        return _one_row(only)
    print(f"real games into {OUT}", flush=True)
    hh = _games("helios-helios", helios("HELIOS_A"), helios("HELIOS_B"), max(2, OTHER - 1))
    learn_lines, models = _learn([g.rcg for g in hh])
    rows = {}
    rows["base"] = _games("base-helios", ours("base"), helios(), GAMES)
    rows["scheme"] = _games("scheme-helios", ours("scheme"), helios(), OTHER)
    tree = f"model:{models['c45']}"
    rows["tree"] = _games("tree-helios", ours(tree, "tree"), helios(), OTHER)
    rules = f"model:{models['frbcs']}"
    rows["rules"] = _games("rules-helios", ours(rules, "rules"), helios(), max(1, OTHER - 2))
    vs_base = _games("tree-base", ours(tree, "tree"), ours("base"), max(1, OTHER - 2))
    header = ("| left team vs right team | games | scores | goals for | goals against | goal difference | "
              "possession | shots | passes completed | turn share | CPU ms/cycle | wall s |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|")
    table = [header,
             _row("base vs HELIOS", rows["base"]),
             _row("scheme vs HELIOS", rows["scheme"]),
             _row("model: HELIOS-taught tree vs HELIOS", rows["tree"]),
             _row("model: HELIOS-taught FRBCS vs HELIOS", rows["rules"]),
             _row("model: HELIOS-taught tree vs base", vs_base),
             _row("HELIOS vs HELIOS (reference)", hh)]
    return "\n".join([
        "## Real rcssserver 19: our teams against HELIOS-base",
        "",
        f"Full games of {CYCLES} cycles in synch mode on the shared stack (`shared/rcss2d/real`), each in its "
        "own private network namespace (`soccerdecide.soccer2d.team.rcss.realgame`); "
        f"{'side by side on the Dask cluster ' + CLUSTER if CLUSTER else 'one game at a time'}, the "
        "machine shared with other work. Goals per game as mean ± half-width of the 95 % t-interval; pairs "
        "are left - right (possession is the left team's share of the cycles either side had the ball; "
        "CPU is per simulation cycle for all 11 players of a side: our team is one Python process, HELIOS "
        "11 C++ processes).",
        "",
        *table,
        "",
        "Seed B's loop with the champion as the teacher:",
        "",
        *learn_lines,
        "",
        f"Logs: `{OUT}` (`REALGAME_OUT` keeps them elsewhere).",
    ])
