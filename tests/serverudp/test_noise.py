"""Noise as rcssserver 19 draws it: the same scripted situation repeated with noise on, in the real
server (samples recorded through its trainer, tests/serverudp/traces/*_noise.jsonl) and in ours, and
each drawn quantity compared with a two-sample Kolmogorov-Smirnov test (scipy.stats.ks_2samp).

Each cycle the trainer puts the player back at (-10, 0), facing 0, at rest (and the ball 0.7 m in
front for the kick, and full stamina for the dash); the player then dashes 100, kicks 100 or turns 90.
What the next `fullstate` shows is one draw: the dash's position after the step (player_rand on the
velocity), the kicked ball's position (kick_rand, then ball_rand), the turned body (the moment times
1 + U(-player_rand, player_rand)). `see` has no random noise in rcssserver (distances and directions
are quantised deterministically; test_protocol.py checks a see byte for byte), so there is nothing
to draw there. The fast test draws ours in-process (the UDP server's `Match`, noise on, three seeds);
the slow one records the real server again and runs our `soccer2d server` through the same recorder.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from scipy.stats import ks_2samp

from soccerdecide.cli.soccer2d_server_cmd import server_wrapper
from soccerdecide.soccer2d.server.commands import parse_command
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams
from soccerdecide.soccer2d.team.rcss.stack import namespace_problem
from tests.serverudp.rcss_trace import read_trace
from tests.serverudp.test_real_traces import TRACES, record_trace
from tests.serverudp.trace_replay import _Remote, trainer_command

N = 300
_HOME = "(move (player PROBE 1) -10 0 0 0 0)"
NOISE_SPECS = {
    "dash_noise": {"trainer_script": [[_HOME, "(recover)"]] * N + [[]], "script": [[["(dash 100)"]]] * N + [[[]]]},
    "kick_noise": {"trainer_script": [[_HOME, "(move (ball) -9.3 0 0 0 0)"]] * N + [[]],
                   "script": [[["(kick 100 0)"]]] * N + [[[]]]},
    "turn_noise": {"trainer_script": [[_HOME]] * N + [[]], "script": [[["(turn 90)"]]] * N + [[[]]]},
}
for _spec in NOISE_SPECS.values():
    _spec.update({"noise": True, "show": False, "players": [{"side": "l", "start": [-10, 0]}]})
# what each draw is: (row part, field) of the row after the command
DRAWN = {"dash_noise": [("players", "x"), ("players", "y")], "kick_noise": [("ball", 0), ("ball", 1)],
         "turn_noise": [("players", "body")]}
MIN_P = 1e-3  # reject equality below this (each test is deterministic: stored samples, fixed seeds)


def samples_of(name: str, rows: list[dict]) -> dict[str, np.ndarray]:
    out = {}
    for part, field in DRAWN[name]:
        if part == "ball":
            vals = [r["ball"][field] for r in rows[1:N + 1]]
        else:
            vals = [r["players"]["l1"][field] for r in rows[1:N + 1]]
        out[f"{part}.{field}"] = np.array(vals)
    return out


def draw_ours(name: str, seed: int) -> dict[str, np.ndarray]:
    """Our draws, in-process: the UDP server's match with noise on, the trace's script."""
    spec = NOISE_SPECS[name]
    header, real_rows = read_trace(TRACES / f"{name}.jsonl.gz")
    sp = ServerParams()
    sp.apply_options(header["server_options"])
    match = Match(_Remote("PROBE"), _Remote("EBORP"), seed=seed, noise=True, server_params=sp)
    match.ref.referees = ()
    phys = match.phys
    phys.two_legs = True
    phys.enabled[:] = False
    phys.enabled[0] = True
    phys.place_player(0, -10.0, 0.0, body_deg=0.0)
    phys.place_ball(*real_rows[0]["ball"])
    match.ref.change_play_mode("play_on")
    rows = []
    for n in range(N + 1):
        rows.append({"ball": [*phys.ball_pos, *phys.ball_vel],
                     "players": {"l1": {"x": phys.pos[0, 0], "y": phys.pos[0, 1],
                                        "body": float(np.degrees(phys.body[0]))}}})
        if n == N:
            break
        for cmd in spec["trainer_script"][n]:
            trainer_command(match, cmd)
        for cmd in spec["script"][n][0]:
            cmd_name, args = parse_command(cmd)
            getattr(phys, cmd_name)(0, *args)
        match.step(auto_kick_off=False)
    return samples_of(name, rows)


def compare(real: dict[str, np.ndarray], ours: dict[str, np.ndarray]) -> dict[str, float]:
    return {key: float(ks_2samp(real[key], ours[key]).pvalue) for key in real}


@pytest.mark.parametrize("name", sorted(NOISE_SPECS))
def test_our_noise_draws_as_the_real_server(name):
    _, real_rows = read_trace(TRACES / f"{name}.jsonl.gz")
    real = samples_of(name, real_rows)
    for values in real.values():
        assert values.std() > 0.0 and len(values) == N  # noise really was on
    ours = {k: np.concatenate(v) for k, v in
            zip(real, zip(*(draw_ours(name, s).values() for s in (1, 2, 3)), strict=True), strict=True)}
    pvalues = compare(real, ours)
    assert min(pvalues.values()) > MIN_P, (name, pvalues)


def test_the_comparison_can_fail():
    """Twice the player noise is told apart from the real server's draws."""
    _, real_rows = read_trace(TRACES / "turn_noise.jsonl.gz")
    real = samples_of("turn_noise", real_rows)["players.body"]
    wider = 90.0 + (real - 90.0) * 2.0
    assert ks_2samp(real, wider).pvalue < MIN_P


#: the seed of our UDP server's noise in the slow test (`server::random_seed`, which ours takes and
#: rcssserver's command line does not), so that the test draws the same samples every run
UDP_SEED = 11


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(NOISE_SPECS))
def test_our_udp_server_draws_as_the_real_server(tmp_path, name):
    """Our `soccer2d server`, seeded, through the same recorder: its draws against the stored real
    samples (the real server seeds its noise from the clock, so a fresh real recording would make the
    test's outcome change from run to run)."""
    problem = namespace_problem()
    if problem:
        pytest.skip(problem)
    ours_out = tmp_path / f"ours_{name}.jsonl"
    spec = {**NOISE_SPECS[name], "options": [f"server::random_seed={UDP_SEED}"]}
    record_trace(server_wrapper(tmp_path), dict(os.environ), name, ours_out, spec)
    real = samples_of(name, read_trace(TRACES / f"{name}.jsonl.gz")[1])
    ours = samples_of(name, read_trace(ours_out)[1])
    pvalues = compare(real, ours)
    assert min(pvalues.values()) > MIN_P, (name, pvalues)


@pytest.mark.slow
def test_our_udp_server_noise_repeats_with_its_seed(tmp_path):
    """`server::random_seed=N` gives the same draws twice, another N other draws."""
    problem = namespace_problem()
    if problem:
        pytest.skip(problem)
    short = {**NOISE_SPECS["dash_noise"], "trainer_script": NOISE_SPECS["dash_noise"]["trainer_script"][-21:],
             "script": NOISE_SPECS["dash_noise"]["script"][-21:]}
    runs = []
    for k, seed in enumerate((UDP_SEED, UDP_SEED, UDP_SEED + 1)):
        out = tmp_path / f"run{k}.jsonl"
        record_trace(server_wrapper(tmp_path), dict(os.environ), "dash_noise", out,
                     {**short, "options": [f"server::random_seed={seed}"]})
        runs.append([r["players"]["l1"]["x"] for r in read_trace(out)[1][1:21]])
    assert runs[0] == runs[1]
    assert runs[0] != runs[2]
