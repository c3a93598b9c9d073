"""Numbers and parameter messages as rcssserver prints them on the wire.

rcssserver writes doubles with C++ `ostream <<` at the default precision of 6 significant digits
(`%g`: `0.006`, `130600`, `125.096`, `-0`), booleans of its parameter messages as 0 / 1 and strings
quoted. The parameter sets are filtered by protocol version as the server does (`InitSenderCommonV8`,
`ServerParam::addParams`' last argument, `HeteroPlayer::printParamsSExp`): a client gets the
parameters of its version and older only; a v18 client (HELIOS-base) does not get the v19 noise rates
(librcsc would otherwise take them as the v19 Gaussian see-noise model's).
"""

from __future__ import annotations

import math

from soccerdecide.soccer2d.server.logs.rcg import format_param_value
from soccerdecide.soccer2d.server.params import PlayerParams, PlayerType, ServerParams

# server_param names introduced after protocol 15, by the version that first gets them
# (rcssserver 19's `ServerParam::addParams`; the older ones reach every client of version 15 and later)
NEWER_SERVER_PARAMS = {
    **dict.fromkeys(("fixed_teamname_l", "fixed_teamname_r", "illegal_defense_dist_x",
                     "illegal_defense_duration", "illegal_defense_number", "illegal_defense_width"), 16),
    **dict.fromkeys(("max_catch_angle", "min_catch_angle"), 17),
    **dict.fromkeys(("dist_noise_rate", "focus_dist_noise_rate", "land_dist_noise_rate",
                     "land_focus_dist_noise_rate"), 19),
}
# ours only (not server parameters the real server sends)
NOT_SENT = frozenset({"coach_msg_file", "max_monitors"})
# the first player_type field of protocol 18 (the vision lengths) and of 19 (the noise rates)
NEWER_TYPE_FIELDS_FROM = {"unum_far_length": 18, "dist_noise_rate": 19}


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
                   if k not in NOT_SENT and version >= NEWER_SERVER_PARAMS.get(k, 0))
    return "(server_param " + "".join(f"({k} {format_param_value(v)})" for k, v in items) + ")"


def player_param_message(pp: PlayerParams) -> str:
    return "(player_param " + "".join(f"({k} {format_param_value(v)})" for k, v in sorted(pp.items())) + ")"


def player_type_message(pt: PlayerType, version: int) -> str:
    parts = [f"(id {pt.id})"]
    for name, value in pt.items():
        if version < NEWER_TYPE_FIELDS_FROM.get(name, 0):
            break
        parts.append(f"({name} {num(float(value))})")
    return "(player_type " + "".join(parts) + ")"


def init_messages(sp: ServerParams, pp: PlayerParams, types: list[PlayerType], version: int) -> list[str]:
    """What follows an init reply (protocol >= 7): server_param, player_param, every player_type."""
    if version < 7:
        return []
    return [server_param_message(sp, version), player_param_message(pp),
            *(player_type_message(t, version) for t in types)]
