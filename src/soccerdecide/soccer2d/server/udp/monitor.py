"""The monitor protocol (versions 3-5, text): what rcssmonitor / soccerwindow2 get from the server.

A monitor connects to the players' port with `(dispinit version N)` and gets `server_param`,
`player_param` and every `player_type` in the game log's format, then after every step a
`(show TIME (pm MODE_ID) (tm LEFT RIGHT SCORE_L SCORE_R) ((b) ...) ((l 1) ...) ...)`: the game log's
show line (`logs.rcg`) with the play mode and the teams inside it, as `SerializerMonitorStdv3` writes
it. `(dispstart)` kicks off before the kick-off; `(dispbye)` ends the connection.
"""

from __future__ import annotations

from soccerdecide.soccer2d.server.logs.rcg import format_params_line, format_show, show_from_physics
from soccerdecide.soccer2d.server.playmodes import PLAYMODE_INDEX

MIN_VERSION, MAX_VERSION = 3, 5


def monitor_init_lines(sp, pp, player_types) -> list[str]:
    lines = [format_params_line("server_param", sorted(sp.items())),
             format_params_line("player_param", sorted(pp.items()))]
    for t in player_types:
        lines.append(format_params_line("player_type", [("id", t.id), *((k, float(v)) for k, v in t.items())]))
    return lines


def monitor_show(time: int, playmode: str, names: tuple[str, str], score: tuple[int, int], phys,
                 version: int) -> str:
    """One show message for a monitor of protocol `version` (3-5)."""
    line = format_show(show_from_physics(time, phys, max(version, 4)), max(version, 4))
    head = f"(show {time}"
    left, right = names[0] or "null", names[1] or "null"
    inside = f" (pm {PLAYMODE_INDEX.get(playmode, 0)}) (tm {left} {right} {score[0]} {score[1]})"
    return head + inside + line[len(head):]
