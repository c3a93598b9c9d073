"""The one S-expression module: both servers' dialects, and its users importing it (no copies)."""

from __future__ import annotations

import pytest

from soccerdecide import sexp
from soccerdecide.errors import SoccerdecideError


def test_2d_message_with_quoted_text() -> None:
    parsed = sexp.parse('(hear 10 referee "goal l 1")')
    assert parsed == ["hear", "10", "referee", "goal l 1"]
    assert isinstance(parsed[3], sexp.Quoted) and not isinstance(parsed[1], sexp.Quoted)


@pytest.mark.parametrize(("text", "where"), [("(a (b)", "1 unclosed '('"), ("(a))", "unbalanced ')' at offset 3"),
                                             ("(a) (b)", "text after the end of the message at offset 4")])
def test_2d_errors_name_the_offset(text: str, where: str) -> None:
    with pytest.raises(sexp.SexpError, match=where.replace("(", r"\(").replace(")", r"\)")) as err:
        sexp.parse(text)
    assert isinstance(err.value, SoccerdecideError) and isinstance(err.value, ValueError)


def test_top_level_groups_as_the_server_splits_commands() -> None:
    assert sexp.split_top_level('(dash 100)(say "a ) b") (turn 30)') == ["(dash 100)", '(say "a ) b")', "(turn 30)"]
    assert sexp.split_top_level("(dash 100") is None
    assert sexp.split_top_level("dash (turn 30)") is None
    assert sexp.split_top_level("(a))(") is None


def test_3d_message_all_expressions_as_bytes() -> None:
    exprs = sexp.parse_all(b"(time (now 1.5))(GYR (n torso) (rt 0.1 -2 3))")
    assert sexp.floats(sexp.child(exprs[0], b"now")) == [1.5]
    assert sexp.floats(sexp.child(exprs[1], b"rt")) == [0.1, -2.0, 3.0]
    assert sexp.child(exprs[1], b"missing") is None


def test_the_domains_use_this_module() -> None:
    from soccerdecide.soccer2d.server import commands
    from soccerdecide.soccer2d.team.rcss import messages
    from soccerdecide.soccer2d.team.rcss import sexp as old_path

    assert commands.split_message is sexp.split_top_level
    assert messages.parse is sexp.parse and old_path.parse is sexp.parse
