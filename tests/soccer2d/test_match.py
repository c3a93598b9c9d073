"""The embedded simulator end to end: determinism, noise off, bad commands, view cone."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team, make_teams

from .helpers import IdleTeam, ScriptTeam


def play(tmp_path: Path, seed: int, tag: str, cycles: int = 300, noise: bool = True) -> tuple[bytes, bytes]:
    left, right = make_teams("simple", "simple")
    rcg, rcl = tmp_path / f"{tag}.rcg", tmp_path / f"{tag}.rcl"
    Match(left, right, seed=seed, noise=noise, rcg=rcg, rcl=rcl, kick_off_wait=5).run(cycles)
    return rcg.read_bytes(), rcl.read_bytes()


def test_same_seed_same_log_bytes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # the result line carries the start date (minutes): fixed, so two games straddling a minute agree
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    a = play(tmp_path, 7, "a")
    b = play(tmp_path, 7, "b")
    c = play(tmp_path, 8, "c")
    assert a == b
    assert a[0] != c[0]


def test_noise_off_is_deterministic_across_seeds_for_the_physics(tmp_path: Path) -> None:
    # with noise off only the referee's random placements and the player order use the seed; the
    # ball roll of an idle game is the exact equation
    m = Match(IdleTeam("L"), IdleTeam("R"), seed=3, noise=False, kick_off_wait=1)
    m.cycle()
    m.ref.change_play_mode("play_on")
    m.phys.place_ball(0.0, 0.0, 2.0, 1.0)
    for _ in range(10):
        m.cycle()
    assert m.phys.ball_pos[0] == pytest.approx(2.0 * (1 - 0.94 ** 10) / 0.06, rel=1e-12)
    assert m.phys.ball_pos[1] == pytest.approx(1.0 * (1 - 0.94 ** 10) / 0.06, rel=1e-12)


def test_bad_commands_are_counted_and_never_crash() -> None:
    def bad(k: int, world, c) -> None:
        if k == 1:
            c.send("(fly 10)")                 # unknown
        elif k == 2:
            c.dash(500.0)                      # out of range -> bounded to 100
        elif k == 3:
            c.dash(50.0)
            c.turn(30.0)                       # second body command in the cycle: ignored
        elif k == 4:
            c.dash(float("nan"))               # not finite -> lower bound
        elif k == 5 and world.playmode == "kick_off_l":
            c.move(0.0, 0.0)                   # move after the kick-off is called: not allowed
        elif k == 6:
            c.send("(dash 100")                # unbalanced
        elif k == 7:
            c.dash("fast")                     # not a number
        elif k == 8:
            raise RuntimeError("agent bug")    # the agent itself crashes
        elif k == 9:
            c.send("(turn 10)(bogus)(dash 100)")  # turn runs, the rest is dropped

    m = Match(ScriptTeam("BAD", bad), IdleTeam("IDLE"), seed=1, kick_off_wait=2)
    result = m.run(40)
    n = result.commands.by_kind()
    cycles = result.steps
    assert n["unknown"] == 4 * cycles        # k=1, 6, 7, 9 every cycle
    assert n["out_of_range"] == 2 * cycles   # k=2, 4
    assert n["repeated"] == cycles           # k=3
    assert n["not_allowed"] == result.time   # k=5 in every cycle of kick_off_l (time 0 .. 39)
    assert result.agent_errors == cycles
    assert m.phys.counts[9, 2] == cycles and m.phys.counts[9, 1] == 0  # turn done, dash dropped
    assert m.phys.counts[2, 1] == cycles and m.phys.counts[3, 2] == 0


def test_kick_off_game_runs_to_requested_cycles(tmp_path: Path) -> None:
    left, right = make_teams("simple", "simple")
    result = Match(left, right, seed=2, kick_off_wait=3).run(120)
    assert result.time == 120
    assert result.left == "simple_A" and result.right == "simple_B"


def test_view_cone_hides_players_behind() -> None:
    seen = {}

    def look(k: int, world, c) -> None:
        if k == 0 and world.playmode != "before_kick_off":
            seen["vis"] = world.visible
            seen["me"] = world.me
            seen["ball"] = world.ball
            seen["hidden"] = [world.player(j) for j in range(22)]

    m = Match(ScriptTeam("EYE", look), IdleTeam("IDLE"), seed=1, view_cone=True, kick_off_wait=1)
    m.run(3)
    vis = seen["vis"]
    assert vis[0] and not vis.all()  # the goalie at -x looking +x does not see everyone
    hidden = int(next(k for k in range(22) if not vis[k]))
    assert not math.isnan(m.team_view("l").pos[hidden, 0])  # it exists, the goalie just cannot see it
    assert math.isnan(seen["hidden"][hidden].x) and math.isnan(seen["hidden"][hidden].body)
    assert not math.isnan(seen["me"].x)


def test_right_team_sees_a_mirrored_world() -> None:
    m = Match(IdleTeam("L"), IdleTeam("R"), seed=1, kick_off_wait=1)
    m.phys.place_ball(10.0, 5.0)
    m.phys.place_player(11, 20.0, -3.0, body_deg=180.0)
    view = m.team_view("r")
    assert tuple(view.ball_pos) == (-10.0, -5.0)
    assert tuple(view.pos[0]) == (-20.0, 3.0) and view.body[0] == pytest.approx(0.0)


def test_team_errors_are_one_line() -> None:
    import soccerdecide.engine.soccer2d  # noqa: F401  (registers `model`, as the command-line tools do)

    with pytest.raises(SoccerdecideError, match=r"^unknown team 'hero' \(known: base, calib, cutback, eager, formation, keeper, model, scheme, simple, talk, wary\)$"):
        make_team("hero")
    with pytest.raises(SoccerdecideError, match="both teams are named 'X'"):
        Match(IdleTeam("X"), IdleTeam("X"))
    with pytest.raises(SoccerdecideError, match="not valid for the server"):
        Match(IdleTeam("bad name"), IdleTeam("Y"))


class TypedTeam(IdleTeam):
    def __init__(self, name: str, ids: list[int]) -> None:
        super().__init__(name)
        self.ids = ids

    def choose_types(self, types) -> list[int]:
        return self.ids


def test_heterogeneous_types_are_applied_and_checked() -> None:
    m = Match(TypedTeam("T", [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]), IdleTeam("I"), seed=3)
    assert list(m.phys.type_id[:11]) == list(range(11)) and not m.phys.type_id[11:].any()
    t5 = m.player_types[5]
    assert m.phys.kickable_area[5] == pytest.approx(t5.player_size + 0.085 + t5.kickable_margin)
    assert m.phys.effort[5] == t5.effort_max
    with pytest.raises(SoccerdecideError, match=r"uses player type 3 2 times; the server allows pt_max = 1"):
        Match(TypedTeam("T", [0, 3, 3] + [0] * 8), IdleTeam("I"))
    with pytest.raises(SoccerdecideError, match=r"need 11 ids in 0..17"):
        Match(TypedTeam("T", [0] * 10), IdleTeam("I"))
