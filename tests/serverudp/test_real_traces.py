"""Noise-free traces of the real rcssserver 19, replayed in our server's match at the printed precision.

Each slow test records its trace now (`rcss_trace.py`, inside `unshare --net`); the fast tests replay
the same traces as stored in tests/serverudp/traces/ (recorded once by `python -m
tests.serverudp.test_real_traces DIR`, no stack needed to replay). The replay (`trace_replay.py`)
runs the same commands in the UDP server's `Match` (physics and referee, two-legs dash) and compares
every value the server prints in its `fullstate` (`%.6g`), its play mode, and the ball's and each
player's part of the game log's show line byte for byte. The situations are the ones the shared
traces do not cover and that issue 24 names: dashes the player cannot pay (server 19's two legs then
push unequally and the body turns), backward and side dashes at every angle step, collisions between
players, with the ball and with a post (a collision's `-0` velocity is `0` a cycle later, as the
server's wind term makes it), tackles, a goalie's catch, kicks on a moving ball, turns at speed, and
stamina, effort and recovery over a half. Under CI a missing stack fails; elsewhere it skips.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from soccerdecide.cli.soccer2d_server_cmd import server_wrapper
from soccerdecide.soccer2d.team.rcss.stack import namespace_prefix, namespace_problem
from tests.serverudp.rcss_trace import read_trace, script_of
from tests.serverudp.trace_replay import replay

TRACES = Path(__file__).parent / "traces"
NOTHING = [[]]


def _idle(n_players: int) -> list[list[str]]:
    return [[] for _ in range(n_players)]


_FOUL_OPTIONS = ["server::coach_w_referee=true", "server::foul_detect_probability=1",
                 "server::tackle_exponent=100", "server::foul_exponent=100"]
_FOUL_SCENE = ["(move (player PROBE 1) -50 0 0 0 0)", "(move (player EBORP 1) -49.4 0.3 0 0 0)",
               "(move (ball) -48.7 0.3 0 0 0)"]

SCRIPTS = {
    "exhausted_dash": {"options": ["server::stamina_max=300"], "start": [-10, 5],
                       "script": [["(dash 100)"]] * 30 + [[]] * 5},
    "back_and_side_dash": {"options": ["server::min_dash_power=-100"], "start": [0, -5],
                           "script": [["(dash -100)"]] * 4 + [["(dash 100 90)"]] * 3 + [["(dash 80 -45)"]] * 3
                           + [["(dash 100 180)"]] * 3 + [["(dash 50 135)"]] * 2 + [["(dash -60 30)"]] * 2
                           + [["(turn 40)"], ["(dash 100 -90)"], ["(dash 100 -170)"]] + [[]] * 4},
    # every dash direction step of 15 degrees, forward and negative power, the player tiring
    "dash_every_angle": {"options": ["server::min_dash_power=-100", "server::stamina_max=2000"], "start": [5, 5],
                         "script": [[f"(dash {p} {a})"] for a in range(-180, 181, 15) for p in (100, -70)]
                         + [[]] * 3},
    # players head-on, a ball rolling into a standing player, a player into the post, idle after
    "collisions": {"players": [{"side": "l", "start": [-10, 0]}, {"side": "r", "start": [-7, 0.2]},
                               {"side": "l", "start": [0, 5]}, {"side": "l", "start": [50, 7.4]},
                               {"side": "l", "start": [-25, 0]}, {"side": "r", "start": [20, -10]}],
                   "ball": [-22.5, 0.1, -0.6, 0],
                   "setup": ["(move (player EBORP 1) -7 0.2 180 0 0)", "(move (player EBORP 2) -20 10 -90 0 0)"],
                   "script": [[["(dash 50)"], ["(dash 50)"], ["(dash 20)"], ["(dash 40)"], [], ["(dash 60)"]]] * 4
                   + [[[], [], ["(dash 20)"], ["(dash 40)"], [], ["(dash 60)"]]] * 6 + [_idle(6)] * 8},
    # a ball rolling to the player, kicked as it arrives, chased and kicked again while it still rolls
    "kick_moving_ball": {"players": [{"side": "l", "start": [5, 3]}], "ball": [7.5, 3.3, -0.5, 0],
                         "script": [[[]]] * 2 + [[["(kick 30 90)"]], [["(kick 40 -60)"]], [["(kick 100 180)"]],
                                                 [["(kick 50 0)"]]] + [[[]]] * 8},
    # a turn and a neck turn at every speed: the turn is divided by 1 + inertia_moment * speed
    "turn_at_speed": {"players": [{"side": "l", "start": [-20, -10]}],
                      "script": [[["(dash 100)"]]] * 4 + [[["(turn 60)"]], [["(dash 100)"]], [["(turn -90)"]],
                                                          [["(turn 180)", "(turn_neck 45)"]], [["(dash 100 45)"]],
                                                          [["(turn -180)", "(turn_neck -90)"]], [["(turn 30)"]],
                                                          [["(dash -100)"]], [["(turn 45)", "(turn_neck 200)"]]]
                      + [[["(turn 20)"]]] * 4 + [[[]]] * 3},
    # tackles: the ball ahead (success), afterwards frozen for tackle_cycles; a tackle out of reach
    "tackles": {"players": [{"side": "l", "start": [5, 0]}, {"side": "r", "start": [10, 10]}],
                "ball": [5.45, 0.02], "setup": ["(move (player EBORP 1) 10 10 -90 0 0)"],
                "script": [[["(tackle 30)"], ["(tackle 0)"]]] + [[["(dash 100)"], ["(dash 100)"]]] * 12
                + [[["(tackle -100)"], []]] + [_idle(2)] * 4},
    # a goalie catches a rolling ball (coach mode: no referee, so play goes on), then kicks it; a field player dashes
    "catch": {"players": [{"side": "l", "start": [-45, 0], "goalie": True}, {"side": "r", "start": [-30, 20]}],
              "ball": [-40, 0.2, -1.2, 0],
              "script": [_idle(2)] * 3 + [[["(catch 0)"], []]] + [_idle(2)] * 3 + [[["(move -42 5)"], []]]
              + [_idle(2)] * 2 + [[["(kick 80 20)"], []]] + [[[], ["(dash 50)"]]] * 8},
    # the foul referee (coach mode with its referee): the right 1 dribbles out of the left goal area, the
    # left 1 tackles through him from behind (a charge, always called: foul_detect_probability 1; the
    # tackle cannot fail: tackle_exponent 100); foul_charge_l, the ball out of the goal area, the left
    # side cleared from it in the last 5 of the 30 cycles, then the right side's indirect free kick.
    # The trainer sets the scene in play_on (before kick-off the referee would clear it).
    "foul_charge": {"options": _FOUL_OPTIONS,
                    "players": [{"side": "l", "start": [-20, 0]}, {"side": "r", "start": [20, 0]}],
                    "trainer_script": [_FOUL_SCENE],
                    "script": [[[], ["(dash 20)"]], [["(tackle 0)"], ["(dash 20)"]]] + [_idle(2)] * 40},
    # the intentional foul (`(tackle 0 on)`: foul_exponent 100): the victim is frozen for foul_cycles (his
    # dashes do nothing), the tackler has no tackle cycles and gets a yellow card (the show's state bits)
    "intentional_foul": {"options": _FOUL_OPTIONS,
                         "players": [{"side": "l", "start": [-20, 0]}, {"side": "r", "start": [20, 0]}],
                         "trainer_script": [_FOUL_SCENE],
                         "script": [[[], ["(dash 20)"]], [["(tackle 0 on)"], ["(dash 20)"]]]
                         + [[[], ["(dash 50)"]]] * 8 + [_idle(2)] * 30},
    # stamina, effort, recovery and capacity over a half (3000 cycles): runs and rests, values every 20 cycles
    "stamina_half": {"players": [{"side": "l", "start": [-50, -30]}], "keep_every": 20,
                     "setup": ["(move (player PROBE 1) -50 -30 0 0 0)"],
                     "script": ([[["(dash 100)"]]] * 150 + [[["(turn 180)"]]] + [[["(dash 100)"]]] * 150
                                + [[["(turn 180)"]]] + [[[]]] * 198) * 6},
}


def stored_name(name: str) -> str:
    return f"{name}.jsonl.gz" if name == "stamina_half" else f"{name}.jsonl"


def record_trace(rcssserver: Path, env: dict, name: str, out: Path, script: dict | None = None) -> None:
    spec = {"name": name, "rcssserver": str(rcssserver), **(script if script is not None else SCRIPTS[name])}
    spec_path = out.with_name(f"{name}.spec.json")
    spec_path.write_text(json.dumps(spec))
    proc = subprocess.run(namespace_prefix() + [sys.executable, "-m", "tests.serverudp.rcss_trace", str(spec_path),
                                                str(out)], env=env, capture_output=True, text=True, timeout=300)
    spec_path.unlink()
    assert proc.returncode == 0 and out.is_file(), proc.stderr[-2000:]


def _check(name: str, header: dict, rows: list[dict]) -> None:
    n_cycles = len(script_of(SCRIPTS[name]))
    assert len(rows) >= n_cycles
    compared = replay(header, rows)
    assert compared >= 10 * len([r for r in rows if "players" in r or "player" in r])




@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_fresh_real_trace_replayed_number_for_number(real_stack, tmp_path, name):
    out = tmp_path / stored_name(name)
    record_trace(real_stack.rcssserver, real_stack.env(), name, out)
    _check(name, *read_trace(out))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_our_udp_server_plays_the_stored_trace_as_rcssserver(tmp_path, name):
    """The same recorder, the same UDP messages, our `soccer2d server` in place of rcssserver: every
    value of every `fullstate` the player got, and the play mode, are the real server's."""
    problem = namespace_problem()
    if problem:
        pytest.skip(problem)
    out = tmp_path / stored_name(name)
    record_trace(server_wrapper(tmp_path), dict(os.environ), name, out)
    _, ours = read_trace(out)
    _, real = read_trace(TRACES / stored_name(name))
    assert len(ours) == len(real)
    for got, want in zip(ours, real, strict=True):
        for key in ("ball", "players", "pmode", "cmds"):
            assert got.get(key) == want.get(key), (name, want["t"], key, got.get(key), want.get(key))


@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_stored_real_trace_replayed_number_for_number(name):
    """The same traces as recorded once (tests/serverudp/traces/, by the test above): no stack needed."""
    _check(name, *read_trace(TRACES / stored_name(name)))


def test_collision_leaves_minus_zero_for_one_cycle_only():
    """The `-0` fix: after the ball bounced off a standing player its y velocity is `-0` in the
    server's log for one cycle, then `0` (the server adds its (0, 0) wind every step); ours too."""
    header, rows = read_trace(TRACES / stored_name("collisions"))
    ball_vy = [r["show"][5:r["show"].index(")", 5)].split()[3] for r in rows if "show" in r]
    assert "-0" in ball_vy
    first = ball_vy.index("-0")
    assert ball_vy[first + 1] == "0"
    replay(header, rows)


if __name__ == "__main__":  # record the stored traces again: python -m tests.serverudp.test_real_traces [NAME...]
    from soccerdecide.soccer2d.team.rcss.stack import find_stack
    from tests.serverudp.test_noise import NOISE_SPECS

    stack = find_stack()
    for trace in sys.argv[1:] or sorted(SCRIPTS) + sorted(NOISE_SPECS):
        if trace in NOISE_SPECS:
            record_trace(stack.rcssserver, stack.env(), trace, TRACES / f"{trace}.jsonl.gz", NOISE_SPECS[trace])
        else:
            record_trace(stack.rcssserver, stack.env(), trace, TRACES / stored_name(trace))
        print("recorded", trace)
