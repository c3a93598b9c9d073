"""The interception loop of `high.intercept_cycles`, compiled (numba, ahead of time as `learn._aot` builds).

Why: the base team's per-cycle plan asks, for all 22 players, the first point of the ball's path each
can reach: on numpy that is ~12 whole-array operations on 22 x 61 arrays per team and cycle, 12 % of a
`base` vs `scheme` game's CPU (profile in BENCHMARKS.md, soccer2d). A loop stops at each player's first
reachable point and works out the body angle only where the turn matters, in a few microseconds.

The loop does the reference's arithmetic element by element in the same order (`math.hypot`,
`math.atan2`, degrees as `x * (180 / pi)`, `wrap_deg`'s floor modulo, NaN kept as numpy keeps it),
so its answers are the reference's (`high.intercept_cycles_numpy`, compared on random and edge
inputs in tests/soccer2d/test_team_speed_paths.py). Without a compiled version (no numba, no C
compiler and no JIT, or `SOCCERDECIDE_JIT=0`) the numpy reference runs.
"""

from __future__ import annotations

import functools
import math

from soccerdecide.learn import _jit

_DEG = 180.0 / math.pi


def intercept_into(pos, body, speed_max, kickable_area, path, cycles, idx):
    """For each player i: `idx[i]` the first path point he can reach (the last index if none) and
    `cycles[i]` that index as a float (inf if none); the arguments as `high.intercept_cycles_numpy`'s."""
    n = pos.shape[0]
    m = path.shape[0]
    for i in range(n):
        px = pos[i, 0]
        py = pos[i, 1]
        r = kickable_area[i] * 0.8
        s = speed_max[i]
        if s < 1e-6:  # np.maximum(s, 1e-6), NaN kept
            s = 1e-6
        found = -1
        for j in range(m):
            rx = path[j, 0] - px
            ry = path[j, 1] - py
            reach = math.hypot(rx, ry) - r
            if reach < 0.0:  # np.maximum(reach, 0.0), NaN kept
                reach = 0.0
            run = reach / s
            k = float(j)
            if run <= k:
                if reach > 0.0 and run + 1.0 > k:  # a turn first would make it one cycle too late
                    a = math.atan2(ry, rx) * _DEG - body[i]
                    a = (a + 180.0) % 360.0 - 180.0
                    if abs(a) > 25.0:
                        continue
                found = j
                break
        if found >= 0:
            idx[i] = found
            cycles[i] = float(found)
        else:
            idx[i] = m - 1
            cycles[i] = math.inf
    return 0


KERNELS = ["intercept_into"]
AOT_EXPORTS = {"intercept_into": ("i8", "f8[:,::1] f8[::1] f8[::1] f8[::1] f8[:,::1] f8[::1] i8[::1]")}


@functools.cache  # asked twice per team and cycle, answered once per process
def compiled() -> bool:
    """Compile (or load) the kernel once per process; False when only the numpy reference can run."""
    return _jit.wanted(globals(), 1.0, 0.0)
