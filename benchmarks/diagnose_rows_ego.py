"""The `rows-every` training rows on the `ego` input set (issue 16, fourth round): fit the model.

Seed A's FRBCS with the experiment's settings (`_fit_final`, as `frbcs_rows`) on the `ego` columns
(seed A's 8 plus distance and bearing to the point behind the ball, lateral offset, detour angle;
`humanoid.feature_sets`), trained on the critical rows plus every N-th row; N by the `rows-every`
extension's own rule on the training episodes (`experiments.rows_every.choose_every`, candidates
2, 4, 8). Then drive it with `diagnose_engine_options.py` on validation placements of seed 12345:

    python benchmarks/diagnose_rows_ego.py DATASET.parquet OUT_MODEL.json
    python benchmarks/diagnose_engine_options.py OUT_MODEL.json 30 2x10,2x15,3x15,2x25,3x25,2x50

Not a benchmark (not run by `make bench`); docs/experiment.md ("Reacting sooner") has its output.
"""

import json
import sys
from pathlib import Path

import numpy as np

from soccerdecide.data.critical import critical_plus_every
from soccerdecide.experiments import rows_every as rows_ext
from soccerdecide.experiments.humanoid_experiment import ExperimentConfig, _fit_final, prepare_data
from soccerdecide.humanoid.feature_sets import FEATURE_SETS
from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES


def main(argv: list[str]) -> None:
    dataset, out = argv[0], Path(argv[1])
    out.parent.mkdir(parents=True, exist_ok=True)
    cfg = ExperimentConfig(data=dataset, extensions=(rows_ext.EXTENSION, "ego"))
    data = prepare_data(cfg, out.parent, None)
    X, y = data.X_sets["ego"], np.asarray(data.ds.y)
    choice = rows_ext.choose_every(X, y, data.mask, data.all_folds, rows_ext.DEFAULT_EVERY, cfg.seed, N_SKILLS)
    print(json.dumps(choice))
    sel = critical_plus_every(data.mask, choice["chosen"])
    res = _fit_final("frbcs", X[sel], y[sel], data.episodes[sel], cfg.seed, N_SKILLS, True, out,
                     list(FEATURE_SETS["ego"]), list(SKILL_NAMES), "humanoid")
    print(json.dumps(res))


if __name__ == "__main__":
    main(sys.argv[1:])
