"""The supervisor's session (plain class): label, accept, undo, relabel, resume, autosave, navigation, bad input."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.data import Dataset, Feature, Schema, make_provenance
from soccerdecide.data.io import write_dataset
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.soccer2d.labels.examples import Example, read_examples, write_examples
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.actions import Action
from soccerdecide.soccer2d.team.scheme import decide
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.web.supervisor_session import (
    ACTION_KEYS,
    SaveError,
    SupervisorError,
    SupervisorSession,
    attribute_rows,
    default_examples_path,
    open_replay,
    parse_action,
)

from ..shared_paths import SHARED
from .helpers import as_the_page_sends

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
LOG_NAME = LOG.name


@pytest.fixture(scope="module")
def replay():
    return open_replay(LOG)


@pytest.fixture
def session(replay, tmp_path):
    return SupervisorSession(replay, tmp_path / "ex.csv", log_path=LOG)


def rows(path: Path) -> list[tuple]:
    return [(e.log, e.cycle, e.stoppage, e.side, e.unum, int(e.action), e.labeller) for e in read_examples(path)]


def key_of(s: SupervisorSession, i: int) -> tuple:
    r = s.refs[i]
    return (LOG_NAME, r.time, r.stoppage, r.side, r.unum)


def test_a_new_session_lists_play_on_situations_without_goalies_and_starts_at_the_first(session, replay):
    assert len(session.refs) == 105 and session.pos == 0
    assert all(replay.frames[r.frame].playmode == "play_on" for r in session.refs)
    assert not any(replay.is_goalie(r.frame, r.side, r.unum) for r in session.refs)
    st = session.state()
    assert st["labelled"] == 0 and st["total"] == 105 and st["file_rows"] == 0 and not st["saved"]
    assert st["situation"]["who"] == "cycle 26 l8" and st["situation"]["label"] is None
    assert not st["can_undo"]
    assert not (session.examples_path).exists()  # nothing written before the first label


def test_label_writes_one_human_example_with_provenance_and_goes_to_the_next_unlabelled(session, replay):
    ref = session.refs[0]
    st = session.label(3)
    assert rows(session.examples_path) == [(LOG_NAME, ref.time, ref.stoppage, ref.side, ref.unum, 3, "human")]
    ex = read_examples(session.examples_path)[0]
    np.testing.assert_array_equal(ex.attributes, replay.situation(ref).attributes)  # the player's own view
    assert st["position"] == 1 and st["labelled"] == 1 and st["labels"][:2] == [3, 0]
    assert st["message"] == "cycle 26 l8: 3 DIRECT_PASS_ATTACK; saved"
    assert st["saved"] and st["saves"] == 1 and st["can_undo"]


def test_accept_labels_with_the_schemes_suggestion(session, replay):
    ref = session.refs[0]
    expected = decide(replay.situation(ref).ego)
    st0 = session.state()
    assert st0["situation"]["suggestion"] == {"action": int(expected.action), "name": expected.action.name,
                                              "rule": expected.rule}
    session.accept()
    assert rows(session.examples_path)[0][5] == int(expected.action)


def test_every_label_and_undo_is_saved_at_once(session):
    history = []
    for cmd in ({"type": "label", "action": 1}, {"type": "accept"}, {"type": "label", "action": "SHOOT"},
                {"type": "undo"}, {"type": "label", "action": 15}, {"type": "undo"}, {"type": "undo"}):
        session.handle(as_the_page_sends(cmd, session.state()))
        on_disk = rows(session.examples_path)
        history.append(len(on_disk))
        assert on_disk == [(e.log, e.cycle, e.stoppage, e.side, e.unum, int(e.action), e.labeller)
                           for e in session.examples]
    assert history == [1, 2, 3, 2, 3, 2, 1]
    assert session.saves == 7


def test_undo_removes_the_last_label_and_goes_back_to_it(session):
    session.label(1)
    session.label(2)
    st = session.label(11)
    assert st["position"] == 3
    st = session.undo()
    assert st["position"] == 2 and st["labelled"] == 2 and st["situation"]["label"] is None
    assert st["message"] == f"undone: {session._who(session.refs[2])}; saved"
    assert [r[5] for r in rows(session.examples_path)] == [1, 2]
    session.undo()
    session.undo()
    assert rows(session.examples_path) == [] and session.pos == 0
    with pytest.raises(SupervisorError, match=r"^nothing to undo: no human label of this log's situations$"):
        session.undo()


def test_relabelling_replaces_the_label_and_undo_restores_it(session):
    session.label(1)  # situation 0
    session.label(2)  # situation 1
    session.goto(0)
    st = session.label(12)
    assert st["message"] == "cycle 26 l8: 12 CLEAR_BALL (was 1 DRIBBLE); saved"
    on_disk = rows(session.examples_path)
    assert len(on_disk) == 2 and [r[5] for r in on_disk] == [2, 12]  # one per situation; the newest last
    assert len({r[:5] for r in on_disk}) == 2
    session.undo()
    assert [r[5] for r in rows(session.examples_path)] == [1, 2]  # the old label back, in its place
    assert session.pos == 0


def test_the_file_lists_examples_in_labelling_order(session):
    order = [5, 2, 9, 0]
    for i, a in zip(order, (1, 2, 3, 4), strict=True):
        session.goto(i)
        session.label(a)
    assert [r[:5] for r in rows(session.examples_path)] == [key_of(session, i) for i in order]


def test_a_restart_resumes_from_the_file(replay, tmp_path):
    path = tmp_path / "ex.csv"
    first = SupervisorSession(replay, path)
    first.label(4)
    first.label(6)
    first.label(7)
    first.close()  # the first supervisor stops (it held the file's lock)
    second = SupervisorSession(replay, path)
    assert second.loaded == 3 and second.labelled == 3 and second.pos == 3  # the first unlabelled
    assert second.labels()[:4] == [4, 6, 7, 0]
    st = second.goto(1)
    assert st["situation"]["label"] == {"action": 6, "name": "DIRECT_PASS_BUILDUP", "labeller": "human"}
    # no history after a restart: undo removes the last human label of this log in the file
    st = second.undo()
    assert st["position"] == 2 and [r[5] for r in rows(path)] == [4, 6]


def test_examples_of_other_logs_and_other_labellers_stay_in_the_file(replay, tmp_path):
    path = tmp_path / "ex.parquet"
    ref0 = replay.situation_refs()[0]
    s0 = replay.situation(ref0)
    other = Example(s0.attributes, Action.CROSS, "other.rcg", 7, 0, "l", 9, "observed")
    by_scheme = Example(s0.attributes, Action.SHOOT, LOG_NAME, ref0.time, ref0.stoppage, ref0.side, ref0.unum,
                        "scheme")
    write_examples([other, by_scheme], path)
    s = SupervisorSession(replay, path)
    assert s.labelled == 1 and s.pos == 1 and s.state()["file_rows"] == 2 and s.state()["log_rows"] == 1
    assert not s.state()["can_undo"]  # nothing labelled by a human yet
    s.goto(0)
    s.label(13)  # a person corrects the scheme's label
    assert rows(path) == [("other.rcg", 7, 0, "l", 9, 9, "observed"),
                          (LOG_NAME, ref0.time, ref0.stoppage, ref0.side, ref0.unum, 13, "human")]
    s.undo()
    assert rows(path)[1][5:] == (11, "scheme")


def test_labelling_the_last_unlabelled_situation_says_all_are_labelled(replay, tmp_path):
    s = SupervisorSession(replay, tmp_path / "ex.csv", playmodes=("kick_off_l",))
    n = len(s.refs)
    assert n == 5
    for _ in range(n - 1):
        s.accept()
    st = s.skip()
    assert st["message"] == "no other unlabelled situation (all 5 labelled but this one)"
    st = s.label(10)
    assert st["labelled"] == 5 and st["position"] == n - 1
    assert st["message"].endswith("; saved; all 5 situations are labelled")
    assert s.skip()["message"] == "no other unlabelled situation (all 5 labelled)"


def test_next_prev_and_skip(session):
    assert session.next()["position"] == 1
    assert session.prev()["position"] == 0
    with pytest.raises(SupervisorError, match=r"^no situation before this one \(the start of the log\)$"):
        session.prev()
    session.goto(1)
    session.label(1)  # -> 2
    session.goto(0)
    assert session.skip()["position"] == 2  # skips the labelled situation 1
    # from a frame the replay moved to: the first situation after / the last before it
    frame = session.refs[10].frame
    assert session.next(from_frame=frame)["position"] == next(k for k, r in enumerate(session.refs) if r.frame > frame)
    assert session.prev(from_frame=frame)["position"] == max(k for k, r in enumerate(session.refs) if r.frame < frame)
    session.goto(104)
    with pytest.raises(SupervisorError, match=r"^no situation after this one \(the end of the log\)$"):
        session.next()


def test_a_failed_save_changes_nothing(replay, tmp_path):
    folder = tmp_path / "gone"
    folder.mkdir()
    s = SupervisorSession(replay, folder / "ex.csv")
    s.label(1)
    shutil.rmtree(folder)
    with pytest.raises(SaveError, match=r"^cannot save the examples to '.*ex\.csv' \(.*\); nothing was changed$"):
        s.label(2)
    assert len(s.examples) == 1 and s.pos == 1 and len(s.history) == 1
    with pytest.raises(SaveError):
        s.undo()
    assert len(s.examples) == 1 and len(s.history) == 1


@pytest.mark.parametrize("value", [0, 16, -1, True, 3.0, "x", None, "16", [3]])
def test_an_unknown_action_names_the_field(value):
    with pytest.raises(SupervisorError) as exc:
        parse_action(value)
    assert str(exc.value) == f"unknown action {value!r}: give a number 1..15 (DRIBBLE .. KICK_OUT)"
    assert exc.value.field == "action"


def test_actions_by_number_or_name():
    assert parse_action(11) is Action.SHOOT and parse_action("11") is Action.SHOOT
    assert parse_action("shoot") is Action.SHOOT


def test_bad_commands_name_the_field(session):
    cases = [
        ({"type": "label"}, "label needs an 'action' (1..15)", "action"),
        ({"type": "label", "action": 99}, "unknown action 99: give a number 1..15 (DRIBBLE .. KICK_OUT)", "action"),
        ({"type": "goto", "situation": 105}, "situation 105 is out of range (this log has 105 situations: 0..104)",
         "situation"),
        ({"type": "goto", "situation": "3"}, "situation must be a whole number, got '3'", "situation"),
        ({"type": "goto"}, "goto needs a 'situation' index", "situation"),
        ({"type": "next", "from_frame": 530}, "frame 530 is out of range (this log has 530 frames: 0..529)",
         "frame"),
        ({"type": "fly"}, "unknown command type 'fly' (known: label, accept, undo, goto, next, prev, skip)", "type"),
    ]
    for message, text, field in cases:
        with pytest.raises(SupervisorError) as exc:
            session.handle(message)
        assert (str(exc.value), exc.value.field) == (text, field)
    with pytest.raises(SupervisorError, match="must be a JSON object"):
        session.handle([1, 2])
    assert session.examples == [] and not session.examples_path.exists()


def test_frames_for_the_page(session, replay):
    f = session.frame(25)
    assert f["time"] == 26 and f["playmode"] == "play_on" and f["situations"] == [0]
    assert len(f["players"]) == 22 and f["score"] == [0, 0] and len(f["ball"]) == 4
    kick = [(p["side"], p["unum"]) for p in f["players"] if p["kickable"]]
    assert kick == replay.kickable_players(25)
    assert [p["unum"] for p in f["players"] if p["goalie"]] == [1, 1]
    with pytest.raises(SupervisorError, match=r"^frame -1 is out of range") as exc:
        session.frame(-1)
    assert exc.value.field == "frame"


def test_attributes_are_shown_with_value_names_and_units(replay):
    s = replay.situation(replay.situation_refs()[0])
    shown = {r["name"]: r["text"] for r in attribute_rows(s.attributes)}
    assert len(shown) == 35
    assert shown["MyPlayerType"] == "midfielder" and shown["MyCurrentPlayingRegion"] == "5 (midfield centre)"
    assert shown["AmIClosestToBall"] == "yes" and shown["BallPossessingTeam"] == "ours"
    assert shown["MyDistanceToBall"] == "0.6 m" and shown["MyAngleToBall"] == "-54.8 deg"
    assert shown["NumberOfVisibleOpponents"].isdigit()
    # unknown values (players not seen: NaN) are shown as 'unknown'
    ref = next(r for r in replay.situation_refs() if np.isnan(replay.situation(r).attributes).any())
    values = replay.situation(ref).attributes
    shown = attribute_rows(values)
    assert [r["text"] == "unknown" for r in shown] == list(np.isnan(values))
    assert all(r["value"] is None for r in shown if r["text"] == "unknown")


def test_hello_lists_actions_with_distinct_keys(session):
    h = session.hello()
    assert [a["number"] for a in h["actions"]] == list(range(1, 16))
    keys = [a["key"] for a in h["actions"]] + [k for c in h["keys"] for k in c["keys"]]
    assert len(keys) == len(set(keys))  # no key does two things
    assert [a["key"] for a in h["actions"]][:10] == list("1234567890") and ACTION_KEYS[Action.SHOOT] == "s"
    assert {c["command"] for c in h["keys"]} >= {"accept", "undo", "next", "prev", "skip"}
    assert h["teams"] == ["HELIOS_A", "HELIOS_B"] and h["frames"] == 530 and len(h["situations"]) == 105


def test_side_and_mode_choices(replay, tmp_path):
    left = SupervisorSession(replay, tmp_path / "a.csv", sides=("l",))
    assert {r.side for r in left.refs} == {"l"} and len(left.refs) == 52
    every = SupervisorSession(replay, tmp_path / "b.csv", playmodes=None)
    assert len(every.refs) == 167
    none = SupervisorSession(replay, tmp_path / "c.csv", playmodes=("penalty_kick_l",))
    assert none.pos is None and none.state()["situation"] is None
    with pytest.raises(SupervisorError, match="^this log has no situation to label"):
        none.label(1)


def test_bad_logs_and_examples_files_are_one_line(replay, tmp_path):
    with pytest.raises(SoccerdecideError, match=r"^log 'nope\.rcg' not found$"):
        open_replay(Path("nope.rcg"))
    text = tmp_path / "notes.rcg"
    text.write_text("hello\n")
    with pytest.raises(DataError) as exc:
        open_replay(text)
    assert str(exc.value) == (f"{text}, row 1: not a text game log: first line is 'hello', expected ULG4, ULG5 "
                              "or ULG6")
    with pytest.raises(SoccerdecideError, match=r"is a folder, not a game log$"):
        open_replay(tmp_path)
    # an examples file of another kind (a dataset, but not seed B's)
    other = tmp_path / "other.csv"
    schema = Schema(features=(Feature("speed", "m/s"),), label="y", classes=("0", "1"))
    write_dataset(Dataset(np.zeros((2, 1)), np.array([0, 1]), schema, {}, make_provenance("test")), other)
    with pytest.raises(DataError) as exc:
        SupervisorSession(replay, other)
    assert str(exc.value) == f"{other}: not a seed B examples file: missing MyPlayerType (expected the 35 attributes)"


def test_default_examples_path():
    assert default_examples_path(Path("/a/g.rcg.gz")) == Path("/a/g.examples.csv")
    assert default_examples_path(Path("/a/g.rcg"), Path("/b")) == Path("/b/g.examples.csv")


def test_our_own_game_log(tmp_path):
    """A log of our simulator: the supervisor labels it the same way."""
    rcg = tmp_path / "g.rcg"
    Match(make_team("scheme", "SCHEME"), make_team("base", "BASE"), seed=3, rcg=rcg).run(300)
    s = SupervisorSession(open_replay(rcg), tmp_path / "g.examples.csv")
    assert len(s.refs) > 0 and s.hello()["teams"] == ["SCHEME", "BASE"]
    s.accept()
    s.label(8)
    assert [r[0] for r in rows(s.examples_path)] == ["g.rcg", "g.rcg"]
    assert rows(s.examples_path)[1][5] == 8


_OPS = st.one_of(
    st.tuples(st.just("label"), st.integers(1, 15)),
    st.tuples(st.just("accept"), st.none()),
    st.tuples(st.just("undo"), st.none()),
    st.tuples(st.just("goto"), st.integers(0, 7)),
    st.tuples(st.just("skip"), st.none()),
)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ops=st.lists(_OPS, min_size=1, max_size=10))
def test_any_command_sequence_keeps_file_and_page_in_step(replay, tmp_path_factory, ops):
    """Whatever is pressed: the file equals the session, one example per situation, undo inverts a label."""
    path = tmp_path_factory.mktemp("prop") / "ex.csv"
    s = SupervisorSession(replay, path, playmodes=("play_on",))
    for kind, arg in ops:
        before = list(s.examples)
        msg = {"type": kind} | ({"action": arg} if kind == "label" else {"situation": arg} if kind == "goto" else {})
        try:
            s.handle(as_the_page_sends(msg, s.state()))
        except SupervisorError as exc:
            assert kind == "undo" and str(exc).startswith("nothing to undo")
            continue
        if path.exists():
            assert rows(path) == [(e.log, e.cycle, e.stoppage, e.side, e.unum, int(e.action), e.labeller)
                                  for e in s.examples]
        keys = [e.key for e in s.examples]
        assert len(keys) == len(set(keys))
        assert s.labelled == len(keys) == sum(1 for v in s.labels() if v)
        if kind in ("label", "accept"):
            pos = s.pos
            s.undo()  # undo right after a label gives back the file as it was, at the labelled situation
            assert [(e.key, e.action) for e in s.examples] == [(e.key, e.action) for e in before]
            assert rows(path) == [
                (e.log, e.cycle, e.stoppage, e.side, e.unum, int(e.action), e.labeller) for e in before]
            s.label(arg) if kind == "label" else s.accept()
            assert s.pos == pos


def test_the_state_says_what_the_player_did_in_the_log(session, replay):
    kicked = [i for i, r in enumerate(session.refs) if replay.kick_at(r.frame, r.side, r.unum) is not None]
    assert kicked and len(kicked) < len(session.refs)
    k = replay.kick_at(session.refs[kicked[0]].frame, session.refs[kicked[0]].side, session.refs[kicked[0]].unum)
    assert session.goto(kicked[0])["situation"]["kicked"] == {"power": k.power, "direction": k.direction}
    idle = next(i for i in range(len(session.refs)) if i not in kicked)
    assert session.goto(idle)["situation"]["kicked"] is None


def test_a_binary_v3_log_is_labelled_like_its_text_original(replay, tmp_path):
    from soccerdecide.soccer2d.server.logs.rcg3 import write_rcg_v3

    copy = write_rcg_v3(replay.log, tmp_path / "copy.rcg")
    s = SupervisorSession(open_replay(copy), tmp_path / "copy.examples.csv")
    text = SupervisorSession(replay, tmp_path / "text.examples.csv")
    assert s.replay.log.version == 3 and len(s.refs) == len(text.refs) == 105
    s.label(4)
    ex = read_examples(s.examples_path)[0]
    assert (ex.log, ex.cycle, int(ex.action)) == ("copy.rcg", text.refs[0].time, 4)
    np.testing.assert_allclose(ex.attributes, replay.situation(text.refs[0]).attributes, atol=0.01, equal_nan=True)
