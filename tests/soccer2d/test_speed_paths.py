"""The embedded game's fast paths (issue 22) give what the general code gives, number for number."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerdecide.soccer2d.server.agent import TeamView, WorldModel
from soccerdecide.soccer2d.server.commands import CommandExecutor, CommandStats, format_command
from soccerdecide.soccer2d.server.logs.rcg import format_show, show_from_physics
from soccerdecide.soccer2d.server.logs.writer import show_line_from_physics
from soccerdecide.soccer2d.server.params import PlayerParams, ServerParams, generate_player_types
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.team.skills.low import Ball, Me
from soccerdecide.soccer2d.team.teams.base import strategic_position


def _physics(seed: int) -> Physics:
    """A physics state with the awkward values a show line must print: negative zeros, tiny and large
    numbers, disabled players, low view quality, state flags, counters."""
    sp = ServerParams()
    phys = Physics(sp, generate_player_types(sp, PlayerParams(), seed))
    rng = np.random.default_rng(seed)
    phys.set_types(rng.integers(0, len(phys.player_types), 22))
    phys.pos[:] = rng.uniform(-60, 60, (22, 2))
    phys.vel[:] = rng.normal(0, 1, (22, 2)) * rng.choice([0.0, 1e-6, 1.0, 1e3], (22, 2))
    phys.pos[3] = (-0.0, 0.0)
    phys.vel[4] = (-0.0, -1e-5)
    phys.body[:] = rng.uniform(-math.pi, math.pi, 22)
    phys.neck[:] = rng.uniform(-1.5, 1.5, 22)
    phys.stamina[:] = rng.uniform(0, 8000, 22)
    phys.capacity[5] = 0.0
    phys.state[:] = rng.integers(0, 0x20000, 22)
    phys.state[6] = 0
    phys.enabled[7] = False
    phys.high_quality[8] = False
    phys.view_width[9] = 180.0
    phys.counts[:] = rng.integers(0, 10 ** 6, phys.counts.shape)
    phys.ball_pos[:] = (-0.0, 1e-5)
    phys.ball_vel[:] = (2.7, -0.00004)
    return phys


@pytest.mark.parametrize("version", [4, 5, 6])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_show_line_is_the_general_formatter(version: int, seed: int) -> None:
    phys = _physics(seed)
    assert show_line_from_physics(17, phys, version) == format_show(show_from_physics(17, phys, version), version)


def test_parameters_read_as_attributes_follow_every_change() -> None:
    sp = ServerParams()
    assert sp.ball_decay == sp["ball_decay"] == 0.94
    sp.ball_decay = 0.9
    assert sp.ball_decay == sp["ball_decay"] == 0.9
    other = sp.copy(ball_rand=0.0)
    assert other.ball_decay == 0.9 and other.ball_rand == 0.0 and sp.ball_rand != 0.0
    sp.set("kick_rand", 0.5)
    assert sp.kick_rand == 0.5 and dict(sp.items())["kick_rand"] == 0.5
    with pytest.raises(AttributeError):
        sp.no_such_parameter  # noqa: B018


@pytest.mark.parametrize("args", [(50.0,), (150.0,), (-150.0, 0.0), (50.0, 200.0), (math.nan,), (math.inf,),
                                  (50, 10), (np.float64(3.5),), (20.0, 30.0, 40.0), ()])
def test_in_bounds_floats_pass_the_check_as_the_general_path_passes_them(args: tuple) -> None:
    phys = Physics(ServerParams(), generate_player_types(ServerParams(), PlayerParams(), 0))
    fast, slow = CommandExecutor(phys, CommandStats()), CommandExecutor(phys, CommandStats())
    got = fast._checked("l", "dash", args)
    # the general path alone: every value through the loop
    bounds = slow.bounds["dash"]
    want = []
    for value, (lo, hi) in zip(args, bounds, strict=False):
        if not math.isfinite(value):
            value = hi if value == math.inf else lo
        elif value < lo or value > hi:
            value = min(max(value, lo), hi)
        want.append(float(value))
    assert tuple(got) == tuple(want)
    assert [type(v) for v in got] == [float] * len(want)


@pytest.mark.parametrize("args", [(100.0,), (85.9, -7.78), (100,), (np.float64(1.25),), ("wide",), (1e-7,)])
def test_command_text_is_the_general_format(args: tuple) -> None:
    want = "(" + " ".join(["x"] + [format(a, ".6g") if isinstance(a, float | int) else str(a) for a in args]) + ")"
    assert format_command("x", args) == want


def test_formation_clip_is_numpy_clip() -> None:
    rng = np.random.default_rng(3)
    for bx, by in [*rng.uniform(-60, 60, (300, 2)).tolist(), (-0.0, -0.0), (52.5, 34.0), (-52.5, -34.0)]:
        for index in range(11):
            for defending in (False, True):
                x, y = strategic_position(index, bx, by, defending)
                assert type(x) is float and type(y) is float
    # the clip itself, on values at, inside and outside the bounds, NaN included
    from soccerdecide.soccer2d.team.teams.base import _clip

    for value in (-31.0, 31.0, -40.0, 40.0, 0.0, -0.0, 12.5, math.nan):
        got, want = _clip(value, -31.0, 31.0), float(np.clip(value, -31.0, 31.0))
        assert (math.isnan(got) and math.isnan(want)) or (got == want and math.copysign(1, got) == math.copysign(1, want))


def test_float_lists_of_the_view_are_the_arrays_numbers() -> None:
    phys = _physics(4)
    sp = phys.sp
    for side in "lr":
        view = TeamView(side=side, time=3, stoppage=0, playmode="play_on", score=(0, 0), sp=sp,
                        player_types=phys.player_types, phys=phys, ball_catcher=-1)
        w = WorldModel(view, 5)
        me, ball = Me.from_world(w), Ball.from_world(w)
        assert (me.x, me.y, me.vx, me.vy) == (float(view.pos[5, 0]), float(view.pos[5, 1]),
                                              float(view.vel[5, 0]), float(view.vel[5, 1]))
        assert (me.body, me.stamina, me.effort) == (float(view.body[5]), float(view.stamina[5]), float(view.effort[5]))
        assert me.ptype is w.my_type
        assert (ball.x, ball.y, ball.vx, ball.vy) == w.ball == (float(view.ball_pos[0]), float(view.ball_pos[1]),
                                                                 float(view.ball_vel[0]), float(view.ball_vel[1]))


def test_noise_draws_are_rng_uniforms_draws() -> None:
    """`Physics._drand` takes `rng.random()` and scales it: the same numbers as `rng.uniform(lo, hi)`."""
    phys = Physics(ServerParams(), generate_player_types(ServerParams(), PlayerParams(), 0),
                   rng=np.random.default_rng(11))
    reference = np.random.default_rng(11)
    for lo, hi in [(-0.1, 0.1), (-math.pi, math.pi), (0.0, 0.37), (0.0, 1e-300), (-5e-17, 5e-17)] * 2000:
        assert phys._drand(lo, hi) == float(reference.uniform(lo, hi))
    assert phys._drand(0.0, 0.0) == 0.0 and phys._drand(0.2, -0.2) == 0.2  # no draw for an empty range
    assert phys.rng.random() == reference.random()  # both streams at the same place


@pytest.mark.parametrize("playmode", ["play_on", "kick_in_l", "free_kick_r", "goal_l", "before_kick_off"])
def test_team_view_is_the_server_state_in_the_teams_frame(playmode: str) -> None:
    phys = _physics(5)
    order = {"l": np.arange(22), "r": np.r_[11:22, 0:11]}
    for side in "lr":
        view = TeamView(side=side, time=3, stoppage=0, playmode=playmode, score=(1, 2), sp=phys.sp,
                        player_types=phys.player_types, phys=phys, ball_catcher=-1)
        o, s = order[side], (-1.0 if side == "r" else 1.0)
        for name in ("stamina", "effort", "recovery", "capacity", "type_id", "goalie", "kickable_area",
                     "view_width"):
            got, want = getattr(view, name), getattr(phys, name)[o]
            assert got.dtype == want.dtype and np.array_equal(got, want)
            assert not np.shares_memory(got, getattr(phys, name))  # a copy: later commands do not show
        assert np.array_equal(view.pos, phys.pos[o] * s) and np.array_equal(view.vel, phys.vel[o] * s)
        assert np.array_equal(np.signbit(view.pos), np.signbit(phys.pos[o] * s))
        assert np.array_equal(view.neck, np.degrees(phys.neck[o]))
        assert view.pos_list == view.pos.tolist() and view.body_list == view.body.tolist()
        letter = playmode[-1] if playmode.endswith(("_l", "_r")) else None
        assert view.mode_side == (None if letter is None else "our" if letter == side else "their")
        assert view.mode_base == (playmode[:-2] if letter else playmode)
        w = WorldModel(view, 4)
        assert (w.mode_side, w.mode_base) == (view.mode_side, view.mode_base)


def test_the_rcl_keeps_the_order_of_its_lines(tmp_path) -> None:
    """The players' lines are written together, but never after a referee line that came later."""
    from soccerdecide.soccer2d.server.logs.rcl import RclWriter, read_rcl

    path = tmp_path / "g.rcl"
    rcl = RclWriter(path)
    rcl.player(0, 0, "A", 1, "(init A (version 19))")
    rcl.flush()
    rcl.player(5, 0, "A", 2, "(dash 100)")
    rcl.player(5, 0, "B", 3, "(turn 30)")
    rcl.referee(5, 0, "kick_in_l")
    rcl.player(5, 1, "B", 4, "(kick 100 0)")
    rcl.flush()
    rcl.flush()  # nothing pending: nothing written
    rcl.player(6, 0, "A", 2, "(dash 50)")
    rcl.close()
    assert path.read_text().splitlines() == [
        "0,0\tRecv A_1: (init A (version 19))", "5,0\tRecv A_2: (dash 100)", "5,0\tRecv B_3: (turn 30)",
        "5,0\t(referee kick_in_l)", "5,1\tRecv B_4: (kick 100 0)", "6,0\tRecv A_2: (dash 50)"]
    assert [e.kind for e in read_rcl(path)] == ["player", "player", "player", "referee", "player", "player"]


def test_mask_tests_are_any_and_all() -> None:
    from soccerdecide.soccer2d.server.physics import _all, _any

    rng = np.random.default_rng(2)
    for shape in [(22,), (22, 22), (0,)]:
        for p in (0.0, 0.02, 0.5, 1.0):
            mask = rng.random(shape) < p
            assert _any(mask) == bool(mask.any())
            if len(shape) == 1:
                assert _all(mask) == bool(mask.all())
    counts = np.array([0, 0, 3, 0])
    assert _any(counts) and not _any(np.zeros(4, dtype=np.int64))


def _state(phys: Physics) -> list:
    """Everything a command or a step can change, for comparing two physics number for number."""
    names = ("pos", "vel", "accel", "body", "body_next", "neck", "neck_next", "stamina", "effort", "counts",
             "state", "command_done", "turn_neck_done", "dash_cycles")
    return [getattr(phys, n).copy() for n in names] + [phys.rng.random()]


def _same(a: list, b: list) -> bool:
    return all(np.array_equal(x, y) and np.array_equal(np.signbit(x), np.signbit(y))
               if isinstance(x, np.ndarray) and x.dtype.kind == "f" else np.array_equal(x, y) if isinstance(x, np.ndarray)
               else x == y for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_float_commands_are_the_general_path(seed: int) -> None:
    """`CommandExecutor.execute_one_float` (the match's dash and turn) has the effect and counts of
    `execute` with the one-float tuple, in range or not (bounded, NaN, infinities, repeated)."""
    rng = np.random.default_rng(seed)
    values = [100.0, -100.0, 0.0, -0.0, 37.5, 180.0, -180.0, 180.5, -250.0, 1e9, math.nan, math.inf, -math.inf]
    both = []
    for _ in range(2):
        phys = _physics(seed)
        phys.rng = np.random.default_rng(seed)
        both.append((phys, CommandExecutor(phys, CommandStats())))
    for _cycle in range(30):
        for (phys, _) in both:
            phys.reset_command_flags()
        for _ in range(30):
            i = int(rng.integers(0, 22))
            name = ("dash", "turn")[int(rng.integers(0, 2))]
            value = float(values[int(rng.integers(0, len(values)))] if rng.random() < 0.4 else rng.uniform(-200, 200))
            both[0][1].execute(i, "lr"[i >= 11], name, (value,))
            both[1][1].execute_one_float(i, "lr"[i >= 11], name, value)
        assert _same(_state(both[0][0]), _state(both[1][0]))
    assert both[0][1].stats == both[1][1].stats and both[0][1].stats.bad  # bad ones were met, and counted alike


def _inc_players_reference(self: Physics) -> None:
    """`Physics._inc_players` as it was before the unbounded-acceleration sum (issue 22)."""
    en = self.enabled
    every = bool(en.all())
    acc = self.accel
    amag = np.hypot(acc[:, 0], acc[:, 1])
    pushed = (amag > 0.0) & en
    if pushed.any():
        scale = np.where(amag > self.player_accel_max, self.player_accel_max / np.where(amag > 0, amag, 1.0), 1.0)
        self.vel += np.where(pushed[:, None], acc * scale[:, None], 0.0)
        vmag = np.hypot(self.vel[:, 0], self.vel[:, 1])
        over = pushed & (vmag > self.speed_max)
        if over.any():
            self.vel[over] *= (self.speed_max[over] / vmag[over])[:, None]
    if every:
        self.body[:] = self.body_next
        self.neck[:] = self.neck_next
    else:
        self.body[en] = self.body_next[en]
        self.neck[en] = self.neck_next[en]
    if self.player_rand > 0.0:
        speed = np.hypot(self.vel[:, 0], self.vel[:, 1])
        r = self.rng.uniform(0.0, 1.0, 22) * self.player_rand * speed
        a = self.rng.uniform(-math.pi, math.pi, 22)
        if every:
            self.vel[:, 0] += r * np.cos(a)
            self.vel[:, 1] += r * np.sin(a)
        else:
            self.vel[:, 0] += np.where(en, r * np.cos(a), 0.0)
            self.vel[:, 1] += np.where(en, r * np.sin(a), 0.0)
    self.vel += 0.0
    from soccerdecide.soccer2d.server.physics import PITCH_LENGTH, POST_COLLIDE, post_collide

    near = en & (np.abs(self.pos[:, 0]) > PITCH_LENGTH * 0.5 - 4.0) \
        & (np.abs(np.abs(self.pos[:, 1]) - self.sp.goal_width * 0.5) < 4.0)
    if near.any():
        for i in np.flatnonzero(near):
            (x, y), (vx, vy), hit = post_collide(self.pos[i, 0], self.pos[i, 1], self.vel[i, 0],
                                                 self.vel[i, 1], self.size[i], float(self.sp.goal_width))
            self.pos[i] = (x, y)
            self.vel[i] = (vx, vy)
            if hit:
                self.state[i] |= POST_COLLIDE
        moved = en & ~near
        self.pos[moved] += self.vel[moved]
    elif every:
        self.pos += self.vel
    else:
        self.pos[en] += self.vel[en]
    if every:
        self.vel *= self.decay[:, None]
    else:
        self.vel[en] *= self.decay[en, None]
    acc[:] = 0.0


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("noise", [True, False])
def test_player_step_is_the_masked_sum(seed: int, noise: bool) -> None:
    """The players' step with the accelerations added as they are (none over the bound, all on the
    pitch) moves every player as the masked, bounded sum did, to the bit (negative zeros included)."""
    runs = []
    for step in (_inc_players_reference, Physics._inc_players):
        phys = _physics(seed)
        phys.player_rand = phys.player_rand if noise else 0.0
        phys.rng = np.random.default_rng(seed)
        phys.enabled[:] = seed % 3 != 0  # seeds 0 and 3: one player off the pitch (as `_physics` leaves him)
        phys.enabled[7] = seed % 3 == 1
        local = np.random.default_rng(seed)
        for _ in range(20):
            kind = local.integers(0, 4, 22)
            phys.accel[:] = np.where((kind == 0)[:, None], 0.0, local.normal(0, 0.4, (22, 2)))
            phys.accel[kind == 1] = (-0.0, -0.0)
            phys.vel[local.random(22) < 0.2] = (-0.0, 0.0)
            if local.random() < 0.3:  # sometimes an acceleration over player_accel_max
                phys.accel[int(local.integers(0, 22))] = (3.0, -2.0)
            phys.pos[:] = np.clip(phys.pos, -60, 60)
            step(phys)
        runs.append(_state(phys))
    assert _same(runs[0], runs[1])
