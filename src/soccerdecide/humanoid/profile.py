"""Kinematic-world profiles: every number of the `kinematic` world, read from validated JSON.

A profile file is a JSON object with `name`, `description`, `source` (text) and one object per
group (`speeds`, `ramps`, `cross_talk`, `noise`, `vision`, `ball`, `body`, `falls`, `checks`), each
holding the numeric fields listed in `PROFILE_FIELDS` with their units and allowed ranges. Missing
fields, unknown fields, non-numbers and out-of-range values are rejected with one line naming the file
and the field. Shipped profiles live next to this module in `profiles/` (`t1`, `nao2012`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError


class ProfileError(SoccerdecideError, ValueError):
    """A profile file is missing, unreadable, or holds a missing / unknown / out-of-range field."""


@dataclass(frozen=True)
class FieldSpec:
    group: str
    name: str
    unit: str
    low: float
    high: float
    description: str


#: Every numeric profile field: group, name, unit, allowed range [low, high], meaning.
PROFILE_FIELDS: tuple[FieldSpec, ...] = (
    FieldSpec("speeds", "forward_m_s", "m/s", 0.01, 3.0, "FORWARD_WALK full speed"),
    FieldSpec("speeds", "backward_m_s", "m/s", 0.01, 3.0, "BACKWARD_WALK full speed"),
    FieldSpec("speeds", "left_m_s", "m/s", 0.01, 3.0, "LEFT_WALK full sideways speed"),
    FieldSpec("speeds", "right_m_s", "m/s", 0.01, 3.0, "RIGHT_WALK full sideways speed"),
    FieldSpec("speeds", "turn_left_rad_s", "rad/s", 0.01, 10.0, "TURN_LEFT full yaw rate (counter-clockwise)"),
    FieldSpec("speeds", "turn_right_rad_s", "rad/s", 0.01, 10.0, "TURN_RIGHT full yaw rate (clockwise)"),
    FieldSpec("ramps", "ramp_up_s", "s", 0.0, 5.0, "time from standstill to full speed (linear ramp)"),
    FieldSpec("ramps", "ramp_down_s", "s", 0.0, 5.0, "time from full speed to standstill"),
    FieldSpec("cross_talk", "lateral_per_forward", "1", 0.0, 0.5, "sideways speed per forward/backward speed"),
    FieldSpec("cross_talk", "yaw_per_side", "rad/m", 0.0, 5.0, "yaw rate per sideways speed (rad/s per m/s)"),
    FieldSpec("cross_talk", "forward_per_turn", "m/rad", 0.0, 1.0, "forward creep per yaw rate while turning"),
    FieldSpec("noise", "heading_drift_deg_s", "deg/s", 0.0, 10.0,
              "sd of the per-episode heading drift bias while translating at full speed"),
    FieldSpec("noise", "speed_noise_rel", "1", 0.0, 0.5, "sd of the per-cycle relative speed noise"),
    FieldSpec("noise", "odometry_noise_rel", "1", 0.0, 0.5, "sd of the relative odometry error per cycle"),
    FieldSpec("noise", "odometry_yaw_noise_deg", "deg", 0.0, 5.0, "sd of the odometry yaw error per cycle"),
    FieldSpec("noise", "localisation_gain", "1", 0.0, 1.0,
              "fraction of the pose error removed by localisation on each vision cycle (0: odometry only)"),
    FieldSpec("noise", "localisation_noise_m", "m", 0.0, 2.0, "sd of a localisation fix, position"),
    FieldSpec("noise", "localisation_noise_deg", "deg", 0.0, 20.0, "sd of a localisation fix, heading"),
    FieldSpec("vision", "fov_deg", "deg", 1.0, 360.0, "total horizontal field of view of the camera"),
    FieldSpec("vision", "period_cycles", "cycles", 1, 50, "vision arrives every this many cycles"),
    FieldSpec("vision", "max_distance_m", "m", 0.5, 200.0, "the ball is not seen beyond this distance"),
    FieldSpec("vision", "noise_distance_rel", "1", 0.0, 0.5, "sd of the relative distance error of a sighting"),
    FieldSpec("vision", "noise_angle_deg", "deg", 0.0, 20.0, "sd of the bearing error of a sighting"),
    FieldSpec("ball", "radius_m", "m", 0.01, 0.5, "ball radius"),
    FieldSpec("ball", "deceleration_m_s2", "m/s^2", 0.01, 20.0, "rolling friction: speed lost per second"),
    FieldSpec("ball", "push_gain", "1", 0.0, 3.0, "ball speed per robot speed towards the ball when walked into"),
    FieldSpec("body", "robot_radius_m", "m", 0.02, 1.0, "contact radius of the robot's feet/body"),
    FieldSpec("falls", "base_rate_per_min", "1/min", 0.0, 60.0, "fall rate while walking at full speed"),
    FieldSpec("falls", "switch_fall_prob", "1", 0.0, 1.0,
              "fall probability of a skill switch at full speed (scales with speed fraction squared)"),
    FieldSpec("falls", "reversal_factor", "1", 1.0, 100.0,
              "multiplier of switch_fall_prob when the switch reverses the motion (forward <-> backward ...)"),
    FieldSpec("falls", "ball_contact_fall_per_s", "1/s", 0.0, 50.0,
              "fall hazard while walking into the ball at full speed"),
    FieldSpec("falls", "get_up_s", "s", 0.0, 60.0, "time lying and getting up; commands are ignored"),
    FieldSpec("checks", "speed_tolerance_rel", "1", 0.0, 1.0,
              "relative tolerance of distance / angle after N s against the profile's speeds"),
)

_GROUPS: tuple[str, ...] = tuple(dict.fromkeys(f.group for f in PROFILE_FIELDS))
_TEXT_KEYS = ("name", "description", "source")


@dataclass(frozen=True)
class Profile:
    """A validated profile (attribute names = field names of `PROFILE_FIELDS`)."""

    name: str
    description: str
    source: str
    forward_m_s: float
    backward_m_s: float
    left_m_s: float
    right_m_s: float
    turn_left_rad_s: float
    turn_right_rad_s: float
    ramp_up_s: float
    ramp_down_s: float
    lateral_per_forward: float
    yaw_per_side: float
    forward_per_turn: float
    heading_drift_deg_s: float
    speed_noise_rel: float
    odometry_noise_rel: float
    odometry_yaw_noise_deg: float
    localisation_gain: float
    localisation_noise_m: float
    localisation_noise_deg: float
    fov_deg: float
    period_cycles: int
    max_distance_m: float
    noise_distance_rel: float
    noise_angle_deg: float
    radius_m: float
    deceleration_m_s2: float
    push_gain: float
    robot_radius_m: float
    base_rate_per_min: float
    switch_fall_prob: float
    reversal_factor: float
    ball_contact_fall_per_s: float
    get_up_s: float
    speed_tolerance_rel: float

    def to_dict(self) -> dict[str, Any]:
        """The JSON document of this profile (groups as in the file)."""
        doc: dict[str, Any] = {k: getattr(self, k) for k in _TEXT_KEYS}
        for spec in PROFILE_FIELDS:
            doc.setdefault(spec.group, {})[spec.name] = getattr(self, spec.name)
        return doc

    def replace(self, **changes: Any) -> Profile:
        """A copy with some fields changed, validated again."""
        doc = self.to_dict()
        for key, value in changes.items():
            spec = _SPEC_BY_NAME.get(key)
            if spec is None:
                doc[key] = value
            else:
                doc[spec.group][key] = value
        return profile_from_dict(doc, source=f"{self.name} (modified)")


_SPEC_BY_NAME = {f.name: f for f in PROFILE_FIELDS}
assert {f.name for f in fields(Profile)} == set(_TEXT_KEYS) | set(_SPEC_BY_NAME)


def profile_from_dict(doc: Any, source: str = "profile") -> Profile:
    """Validate a profile document; ProfileError naming `source` and the field on any problem."""
    if not isinstance(doc, dict):
        raise ProfileError(f"{source}: a profile must be a JSON object")
    values: dict[str, Any] = {}
    for key in _TEXT_KEYS:
        if key not in doc:
            raise ProfileError(f"{source}: missing field '{key}'")
        if not isinstance(doc[key], str):
            raise ProfileError(f"{source}: field '{key}' must be text")
        values[key] = doc[key]
    unknown = sorted(set(doc) - set(_TEXT_KEYS) - set(_GROUPS))
    if unknown:
        raise ProfileError(f"{source}: unknown field '{unknown[0]}'")
    for group in _GROUPS:
        if group not in doc:
            raise ProfileError(f"{source}: missing field '{group}'")
        if not isinstance(doc[group], dict):
            raise ProfileError(f"{source}: field '{group}' must be an object")
        known = {f.name for f in PROFILE_FIELDS if f.group == group}
        extra = sorted(set(doc[group]) - known)
        if extra:
            raise ProfileError(f"{source}: unknown field '{group}.{extra[0]}'")
    for spec in PROFILE_FIELDS:
        where = f"{spec.group}.{spec.name}"
        group = doc[spec.group]
        if spec.name not in group:
            raise ProfileError(f"{source}: missing field '{where}'")
        value = group[spec.name]
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise ProfileError(f"{source}: field '{where}' must be a finite number, got {value!r}")
        if not spec.low <= value <= spec.high:
            raise ProfileError(f"{source}: field '{where}' = {value!r} is out of range "
                               f"[{spec.low:g}, {spec.high:g}] {spec.unit}")
        if spec.name == "period_cycles":
            if value != int(value):
                raise ProfileError(f"{source}: field '{where}' must be a whole number, got {value!r}")
            value = int(value)
        else:
            value = float(value)
        values[spec.name] = value
    return Profile(**values)


def shipped_profiles() -> list[str]:
    """Names of the profiles shipped with the package."""
    folder = resources.files("soccerdecide.humanoid") / "profiles"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".json"))


def load_profile(name_or_path: str | Path) -> Profile:
    """A shipped profile by name (`t1`, `nao2012`) or a profile JSON file by path."""
    text_name = str(name_or_path)
    path = Path(text_name)
    if not text_name.endswith(".json") and path.parent == Path(".") and not path.exists():
        if text_name not in shipped_profiles():
            raise ProfileError(f"unknown profile '{text_name}' (shipped: {', '.join(shipped_profiles())}; "
                               "or give a path to a .json file)")
        res = resources.files("soccerdecide.humanoid") / "profiles" / f"{text_name}.json"
        return profile_from_dict(_parse(res.read_text(encoding="utf-8"), f"{text_name}.json"), f"{text_name}.json")
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProfileError(f"{path}: profile file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileError(f"{path}: cannot read profile ({exc.__class__.__name__})") from None
    return profile_from_dict(_parse(text, str(path)), str(path))


def _parse(text: str, source: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ProfileError(f"{source}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
