"""The base team's fast paths (issue 22: interception, the holder's races, support runs) give what the
plain code gives, number for number: each reference below is the code as it was before it was made
fast, and the seeded games stay byte-identical only if these agree on every input."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.angles import wrap_deg
from soccerdecide.soccer2d.server.params import ServerParams, default_player_type
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.skills.low import Ball, Me
from soccerdecide.soccer2d.team.teams import offence as O


def _intercept_cycles_reference(pos, body, speed_max, kickable_area, path):
    k = np.arange(path.shape[0])
    rel = path[None, :, :] - pos[:, None, :]
    d = np.hypot(rel[..., 0], rel[..., 1])
    ang = np.abs(wrap_deg(np.degrees(np.arctan2(rel[..., 1], rel[..., 0])) - body[:, None]))
    reach = np.maximum(d - kickable_area[:, None] * 0.8, 0.0)
    turn = np.where((ang > 25.0) & (reach > 0.0), 1.0, 0.0)
    need = reach / np.maximum(speed_max[:, None], 1e-6) + turn
    ok = need <= k[None, :]
    hit = ok.any(axis=1)
    idx = np.where(hit, ok.argmax(axis=1), path.shape[0] - 1)
    return np.where(hit, idx.astype(float), math.inf), idx


def _ball_path_reference(sx, sy, ux, uy, speed, decay, length, delay):
    pts, ts = [], []
    travelled, s, t = 0.0, speed, delay
    while travelled < length and s > 0.05 and t < 60:
        travelled += s
        s *= decay
        t += 1
        d = min(travelled, length)
        pts.append((sx + ux * d, sy + uy * d))
        ts.append(float(t))
    if not pts:
        pts, ts = [(sx + ux * length, sy + uy * length)], [float(delay + 1)]
    return np.array(pts), np.array(ts)


def _race_reference(pl, pts, ts, mx, my, speed):
    d = np.hypot(pts[:, 0] - mx, pts[:, 1] - my)
    mate_t = np.maximum(d - O.MATE_REACH, 0.0) / speed + np.where(d > O.MATE_REACH, 1.0, 0.0)
    wins = np.flatnonzero(mate_t <= ts)
    if len(wins):
        j = int(wins[0])
    elif mate_t[-1] <= ts[-1] + 1.0:
        j = len(ts) - 1
    else:
        return -math.inf
    if len(pl.opps) == 0:
        return math.inf
    first = ts[: j + 1].copy()
    first[-1] = max(first[-1], mate_t[j])
    t = O._reach_times(pl.opp_pos, pts[: j + 1], pl.opp_reach, pl.opp_speed, O.OPP_START) + pl.opp_delay[:, None]
    return float((t - first[None, :]).min())


def _passes_reference(pl):
    v = pl.w.view
    bx, by = pl.ball.x, pl.ball.y
    out = []
    offside = pl._offside_x()
    for k in pl.mates:
        if v.goalie[k]:
            continue
        mx, my = float(v.pos[k, 0]), float(v.pos[k, 1])
        if mx > offside + 0.5:
            continue
        ptype = v.player_types[int(v.type_id[k])]
        run = math.atan2(-my * 0.3, O.HALF_LENGTH - mx)
        for lead in O.PASS_LEADS:
            tx, ty = mx + lead * math.cos(run), my + lead * math.sin(run)
            if abs(tx) > O.HALF_LENGTH - 1.5 or abs(ty) > O.HALF_WIDTH - 1.5:
                continue
            dx, dy = tx - bx, ty - by
            L = math.hypot(dx, dy)
            if not O.PASS_MIN <= L <= O.PASS_MAX:
                continue
            ux, uy = dx / L, dy / L
            best = None
            for end in O.PASS_END_SPEEDS:
                wanted = min(end + L * (1.0 - pl.decay), float(pl.me.sp.ball_speed_max))
                fs = pl._first_speed(ux, uy, wanted)
                if fs is None:
                    continue
                speed, several = fs
                pts, ts = _ball_path_reference(bx, by, ux, uy, speed, pl.decay, L, 1 if several else 0)
                if math.hypot(pts[-1, 0] - bx, pts[-1, 1] - by) < L - 1.0:
                    continue
                margin = _race_reference(pl, pts, ts, mx, my, ptype.player_speed_max)
                if margin < pl.risky:
                    continue
                if best is None or margin > best[0]:
                    best = (margin, speed, several)
            if best is None:
                continue
            margin, speed, several = best
            free = float(np.hypot(pl.opp_pos[:, 0] - tx, pl.opp_pos[:, 1] - ty).min()) if len(pl.opps) else 20.0
            value = O.field_value(tx, ty) - 3.0 * max(0.0, 4.0 - free) - 1.0 * max(0.0, 3.0 - margin) \
                - (1.0 if several else 0.0) - O.RISK_COST * max(0.0, O.PASS_MARGIN - margin)
            out.append(O.Option("pass", value, tx, ty, speed, several))
    return out


def _shots_reference(pl):
    bx, by = pl.ball.x, pl.ball.y
    if math.hypot(O.HALF_LENGTH - bx, by) > O.SHOT_RANGE:
        return []
    out = []
    for ty in np.linspace(-O.GOAL_HALF + 0.9, O.GOAL_HALF - 0.9, 9):
        dx, dy = O.HALF_LENGTH - bx, float(ty) - by
        L = math.hypot(dx, dy)
        ux, uy = dx / L, dy / L
        fs = pl._first_speed(ux, uy, float(pl.me.sp.ball_speed_max))
        if fs is None:
            continue
        speed, several = fs
        pts, ts = _ball_path_reference(bx, by, ux, uy, speed, pl.decay, L + 0.5, 1 if several else 0)
        if pts.shape[0] and math.hypot(pts[-1, 0] - bx, pts[-1, 1] - by) < L - 0.1:
            continue
        if len(pl.opps) == 0:
            margin = math.inf
        else:
            t = O._reach_times(pl.opp_pos, pts, pl.opp_reach, pl.opp_speed, O.OPP_START) + pl.opp_delay[:, None]
            margin = float((t - ts[None, :]).min())
        if margin >= O.SHOT_MARGIN:
            out.append(O.Option("shoot", 1000.0 + min(margin, 5.0) - 0.1 * L, O.HALF_LENGTH, float(ty), speed, several))
    return out


def _dribbles_reference(pl):
    me = pl.me
    goal = math.degrees(math.atan2(-me.y, O.HALF_LENGTH - me.x))
    out = []
    for off in O.DRIBBLE_DIRS:
        direction = goal + off
        rad = math.radians(direction)
        ux, uy = math.cos(rad), math.sin(rad)
        tx, ty = me.x + O.DRIBBLE_STEP * ux, me.y + O.DRIBBLE_STEP * uy
        if abs(tx) > O.HALF_LENGTH - 2.0 or abs(ty) > O.HALF_WIDTH - 2.0:
            continue
        rel = abs(((direction - me.body) + 180.0) % 360.0 - 180.0)
        turn = 1.0 if rel > 20.0 else 0.0
        steps = np.array([1.5, 3.0, 4.5, O.DRIBBLE_STEP])
        pts = np.column_stack([me.x + steps * ux, me.y + steps * uy])
        my_t = steps / 0.9 + turn
        if len(pl.opps):
            t = O._reach_times(pl.opp_pos, pts, O.OPP_REACH, pl.opp_speed, O.OPP_START)
            margin = float((t - my_t[None, :]).min())
        else:
            margin = math.inf
        if margin < (O.DRIBBLE_MARGIN if pl.ball.x < O.OWN_THIRD_X else O.RISKY):
            continue
        value = O.field_value(tx, ty) - 1.0 - 0.5 * max(0.0, 4.0 - margin) - 3.0 * turn \
            - O.RISK_COST * max(0.0, O.DRIBBLE_MARGIN - margin)
        out.append(O.Option("dribble", value, tx, ty, float(direction)))
    return out


def _support_reference(w, index, tx, ty, x_max):
    v = w.view
    bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
    if index < O.SUPPORT_FROM:
        return tx, ty
    line = O.offside_line(w) - O.ONSIDE_GAP
    tx = min(tx + O.FORWARD_PUSH, x_max, max(line, 0.0) if tx + O.FORWARD_PUSH > 0.0 else O.HALF_LENGTH)
    if math.hypot(tx - bx, ty - by) > O.SUPPORT_NEAR:
        return tx, ty
    ks = [k for k in range(11, 22) if np.isfinite(v.pos[k]).all()]
    opps = v.pos[ks] if ks else np.zeros((0, 2))
    best, best_score = (tx, ty), -math.inf
    cands = [(tx, ty)] + [(tx + r * math.cos(a), ty + r * math.sin(a)) for r in O.SUPPORT_RADII
                          for a in np.radians(np.arange(0, 360, 45))]
    for cx, cy in cands:
        if abs(cx) > O.HALF_LENGTH - 3.0 or abs(cy) > O.HALF_WIDTH - 3.0 or (cx > 0.0 and cx > line):
            continue
        if math.hypot(cx - bx, cy - by) < 5.0:
            continue
        free = float(np.hypot(opps[:, 0] - cx, opps[:, 1] - cy).min()) if len(opps) else 20.0
        lane = O._lane_clearance(opps, bx, by, cx, cy)
        score = min(free, 8.0) + 0.7 * min(lane, 5.0) - 0.3 * math.hypot(cx - tx, cy - ty) + 0.05 * cx
        if score > best_score:
            best, best_score = (cx, cy), score
    return best


def _world(rng: np.random.Generator, n_opps: int, index: int = 9):
    """A world with the holder (`index`) next to the ball, 10 team-mates and `n_opps` opponents known."""
    sp = ServerParams()
    pos = np.full((22, 2), np.nan)
    pos[:11] = rng.uniform((-50, -32), (50, 32), (11, 2))
    pos[11:11 + n_opps] = rng.uniform((-50, -32), (50, 32), (n_opps, 2))
    bx, by = pos[index] + rng.uniform(-0.6, 0.6, 2)
    goalie = np.zeros(22, dtype=bool)
    goalie[[0, 11]] = True
    view = SimpleNamespace(pos=pos, goalie=goalie, type_id=np.zeros(22, dtype=int),
                           player_types=[default_player_type(sp)], sp=sp, cache={},
                           ball_pos=np.array((bx, by)), ball_vel=rng.normal(0, 0.3, 2))
    w = SimpleNamespace(view=view, index=index, time=100, playmode="play_on")
    view.cache["counts"] = rng.integers(0, 12, 22)  # cycles since each player was seen (stale ones are no receivers)
    me = Me(float(pos[index, 0]), float(pos[index, 1]), 0.1, -0.1, float(rng.uniform(-180, 180)), 8000.0, 1.0,
            default_player_type(sp), sp)
    return w, me, Ball(float(bx), float(by), float(view.ball_vel[0]), float(view.ball_vel[1]))


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 22))
def test_interception_is_the_full_angle_computation(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-55, 55, (n, 2))
    pos[rng.random(n) < 0.1] = np.nan  # players the world model does not know
    body = rng.uniform(-180, 180, n)
    speed = rng.uniform(0.6, 1.3, n)
    area = rng.uniform(0.9, 1.3, n)
    path = high.ball_path(*rng.uniform(-50, 50, 2), *rng.normal(0, 1.5, 2), 0.94)
    got, want = high.intercept_cycles(pos, body, speed, area, path), _intercept_cycles_reference(pos, body, speed, area, path)
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.integers(1, 22))
def test_compiled_interception_is_the_numpy_one_near_the_path(seed: int, n: int) -> None:
    """The compiled loop (`skills._kernels`) against the numpy version and the full-angle reference,
    with players close to the path (where the turn decides), unknown ones and ones that cannot run."""
    from soccerdecide.soccer2d.team.skills import _kernels

    assert _kernels.compiled()  # numba is a dependency: the loop is compiled (ahead of time or JIT)
    rng = np.random.default_rng(seed)
    path = high.ball_path(*rng.uniform(-50, 50, 2), *rng.normal(0, 1.5, 2), 0.94)
    pos = path[rng.integers(0, path.shape[0], n)] + rng.normal(0, 2.0, (n, 2))
    pos[rng.random(n) < 0.1] = np.nan
    body = rng.uniform(-180, 180, n)
    speed = rng.choice([0.0, 0.6, 1.05, 1.2], n)
    area = rng.uniform(0.9, 1.3, n)
    got = high.intercept_cycles(pos, body, speed, area, path)
    plain = high.intercept_cycles_numpy(pos, body, speed, area, path)
    want = _intercept_cycles_reference(pos, body, speed, area, path)
    for a, b in ((got, plain), (plain, want)):
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
        assert a[0].dtype == b[0].dtype and a[1].dtype == b[1].dtype


def test_ball_path_is_the_column_stack_of_the_two_coordinates() -> None:
    rng = np.random.default_rng(4)
    for _ in range(50):
        bx, by, vx, vy = rng.normal(0, 20, 2).tolist() + rng.normal(0, 1.5, 2).tolist()
        f = high._path_factors(0.94, high.HORIZON)
        assert np.array_equal(high.ball_path(bx, by, vx, vy, 0.94), np.column_stack([bx + vx * f, by + vy * f]))


@settings(max_examples=300, deadline=None)
@given(st.floats(-50, 50), st.floats(-30, 30), st.floats(-math.pi, math.pi), st.floats(0.0, 3.2),
       st.sampled_from([0.94, 0.9, 0.5]), st.floats(-1.0, 45.0), st.integers(0, 61))
def test_ball_path_is_the_cycle_by_cycle_roll(sx, sy, a, speed, decay, length, delay) -> None:
    ux, uy = math.cos(a), math.sin(a)
    got = O._ball_path(sx, sy, ux, uy, speed, decay, length, delay)
    want = _ball_path_reference(sx, sy, ux, uy, speed, decay, length, delay)
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


@pytest.mark.parametrize("n_opps", [0, 1, 5, 11])
@pytest.mark.parametrize("seed", range(12))
def test_the_holders_races_and_choice_are_the_plain_computation(seed: int, n_opps: int) -> None:
    rng = np.random.default_rng(seed)
    w, me, ball = _world(rng, n_opps)
    pl = O.Planner(w, me, ball)
    for _ in range(40):
        a = rng.uniform(-math.pi, math.pi)
        pts, ts = O._ball_path(ball.x, ball.y, math.cos(a), math.sin(a), rng.uniform(0.5, 3.0), pl.decay,
                               rng.uniform(3, 40), int(rng.integers(0, 2)))
        mx, my = ball.x + rng.uniform(-30, 30), ball.y + rng.uniform(-20, 20)
        assert pl._race(pts, ts, mx, my, 1.05) == _race_reference(pl, pts, ts, mx, my, 1.05)
        if n_opps:
            t = O._reach_times(pl.opp_pos, pts, pl.opp_reach, pl.opp_speed, O.OPP_START) + pl.opp_delay[:, None]
            assert pl._path_margin(pts, ts) == float((t - ts[None, :]).min())
    assert pl.dribbles() == _dribbles_reference(pl)
    # the shots from near the goal, their margins taken at once, are the shot-by-shot ones
    for x in (30.0, 36.0, 42.0, 48.0):
        w.view.pos[9] = (x, float(rng.uniform(-12, 12)))
        me2 = Me(x, float(w.view.pos[9, 1]), 0.0, 0.0, 0.0, 8000.0, 1.0, me.ptype, me.sp)
        ball2 = Ball(x + 0.5, me2.y, 0.0, 0.0)
        shooter = O.Planner(w, me2, ball2)
        assert shooter.shots() == _shots_reference(shooter)
    # all the passes of the kick, raced at once, are the pass-by-pass races' (risky ones too)
    for risky in (O.RISKY, O.PASS_MARGIN, -3.0):
        pl.risky = risky
        assert pl.passes() == _passes_reference(pl)


@pytest.mark.parametrize("n_opps", [0, 3, 11])
@pytest.mark.parametrize("seed", range(15))
def test_support_runs_are_the_candidate_by_candidate_choice(seed: int, n_opps: int) -> None:
    rng = np.random.default_rng(seed)
    w, _, _ = _world(rng, n_opps)
    bx, by = w.view.ball_pos
    for index in (7, 8, 9, 10):
        tx, ty = float(bx + rng.uniform(-15, 15)), float(by + rng.uniform(-15, 15))  # near the ball: the search
        w.view.cache.clear()
        assert O.support_position(w, index, tx, ty, 46.0) == _support_reference(w, index, tx, ty, 46.0)


def _simple_plan_reference(brain, world) -> dict:
    """`simple.TeamBrain.plan` as it was before fewer numpy calls (issue 22)."""
    v = world.view
    factor = brain._path_factor(float(v.sp.ball_decay))
    path = v.ball_pos[None, :] + v.ball_vel[None, :] * factor[:, None]
    pos = v.pos[:11]
    dist = np.hypot(path[None, :, 0] - pos[:, 0, None], path[None, :, 1] - pos[:, 1, None])
    reach = np.maximum(dist - v.kickable_area[:11, None], 0.0)
    ok = reach + 2.0 <= np.arange(1, 41).astype(float)
    first = np.where(ok.any(axis=1), ok.argmax(axis=1), 39)
    intercept = path[first]
    ours = first.astype(float)
    kickable_now = np.hypot(*(v.ball_pos - v.pos[:11]).T) <= v.kickable_area[:11]
    if brain.set_play_kicker >= 0:
        others = np.hypot(*(v.ball_pos - v.pos).T) <= v.kickable_area
        others[brain.set_play_kicker] = False
        if others.any() or world.playmode != "play_on" and world.mode_side != "our":
            brain.set_play_kicker = -1
        else:
            ours[brain.set_play_kicker] = 99.0
    bx, by = v.ball_tuple[:2]
    ours[0] += 0.0 if abs(by) < 20 and bx < -36 else 99.0
    return {"chaser": int(np.argmin(ours)), "intercept": intercept, "first": first, "kickable_now": kickable_now,
            "kickable_list": kickable_now.tolist(), "taker": None}


@pytest.mark.parametrize("seed", range(8))
def test_simple_teams_plan_is_the_plain_computation(seed: int) -> None:
    """The simple team's chaser, interception points and kickable flags, on states where the ball is
    near players, far away, fast, still, and with a set-play kicker barred."""
    from soccerdecide.soccer2d.server.agent import TeamView, WorldModel
    from soccerdecide.soccer2d.server.params import PlayerParams, generate_player_types
    from soccerdecide.soccer2d.server.physics import Physics
    from soccerdecide.soccer2d.team.teams.simple import TeamBrain

    rng = np.random.default_rng(seed)
    sp = ServerParams()
    phys = Physics(sp, generate_player_types(sp, PlayerParams(), seed))
    phys.set_types(rng.integers(0, len(phys.player_types), 22))
    for trial in range(40):
        phys.pos[:] = rng.uniform(-55, 55, (22, 2)) * rng.choice([1.0, 0.05])
        phys.ball_pos[:] = rng.uniform(-52, 52, 2)
        phys.ball_vel[:] = rng.normal(0, 1.5, 2) * rng.choice([0.0, 1.0])
        if trial % 3 == 0:  # the ball at a player's feet, or two players'
            phys.ball_pos[:] = phys.pos[int(rng.integers(0, 22))] + rng.normal(0, 0.3, 2)
        if trial % 5 == 0:  # near our goal: the goalie may chase
            phys.ball_pos[:] = (-45.0, rng.uniform(-25, 25))
        for side in "lr":
            playmode = ("play_on", "kick_in_l", "free_kick_r")[trial % 3]
            view = TeamView(side=side, time=3, stoppage=0, playmode=playmode, score=(0, 0), sp=sp,
                            player_types=phys.player_types, phys=phys, ball_catcher=-1)
            kicker = int(rng.integers(-1, 11))
            old, new = TeamBrain(), TeamBrain()
            old.set_play_kicker = new.set_play_kicker = kicker
            want = _simple_plan_reference(old, WorldModel(view, 3))
            got = new.plan(WorldModel(view, 3))
            assert got.keys() == want.keys() and old.set_play_kicker == new.set_play_kicker
            for key in want:
                assert np.array_equal(got[key], want[key]) and type(got[key]) is type(want[key]), key
            assert new.plan(WorldModel(view, 7)) is got  # once per team view
