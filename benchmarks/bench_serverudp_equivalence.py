"""Statistical equivalence of `soccerdecide soccer2d server` with rcssserver 19: HELIOS-base vs HELIOS-base.

The same pairing (`EQUIV_LEFT`: HELIOS-base, default, or our team with that policy, against
HELIOS-base) plays `EQUIV_GAMES` games (default 5) of `EQUIV_CYCLES` cycles (default 2000: two
halves of 1000) in each server, alternately, through `realgame.play_game` (synch mode, noise on,
`unshare --net`), game k with `player::random_seed=k`. Per game, from the logs: goals, kicks, tackles,
passes completed, ball out of bounds (kick-ins, corner kicks, goal kicks), offsides, free kicks,
fouls called (`foul_charge_l/r`), the left team's possession share, and the mean stamina of the 22 players at half time. Each measure's
per-game values in the two servers are compared with a two-sample Mann-Whitney U test (scipy); with
a handful of games a test only finds large differences, which the section says. Each game's
measures are appended (and flushed) to `games.jsonl` in the run's directory as it ends, so a run
cut short keeps the games it played; `EQUIV_FROM=.../games.jsonl` (with the run's `EQUIV_CYCLES`)
rebuilds the section from such a file, its complete pairs of games, without playing (with
`EQUIV_UNPAIRED=1`, every game of each server: a run cut short whose real games are an earlier run's).
`EQUIV_REAL_FROM=.../games.jsonl` takes the real server's games from such a file (the same
`EQUIV_CYCLES` and seeds; the real server does not change with our fixes) and plays only ours,
which halves the run; the section says so.
"""

from __future__ import annotations

import json
import os
import statistics
import tempfile
from pathlib import Path

GAMES = int(os.environ.get("EQUIV_GAMES", "5"))
LEFT = os.environ.get("EQUIV_LEFT", "helios")  # helios, or a policy of our team (base, scheme, model:PATH)
CYCLES = int(os.environ.get("EQUIV_CYCLES", "2000"))
MEASURES = ("goals", "kicks", "tackles", "passes", "outs", "offsides", "fouls", "free kicks",
            "possession (left)", "stamina at half time")


def measures(game, half: int) -> dict[str, float]:
    """The per-game measures of one played game (its logs)."""
    from soccerdecide.soccer2d.server.logs.rcg import read_rcg

    log = read_rcg(game.rcg)
    modes = [m for _, m in log.playmodes]
    st = game.stats
    at_half = [s for s in log.shows if s.time <= half][-1]
    return {
        "goals": float(sum(st.score)),
        "kicks": float(st.left.kicks + st.right.kicks),
        "tackles": float(st.left.body_commands_all["tackle"] + st.right.body_commands_all["tackle"]),
        "passes": float(st.left.passes + st.right.passes),
        "outs": float(sum(m.startswith(("kick_in_", "corner_kick_", "goal_kick_")) for m in modes)),
        "offsides": float(sum(m.startswith("offside_") for m in modes)),
        "fouls": float(sum(m.startswith("foul_charge_") for m in modes)),
        "free kicks": float(sum(m.startswith("free_kick_") for m in modes)),
        "possession (left)": float(st.possession_share[0]),
        "stamina at half time": statistics.fmean(p.stamina for p in at_half.players),
    }


def from_saved(path: Path, *, unpaired: bool = False) -> str:
    """The section from a saved `games.jsonl` (`EQUIV_FROM`): the complete pairs of games it holds,
    or (`unpaired`, `EQUIV_UNPAIRED=1`: a run cut short, its real games taken from an earlier one)
    every game of each server, the two samples of different sizes."""
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    names = list(dict.fromkeys(r["server"] for r in rows))
    paired = sorted({r["game"] for r in rows if all(any(x["game"] == r["game"] and x["server"] == n for x in rows)
                                                    for n in names)})
    games = {n: sorted({r["game"] for r in rows if r["server"] == n}) if unpaired else paired for n in names}
    values = {n: {m: [r[m] for g in games[n] for r in rows if r["server"] == n and r["game"] == g] for m in MEASURES}
              for n in names}
    scores = {n: [r["score"] for g in games[n] for r in rows if r["server"] == n and r["game"] == g] for n in names}
    counts = [len(games[n]) for n in names]
    return section(names, values, scores, counts[0] if counts[0] == counts[1] else tuple(counts),
                   f"Rebuilt from `{path.name}` (`EQUIV_FROM`{', `EQUIV_UNPAIRED=1`' if unpaired else ''}).")


def p_value(p: float) -> str:
    """Two decimals, or one significant digit below 0.01 (so that a small p is not printed as 0.00)."""
    return f"{p:.2f}" if p >= 0.01 else f"{p:.1g}"


def section(names: list[str], values: dict, scores: dict, games: int | tuple[int, int], note: str) -> str:
    """The Markdown section: per measure the means, each game's value and the Mann-Whitney p-value
    (`games`: per server, or the two servers' counts when they differ)."""
    from scipy.stats import mannwhitneyu

    n_a, n_b = games if isinstance(games, tuple) else (games, games)
    played = (f"{n_a} games of {CYCLES} cycles in each server" if n_a == n_b else
              f"{n_a} games of {CYCLES} cycles in {names[0]} and {n_b} in {names[1]}")

    rows = []
    for m in MEASURES:
        a, b = values[names[0]][m], values[names[1]][m]
        p = mannwhitneyu(a, b, alternative="two-sided").pvalue if a != b else 1.0
        fmt = (lambda v: f"{v:.2f}") if m == "possession (left)" else (lambda v: f"{v:.1f}")
        rows.append(f"| {m} | {fmt(statistics.fmean(a))} ({', '.join(fmt(v) for v in a)}) | "
                    f"{fmt(statistics.fmean(b))} ({', '.join(fmt(v) for v in b)}) | {p_value(p)} |")
    return "\n".join([
        "## The embedded simulator as a UDP server: statistical equivalence with rcssserver 19 (issue 24)",
        "",
        f"{'HELIOS-base' if LEFT == 'helios' else f'our `{LEFT}` team'} vs HELIOS-base, {played} (game k with "
        "`player::random_seed=k`, synch mode, noise on, `realgame.play_game` in `unshare --net`), played "
        "alternately. Per game, from the logs: mean (each game); two-sided Mann-Whitney U p-value of the "
        "per-game values.",
        "",
        f"| per game | {names[0]} | {names[1]} | p |",
        "|---|---|---|---:|",
        *rows,
        "",
        f"Scores: {names[0]} {' '.join(scores[names[0]])}; {names[1]} {' '.join(scores[names[1]])}. "
        f"With {n_a} + {n_b} games a two-sample test can only reject large differences (the smallest "
        f"p-value Mann-Whitney can give with {n_a} + {n_b} values is "
        f"{p_value(mannwhitneyu(list(range(n_a)), list(range(n_a, n_a + n_b))).pvalue)}). "
        "The heterogeneous player types are the same in both servers (ours draws them with rcssserver's "
        f"generator from the same `player::random_seed`). {note}",
    ])


def main() -> str:
    if os.environ.get("EQUIV_FROM"):
        return from_saved(Path(os.environ["EQUIV_FROM"]), unpaired=os.environ.get("EQUIV_UNPAIRED") == "1")
    from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, ours, play_game
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    out = Path(tempfile.mkdtemp(prefix="serverudp-equivalence-"))
    print(f"  per-game measures: {out / 'games.jsonl'}", flush=True)
    load_before = os.getloadavg()[0]
    real = find_stack()
    stacks = {"rcssserver 19": real, "soccerdecide soccer2d server": embedded_stack(real, out)}
    values: dict[str, dict[str, list[float]]] = {name: {m: [] for m in MEASURES} for name in stacks}
    scores: dict[str, list[str]] = {name: [] for name in stacks}
    saved: dict[int, dict] = {}
    if os.environ.get("EQUIV_REAL_FROM"):
        rows = [json.loads(line) for line in Path(os.environ["EQUIV_REAL_FROM"]).read_text().splitlines() if line]
        saved = {r["game"]: r for r in rows if r["server"] == "rcssserver 19"}
        missing = [k for k in range(GAMES) if k not in saved]
        if missing:
            raise SystemExit(f"EQUIV_REAL_FROM: no rcssserver 19 game {missing[0]} in {os.environ['EQUIV_REAL_FROM']}")
    for k in range(GAMES):
        for name, stack in stacks.items():
            if stack is real and saved:
                row = {m: saved[k][m] for m in MEASURES}
                scores[name].append(saved[k]["score"])
                for m, v in row.items():
                    values[name][m].append(v)
                with (out / "games.jsonl").open("a") as f:
                    f.write(json.dumps({"server": name, "game": k, "score": saved[k]["score"], **row}) + "\n")
                continue
            left = helios("HELIOS_A") if LEFT == "helios" else ours(LEFT)
            game = play_game(left, helios("HELIOS_B"), out_dir=out / f"{k}",
                             name="real" if stack is real else "ours", stack=stack,
                             options=ServerOptions(cycles=CYCLES, player_seed=k))
            print(f"  {name} game {k}: {game.summary()}", flush=True)
            scores[name].append(f"{game.score[0]}-{game.score[1]}")
            row = measures(game, CYCLES // 2)
            for m, v in row.items():
                values[name][m].append(v)
            with (out / "games.jsonl").open("a") as f:
                f.write(json.dumps({"server": name, "game": k, "score": scores[name][-1], **row}) + "\n")
                f.flush()
    note = (f"Load average (1 min) {load_before:.1f} before and {os.getloadavg()[0]:.1f} after the run, "
            f"on {os.cpu_count()} cores.")
    if saved:
        note += (f" The rcssserver 19 games are those of an earlier run of this benchmark (`EQUIV_REAL_FROM="
                 f"{Path(os.environ['EQUIV_REAL_FROM']).name}`: same seeds, cycles and binaries); only ours were played now.")
    return section(list(stacks), values, scores, GAMES, note)
