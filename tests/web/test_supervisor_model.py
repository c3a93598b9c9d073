"""The supervisor with a model (issue 17, 2D): the model's decision beside the scheme's suggestion, and
each label stored with both in `<examples>.decisions.csv`, so a person can correct a tree team."""

from __future__ import annotations

import csv

import numpy as np
import pandas as pd
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.c45.export import save_model
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES
from soccerdecide.web.supervisor_session import (
    DECISION_COLUMNS,
    SupervisorSession,
    decisions_path,
    open_replay,
)

from ..shared_paths import SHARED

LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


@pytest.fixture(scope="module")
def replay():
    return open_replay(LOG)


@pytest.fixture(scope="module")
def tree(replay, tmp_path_factory):
    """A C4.5 tree that does not always agree with the scheme: trained on labels that hold the ball
    wherever the scheme would dribble."""
    s = SupervisorSession(replay, tmp_path_factory.mktemp("t") / "scratch.csv", log_path=LOG)
    X = np.array([s.situation(i).attributes for i in range(len(s.refs))])
    y = [str(10 if int(s.suggestion(i).action) == 1 else int(s.suggestion(i).action)) for i in range(len(s.refs))]
    s.close()
    path = tmp_path_factory.mktemp("m") / "tree.json"
    save_model(C45Classifier().fit(pd.DataFrame(X, columns=list(ATTRIBUTE_NAMES)), np.array(y)), path,
               domain="soccer2d")
    return path


def _decisions(path):
    with open(decisions_path(path), newline="") as fh:
        return list(csv.reader(fh))


def test_the_models_decision_is_shown_and_stored_with_the_label(replay, tree, tmp_path):
    ex = tmp_path / "ex.csv"
    with SupervisorSession(replay, ex, log_path=LOG, model=tree) as s:
        assert s.hello()["model_file"] == str(tree)
        st = s.state()
        shown = st["situation"]["model"]
        expect = s.model.actions[s.model.engine.decide(np.asarray(s.situation(0).attributes, dtype=np.float64))]
        assert shown["action"] == int(expect)
        scheme = st["situation"]["suggestion"]["action"]
        s.label(7, situation=0)  # the person's own choice
        s.accept(situation=s.pos)
        rows = _decisions(ex)
        assert rows[0] == list(DECISION_COLUMNS) and len(rows) == 3
        first = dict(zip(DECISION_COLUMNS, rows[1], strict=True))
        assert first["label"] == "7" and first["scheme"] == str(scheme) and first["model"] == str(shown["action"])
        assert first["model_file"] == str(tree) and first["labeller"] == "human" and first["scheme_rule"]
        s.undo(situation=s.undo_target())
        assert len(_decisions(ex)) == 2  # undo removes the label's decisions too
    # a restart without the model keeps what was stored (the model's decision as it was shown)
    with SupervisorSession(replay, ex, log_path=LOG) as s2:
        assert s2.state()["situation"]["model"] is None
        s2.label(3, situation=s2.pos)
        rows = _decisions(ex)
        assert rows[1][9] == first["model"] and rows[2][9] == "" and rows[2][5] == "3"


def test_some_situations_show_the_model_disagreeing_with_the_scheme(replay, tree, tmp_path):
    with SupervisorSession(replay, tmp_path / "ex.csv", log_path=LOG, model=tree) as s:
        pairs = [(int(s.suggestion(i).action), int(s.model_decision(i))) for i in range(len(s.refs))]
    assert any(a != b for a, b in pairs) and any(a == b for a, b in pairs)


def test_a_bad_model_file_is_one_line(replay, tmp_path):
    bad = tmp_path / "m.json"
    bad.write_text("{}")
    with pytest.raises(SoccerdecideError, match="m.json"):
        SupervisorSession(replay, tmp_path / "ex.csv", log_path=LOG, model=bad)


def test_a_broken_decisions_file_is_one_line(replay, tmp_path):
    ex = tmp_path / "ex.csv"
    decisions_path(ex).write_text("nonsense\n")
    with pytest.raises(SoccerdecideError, match="not a decisions file"):
        SupervisorSession(replay, ex, log_path=LOG)
