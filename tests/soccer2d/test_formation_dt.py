"""HELIOS-style Delaunay formations (`formation_dt`) and the `formation` team built on them.

The interpolation is checked against librcsc's own formula (`FormationDT::interpolate`: the line from
the triangle's first vertex through the ball cut with the opposite edge), written out here
independently, on HELIOS-base's real formation file; the reader's errors name the sample and field.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.formation_dt import DelaunayFormation, helios_formations
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.formation import (
    FormationAgent,
    FormationTeam,
    set_play_formation,
    situation,
)
from tests.shared_paths import SHARED

FORMATIONS = SHARED / "rcss2d" / "real" / "helios-base" / "formations-dt"
needs_files = pytest.mark.skipif(not (FORMATIONS / "defense-formation.conf").is_file(),
                                 reason="HELIOS-base's formation files are not here")


def _doc(balls: list[tuple[float, float]], shift: float = 0.0) -> dict:
    """A formation document: player u's place for ball (bx, by) is (bx / 2 + u + shift, by / 2 - u)."""
    data = [{"index": k, "ball": {"x": bx, "y": by},
             **{str(u): {"x": bx / 2 + u + shift, "y": by / 2 - u} for u in range(1, 12)}}
            for k, (bx, by) in enumerate(balls)]
    return {"method": "DelaunayTriangulation", "data": data}


SQUARE = [(-50.0, -30.0), (50.0, -30.0), (50.0, 30.0), (-50.0, 30.0), (0.0, 0.0)]


def test_places_at_a_sample_are_the_samples_and_linear_between() -> None:
    f = DelaunayFormation.from_dict(_doc(SQUARE))
    assert f.position(3, 0.0, 0.0) == pytest.approx((3.0, -3.0))
    assert f.position(1, 50.0, 30.0) == pytest.approx((26.0, 14.0))
    # the places of `_doc` are linear in the ball, so linear interpolation reproduces them anywhere inside
    for bx, by in [(10.0, 5.0), (-33.0, 21.0), (49.0, -29.0), (0.1, -0.1)]:
        assert f.position(7, bx, by) == pytest.approx((bx / 2 + 7, by / 2 - 7))
    idx, w = f.weights(10.0, 5.0)
    assert len(idx) == 3 and w.sum() == pytest.approx(1.0) and (w >= 0).all()


def test_a_ball_outside_every_triangle_takes_the_nearest_samples_places() -> None:
    f = DelaunayFormation.from_dict(_doc(SQUARE))
    assert f.position(2, 60.0, 40.0) == pytest.approx((27.0, 13.0))  # the (50, 30) sample
    assert f.positions(-70.0, 0.0).shape == (11, 2)


def _librcsc(f: DelaunayFormation, unum: int, bx: float, by: float) -> tuple[float, float]:
    """librcsc's interpolation in its own terms (rcsc/formation/formation_dt.cpp), on our triangle."""
    idx, _ = f.weights(bx, by)
    v0, v1, v2 = (f.balls[k] for k in idx)
    r0, r1, r2 = (f.places[k, unum - 1] for k in idx)
    p = np.array([bx, by])
    d, e = p - v0, v2 - v1  # the line v0 + s d cut with the segment v1 + t e
    _, t = np.linalg.solve(np.column_stack([d, -e]), v1 - v0)
    inter = v1 + t * e
    d1i, d2i = np.linalg.norm(v1 - inter), np.linalg.norm(v2 - inter)
    r12 = r1 + (r2 - r1) * (d1i / (d1i + d2i))
    d0b, d0i = np.linalg.norm(v0 - p), np.linalg.norm(v0 - inter)
    res = r0 + (r12 - r0) * (d0b / d0i)
    return float(res[0]), float(res[1])


@needs_files
def test_helios_defence_file_matches_librcscs_formula_and_its_mirror_samples() -> None:
    f = DelaunayFormation.from_file(FORMATIONS / "defense-formation.conf")
    assert len(f.balls) > 50
    rng = np.random.default_rng(3)
    for bx, by in rng.uniform((-52.0, -33.0), (52.0, 33.0), size=(40, 2)):
        idx, _ = f.weights(bx, by)
        if len(idx) != 3:
            continue
        for unum in (2, 6, 11):
            assert f.position(unum, bx, by) == pytest.approx(_librcsc(f, unum, bx, by), abs=1e-6)
    assert f.position(1, 0.0, 0.0) == pytest.approx((-50.0, 0.0), abs=0.5)
    # HELIOS's back line with the ball near our penalty spot: inside our area, in front of the goal
    backs = f.positions(-40.0, 0.0)[1:5]
    assert (backs[:, 0] < -40.0).all() and (np.abs(backs[:, 1]) < 10.0).all()


def test_bad_formation_files_give_one_line_errors_naming_the_field(tmp_path) -> None:
    doc = _doc(SQUARE)
    del doc["data"][2]["7"]
    with pytest.raises(SoccerdecideError, match=r"sample 2: field '7'"):
        DelaunayFormation.from_dict(doc, "f.conf")
    doc = _doc(SQUARE)
    doc["data"][1]["ball"]["x"] = "far"
    with pytest.raises(SoccerdecideError, match=r"sample 1: field 'ball' has a non-numeric"):
        DelaunayFormation.from_dict(doc)
    with pytest.raises(SoccerdecideError, match=r"'method'"):
        DelaunayFormation.from_dict({"method": "Static", "data": []})
    with pytest.raises(SoccerdecideError, match="at least 3 samples"):
        DelaunayFormation.from_dict(_doc(SQUARE[:2]))
    bad = tmp_path / "broken.conf"
    bad.write_text("{ not json")
    with pytest.raises(SoccerdecideError, match="broken.conf: not a readable JSON"):
        DelaunayFormation.from_file(bad)
    good = tmp_path / "ok.conf"
    good.write_text(json.dumps(_doc(SQUARE)))
    assert DelaunayFormation.from_file(good).position(1, 0.0, 0.0) == pytest.approx((1.0, -1.0))


def test_situation_and_set_play_formations_follow_helios_base() -> None:
    assert situation(our_min=5, opp_min=3) == "defense"
    assert situation(our_min=3, opp_min=5) == "offense"
    assert situation(our_min=4, opp_min=5) == "normal"
    assert situation(math.inf, 2) == "defense"
    assert set_play_formation("kick_in", ours=True) == "kickin_our"
    assert set_play_formation("free_kick", ours=True) == "setplay_our"
    assert set_play_formation("corner_kick", ours=False) == "setplay_opp"


@needs_files
def test_formation_team_is_registered_and_its_agents_use_the_formation() -> None:
    team = make_team("formation")
    assert isinstance(team, FormationTeam) and team.mark
    assert not make_team("formation:nomark").mark
    with pytest.raises(SoccerdecideError, match="formation:zone"):
        make_team("formation:zone")
    agents = team.create_agents("l")
    assert len(agents) == 11 and all(isinstance(a, FormationAgent) for a in agents)
    # without a world yet (no cycle played) an agent's place is the base team's
    from soccerdecide.soccer2d.team.teams.base import strategic_position

    assert agents[4].home(4, 10.0, 5.0, False) == strategic_position(4, 10.0, 5.0, False)
    assert set(helios_formations()) >= {"normal", "defense", "offense", "setplay_opp"}


@needs_files
def test_formation_team_plays_an_embedded_game_and_keeps_helios_shape() -> None:
    """A short seeded embedded game against the base team: no agent errors, and off the ball our
    field players stand near HELIOS's places for the ball (at most the offside limit in front)."""
    from soccerdecide.soccer2d.server.match import Match

    team = FormationTeam("formation")
    m = Match(team, make_team("base", "base"), seed=5, kick_off_wait=1)
    for _ in range(160):
        m.cycle()
    assert m.agent_errors == 0
    f = team.formations["normal"]
    bx, by = float(m.phys.ball_pos[0]), float(m.phys.ball_pos[1])
    places = f.positions(bx, by)
    # the left team's field players against the places for the ball now: the formation, within the
    # running the focus point and the marking allow (the base team's 4-3-3 is farther off: compare)
    ours = np.array([m.phys.pos[k] for k in range(1, 11)])
    from soccerdecide.soccer2d.team.teams.base import strategic_position

    base = np.array([strategic_position(k, bx, by, False) for k in range(1, 11)])
    d_helios = np.median(np.hypot(*(ours - places[1:]).T))
    d_base = np.median(np.hypot(*(ours - base).T))
    assert d_helios < d_base, (d_helios, d_base)
