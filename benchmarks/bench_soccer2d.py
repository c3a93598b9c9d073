"""Embedded 2D simulator: wall time of a full 6000-cycle 11 v 11 game between two `simple` teams.

Target (issue 9): <= 44 s per game including the teams' decisions (the real rcssserver with two
HELIOS-base teams needs ~44 s on this machine); issue 22: >= 10x faster than that (<= 4.4 s).
Measured with and without writing the .rcg + .rcl. Also one logged `base` vs `scheme` game (seed B's
experiment's kind of game, about 3x a simple game's CPU), in a fresh process.

Side by side (issue 22): with `BENCH_SOCCER2D_BASELINE=DIR` (a checkout of an earlier commit, e.g.
`git worktree add DIR COMMIT`), the logged `simple` games and three games of the other teams (`base`
and `scheme`: the experiment's kind of game) are played alternately by that checkout and this one, each in a fresh
process, and their CPU times compared; the logs' SHA-256 says whether both wrote the same bytes.

CPU times include the .rcg's writer process (`logs.child`: the show lines are formatted there, on the
second core), so the CPU column does not hide the work moved off the game's process; wall times show
what moving it buys. Side by side, seed B's Table 4 kind of games are also played without logs (as
the experiment plays them), and with `BENCH_SOCCER2D_MODEL=PATH` (a trained seed B C4.5 tree) the
tree's team against `base` and `scheme`: issue 19's full run is mostly these.

With `BENCH_SOCCER2D_REAL=1`, full 6000-cycle games of the real stack (rcssserver 19 in synch mode
with two HELIOS-base teams, `shared/rcss2d/real`, logs written, in a private network namespace) are
played in the same run, one before each of our logged games (`REAL_RUNS`), and their median wall time
set against our logged games' median (issue 22: the 10x target is against these games, not against a
figure from another day); the ~44 s figure is then replaced by the measured one.
"""

from __future__ import annotations

import hashlib
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUNS = 3
REAL_RUNS = 3  # real-stack games, one before each logged game of ours
TARGET_S = 44.0  # issue 9's figure for the real stack, when it is not measured in the same run


def cpu_seconds() -> float:
    """CPU of this process and of its waited-for children (the .rcg's writer process, `logs.child`)."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def one_game(seed: int, folder: Path | None) -> tuple[float, float, int, int, tuple[int, int]]:
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_teams

    left, right = make_teams("simple", "simple")
    rcg = folder / f"g{seed}.rcg" if folder else None
    rcl = folder / f"g{seed}.rcl" if folder else None
    started, cpu_started = time.perf_counter(), cpu_seconds()
    match = Match(left, right, seed=seed, rcg=rcg, rcl=rcl)
    result = match.run()
    wall, cpu = time.perf_counter() - started, cpu_seconds() - cpu_started
    return wall, cpu, result.steps, result.time, result.score


def logged_game(left: str, right: str, seed: int, folder: str, logged: bool = True) -> dict:
    """One game in this process: CPU (with the log writer's) and wall seconds, and what says it is the
    same game: the logs' SHA-256 (date fixed), or without logs the SHA-256 of the referee's decisions,
    the command counts, the score and the steps."""
    os.environ["SOURCE_DATE_EPOCH"] = "0"  # the result line's date: the same bytes in every run
    if left.startswith("model:") or right.startswith("model:"):
        import soccerdecide.engine.soccer2d  # noqa: F401  (registers the model:PATH team)
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_teams

    lt, rt = make_teams(left, right)
    rcg, rcl = (Path(folder) / "g.rcg", Path(folder) / "g.rcl") if logged else (None, None)
    started, cpu_started = time.perf_counter(), cpu_seconds()
    result = Match(lt, rt, seed=seed, rcg=rcg, rcl=rcl).run()
    wall, cpu = time.perf_counter() - started, cpu_seconds() - cpu_started
    if logged:
        digest = hashlib.sha256(rcg.read_bytes() + b"|" + rcl.read_bytes()).hexdigest()
    else:
        digest = hashlib.sha256(repr((result.referee_log, sorted(result.commands.total.items()),
                                      result.score, result.steps)).encode()).hexdigest()
    return {"cpu": cpu, "wall": wall, "sha": digest, "score": list(result.score)}


def _child(tree: Path, left: str, right: str, seed: int, logged: bool = True) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, PYTHONPATH=f"{tree / 'src'}{os.pathsep}{tree}")
        out = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--one", left, right, str(seed), tmp,
                              "logs" if logged else "nolog"],
                             env=env, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


SIDE_BY_SIDE = (("simple", "simple", 0), ("simple", "simple", 1), ("simple", "simple", 2), ("base", "scheme", 1),
                ("scheme", "base", 2), ("simple", "base", 3))
#: seed B's Table 4 kind of games, without logs (as the experiment plays them): the trained tree's team
#: (`BENCH_SOCCER2D_MODEL=PATH`, a `soccerdecide train c45 ... --domain soccer2d` model) when given
TABLE4_GAMES = (("base", "scheme", 1), ("scheme", "base", 2))


#: the seed-B experiment's kind of game (Table 4 is mostly these): its cost is set against a simple game's
BASE_GAME = ("base", "scheme", 1)


def side_by_side(baseline: Path, played: dict) -> list[str]:
    """The side-by-side table; every game's two results are also put in `played[(left, right, seed)]`."""
    here = Path(__file__).resolve().parent.parent
    rows, same = [], True
    for left, right, seed in SIDE_BY_SIDE:
        old = _child(baseline, left, right, seed)
        new = _child(here, left, right, seed)
        played[(left, right, seed)] = (old, new)
        same = same and old["sha"] == new["sha"]
        rows.append(f"| {left} vs {right}, seed {seed} | {old['cpu']:.1f} | {new['cpu']:.1f} | "
                    f"{old['cpu'] / new['cpu']:.2f}x | {'yes' if old['sha'] == new['sha'] else '**NO**'} |")
    label = os.environ.get("BENCH_SOCCER2D_BASELINE_LABEL", str(baseline))  # e.g. the baseline's commit
    games = list(TABLE4_GAMES)
    model = os.environ.get("BENCH_SOCCER2D_MODEL")
    if model:
        games += [(f"model:{model}", "base", 3), (f"model:{model}", "scheme", 4)]
    rows4, old_cpu, new_cpu = [], [], []
    for left, right, seed in games:
        old = _child(baseline, left, right, seed, logged=False)
        new = _child(here, left, right, seed, logged=False)
        same = same and old["sha"] == new["sha"]
        old_cpu.append(old["cpu"])
        new_cpu.append(new["cpu"])
        name = "tree" if left.startswith("model:") else left
        rows4.append(f"| {name} vs {right}, seed {seed} | {old['cpu']:.1f} | {new['cpu']:.1f} | "
                     f"{old['cpu'] / new['cpu']:.2f}x | {'yes' if old['sha'] == new['sha'] else '**NO**'} |")
    cut = 1.0 - sum(new_cpu) / sum(old_cpu)
    tree_note = (f" The tree is `{Path(model).name}` (`BENCH_SOCCER2D_MODEL`)." if model else
                 " (No tree game: set `BENCH_SOCCER2D_MODEL` to a trained seed B tree.)")
    return ["", f"Side by side, logged games, each in a fresh process, alternately (baseline: {label}; CPU "
            "includes the .rcg writer process's):", "",
            "| game | baseline CPU s | this tree CPU s | speed-up | same .rcg + .rcl bytes |",
            "|---|---:|---:|---:|---|", *rows, "",
            "Seed B's Table 4 kind of game, no logs (as the experiment plays them), side by side likewise "
            "(same game: the SHA-256 of the referee's decisions, command counts, score and steps):" + tree_note, "",
            "| game, no logs | baseline CPU s | this tree CPU s | speed-up | same game |",
            "|---|---:|---:|---:|---|", *rows4, "",
            f"CPU per no-log game, all {len(games)} together: **{100 * cut:.0f} %** less than the baseline's "
            "(issue 19's wish: -20 %).", "",
            f"Every game byte-identical to the baseline's: **{'yes' if same else 'NO'}**."]


def real_game(folder: Path) -> tuple[float, str]:
    """One full HELIOS-base vs HELIOS-base game on rcssserver 19 (synch mode, logs on): wall s, score."""
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, play_game

    game = play_game(helios("HELIOS_A"), helios("HELIOS_B"), out_dir=folder, name="real",
                     options=ServerOptions(cycles=6000))
    return game.wall_seconds, f"{game.score[0]}-{game.score[1]}"


def main() -> str:
    rows = []
    medians, cpu_medians = {}, {}
    real: list[tuple[float, str]] = []
    with_real = os.environ.get("BENCH_SOCCER2D_REAL", "") not in ("", "0")
    with tempfile.TemporaryDirectory() as tmp:
        for label, folder in (("no logs", None), ("with .rcg + .rcl", Path(tmp))):
            walls, cpus, steps, scores = [], [], [], []
            for seed in range(RUNS):
                if with_real and folder is not None and seed < REAL_RUNS:  # interleaved with ours
                    real.append(real_game(Path(tmp) / f"real{seed}"))
                wall, cpu, n_steps, t, score = one_game(seed, folder)
                assert t == 6000
                walls.append(wall)
                cpus.append(cpu)
                steps.append(n_steps)
                scores.append(f"{score[0]}-{score[1]}")
            med = statistics.median(walls)
            medians[label] = med
            cpu_medians[label] = statistics.median(cpus)
            rate = statistics.median(s / w for s, w in zip(steps, walls, strict=True))
            rows.append(f"| {label} | {med:.1f} | {min(walls):.1f} | {max(walls):.1f} | "
                        f"{cpu_medians[label]:.1f} | {rate:.0f} | {', '.join(scores)} |")
    worst = max(medians.values())
    logged = medians["with .rcg + .rcl"]  # issue 22's 10x is for a game with its logs written
    load = os.getloadavg()[0]
    ratio = cpu_medians["with .rcg + .rcl"] / cpu_medians["no logs"]
    baseline = os.environ.get("BENCH_SOCCER2D_BASELINE")
    played: dict = {}
    extra = side_by_side(Path(baseline), played) if baseline else []
    if BASE_GAME in played:
        old, new = played[BASE_GAME]
        base_line = (f"baseline {old['cpu']:.1f} s CPU, this tree **{new['cpu']:.1f} s** "
                     f"(**{old['cpu'] / new['cpu']:.2f}x** faster, same bytes: {'yes' if old['sha'] == new['sha'] else 'NO'})")
    else:
        new = _child(Path(__file__).resolve().parent.parent, *BASE_GAME)
        base_line = f"**{new['cpu']:.1f} s** CPU"
    simple_cpu = cpu_medians["with .rcg + .rcl"]
    extra = ["", f"A logged `{BASE_GAME[0]}` vs `{BASE_GAME[1]}` game (seed {BASE_GAME[2]}, 6000 cycles, the kind of game "
             f"of seed B's experiment, in a fresh process): {base_line}; {new['cpu'] / simple_cpu:.1f}x the CPU of a "
             f"logged simple game here.", *extra]
    reference, reference_text = TARGET_S, "~44 s here (issue 9's figure, not measured in this run)"
    if real:
        real_wall = statistics.median(w for w, _ in real)
        ours = medians["with .rcg + .rcl"]
        reference, reference_text = real_wall, f"{real_wall:.1f} s, measured in this run"
        extra = ["", f"Same run, the real stack: {len(real)} full games of rcssserver 19 with two HELIOS-base teams "
                 f"in synch mode, logs written (`realgame.play_game`, `unshare --net`), one before each of our "
                 f"logged games: {', '.join(f'{w:.1f} s ({sc})' for w, sc in real)}, median **{real_wall:.1f} s** "
                 f"wall; our logged game's median {ours:.1f} s: **{real_wall / ours:.1f}x** faster (issue 22's "
                 f"target 10x: **{'met' if real_wall / ours >= 10 else 'NOT met'}**).", *extra]
    return "\n".join([
        "## soccer2d: full game in the embedded simulator",
        "",
        f"Full 6000-cycle games, `simple` vs `simple`, seeds 0..{RUNS - 1}, noise on, {RUNS} runs each; "
        f"wall time includes the 22 agents' decisions. Medians; load average (1 min) {load:.1f} at the end "
        "(2 cores; above ~1 other work was running).",
        "",
        "| logging | median wall s / game | min s | max s | median CPU s | steps/s (median) | scores |",
        "|---|---:|---:|---:|---:|---:|---|",
        *rows,
        "",
        f"Writing the logs costs x{ratio:.2f} in CPU time (CPU time is less disturbed by the other "
        "processes than wall time; a step is one server cycle, including the before-kick-off and "
        f"stopped-clock cycles). Target: no slower than the real rcssserver with two HELIOS-base teams "
        f"({reference_text}): **{'met' if worst <= reference else 'NOT met'}** ({worst:.1f} s, "
        f"{reference / worst:.1f}x faster); issue 22's 10x for a game with logs written (<= {reference / 10:.1f} s): "
        f"**{'met' if logged <= reference / 10 else 'NOT met'}** ({logged:.1f} s).",
        *extra,
    ])


if __name__ == "__main__":
    if sys.argv[1:2] == ["--one"]:
        print(json.dumps(logged_game(sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5],
                                     sys.argv[6:7] != ["nolog"])))
    else:
        print(main())
