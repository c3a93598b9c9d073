"""`formation`: the base team with HELIOS-base's own positioning (opt-in; `base` is unchanged).

Every player off the ball goes to the home place HELIOS-base would give him: the place its Delaunay
formation files (`formation_dt`) interpolate for the *focus point*, the ball where the first player of
either team will reach it (helios-base `Strategy::updatePosition`: the ball's inertia point after the
smallest intercept step of both teams), with the formation of the situation (`Strategy::getFormation`:
in play the defence one when the opponents reach the ball two cycles sooner, the offence one when we
do, else the normal one; at set plays the set-play ones), and no further forward than the offside line
less 1 m (or the point where our first player traps the ball). HELIOS-base's default `formations-dt`
has the same samples in its normal, defence and offence files, so in play the situation changes
nothing there; other formation directories may differ.

Why: the base team's 4-3-3 and its defending block were hand-set; read from real games against
HELIOS-base (docs/rcss2d.md), HELIOS's goals come from the space 9-19 m out in the middle while our
block stood deep, and our ball holder never got beyond x = +7. HELIOS's own formation keeps a compact
block that pushes up with the ball (its back line at x = -16 with the ball on the centre spot, ours at
about -33) and forwards near the offside line.

Everything else (interception, pressing, tackles, the goalie, set-play kicks, the offence planner)
is the base team's; `formation:nomark` also leaves out the base team's man-marking in our half
(HELIOS-base does not mark: its players keep their formation places).
"""

from __future__ import annotations

import math

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team.formation_dt import DelaunayFormation, helios_formations
from soccerdecide.soccer2d.team.skills.low import Me
from soccerdecide.soccer2d.team.teams import offence
from soccerdecide.soccer2d.team.teams.base import BaseAgent, BaseTeam, TeamBrain, base_selector

SITUATION_STEPS = 2  # cycles one team must be sooner at the ball for the defence/offence formation
OFFSIDE_GAP = 1.0  # m behind the offside line
FOCUS_STEP_MAX = 50  # cycles: a later interception counts as this far along the ball's path
TRAP_STEP_MAX = 50  # our first player's trap point moves the offside limit when he gets there this soon
KICK_IN_MODES = ("kick_in", "corner_kick")


def situation(our_min: float, opp_min: float) -> str:
    """helios-base's play-on situation from the two teams' fastest interception steps."""
    if opp_min <= our_min - SITUATION_STEPS:
        return "defense"
    if our_min <= opp_min - SITUATION_STEPS:
        return "offense"
    return "normal"


def set_play_formation(mode_base: str, ours: bool) -> str:
    """The formation at a set play: ours at a kick-in or corner, ours at another, or theirs."""
    if not ours:
        return "setplay_opp"
    return "kickin_our" if mode_base in KICK_IN_MODES else "setplay_our"


class FormationAgent(BaseAgent):
    """A base agent whose formation places (`home`) come from Delaunay formations."""

    def __init__(self, index: int, brain: TeamBrain, formations: dict[str, DelaunayFormation],
                 mark: bool = True) -> None:
        super().__init__(index, brain, base_selector, defend=True, offence=True)
        self.formations = formations
        self.marks = mark
        self._w: WorldModel | None = None

    def act(self, w: WorldModel, c: Commands) -> None:
        self._w = w
        super().act(w, c)

    def mark(self, w: WorldModel, c: Commands, me: Me, plan: dict) -> bool:
        return self.marks and super().mark(w, c, me, plan)

    def home(self, index: int, bx: float, by: float, defending: bool) -> tuple[float, float]:
        w = self._w
        if w is None:
            return super().home(index, bx, by, defending)
        v = w.view
        key = ("formation_focus", bx, by)
        cached = v.cache.get(key)
        if cached is None:
            cached = v.cache[key] = focus_and_limit(w, bx, by)
        fx, fy, name, max_x = cached
        x, y = self.formations[name].position(index + 1, fx, fy)
        if index > 0:
            x = min(x, max_x)
        return x, y


def focus_and_limit(w: WorldModel, bx: float, by: float) -> tuple[float, float, str, float]:
    """(focus x, focus y, formation name, the x no home place may pass) for this cycle.

    In play the focus is the ball's point on its path after the fewest intercept cycles of anybody
    (the plan's), the formation the situation's; at set plays the ball itself and the set-play
    formation. The limit is the offside line (second-last opponent, at least the ball and half-way)
    or our first player's trap point if farther, less `OFFSIDE_GAP`."""
    v = w.view
    plan = v.cache.get("base")
    line = offence.offside_line(w)
    if w.playmode != "play_on":
        return bx, by, set_play_formation(w.mode_base, w.mode_side == "our"), line - OFFSIDE_GAP
    if plan is None:
        return bx, by, "normal", line - OFFSIDE_GAP
    cycles = plan["cycles"]
    ours = [float(t) for t in cycles[:11]]
    opp = [float(t) for t in cycles[11:]]
    our_min, opp_min = min(ours), min(opp)
    path = plan["path"]
    step = min(our_min, opp_min, FOCUS_STEP_MAX)
    k = min(int(step) if math.isfinite(step) else 0, len(path) - 1)
    fx, fy = float(path[k, 0]), float(path[k, 1])
    if our_min < TRAP_STEP_MAX:
        line = max(line, float(path[min(int(our_min), len(path) - 1), 0]))
    return fx, fy, situation(our_min, opp_min), line - OFFSIDE_GAP


class FormationTeam(BaseTeam):
    """The base team with HELIOS-base's Delaunay formations (`formation`, `formation:nomark`)."""

    def __init__(self, name: str = "formation", mark: bool = True, directory: str | None = None) -> None:
        super().__init__(name)
        self.mark = mark
        self.formations = helios_formations(directory)

    def create_agents(self, side: str) -> list[BaseAgent]:
        brain = TeamBrain(own_kicks=True)
        self.brains.append(brain)
        return [FormationAgent(k, brain, self.formations, self.mark) for k in range(11)]


def make(name: str, arg: str | None) -> FormationTeam:
    """The registry's factory: `formation` or `formation:nomark`."""
    if arg not in (None, "nomark"):
        raise SoccerdecideError(f"team 'formation' takes no argument or 'nomark' (got 'formation:{arg}')")
    return FormationTeam(name, mark=arg is None)
