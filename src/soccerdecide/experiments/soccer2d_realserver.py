"""Table 4's games against HELIOS-base on the real rcssserver 19 (`--opponents ...,helios`).

The runner plays one `GameSpec` with the shared stack (docs/rcss2d.md): rcssserver and HELIOS-base's
11 players inside a private network namespace, our team as one `soccer2d play` process with the
spec's ball-holder policy (`model:PATH` for the tree team, `scheme` for its teacher). The real server is
not seeded like our simulator: `spec.seed` becomes the server's player random seed, so games are
paired by index and side only (docs/experiment2d.md says what that means for the paired test).
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments.soccer2d_matches import GameSpec

HELIOS = "helios"
CONNECT_TIMEOUT = 90.0  # s for 11 players to connect: our team's process imports for a while on a busy machine


def real_server_cycles(cycles: int) -> int:
    """The server plays two halves of whole seconds: the spec's cycles rounded up to a multiple of 20."""
    return max(20, -(-int(cycles) // 20) * 20)


def real_server_game(spec: GameSpec) -> dict[str, Any]:
    """One game of our team (`spec.policy`) against `spec.opponent` (HELIOS-base) on the real server."""
    from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, ours, play_game

    if spec.opponent != HELIOS:
        raise SoccerdecideError(f"the real-server runner plays HELIOS-base only, not '{spec.opponent}'")
    team = ours(spec.policy, team=spec.team)
    other = helios()
    left, right = (team, other) if spec.side == "l" else (other, team)
    logs = Path(spec.rcg).parent if spec.rcg else None
    out = Path(tempfile.mkdtemp(prefix="table4-real-")) if logs is None else logs
    try:
        out.mkdir(parents=True, exist_ok=True)
        game = play_game(left, right, out_dir=out, name=Path(spec.rcg).name.split(".rcg")[0] if spec.rcg else None,
                         options=ServerOptions(cycles=real_server_cycles(spec.cycles),
                                               player_seed=int(spec.seed) % 2**31),
                         connect_timeout=CONNECT_TIMEOUT)
        side = game.side_of(spec.team)
        mine = game.left if side == "l" else game.right
        score = game.score if side == "l" else game.score[::-1]
        errors = sum(1 for code in mine.exit_codes if code not in (0, None))
        return {"score": [int(score[0]), int(score[1])], "cycles": int(game.cycles), "agent_errors": errors}
    finally:
        if logs is None:
            shutil.rmtree(out, ignore_errors=True)
