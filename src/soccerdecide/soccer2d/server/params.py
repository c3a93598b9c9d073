"""Server and player parameters of the 2D soccer server (rcssserver 19.0.0 defaults).

`ServerParams` holds every `server::` parameter and `PlayerParams` every `player::` parameter, with
the values the real server writes into its own `server.conf` / `player.conf`. Both load that file
format (`server::name = value` lines, `#` and `/* */` comments) and take overrides, so a simulation
can be configured exactly like a real server run (`server::ball_rand=0 ...`).

`PlayerType` is one heterogeneous player type (id 0 is the default type, built from the server
parameters as `HeteroPlayer::setDefault` does); `generate_player_types` draws the others with the
server's trade-off formulas (`HeteroPlayer::HeteroPlayer`), from our own seeded generator or, for the
UDP server, from rcssserver's (`Mt19937`: the real server's types for the same `player::random_seed`).

Field geometry constants (not parameters in the server either) are module constants.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server._defaults import PLAYER_DEFAULTS, SERVER_DEFAULTS

# Geometry of the pitch (rcssserver `ServerParam::PITCH_LENGTH` ...), metres.
PITCH_LENGTH = 105.0
PITCH_WIDTH = 68.0
PITCH_MARGIN = 5.0
GOAL_DEPTH = 2.44
GOAL_POST_RADIUS = 0.06
PENALTY_AREA_LENGTH = 16.5
PENALTY_AREA_WIDTH = 40.32
GOAL_AREA_LENGTH = 5.5
GOAL_AREA_WIDTH = 18.32
KICK_OFF_CLEAR_DISTANCE = 9.15
EPS = 1.0e-10

ParamValue = bool | int | float | str

_LINE = re.compile(r"^\s*(server|player)::([A-Za-z0-9_]+)\s*=\s*(.*?)\s*$")


def _convert(name: str, raw: str, default: ParamValue, file: str | None, row: int | None) -> ParamValue:
    """Convert `raw` to the type of the parameter's default; raise DataError naming the parameter."""
    text = raw.strip()
    if isinstance(default, bool):
        low = text.lower().strip("'\"")
        if low in ("true", "on", "1"):
            return True
        if low in ("false", "off", "0"):
            return False
        raise DataError(f"parameter {name}: expected true or false, got {raw!r}", file=file, row=row)
    if isinstance(default, str):
        if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
            return text[1:-1]
        return text
    try:
        value = float(text)
    except ValueError:
        raise DataError(f"parameter {name}: expected a number, got {raw!r}", file=file, row=row) from None
    if isinstance(default, int) and value.is_integer() and re.fullmatch(r"[+-]?\d+", text):
        return int(value)
    return value


class _Params:
    """A flat, typed parameter set; attribute access (`sp.ball_decay`) and `sp["ball_decay"]`."""

    PREFIX = ""
    DEFAULTS: dict[str, ParamValue] = {}

    def __init__(self, **overrides: ParamValue) -> None:
        object.__setattr__(self, "_values", dict(self.DEFAULTS))
        # every value also as a plain instance attribute: `sp.ball_decay` is read in every physics
        # command and agent skill, and an instance-dict hit is ~5x cheaper than `__getattr__`
        self.__dict__.update(self._values)
        for name, value in overrides.items():
            self.set(name, value)

    def set(self, name: str, value: ParamValue, *, file: str | None = None, row: int | None = None) -> None:
        if name not in self._values:
            raise DataError(f"unknown {self.PREFIX} parameter {name!r}", file=file, row=row)
        default = self.DEFAULTS[name]
        if isinstance(value, str) and not isinstance(default, str):
            value = _convert(name, value, default, file, row)
        elif isinstance(default, bool):
            value = bool(value)
        elif isinstance(default, int | float) and (not isinstance(value, int | float) or isinstance(value, bool)):
            raise DataError(f"parameter {name}: expected a number, got {value!r}", file=file, row=row)
        self._values[name] = value
        self.__dict__[name] = value

    def __getattr__(self, name: str) -> ParamValue:
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(name) from None

    def __setattr__(self, name: str, value: ParamValue) -> None:
        self.set(name, value)

    def __getitem__(self, name: str) -> ParamValue:
        return self._values[name]

    def items(self) -> list[tuple[str, ParamValue]]:
        return list(self._values.items())

    def copy(self, **overrides: ParamValue):
        new = type(self)()
        new._values.update(self._values)
        new.__dict__.update(self._values)
        for name, value in overrides.items():
            new.set(name, value)
        return new

    def load(self, path: str | Path) -> None:
        """Read a `server.conf`/`player.conf` style file into this set (unknown names are errors)."""
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise DataError(f"cannot read parameter file: {exc.strerror}", file=str(path)) from None
        text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
        for row, line in enumerate(text.splitlines(), start=1):
            stripped = line.split("#", 1)[0].strip()
            if not stripped:
                continue
            match = _LINE.match(stripped)
            if not match:
                raise DataError(f"not a '{self.PREFIX}::name = value' line: {stripped!r}", file=str(path), row=row)
            prefix, name, raw = match.groups()
            if prefix != self.PREFIX:
                raise DataError(f"{prefix}:: parameter in a {self.PREFIX} file", file=str(path), row=row)
            if name == "version":
                continue
            if name not in self._values:
                raise DataError(f"unknown {self.PREFIX} parameter {name!r}", file=str(path), row=row)
            self.set(name, _convert(name, raw, self.DEFAULTS[name], str(path), row), file=str(path), row=row)

    def apply_options(self, options: list[str]) -> None:
        """Apply command-line style options like `server::ball_rand=0` (other prefixes are ignored)."""
        for option in options:
            key, sep, value = option.partition("=")
            prefix, _, name = key.partition("::")
            if not sep or not name:
                raise DataError(f"option {option!r} is not of the form prefix::name=value")
            if prefix == self.PREFIX:
                self.set(name, value)


class ServerParams(_Params):
    """All `server::` parameters, rcssserver 19.0.0 defaults."""

    PREFIX = "server"
    DEFAULTS = SERVER_DEFAULTS

    @classmethod
    def from_file(cls, path: str | Path) -> ServerParams:
        params = cls()
        params.load(path)
        return params

    @property
    def half_time_cycles(self) -> int:
        """`half_time` is in seconds; the server scales it by 1000 / simulator_step (10 at 100 ms)."""
        return int(round(self.half_time * 1000 / self.simulator_step))

    @property
    def extra_half_time_cycles(self) -> int:
        return int(round(self.extra_half_time * 1000 / self.simulator_step))


class PlayerParams(_Params):
    """All `player::` parameters (heterogeneous player generation), rcssserver 19.0.0 defaults."""

    PREFIX = "player"
    DEFAULTS = PLAYER_DEFAULTS

    @classmethod
    def from_file(cls, path: str | Path) -> PlayerParams:
        params = cls()
        params.load(path)
        return params


@dataclass(frozen=True)
class PlayerType:
    """One heterogeneous player type, fields in the order the server logs them (`player_type` line)."""

    id: int
    player_speed_max: float
    stamina_inc_max: float
    player_decay: float
    inertia_moment: float
    dash_power_rate: float
    player_size: float
    kickable_margin: float
    kick_rand: float
    extra_stamina: float
    effort_max: float
    effort_min: float
    kick_power_rate: float
    foul_detect_probability: float
    catchable_area_l_stretch: float
    unum_far_length: float = 20.0
    unum_too_far_length: float = 40.0
    team_far_length: float = math.hypot(PITCH_LENGTH, PITCH_WIDTH)
    team_too_far_length: float = math.hypot(PITCH_LENGTH, PITCH_WIDTH)
    player_max_observation_length: float = math.hypot(PITCH_LENGTH, PITCH_WIDTH)
    ball_vel_far_length: float = 20.0
    ball_vel_too_far_length: float = 40.0
    ball_max_observation_length: float = math.hypot(PITCH_LENGTH, PITCH_WIDTH)
    flag_chg_far_length: float = 20.0
    flag_chg_too_far_length: float = 40.0
    flag_max_observation_length: float = math.hypot(PITCH_LENGTH, PITCH_WIDTH)
    dist_noise_rate: float = 0.0125
    focus_dist_noise_rate: float = 0.0125
    land_dist_noise_rate: float = 0.00125
    land_focus_dist_noise_rate: float = 0.00125

    @property
    def kickable_area(self) -> float:
        """Ball centre within this distance of the player centre is kickable (server `kickableArea`)."""
        return self.player_size + SERVER_DEFAULTS["ball_size"] + self.kickable_margin

    def items(self) -> list[tuple[str, float]]:
        return [(f.name, getattr(self, f.name)) for f in fields(self) if f.name != "id"]


def default_player_type(sp: ServerParams) -> PlayerType:
    """Type 0, from the server parameters (`HeteroPlayer::setDefault`)."""
    return PlayerType(
        id=0,
        player_speed_max=float(sp.player_speed_max),
        stamina_inc_max=float(sp.stamina_inc_max),
        player_decay=float(sp.player_decay),
        inertia_moment=float(sp.inertia_moment),
        dash_power_rate=float(sp.dash_power_rate),
        player_size=float(sp.player_size),
        kickable_margin=float(sp.kickable_margin),
        kick_rand=float(sp.kick_rand),
        extra_stamina=float(sp.extra_stamina),
        effort_max=float(sp.effort_init),
        effort_min=float(sp.effort_min),
        kick_power_rate=float(sp.kick_power_rate),
        foul_detect_probability=float(sp.foul_detect_probability),
        catchable_area_l_stretch=1.0,
        dist_noise_rate=float(sp.dist_noise_rate),
        focus_dist_noise_rate=float(sp.focus_dist_noise_rate),
        land_dist_noise_rate=float(sp.land_dist_noise_rate),
        land_focus_dist_noise_rate=float(sp.land_focus_dist_noise_rate),
    )


class Mt19937:
    """C++'s `std::mt19937` seeded as `engine.seed(n)`, with libstdc++'s
    `std::uniform_real_distribution<double>` on top (`generate_canonical`: two 32-bit outputs per
    number, `(g1 + g2 * 2**32) / 2**64`): the generator rcssserver's `HeteroPlayer::delta` draws the
    heterogeneous types from, so that `player::random_seed=N` gives the real server's types.
    Written by hand: Python's `random` seeds MT19937 differently (`init_by_array`) and numpy's
    `MT19937` through a SeedSequence; the 624-word algorithm is short."""

    def __init__(self, seed: int) -> None:
        mt = [seed & 0xFFFFFFFF]
        for i in range(1, 624):
            mt.append((1812433253 * (mt[-1] ^ (mt[-1] >> 30)) + i) & 0xFFFFFFFF)
        self.mt, self.index = mt, 624

    def _twist(self) -> None:
        mt = self.mt
        for i in range(624):
            y = (mt[i] & 0x80000000) | (mt[(i + 1) % 624] & 0x7FFFFFFF)
            mt[i] = mt[(i + 397) % 624] ^ (y >> 1) ^ (0x9908B0DF if y & 1 else 0)
        self.index = 0

    def next32(self) -> int:
        if self.index >= 624:
            self._twist()
        y = self.mt[self.index]
        self.index += 1
        y ^= y >> 11
        y ^= (y << 7) & 0x9D2C5680
        y ^= (y << 15) & 0xEFC60000
        return (y ^ (y >> 18)) & 0xFFFFFFFF

    def uniform(self, lo: float, hi: float) -> float:
        total = float(self.next32())
        total += float(self.next32()) * 4294967296.0
        r = total / 18446744073709551616.0
        if r >= 1.0:
            r = math.nextafter(1.0, 0.0)
        return r * (hi - lo) + lo


def _random_type(type_id: int, sp: ServerParams, pp: PlayerParams, uniform) -> PlayerType:
    """One random type with the server's trade-offs and its acceptance test (max 1000 trials), drawn
    and checked in `HeteroPlayer::HeteroPlayer`'s order (a failed check starts the next trial at once)."""

    def delta(lo: float, hi: float) -> float:
        if lo == hi:
            return float(lo)
        lo, hi = min(lo, hi), max(lo, hi)
        return float(uniform(lo, hi))

    for _ in range(1000):
        d = delta(pp.player_speed_max_delta_min, pp.player_speed_max_delta_max)
        speed_max = sp.player_speed_max + d
        if speed_max <= 0.0 or sp.stamina_inc_max + d * pp.stamina_inc_max_delta_factor <= 0.0:
            continue
        d = delta(pp.player_decay_delta_min, pp.player_decay_delta_max)
        decay = sp.player_decay + d
        inertia = sp.inertia_moment + d * pp.inertia_moment_delta_factor
        if decay <= 0.0 or inertia < 0.0:
            continue
        d = delta(pp.dash_power_rate_delta_min, pp.dash_power_rate_delta_max)
        size = sp.player_size + d * pp.player_size_delta_factor
        if sp.dash_power_rate + d <= 0.0 or size <= 0.0:
            continue
        d = delta(pp.new_dash_power_rate_delta_min, pp.new_dash_power_rate_delta_max)
        dash_rate = sp.dash_power_rate + d
        stamina_inc = sp.stamina_inc_max + d * pp.new_stamina_inc_max_delta_factor
        if dash_rate <= 0.0 or stamina_inc <= 0.0:
            continue
        d = delta(pp.kickable_margin_delta_min, pp.kickable_margin_delta_max)
        margin = sp.kickable_margin + d
        kick_rand = sp.kick_rand + d * pp.kick_rand_delta_factor
        if margin <= 0.0 or kick_rand < 0.0:
            continue
        d = delta(pp.extra_stamina_delta_min, pp.extra_stamina_delta_max)
        extra = sp.extra_stamina + d
        effort_max = sp.effort_init + d * pp.effort_max_delta_factor
        effort_min = sp.effort_min + d * pp.effort_min_delta_factor
        if extra < 0.0 or effort_max <= 0.0 or effort_min <= 0.0:
            continue
        d = delta(pp.kick_power_rate_delta_min, pp.kick_power_rate_delta_max)
        kick_power_rate = sp.kick_power_rate + d
        foul_p = sp.foul_detect_probability + d * pp.foul_detect_probability_delta_factor
        stretch = delta(pp.catchable_area_l_stretch_min, pp.catchable_area_l_stretch_max)
        real_speed_max = sp.maxpower * dash_rate * effort_max / (1.0 - decay)
        if sp.player_speed_max_min - EPS < real_speed_max < speed_max + EPS:
            return PlayerType(type_id, speed_max, stamina_inc, decay, inertia, dash_rate, size, margin,
                              kick_rand, extra, effort_max, effort_min, kick_power_rate, foul_p, stretch,
                              dist_noise_rate=float(sp.dist_noise_rate),
                              focus_dist_noise_rate=float(sp.focus_dist_noise_rate),
                              land_dist_noise_rate=float(sp.land_dist_noise_rate),
                              land_focus_dist_noise_rate=float(sp.land_focus_dist_noise_rate))
    return PlayerType(**{**default_player_type(sp).__dict__, "id": type_id})


def generate_player_types(sp: ServerParams, pp: PlayerParams, seed: int, *,
                          as_rcssserver: bool = False) -> list[PlayerType]:
    """`player_types` types: the default first, then random ones drawn from `seed`: from numpy's
    generator (the in-process simulator's seeded games), or, `as_rcssserver`, from rcssserver's
    own (`Mt19937`): the real server's types for `player::random_seed=seed` (the UDP server)."""
    uniform = Mt19937(seed).uniform if as_rcssserver else np.random.default_rng(seed).uniform
    types = [default_player_type(sp)]
    for type_id in range(1, int(pp.player_types)):
        types.append(_random_type(type_id, sp, pp, uniform))
    return types
