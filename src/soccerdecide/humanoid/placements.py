"""Drop-ball placements: where the ball and the robot start an episode (seeded, or given).

Placements are drawn inside the field with a margin and with a bounded robot-ball distance, so that
trials in different worlds (same seed -> same placement) are comparable.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.field import Field


@dataclass(frozen=True)
class PlacementRules:
    """Bounds for random placements: field margin (m) and robot-ball start distance range (m)."""

    margin: float = 1.0
    min_distance: float = 1.0
    max_distance: float = 8.0

    def __post_init__(self) -> None:
        if self.margin < 0 or self.min_distance < 0 or self.max_distance < self.min_distance:
            raise SoccerdecideError(
                f"bad placement rules: margin {self.margin}, distance {self.min_distance}-{self.max_distance} m")


@dataclass(frozen=True)
class Placement:
    """Start of an episode: ball (x, y) and robot (x, y, theta rad), field frame."""

    ball: tuple[float, float]
    robot: tuple[float, float, float]


DEFAULT_RULES = PlacementRules()


def draw_placement(seed: int, field: Field, rules: PlacementRules = DEFAULT_RULES) -> Placement:
    """A random placement from `seed`: ball inside the margin, robot at a bounded distance, any heading."""
    rng = random.Random(f"placement:{int(seed)}")
    hx, hy = field.half_length - rules.margin, field.half_width - rules.margin
    if hx <= 0 or hy <= 0:
        raise SoccerdecideError(f"placement margin {rules.margin} m leaves no room on field '{field.name}'")
    for _ in range(10_000):
        bx, by = rng.uniform(-hx, hx), rng.uniform(-hy, hy)
        dist = rng.uniform(rules.min_distance, rules.max_distance)
        ang = rng.uniform(-math.pi, math.pi)
        rx, ry = bx + dist * math.cos(ang), by + dist * math.sin(ang)
        if abs(rx) <= hx and abs(ry) <= hy:
            theta = rng.uniform(-math.pi, math.pi)
            return Placement((bx, by), (rx, ry, theta))
    raise SoccerdecideError(f"no placement fits field '{field.name}' with {rules}")  # pragma: no cover


def check_placement(field: Field, ball: tuple[float, float] | None,
                    robot: tuple[float, float, float] | None) -> None:
    """One-line error if a given ball is off the field or a given robot is outside field + border."""
    if ball is not None:
        if len(ball) != 2 or not all(math.isfinite(v) for v in ball):
            raise SoccerdecideError(f"ball position must be two finite numbers (x, y), got {ball!r}")
        if not field.contains(ball[0], ball[1]):
            raise SoccerdecideError(f"ball ({ball[0]:g}, {ball[1]:g}) is off the {field.name} field "
                                    f"(|x| <= {field.half_length:g}, |y| <= {field.half_width:g})")
    if robot is not None:
        if len(robot) != 3 or not all(math.isfinite(v) for v in robot):
            raise SoccerdecideError(f"robot pose must be three finite numbers (x, y, theta), got {robot!r}")
        if not field.contains(robot[0], robot[1], margin=-field.border):
            raise SoccerdecideError(f"robot ({robot[0]:g}, {robot[1]:g}) is outside the {field.name} field "
                                    f"and its {field.border:g} m border")
