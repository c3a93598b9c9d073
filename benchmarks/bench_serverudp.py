"""Cycle rate of `soccerdecide soccer2d server` in synch mode with HELIOS-base clients, beside rcssserver 19.

The same pairing (HELIOS-base vs HELIOS-base, 22 `sample_player` processes) plays games of two lengths in
both servers, alternately, through `realgame.play_game` (private network namespace); the cycle rate is
`(LONG - SHORT) / (median wall of the long games - median wall of the short ones)`, which cancels the
start-up, connection and leaving time common to both lengths. `SERVERUDP_RUNS` games of each length per
server (default 2), `SERVERUDP_LONG` / `SERVERUDP_SHORT` cycles (default 1000 / 200).
"""

from __future__ import annotations

import os
import statistics
import tempfile
from pathlib import Path

RUNS = int(os.environ.get("SERVERUDP_RUNS", "2"))
LONG = int(os.environ.get("SERVERUDP_LONG", "1000"))
SHORT = int(os.environ.get("SERVERUDP_SHORT", "200"))


def main() -> str:
    from soccerdecide.cli.soccer2d_server_cmd import embedded_stack
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, play_game
    from soccerdecide.soccer2d.team.rcss.stack import find_stack

    out = Path(tempfile.mkdtemp(prefix="serverudp-bench-"))
    load_before = os.getloadavg()[0]
    real = find_stack()
    stacks = {"rcssserver 19": real, "soccerdecide soccer2d server": embedded_stack(real, out)}
    walls: dict[tuple[str, int], list[float]] = {}
    scores: dict[str, list[str]] = {name: [] for name in stacks}
    missed: dict[str, int] = dict.fromkeys(stacks, 0)
    for k in range(RUNS):
        for cycles in (LONG, SHORT):
            for name, stack in stacks.items():
                game = play_game(helios("HELIOS_A"), helios("HELIOS_B"), out_dir=out / f"{k}-{cycles}",
                                 name=f"{'ours' if stack is not real else 'real'}", stack=stack,
                                 options=ServerOptions(cycles=cycles))
                print(f"  {name} {cycles} cycles: {game.summary()}", flush=True)
                walls.setdefault((name, cycles), []).append(game.wall_seconds)
                missed[name] += game.missed_cycles
                if cycles == LONG:
                    scores[name].append(f"{game.score[0]}-{game.score[1]}")
    rows = []
    rates = {}
    for name in stacks:
        wl, ws = statistics.median(walls[(name, LONG)]), statistics.median(walls[(name, SHORT)])
        rates[name] = (LONG - SHORT) / (wl - ws) if wl > ws else float("nan")
        rows.append(f"| {name} | {RUNS} + {RUNS} | {wl:.1f} s | {ws:.1f} s | {rates[name]:.0f} | "
                    f"{' '.join(scores[name])} | {missed[name]} |")
    names = list(stacks)
    ratio = rates[names[1]] / rates[names[0]]
    return "\n".join([
        "## The embedded simulator as a UDP server: cycle rate with HELIOS-base (issue 24)",
        "",
        f"HELIOS-base vs HELIOS-base in synch mode, games of {LONG} and {SHORT} cycles played alternately in both "
        "servers (`realgame.play_game`, `unshare --net`); cycles per second = "
        f"({LONG} - {SHORT}) / (median wall of the {LONG}-cycle games - median wall of the {SHORT}-cycle games).",
        "",
        f"| server | games ({LONG} + {SHORT}) | median wall, {LONG} | median wall, {SHORT} | cycles / s | "
        f"scores of the {LONG}-cycle games | cycles a client missed |",
        "|---|---|---:|---:|---:|---|---:|",
        *rows,
        "",
        f"Ours / rcssserver: {ratio:.2f}x the cycle rate. Both servers wait each cycle for the 22 HELIOS "
        "players' `(done)`, so the rate is bounded by the clients as much as by the server. Load average "
        f"(1 min) {load_before:.1f} before and {os.getloadavg()[0]:.1f} after the run, on "
        f"{os.cpu_count()} cores.",
    ])
