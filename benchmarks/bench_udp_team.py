"""Our UDP team's CPU on the real rcssserver 19, this tree beside a baseline commit (issue 19).

1. **Record**: one game of `base` vs HELIOS-base (`UDP_RECORD_CYCLES`, default 1000 cycles, synch mode,
   `realgame.play_game` in a private network namespace) with every message each of our 11 players
   received and sent (`ours(record=True)`); or the sessions in `UDP_SESSIONS=DIR` when given.
2. **Replay** (`soccerdecide.soccer2d.team.rcss.replay`): each tree replays all 11 sessions offline in a
   fresh process (parsing, world model, decisions, commands; no sockets), `UDP_REPLAY_RUNS` times
   (default 3), alternately; median CPU per decision cycle, and whether every session gave exactly the
   recorded sends (byte-identical commands).
3. **Full games**: `UDP_FULL_GAMES` (default 1) full 6000-cycle games of `base` vs HELIOS-base per tree,
   alternately: wall seconds and our process's CPU per simulation cycle (`wait4`).

The baseline is `git archive UDP_BASELINE` (default 668fb18, main before this work) with this tree's
replay harness copied in (it uses only the player API both trees have).
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
BASELINE = os.environ.get("UDP_BASELINE", "668fb18")
RECORD_CYCLES = int(os.environ.get("UDP_RECORD_CYCLES", "1000"))
REPLAY_RUNS = int(os.environ.get("UDP_REPLAY_RUNS", "3"))
FULL_GAMES = int(os.environ.get("UDP_FULL_GAMES", "1"))
SESSIONS = os.environ.get("UDP_SESSIONS")
REPLAY_MODULE = "soccerdecide/soccer2d/team/rcss/replay.py"


def _baseline_tree(work: Path) -> Path:
    tree = work / "baseline"
    tree.mkdir()
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", BASELINE], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
    shutil.copy(ROOT / "src" / REPLAY_MODULE, tree / "src" / REPLAY_MODULE)
    return tree


def _env(tree: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(tree / "src")
    return env


def _replay(tree: Path, sessions: Path) -> dict:
    out = subprocess.run([sys.executable, "-m", "soccerdecide.soccer2d.team.rcss.replay", str(sessions)],
                         env=_env(tree), check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _game(tree: Path, out: Path, cycles: int, record: bool) -> dict:
    code = (
        "import json, sys\n"
        "from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, ours, play_game\n"
        f"g = play_game(ours('base', record={record}), helios(), out_dir={str(out)!r},\n"
        f"              options=ServerOptions(cycles={cycles}, player_seed=7))\n"
        "print(json.dumps({'score': list(g.score), 'cycles': g.cycles, 'wall': g.wall_seconds,\n"
        "                  'ms': g.cpu_per_cycle_ms('l'), 'helios_ms': g.cpu_per_cycle_ms('r'),\n"
        "                  'missed': g.missed_cycles, 'lost': g.lost_server()}))\n")
    res = subprocess.run([sys.executable, "-c", code], env=_env(tree), check=True, capture_output=True, text=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> str:
    work = Path(tempfile.mkdtemp(prefix="udp-team-bench-"))
    load_before = os.getloadavg()[0]
    trees = {"baseline " + BASELINE: _baseline_tree(work), "this tree": ROOT}
    if SESSIONS:
        sessions = Path(SESSIONS)
        recorded = f"the sessions in `{sessions}`"
    else:
        rec = _game(ROOT, work / "recorded", RECORD_CYCLES, record=True)
        sessions = work / "recorded" / "base-sessions"
        recorded = (f"a {rec['cycles']}-cycle game recorded by this tree ({rec['score'][0]}-{rec['score'][1]}, "
                    f"{rec['ms']:.1f} ms/cycle of our CPU in that game)")
    replays: dict[str, list[dict]] = {name: [] for name in trees}
    for _ in range(REPLAY_RUNS):
        for name, tree in trees.items():
            r = _replay(tree, sessions)
            print(f"  replay {name}: {r}", flush=True)
            replays[name].append(r)
    games: dict[str, list[dict]] = {name: [] for name in trees}
    for k in range(FULL_GAMES):
        for name, tree in trees.items():
            g = _game(tree, work / f"full-{k}-{name.split()[0]}", 6000, record=False)
            print(f"  full game {name}: {g}", flush=True)
            games[name].append(g)
    load_after = os.getloadavg()[0]
    lines = ["## Our UDP team's CPU on rcssserver 19: replayed sessions and full games (issue 19)", "",
             f"Replay: {recorded}, all 11 players' sessions replayed offline by each tree in a fresh process "
             f"(`python -m soccerdecide.soccer2d.team.rcss.replay DIR`: parsing, world model, the agents' "
             f"decisions, view and say choices, command text; no sockets), {REPLAY_RUNS} runs each, alternately. "
             "CPU per decision cycle is the replay's CPU over the decisions of one player (all 11 players' "
             "work in that cycle); identical = sessions whose replayed sends equal the recorded ones byte "
             "for byte.", "",
             "| tree | runs | median CPU s | ms / decision cycle | ms / game cycle | identical sessions |",
             "|---|---:|---:|---:|---:|---|"]
    med = {}
    for name, rs in replays.items():
        cpu = statistics.median(r["cpu_seconds"] for r in rs)
        med[name] = cpu
        dec, cyc = rs[0]["decisions"], rs[0]["cycles"]
        same = ", ".join(f"{r['identical']}/{r['sessions']}" for r in rs)
        lines.append(f"| {name} | {len(rs)} | {cpu:.2f} | {1000 * cpu / max(dec, 1):.2f} | "
                     f"{1000 * cpu / max(cyc, 1):.2f} | {same} |")
    base_name, new_name = list(trees)
    lines += ["", f"Replay speed-up, this tree over the baseline: **{med[base_name] / med[new_name]:.2f}x** "
              "(ratio of the medians, measured side by side)."]
    if FULL_GAMES:
        lines += ["", f"Full games, `base` vs HELIOS-base, 6000 cycles, synch mode, player seed 7, {FULL_GAMES} "
                  "per tree, alternately (`realgame.play_game`, one game at a time):", "",
                  "| tree | scores | median wall s | median our CPU ms/cycle | HELIOS CPU ms/cycle | "
                  "cycles a client missed |", "|---|---|---:|---:|---:|---:|"]
        for name, gs in games.items():
            scores = " ".join(f"{g['score'][0]}-{g['score'][1]}" for g in gs)
            lines.append(f"| {name} | {scores} | "
                         f"{statistics.median(g['wall'] for g in gs):.0f} | "
                         f"{statistics.median(g['ms'] for g in gs):.1f} | "
                         f"{statistics.median(g['helios_ms'] for g in gs):.1f} | {sum(g['missed'] for g in gs)} |")
    lines += ["", f"Load average (1 min) {load_before:.1f} before and {load_after:.1f} after, on "
              f"{os.cpu_count()} cores."]
    shutil.rmtree(work, ignore_errors=True)
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(main())
