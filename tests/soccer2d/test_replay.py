"""Replay of game logs: frames with their stoppage index, kickable players, situations and kicks,
on the real server's log and on ours; the situations a replay finds are the ones the live team
decided in, with the same 35 attributes."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.labels.replay import Replay, sibling_rcl
from soccerdecide.soccer2d.server.logs.rcg import RcgLog
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.attributes import compute_attributes
from soccerdecide.soccer2d.team.teams.base import BaseTeam
from soccerdecide.soccer2d.team.teams.scheme import SchemeTeam
from tests.shared_paths import SHARED

REAL = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


@pytest.fixture(scope="module")
def real() -> Replay:
    return Replay.open(REAL)


def test_real_log_frames_and_stoppage_index(real: Replay) -> None:
    assert real.rcl is not None  # the .rcl.gz next to the .rcg.gz was found
    times = Counter(s.time for s in real.frames)
    assert times[291] == 31  # the clock stopped for a foul at cycle 291
    repeats = [k for s, k in zip(real.frames, real.stoppage, strict=True) if s.time == 291]
    assert repeats == list(range(31))
    for i in (0, 100, len(real) - 1):
        assert real.frame_index(real.frames[i].time, real.stoppage[i]) == i
    with pytest.raises(SoccerdecideError, match=r"no frame for cycle 99999 \(stoppage 0\)"):
        real.frame_index(99999)


def test_kickable_players_are_within_their_types_kickable_area(real: Replay) -> None:
    found = 0
    for i, show in enumerate(real.frames):
        holders = real.kickable_players(i)
        bx, by = show.ball[:2]
        for p in show.players:
            d = math.hypot(p.x - bx, p.y - by)
            area = real.player_size + real.ball_size + float(real.log.player_types[p.type_id]["kickable_margin"])
            assert ((p.side, p.unum) in holders) == (bool(p.state) and d <= area)
        dists = [math.hypot(show.player(s, u).x - bx, show.player(s, u).y - by) for s, u in holders]
        assert dists == sorted(dists)
        found += len(holders)
    assert found > 100


def test_situations_are_play_on_field_players_by_default(real: Replay) -> None:
    refs = real.situation_refs()
    assert len(refs) > 50
    for r in refs:
        assert real.frames[r.frame].playmode == "play_on"
        assert not real.is_goalie(r.frame, r.side, r.unum)
    everything = real.situation_refs(playmodes=None, goalies=True)
    assert len(everything) > len(refs)
    only_left = real.situation_refs(sides=("l",))
    assert {r.side for r in only_left} == {"l"} and 0 < len(only_left) <= len(refs)


def test_kicks_from_the_rcl_agree_with_the_kick_counters(real: Replay) -> None:
    from_rcl = real.kicks
    from_counters = Replay(real.log, name="no rcl").kicks
    assert all(math.isfinite(k.power) and math.isfinite(k.direction) for k in from_rcl)
    assert all(math.isnan(k.power) for k in from_counters)
    a = {(k.frame, k.side, k.unum) for k in from_rcl}
    b = {(k.frame, k.side, k.unum) for k in from_counters}
    assert len(a) > 50
    assert b <= a and len(a - b) <= 2  # a kick command the server refused (ball not kickable) counts no kick
    first = from_rcl[0]
    assert (first.time, first.side, first.unum, first.power) == (23, "l", 11, 100.0)  # the kick-off
    assert real.kick_at(first.frame, "l", 11) == first
    assert real.kick_at(first.frame, "r", 11) is None


def test_an_empty_log_is_refused_in_one_line() -> None:
    with pytest.raises(SoccerdecideError, match="^x.rcg: the log has no show lines, nothing to replay$"):
        Replay(RcgLog(version=6), name="x.rcg")


def test_sibling_rcl(tmp_path) -> None:
    (tmp_path / "a.rcg").write_text("")
    assert sibling_rcl(tmp_path / "a.rcg") is None
    (tmp_path / "a.rcl").write_text("")
    assert sibling_rcl(tmp_path / "a.rcg") == tmp_path / "a.rcl"
    assert sibling_rcl(tmp_path / "a.txt") is None


class RecordingScheme(SchemeTeam):
    """The scheme team, keeping the attributes each ball holder decided from, by (time, unum)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.live: dict[tuple[int, int], np.ndarray] = {}
        inner = self.action_selector

        def selector(attributes, ego):
            self.live[(ego.time, ego.unum)] = np.array(attributes)
            return inner(attributes, ego)

        self.action_selector = selector


@pytest.mark.parametrize("side", ["l", "r"])
def test_replayed_situations_are_where_the_live_team_decided_with_the_same_attributes(tmp_path, side) -> None:
    team = RecordingScheme("rec")
    other = BaseTeam("other")
    left, right = (team, other) if side == "l" else (other, team)
    rcg = tmp_path / "g.rcg"
    Match(left, right, seed=5, rcg=rcg, kick_off_wait=2).run(900)
    replay = Replay.open(rcg)
    situations = {(s.time, s.unum): s for s in replay.situations(sides=(side,))}
    assert len(team.live) > 20
    # every live decision is a replayed situation (the log is the state the agent saw that cycle)
    missing = [k for k in team.live if k not in situations]
    assert len(missing) <= 0.03 * len(team.live)
    compared = closest_flips = 0
    for key, live in team.live.items():
        if key in situations:
            logged = situations[key].attributes
            np.testing.assert_array_equal(logged[:2], live[:2])  # MyPlayerType, MyCurrentPlayingRegion
            # AmIClosestToBall, ClosestTeamToBall, BallPossessingTeam: a near tie between two players'
            # distances to the ball can flip on the log's 0.0001 m rounding
            closest_flips += not np.array_equal(logged[2:5], live[2:5])
            np.testing.assert_allclose(logged[5:], live[5:], atol=0.02, equal_nan=True)
            compared += 1
    assert compared > 20
    assert closest_flips <= 0.02 * compared
    # and the replayed situation's attributes are the 35 of that player's world model
    s = next(iter(situations.values()))
    np.testing.assert_array_equal(s.attributes, compute_attributes(s.ego))


def test_a_binary_v3_copy_replays_to_the_same_situations(real: Replay, tmp_path) -> None:
    from soccerdecide.soccer2d.server.logs.rcg3 import write_rcg_v3

    copy = write_rcg_v3(real.log, tmp_path / "copy.rcg")
    binary = Replay.open(copy)
    assert binary.log.version == 3
    assert binary.situation_refs() == real.situation_refs()
    a = np.array([s.attributes for s in real.situations()])
    b = np.array([s.attributes for s in binary.situations()])
    np.testing.assert_allclose(a, b, atol=0.01, equal_nan=True)  # 1/65536 m positions, radians


def _same_situations(a: Replay, b: Replay) -> int:
    sa, sb = list(a.situations()), list(b.situations())
    assert [s.key for s in sa] == [s.key for s in sb]
    assert [(s.frame, s.playmode) for s in sa] == [(s.frame, s.playmode) for s in sb]
    for x, y in zip(sa, sb, strict=True):
        np.testing.assert_array_equal(x.attributes, y.attributes)  # the same floats, not close ones
    return len(sa)


def test_a_lazy_replay_finds_the_same_situations_and_parses_only_kickable_frames(real: Replay, tmp_path) -> None:
    from soccerdecide.soccer2d.server.logs.model import LazyShow

    lazy = Replay.open(REAL, lazy=True)
    assert lazy.stoppage == real.stoppage and [f.time for f in lazy.frames] == [f.time for f in real.frames]
    assert _same_situations(real, lazy) > 50
    assert all(isinstance(f, LazyShow) for f in lazy.frames)
    kickable = {i for i in range(len(real)) if real.kickable_players(i)}
    parsed = {i for i, f in enumerate(lazy.frames) if f._show is not None}
    assert parsed <= kickable and len(parsed) < 0.7 * len(lazy)
    # ours: a seeded game written by the simulator (the experiment's case)
    rcg = tmp_path / "g.rcg.gz"
    Match(SchemeTeam("a"), BaseTeam("b"), seed=3, rcg=rcg, kick_off_wait=2).run(400)
    assert _same_situations(Replay.open(rcg), Replay.open(rcg, lazy=True)) > 20


def test_a_lazy_replay_names_the_row_of_a_malformed_show_line(tmp_path) -> None:
    from soccerdecide.errors import DataError

    rcg = tmp_path / "g.rcg"
    Match(SchemeTeam("a"), BaseTeam("b"), seed=3, rcg=rcg, kick_off_wait=2).run(100)
    lines = rcg.read_text().splitlines()
    row = next(i for i, line in enumerate(lines) if line.startswith("(show 50 ")) + 1
    lines[row - 1] = lines[row - 1].replace("((l 1) ", "((l 1) x ", 1)  # one number too many
    rcg.write_text("\n".join(lines) + "\n")
    assert len(Replay.open(rcg).log.unknown_lines) == 1  # the eager reader skips it
    lazy = Replay.open(rcg, lazy=True)
    frame = next(i for i, f in enumerate(lazy.frames) if f.time == 50)
    with pytest.raises(DataError, match=rf"g\.rcg.*row {row}.*malformed show line: player \(l 1\) has 9 numbers"):
        lazy.kickable_players(frame)
