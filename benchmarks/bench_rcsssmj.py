"""Benchmark of the real humanoid world: rcsssmj with the T1 policy, in-process and over TCP.

Measures (medians of 3 repeats of 1000 cycles): the simulator alone (MuJoCo step + perceptions, no
policy), one T1 walking on the policy in-process and over TCP to `rcssservermj --sync`; then the time
to collect 10,000 rows with the expert operator in the kinematic world and in the mujoco world.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path

REPEATS = 3
CYCLES = 1000
ROWS = 10_000


def _policy() -> Path:
    env = os.environ.get("SOCCERDECIDE_T1_POLICY")
    here = Path(__file__).resolve().parents[1]
    for cand in ([Path(env)] if env else []) + [here.parent / "shared/rcsssmj/locomotion_nn.pth",
                                                 here.parent.parent / "shared/rcsssmj/locomotion_nn.pth"]:
        if cand.is_file():
            return cand
    raise SystemExit("bench_rcsssmj: set SOCCERDECIDE_T1_POLICY to locomotion_nn.pth")


def _rate(fn, n: int) -> float:
    t0 = time.perf_counter()
    fn(n)
    return n / (time.perf_counter() - t0)


def bench_sim_alone() -> list[float]:
    from soccerdecide.humanoid.policy import FLIP, NOMINAL
    from soccerdecide.humanoid.rcsssmj_link import InProcessLink

    link = InProcessLink()
    link.place_robot(0.0, 0.0, 0.0)
    targets = FLIP * NOMINAL

    def run(n: int) -> None:
        for _ in range(n):
            link.exchange(targets)

    rates = [_rate(run, CYCLES) for _ in range(REPEATS)]
    link.close()
    return rates


def bench_world(policy: Path, server: str | None) -> list[float]:
    from soccerdecide.humanoid.mujoco import MujocoWorld
    from soccerdecide.humanoid.skills import Skill

    world = MujocoWorld(policy, server=server)
    rates = []
    for r in range(REPEATS):
        world.reset(r, ball=(20.0, 14.0), robot=(-8.0, 0.0, 0.0))

        def run(n: int) -> None:
            for _ in range(n):
                world.step(Skill.FORWARD_WALK)

        rates.append(_rate(run, CYCLES))
    world.close()
    return rates


def bench_collect(world: str) -> tuple[float, int, int]:
    from soccerdecide.humanoid.collect import CollectConfig, Collection

    cfg = CollectConfig(rows=ROWS, operator="expert", seed=0, world=world,
                        field="rcsssmj" if world == "mujoco" else "simspark")
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run = Collection(cfg, Path(tmp) / "rows.csv")
        summary = run.run()
        wall = time.perf_counter() - t0
    return wall, summary.episodes, summary.falls


def main() -> str:
    from soccerdecide.humanoid.rcsssmj_link import ServerProcess

    policy = _policy()
    os.environ.setdefault("SOCCERDECIDE_T1_POLICY", str(policy))
    alone = bench_sim_alone()
    inproc = bench_world(policy, None)
    with ServerProcess() as server:
        tcp = bench_world(policy, server.address)
    med = {k: statistics.median(v) for k, v in (("alone", alone), ("inproc", inproc), ("tcp", tcp))}
    lines = [
        "## rcsssmj: the real humanoid world (Booster T1 on the example locomotion policy)",
        "",
        f"One T1, {CYCLES} cycles of 20 ms per repeat, median of {REPEATS} repeats; measured while other "
        "engineers' jobs shared the 2 cores (timings are noisy).",
        "",
        "| what | cycles/s (median) | ms/cycle | repeats |",
        "|---|---:|---:|---|",
        f"| simulator alone, in-process (MuJoCo 4 x 5 ms + perceptions, fixed targets) | {med['alone']:.0f} | "
        f"{1000 / med['alone']:.2f} | {', '.join(f'{r:.0f}' for r in alone)} |",
        f"| T1 + numpy policy, in-process (`MujocoWorld`) | {med['inproc']:.0f} | {1000 / med['inproc']:.2f} | "
        f"{', '.join(f'{r:.0f}' for r in inproc)} |",
        f"| T1 + numpy policy over TCP (`rcssservermj --sync --no-realtime`) | {med['tcp']:.0f} | "
        f"{1000 / med['tcp']:.2f} | {', '.join(f'{r:.0f}' for r in tcp)} |",
        "",
        f"In-process / TCP: {med['inproc'] / med['tcp']:.1f}x. Policy + world model cost per cycle: "
        f"{1000 / med['inproc'] - 1000 / med['alone']:.2f} ms. Real time is 50 cycles/s.",
        "",
        f"Collecting {ROWS:,} rows with the expert operator (simulated; one process, one run each):",
        "",
        "| world | wall time (s) | rows/s | episodes | falls |",
        "|---|---:|---:|---:|---:|",
    ]
    for world in ("kinematic", "mujoco"):
        wall, episodes, falls = bench_collect(world)
        lines.append(f"| {world}{' (in-process)' if world == 'mujoco' else ' (profile t1)'} | {wall:.1f} | "
                     f"{ROWS / wall:.0f} | {episodes} | {falls} |")
    lines += ["", "Targets (issue 6): in-process faster than TCP (README: ~4x; simulator alone ~0.8 ms per cycle); "
              "no speed is asserted in tests."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(main())
