"""Same sensations, same commands: recorded real sessions replayed through our player offline.

`data/base_vs_helios_1000_player{1,7}.session.gz` are the goalie and player 7 of our `base` team in a
1000-cycle game against HELIOS-base on rcssserver 19 (synch mode, `ours("base", record=True)`, recorded
with main 668fb18's client). Replaying them (`replay.replay_commands`: parsing, world model, the
agent's decisions, view and say choices, command text) must send exactly what the player sent in the
game, byte for byte: the check that the client's speed work changed no behaviour. A deliberate change
of the team's decisions re-blesses them (`python -m soccerdecide.soccer2d.team.rcss.replay DIR
--bless OUT`). The fast message paths are checked against the careful parser on every recorded
message and on damaged ones.
"""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.messages import Unparsed, parse_message, parse_message_careful
from soccerdecide.soccer2d.team.rcss.replay import bless, load_recording, main, replay_commands, replay_team

DATA = Path(__file__).parent / "data"
SESSIONS = [DATA / "base_vs_helios_1000_player1.session.gz", DATA / "base_vs_helios_1000_player7.session.gz"]


@pytest.fixture(scope="module")
def recordings():
    return [load_recording(p) for p in SESSIONS]


def test_replayed_sessions_send_the_recorded_commands_byte_for_byte(recordings):
    for rec in recordings:
        sent = replay_commands(rec)
        assert rec.cycles > 1000  # the game's 1000 cycles and the ones before kick-off
        assert sent[0] == rec.sent[0] and sent[0].startswith("(init base")
        first_diff = next((i for i, (a, b) in enumerate(zip(sent, rec.sent, strict=False)) if a != b), None)
        assert first_diff is None, (rec.path.name, first_diff, sent[first_diff], rec.sent[first_diff])
        assert len(sent) == len(rec.sent)
    assert recordings[0].goalie and not recordings[1].goalie


def test_a_changed_command_is_caught(recordings, monkeypatch):
    """The check can fail: one extra space in a command text shows up as a difference."""
    from soccerdecide.soccer2d.team.rcss import player

    real = player.render_commands
    monkeypatch.setattr(player, "render_commands", lambda c: real(c).replace(" ", "  ", 1))
    assert replay_commands(recordings[1]) != recordings[1].sent


def test_replay_team_counts_identical_sessions_and_cycles(recordings):
    result = replay_team(recordings)
    assert result["sessions"] == 2 and result["identical"] == 2
    # the last sense_body of a 1000-cycle game is at cycle 999 (time_over comes with cycle 1000)
    assert result["cycles"] == 999 and result["decisions"] > 1000 and result["cpu_seconds"] > 0


def test_bless_rewrites_the_expected_sends_and_keeps_the_sensations(recordings, tmp_path):
    out = tmp_path / "blessed.session.gz"
    assert bless(recordings[1].path, out) == 0  # nothing changed: the same sends
    again = load_recording(out)
    assert again.received == recordings[1].received and again.sent == recordings[1].sent


def test_the_command_line_prints_one_json_line_and_names_a_bad_file(tmp_path, capsys):
    assert main([str(tmp_path)]) == 2
    assert "no *.session.gz files" in capsys.readouterr().err
    with gzip.open(tmp_path / "x.session.gz", "wt") as f:
        f.write("r (see 0)\n")
    assert main([str(tmp_path)]) == 2
    assert "x.session.gz: not a player session" in capsys.readouterr().err
    with pytest.raises(SoccerdecideError, match="not a player session"):
        load_recording(tmp_path / "x.session.gz")


def _received(recordings) -> list[str]:
    return [t for rec in recordings for t in rec.received]


def test_every_recorded_message_reads_as_the_careful_parser_reads_it(recordings):
    texts = _received(recordings)
    assert len(texts) > 8000
    for text in texts:
        assert repr(parse_message(text)) == repr(parse_message_careful(text)), text[:200]
    assert not any(isinstance(parse_message(t), Unparsed) for t in texts)


_DAMAGE = ["(", ")", '"', " ", "  ", "\\", "\x00", "\x01", "nan", "inf", "1e12", "-", "k", "p", "P",
           "goalie", '"x y"', ",", "[", "]", "{", "1", ".", "٣", "\u00a0"]


@settings(max_examples=400, deadline=None)
@given(pick=st.integers(0, 10**6), edits=st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(_DAMAGE),
                                                          st.booleans()), min_size=1, max_size=4))
def test_damaged_messages_read_as_the_careful_parser_reads_them(pick, edits):
    """Inserted or replaced characters (quotes, parentheses, NaNs, huge numbers, control and Unicode
    characters): the fast paths give the careful parser's record or its Unparsed reason, never another."""
    texts = _CORPUS
    text = texts[pick % len(texts)]
    for at, piece, replace in edits:
        k = at % (len(text) + 1)
        text = text[:k] + piece + text[k + (len(piece) if replace else 0):]
    assert repr(parse_message(text)) == repr(parse_message_careful(text))


def _corpus() -> list[str]:
    texts = _received([load_recording(SESSIONS[1])])
    kinds: dict[str, list[str]] = {}
    for t in texts:
        kinds.setdefault(t.split(" ", 1)[0], []).append(t)
    return [t for group in kinds.values() for t in group[:40]]


_CORPUS = _corpus()


def test_sessions_from_before_one_datagram_answers_are_joined_as_sent_now():
    from soccerdecide.soccer2d.team.rcss.replay import joined_done

    old = ["(init base (version 19))", "(synch_see)", "(done)", "(move -10 0)", "(done)", "(done)",
           "(dash 100)(turn_neck 5)", "(done)", "(bye)"]
    assert joined_done(old) == ["(init base (version 19))", "(synch_see)", "(done)", "(move -10 0)(done)",
                                "(done)", "(dash 100)(turn_neck 5)(done)", "(bye)"]
    new = ["(init base (version 19))", "(synch_see)", "(move -10 0)(done)", "(done)", "(bye)"]
    assert joined_done(new) == new
