"""Numbers and parameter messages as rcssserver prints them on the wire.

rcssserver writes doubles with C++ `ostream <<` at the default precision of 6 significant digits
(`%g`: `0.006`, `130600`, `125.096`, `-0`), booleans of its parameter messages as 0 / 1 and strings
quoted. The parameter sets are filtered by protocol version as the server does (`InitSenderCommonV8`):
a client older than 18 does not get the parameters introduced with 16-19.
"""

from __future__ import annotations

import math

from soccerdecide.soccer2d.server.logs.rcg import format_param_value
from soccerdecide.soccer2d.server.params import PlayerParams, PlayerType, ServerParams

# server_param names a client of protocol < 18 does not get (absent from the real server's v15 init).
NEWER_SERVER_PARAMS = frozenset({
    "dist_noise_rate", "fixed_teamname_l", "fixed_teamname_r", "focus_dist_noise_rate",
    "illegal_defense_dist_x", "illegal_defense_duration", "illegal_defense_number", "illegal_defense_width",
    "land_dist_noise_rate", "land_focus_dist_noise_rate", "max_catch_angle", "min_catch_angle",
})
# ours only (not server parameters the real server sends)
NOT_SENT = frozenset({"coach_msg_file", "max_monitors"})
# player_type fields a client of protocol < 18 does not get (the v18 vision lengths and noise rates)
NEWER_TYPE_FIELDS_FROM = "unum_far_length"


def num(value: float | int | bool) -> str:
    """A number as `ostream <<` prints it (6 significant digits, no trailing zeros), as in the logs."""
    return format_param_value(value)


def quantize(value: float, step: float) -> float:
    """rcssserver's `Quantize`: `rint(value / step) * step`."""
    return round(value / step) * step


def rad_to_ideg(rad: float) -> int:
    """rcssserver's `Rad2IDegRound`: degrees rounded to the nearest integer (`rint`; vision and
    audio of protocol 7 and later, the coaches' views)."""
    return int(round(math.degrees(rad)))


def rad_to_ideg_trunc(rad: float) -> int:
    """rcssserver's `Rad2IDeg`: degrees truncated toward zero (sense_body's speed direction and neck)."""
    return int(math.degrees(rad))


def server_param_message(sp: ServerParams, version: int) -> str:
    items = sorted((k, v) for k, v in sp.items()
                   if k not in NOT_SENT and (version >= 18 or k not in NEWER_SERVER_PARAMS))
    return "(server_param " + "".join(f"({k} {format_param_value(v)})" for k, v in items) + ")"


def player_param_message(pp: PlayerParams) -> str:
    return "(player_param " + "".join(f"({k} {format_param_value(v)})" for k, v in sorted(pp.items())) + ")"


def player_type_message(pt: PlayerType, version: int) -> str:
    parts = [f"(id {pt.id})"]
    for name, value in pt.items():
        if version < 18 and name == NEWER_TYPE_FIELDS_FROM:
            break
        parts.append(f"({name} {num(float(value))})")
    return "(player_type " + "".join(parts) + ")"


def init_messages(sp: ServerParams, pp: PlayerParams, types: list[PlayerType], version: int) -> list[str]:
    """What follows an init reply (protocol >= 7): server_param, player_param, every player_type."""
    if version < 7:
        return []
    return [server_param_message(sp, version), player_param_message(pp),
            *(player_type_message(t, version) for t in types)]
