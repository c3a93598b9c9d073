"""Our team's online coach (rcssserver's port 6002): heterogeneous types by role, before the kick-off.

Without a coach, rcssserver 19 gives a team's players their types at the first kick-off by uniform
number (`Team::assignPlayerTypes`: the goalie first, then each player the lowest type id not used
yet, so unum k plays type k - 1), whatever the player's role or the type's speed. HELIOS-base's coach
(`SampleCoach::doFirstSubstitute`) instead keeps the default type for its goalie and hands each
field player, in an order of roles, the fastest type left (`getFastestType`: the highest real top
speed, then the fewest cycles to reach it, then the lowest stamina a cycle at top speed; each type at
most `pt_max` times a team). `first_substitution` does the same for our roles (`ROLE_PRIORITY`),
and `run_coach` connects, asks for it before the kick-off (when rcssserver counts no substitution,
`Team::substitute`), reports the server's answers and leaves: the types stay.

Written by hand: no library speaks the coach protocol; the type measures are librcsc's
(`PlayerType::initAdditionalParams`, `getOneStepStaminaComsumption`), without its stamina model
(the few cycles to top speed start from full stamina, where it changes nothing).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from soccerdecide.soccer2d.server.params import PlayerType
from soccerdecide.soccer2d.team.rcss.client import UdpClient
from soccerdecide.soccer2d.team.rcss.messages import Ok, Params, ServerError, Warning_

# our base team's roles (teams/base.py HOME): 1 goalie; 2, 5 full backs; 3, 4 centre backs; 6, 8 wide
# and 7 centre midfield; 9, 11 wide and 10 centre forward. HELIOS-base's order of roles mapped onto
# ours: centre forward, centre backs, wide attackers, centre half, full backs, the other midfielders.
ROLE_PRIORITY = (10, 3, 4, 9, 11, 7, 2, 5, 6, 8)
GOALIE = 1
DEFAULT_TYPE = 0


@dataclass(frozen=True)
class TypeSpeed:
    """How fast a type runs: librcsc's real top speed, cycles to reach it, stamina a cycle there."""

    id: int
    real_speed_max: float
    cycles_to_max: int
    stamina_per_cycle: float


def type_speed(t: PlayerType, max_dash_power: float = 100.0) -> TypeSpeed:
    """librcsc's `realSpeedMax`, `cyclesToReachMaxSpeed` and `getOneStepStaminaComsumption` of a type."""
    accel = max_dash_power * t.dash_power_rate * t.effort_max
    real_max = min(t.player_speed_max, accel / (1.0 - t.player_decay))
    speed, cycles = 0.0, -1
    for counter in range(1, 51):
        step = min(accel, t.player_speed_max - speed)
        speed += step
        if speed >= real_max - 0.01:
            cycles = counter
            break
        speed *= t.player_decay
    keep = min(max_dash_power, t.player_speed_max * (1.0 - t.player_decay) / (t.effort_max * t.dash_power_rate))
    return TypeSpeed(t.id, real_max, cycles if cycles > 0 else 51, keep - t.stamina_inc_max)


def _fastest(candidates: list[TypeSpeed]) -> TypeSpeed:
    """librcsc `getFastestType`: among the types within 0.01 of the top speed, the fewest cycles to
    reach it, then the least stamina."""
    ordered = sorted(candidates, key=lambda c: -c.real_speed_max)
    best = ordered[0]
    for c in ordered[1:]:
        if c.real_speed_max < best.real_speed_max - 0.01:
            break
        if c.cycles_to_max < best.cycles_to_max or (
                c.cycles_to_max == best.cycles_to_max and c.stamina_per_cycle < best.stamina_per_cycle):
            best = c
    return best


def first_substitution(types: list[PlayerType], *, pt_max: int = 1, players: tuple[int, ...] = tuple(range(1, 12)),
                       priority: tuple[int, ...] = ROLE_PRIORITY, max_dash_power: float = 100.0) -> dict[int, int]:
    """unum -> type id for the players present: the goalie the default type, the others by `priority`
    the fastest type left (each type `pt_max` times; a player missing from `players` is skipped)."""
    candidates = [type_speed(t, max_dash_power) for t in types for _ in range(pt_max)]
    out: dict[int, int] = {}
    if GOALIE in players:
        out[GOALIE] = DEFAULT_TYPE
        default = next((c for c in candidates if c.id == DEFAULT_TYPE), None)
        if default is not None:
            candidates.remove(default)
    for unum in priority:
        if unum not in players or not candidates:
            continue
        best = _fastest(candidates)
        candidates.remove(best)
        out[unum] = best.id
    return out


@dataclass
class CoachReport:
    """What the coach asked for and what the server answered, per unum."""

    side: str | None = None
    assigned: dict[int, int] = field(default_factory=dict)
    answers: dict[int, str] = field(default_factory=dict)
    error: str | None = None

    @property
    def accepted(self) -> int:
        return sum(1 for a in self.answers.values() if a.startswith("(ok "))

    def as_dict(self) -> dict:
        """The report as JSON-ready data (unums as strings), as `soccer2d play --report` writes it."""
        return {"side": self.side, "assigned": {str(u): t for u, t in self.assigned.items()},
                "answers": {str(u): a for u, a in self.answers.items()}, "error": self.error}


def coach_line(coach: dict) -> str:
    """`coach: types 1:0 10:8 ... (11 of 11 taken)` from a report's data (`CoachReport.as_dict`), or the
    coach's error; what `soccer2d play --coach` and `soccer2d realgame --coach` print."""
    taken = sum(1 for a in coach["answers"].values() if a.startswith("(ok "))
    said = coach["error"] or f"{taken} of {len(coach['assigned'])} taken"
    return "coach: types " + " ".join(f"{u}:{t}" for u, t in coach["assigned"].items()) + f" ({said})"


def _read_types(client: UdpClient, seconds: float) -> tuple[list[PlayerType], int, float]:
    """The player types, pt_max and max_dash_power from the messages after the init reply."""
    from soccerdecide.soccer2d.team.rcss.world import RemoteWorld

    known = RemoteWorld("coach")  # it reads the parameter messages as a player's world does
    expected = None
    seen: set[int] = set()
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        msg = client.receive(deadline - time.monotonic())
        if not isinstance(msg, Params):
            continue
        known.update(msg)
        if msg.kind == "player_param":
            expected = int(known.pp.player_types)
        elif msg.kind == "player_type":
            seen.add(int(msg.values.get("id", -1)))
        if expected is not None and len(seen) >= expected:
            break
    return list(known.player_types), int(known.pp.pt_max), float(known.sp.max_dash_power)


def run_coach(host: str, port: int, team: str, *, players: tuple[int, ...] = tuple(range(1, 12)),
              version: int = 19, timeout: float = 2.0) -> CoachReport:
    """Connect as `team`'s online coach, make the first substitution, leave (see the module docstring)."""
    report = CoachReport()
    client = UdpClient(host, port, loss_timeout=timeout)
    try:
        reply = client.wait_init(f"(init {team} (version {version}))")
        report.side = reply.side
        types, pt_max, max_dash = _read_types(client, timeout)
        report.assigned = first_substitution(types, pt_max=max(1, pt_max), players=players, max_dash_power=max_dash)
        for unum, tid in report.assigned.items():
            client.send(f"(change_player_type {unum} {tid})")
            report.answers[unum] = _answer(client, timeout)
        client.send("(bye)")
    except Exception as exc:  # a coach that cannot help must not stop the team: say why, play on
        report.error = f"{exc.__class__.__name__}: {exc}"
    finally:
        client.close()
    return report


def _answer(client: UdpClient, timeout: float) -> str:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        msg = client.receive(deadline - time.monotonic())
        if isinstance(msg, Ok) and msg.command == "change_player_type":
            return "(ok change_player_type " + " ".join(str(a) for a in msg.args) + ")"
        if isinstance(msg, (ServerError, Warning_)):
            kind = "error" if isinstance(msg, ServerError) else "warning"
            return f"({kind} {msg.text})"
    return "(no answer)"
