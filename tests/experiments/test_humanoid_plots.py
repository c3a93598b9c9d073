"""The seed A report's per-trial metric plot lays out every controller's name without a layout warning."""

from __future__ import annotations

import warnings
from types import SimpleNamespace

import numpy as np

from soccerdecide.experiments.humanoid_plots import TRAJECTORY_CONTROLLERS, drawn_controllers, plot_metrics

# the controllers and labels of the full seed A run (results.json), extensions included
FULL_RUN_LABELS = {
    "frbcs_engine": "FRBCS engine (hold 3, period 1)", "frbcs_engine_per_cycle": "FRBCS engine, per cycle",
    "mlp_engine": "MLP engine (hold 1, period 25)", "mlp_engine_per_cycle": "MLP engine, per cycle",
    "c45_engine": "C4.5 engine (hold 1, period 25)", "c45_engine_per_cycle": "C4.5 engine, per cycle",
    "frbcs_engine_rows": "FRBCS engine, critical + every 8th row (extension) (hold 2, period 25)",
    "frbcs_engine_rows_ego": "FRBCS engine + ego inputs, critical + every 8th row (extension) (hold 2, period 25)",
    "expert": "expert (simulated)", "footballer": "footballer (simulated)",
    "regular": "regular person (simulated)", "naive": "naive turn-then-walk",
}


def test_metric_boxes_for_many_long_named_controllers_render_without_a_layout_warning(tmp_path):
    rng = np.random.default_rng(0)
    labels = FULL_RUN_LABELS
    names = list(labels)

    def trial(i: int) -> SimpleNamespace:
        return SimpleNamespace(metrics=SimpleNamespace(time_total=rng.uniform(5, 20), angle=rng.uniform(0, 90),
                                                       time_dis=float("nan") if i % 3 else rng.uniform(1, 5),
                                                       action_changes=int(rng.integers(0, 30)),
                                                       falls=int(rng.integers(0, 2))))

    trials = {n: [trial(i) for i in range(12)] for n in names}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = plot_metrics(tmp_path / "metrics.png", trials, labels)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [str(w.message) for w in caught if "layout" in str(w.message).lower()] == []


def test_trajectory_plot_draws_every_engine_that_meets_the_goal_and_the_teacher():
    # the real T1 run: only the ego extension met the goal, and it was missing from the picture
    results = {"controllers": [{"name": n, "label": lab} for n, lab in FULL_RUN_LABELS.items()],
               "learned_from": "expert",
               "goal": {n: {"met": n == "frbcs_engine_rows_ego"} for n in FULL_RUN_LABELS if "engine" in n}}
    drawn = drawn_controllers(results)
    assert "frbcs_engine_rows_ego" in drawn and "expert" in drawn
    assert "footballer" not in drawn and "c45_engine_per_cycle" not in drawn
    assert drawn == [n for n in FULL_RUN_LABELS if n in drawn]  # the report's order
    assert set(drawn) == set(TRAJECTORY_CONTROLLERS) | {"frbcs_engine_rows_ego"}
