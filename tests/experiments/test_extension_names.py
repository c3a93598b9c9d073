"""Every extension input set gets its own learner, engine and report names (results.json's contract:
extended configurations never share a name with the seed-faithful one)."""

import pytest

from soccerdecide.experiments.humanoid_experiment import (
    ExperimentConfig,
    engine_label,
    engine_name,
    feature_set_of_learner,
    learner_names,
)
from soccerdecide.experiments.humanoid_report import _title
from soccerdecide.humanoid.feature_sets import FEATURE_SETS


@pytest.mark.parametrize("ext, learner, engine, title", [
    ("ego", "frbcs_ego", "frbcs_engine_ego", "FRBCS (proposed) + ego inputs (extension)"),
    ("ego+skill", "frbcs_ego_skill", "frbcs_engine_ego_skill", "FRBCS (proposed) + ego+skill inputs (extension)"),
    ("ego-only", "frbcs_ego_only", "frbcs_engine_ego_only", "FRBCS (proposed) + ego-only inputs (extension)"),
    ("ego-frame", "frbcs_ego_frame", "frbcs_engine_ego_frame", "FRBCS (proposed) + ego-frame inputs (extension)"),
])
def test_extension_names(ext, learner, engine, title):
    names = learner_names((ext,))
    assert names[:3] == ["frbcs", "mlp", "c45"] and names[3] == learner
    assert feature_set_of_learner(learner) == ext and FEATURE_SETS[ext]
    assert engine_name(learner) == engine and engine_name(learner, per_cycle=True) == engine + "_per_cycle"
    assert _title(learner) == title
    assert engine_label(learner, "FRBCS engine") == f"FRBCS engine + {ext} inputs (extension)"
    ExperimentConfig(extensions=(ext,)).check()


def test_seed_faithful_names_are_unchanged():
    assert [engine_name(n) for n in learner_names(())] == ["frbcs_engine", "mlp_engine", "c45_engine"]
    assert feature_set_of_learner("frbcs") == "seed" and _title("frbcs") == "FRBCS (proposed)"
