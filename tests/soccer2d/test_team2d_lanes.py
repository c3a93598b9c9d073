"""The `seedb+lanes` attribute set on hand-built scenes with known freedom, lanes and counts, and the
`model:PATH` team computing a lanes model's columns from the same egocentric view."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerdecide.engine.soccer2d import ModelSelector
from soccerdecide.errors import ModelFileError
from soccerdecide.learn.c45.classifier import C45Classifier
from soccerdecide.learn.kinds import save_model
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES, compute_attributes
from soccerdecide.soccer2d.team.lanes import (
    FREEDOM_CAP,
    GROUPS,
    LANE_ATTRIBUTE_NAMES,
    MARGIN_CAP,
    compute_lane_attributes,
    extension_names,
)
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

from .test_team2d_attributes import scene


def lanes(**kw) -> dict[str, float]:
    pos, body, neck, width, ball = scene(**kw)
    ego = EgoWorld.from_global("l", 7, pos, body, neck, width, ball)
    return dict(zip(LANE_ATTRIBUTE_NAMES, compute_lane_attributes(ego), strict=True))


# me at (0, 0) facing the opponent goal (+x), the ball at my feet. Mate 1 (10 m ahead) has an opponent in
# the pass lane 5 m from him; mate 2 is tightly marked (2 m); mate 3 is out wide, the lane to him open.
MATES = ((10.0, 0.0), (12.0, 12.0), (15.0, -12.0))
OPPS = ((5.0, 0.2), (12.0, 14.0))


def test_freedom_ahead_and_lanes_of_the_three_nearest_mates():
    a = lanes(mates=MATES, opps=OPPS)
    assert a["FirstVisibleTeammateFreedom"] == pytest.approx(math.hypot(5.0, 0.2))
    assert a["SecondVisibleTeammateFreedom"] == pytest.approx(2.0)
    assert a["ThirdVisibleTeammateFreedom"] == pytest.approx(math.hypot(10.0, 12.2))
    assert [a[f"{o}VisibleTeammateAhead"] for o in ("First", "Second", "Third")] == [10.0, 12.0, 15.0]
    # the opponent on the line to mate 1 intercepts (negative margin); the lane to mate 3 is open
    assert a["FirstVisibleTeammatePassLane"] < 0 < a["ThirdVisibleTeammatePassLane"]
    assert a["OpponentsTowardGoal"] == 1.0  # (5, 0.2) is 2 deg off the line to goal; (12, 14) 49 deg
    assert a["OpponentsWithin6m"] == 1.0
    assert a["ShotLaneMargin"] < 0  # the same opponent stands on the shot line


def test_an_empty_field_is_free_everywhere():
    a = lanes(mates=MATES, opps=())
    assert [a[f"{o}VisibleTeammateFreedom"] for o in ("First", "Second", "Third")] == [FREEDOM_CAP] * 3
    assert [a[f"{o}VisibleTeammatePassLane"] for o in ("First", "Second", "Third")] == [MARGIN_CAP] * 3
    assert a["OpponentsTowardGoal"] == a["OpponentsWithin6m"] == 0.0
    assert a["ShotLaneMargin"] == MARGIN_CAP


def test_only_what_the_player_sees_counts():
    # one mate visible: the second and third mates' columns are unknown; an opponent behind me (out of the
    # view cone, beyond the feel radius) is neither "within 6 m" nor in any lane
    a = lanes(mates=((10.0, 0.0),), opps=((-5.0, 0.0),))
    assert a["FirstVisibleTeammateFreedom"] == FREEDOM_CAP
    for o in ("Second", "Third"):
        for q in ("Freedom", "Ahead", "PassLane"):
            assert math.isnan(a[f"{o}VisibleTeammate{q}"])
    assert a["OpponentsWithin6m"] == 0.0
    # the same opponent in front (2 m) counts
    assert lanes(mates=((10.0, 0.0),), opps=((2.0, 1.0),))["OpponentsWithin6m"] == 1.0


def test_an_unseen_ball_leaves_the_shot_lane_unknown():
    a = lanes(mates=MATES, opps=OPPS, ball=(-20.0, 0.0))  # behind me: not seen
    assert math.isnan(a["ShotLaneMargin"])


def test_groups_name_the_candidate_columns_in_order():
    assert extension_names(("free",)) == GROUPS["free"] and len(GROUPS["free"]) == 8
    assert extension_names(("free", "lanes")) == LANE_ATTRIBUTE_NAMES and len(LANE_ATTRIBUTE_NAMES) == 12
    with pytest.raises(ValueError, match="unknown lane attribute group 'walls'"):
        extension_names(("walls",))


@pytest.fixture
def lanes_model(tmp_path):
    """A small C4.5 tree over the 35 attributes + 2 lane columns, splitting on a lane column only."""
    extra = ["FirstVisibleTeammatePassLane", "OpponentsWithin6m"]
    rng = np.random.default_rng(0)
    X = np.hstack([rng.normal(size=(60, 35)), rng.normal(size=(60, 1)) * 5, rng.integers(0, 3, (60, 1))])
    y = (X[:, 35] > 0).astype(int) * 2  # class 0 (action 1 DRIBBLE) or 2 (action 3 DIRECT_PASS_ATTACK)
    model = C45Classifier(classes=list(range(15))).fit(X, y)
    path = tmp_path / "lanes.json"
    save_model("c45", model, path, feature_names=[*ATTRIBUTE_NAMES, *extra], label_names=[str(a) for a in range(1, 16)],
               domain="soccer2d", tree="pruned")
    return path, extra


def test_the_model_team_computes_a_lanes_models_columns_from_the_ego_view(lanes_model):
    path, extra = lanes_model
    selector = ModelSelector(path)
    assert selector.extra == tuple(extra)
    for mates, opps, action in ((MATES, OPPS, 1), (MATES, (), 3)):  # blocked lane: dribble; open lane: pass
        pos, body, neck, width, ball = scene(mates=mates, opps=opps)
        ego = EgoWorld.from_global("l", 7, pos, body, neck, width, ball)
        attributes = compute_attributes(ego)
        row = selector.row(attributes, ego)
        assert row.shape == (37,) and np.array_equal(row[:35], attributes, equal_nan=True)
        assert row[35] == compute_lane_attributes(ego)[LANE_ATTRIBUTE_NAMES.index(extra[0])]
        assert selector(attributes, ego) == action


def test_a_model_with_an_unknown_extra_feature_is_one_line(tmp_path):
    rng = np.random.default_rng(1)
    X, y = rng.normal(size=(40, 36)), rng.integers(0, 2, 40)
    bad = tmp_path / "bad.json"
    save_model("c45", C45Classifier(classes=list(range(15))).fit(X, y), bad,
               feature_names=[*ATTRIBUTE_NAMES, "WindSpeed"], label_names=[str(a) for a in range(1, 16)],
               domain="soccer2d", tree="pruned")
    with pytest.raises(ModelFileError, match="model feature 'WindSpeed' is not one of the seedb\\+lanes attributes"):
        ModelSelector(bad)
