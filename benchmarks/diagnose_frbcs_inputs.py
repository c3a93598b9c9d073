"""Why the FRBCS engine is weak (issue 16): the FRBCS on several input sets and training rows, judged
on the *validation* placements only (`trials.trial_placements(n, seed, namespace="validation")`).

    python benchmarks/diagnose_frbcs_inputs.py OUT ROWS N_VALIDATION VARIANTS CANDIDATES
    python benchmarks/diagnose_frbcs_inputs.py /tmp/diag 128000 20 \
        seed:crit,seed:all,ego:crit,ego:all,ego-only:crit,ego-only:all,ego-frame:crit,ego-frame:all,ego-only:s4 \
        1x1,3x1,8x1,1x10,2x10,1x25,2x25,1x5,2x5,5x1

A variant is `SET:ROWS` (SET: an input set of `humanoid.feature_sets`; ROWS: `crit` the critical rows,
alpha 10, as seed A; `all` every row; `sN` every N-th row; `crit+sN` both). For each: held-out accuracy
and recall per class on 20 % of the episodes (whole episodes held out), the predicted class shares,
the rule list (OUT/<variant>.rules.txt), then the model trained on all its rows drives every hold x
period candidate on the validation placements beside the simulated expert who made the data
(collected with seed 0, 1 job). Not a benchmark (it is not run by `make bench`); docs/experiment.md
("Why the FRBCS engine is weak") has its output.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np

from soccerdecide.data.critical import critical_mask
from soccerdecide.data.io import read_dataset
from soccerdecide.engine.consistency import Consistency
from soccerdecide.engine.humanoid import EngineSpec
from soccerdecide.experiments.crossval import recall_per_class
from soccerdecide.experiments.humanoid_experiment import goal_check, summarise_trials
from soccerdecide.humanoid.collect import CollectConfig, collect
from soccerdecide.humanoid.feature_sets import FEATURE_SETS, dataset_columns
from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES
from soccerdecide.humanoid.trials import OperatorSpec, WorldSpec, run_trials
from soccerdecide.learn.kinds import make_learner, save_model

GOAL = (15.0, 0.0)


def rows_of(kind: str, mask: np.ndarray) -> np.ndarray:
    """crit, all, sN (every N-th row) or crit+sN."""
    if kind == "crit":
        return mask
    if kind == "all":
        return np.ones_like(mask)
    every = np.arange(mask.size) % int(kind.split("s")[-1]) == 0
    return every | mask if kind.startswith("crit+") else every


def main(argv: list[str]) -> None:
    out, n_rows, n_val = Path(argv[0]), int(argv[1]), int(argv[2])
    variants = argv[3].split(",")
    cands = [tuple(map(int, c.split("x"))) for c in argv[4].split(",")]
    out.mkdir(parents=True, exist_ok=True)
    ds_path = out / "dataset.parquet"
    if not ds_path.exists():
        collect(CollectConfig(rows=n_rows, operator="expert", seed=0, world="kinematic", profile="t1",
                              field="simspark", timeout_s=120.0, jobs=1), ds_path, lambda r, e: None)
    ds = read_dataset(ds_path)
    ep, cyc, y = np.asarray(ds.meta["episode"]), np.asarray(ds.meta["cycle"]), np.asarray(ds.y)
    mask = critical_mask(y, ep, 10)
    eps = np.unique(ep)
    held = np.isin(ep, np.random.default_rng(0).choice(eps, size=len(eps) // 5, replace=False))
    print(f"data: {ds.n_rows} rows, {eps.size} episodes; true class shares (held-out rows)",
          np.round(np.bincount(y[held], minlength=N_SKILLS) / held.sum(), 3).tolist(), flush=True)
    specs = []
    for v in variants:
        fs, kind = v.split(":")
        X = dataset_columns(ds.X, FEATURE_SETS[fs], GOAL, episodes=ep, cycles=cyc, labels=y)
        sel = rows_of(kind, mask)
        t = time.perf_counter()
        m = make_learner("frbcs", 0, N_SKILLS).fit(X[sel & ~held], y[sel & ~held])
        fit_s = time.perf_counter() - t
        pc, pa = m.predict(X[mask & held]), m.predict(X[held])
        print(f"== {v}: train rows {int(sel.sum())}, held-out acc critical {np.mean(pc == y[mask & held]):.3f}, "
              f"all rows {np.mean(pa == y[held]):.3f}; fit {fit_s:.1f} s, {m.n_rules_} rules", flush=True)
        print("   recall critical", np.round(recall_per_class(y[mask & held], pc, N_SKILLS), 2).tolist(),
              "all rows", np.round(recall_per_class(y[held], pa, N_SKILLS), 2).tolist())
        print("   predicted shares (all rows)", np.round(np.bincount(pa, minlength=N_SKILLS) / pa.size, 3).tolist())
        final = make_learner("frbcs", 0, N_SKILLS).fit(X[sel], y[sel])
        name = v.replace(":", "_")
        path = out / f"{name}.json"
        save_model("frbcs", final, path, feature_names=list(FEATURE_SETS[fs]), label_names=list(SKILL_NAMES),
                   domain="humanoid")
        (out / f"{name}.rules.txt").write_text(final.describe(feature_names=list(FEATURE_SETS[fs]),
                                                              class_names=list(SKILL_NAMES)))
        specs += [EngineSpec.from_file(path, name=f"{name}@{h}x{p}", consistency=Consistency(h, p)) for h, p in cands]
    specs.append(OperatorSpec("expert"))
    outs = run_trials(specs, n_val, 0, world=WorldSpec("kinematic", "t1", "simspark"), jobs=1, namespace="validation")
    op = outs["expert"].results
    so = summarise_trials(op)
    print(f"expert: {so['successes']}/{n_val}, changes {so['action_changes']['mean']:.1f}, "
          f"falls {so['falls']['mean']:.2f}, time total {so['time_total']['mean']:.1f} s")
    res = {}
    for s in specs[:-1]:
        g = goal_check(outs[s.name].results, op)
        res[s.name] = g
        print(f"{s.name:28s} {g['successes']:3d}/{n_val} changes {g['changes']:6.1f} falls {g['falls']:.2f} "
              f"time x{g['time_ratio']:.2f} criteria {g['criteria_met']}/4 {'MET' if g['met'] else ''}")
    (out / "diag.json").write_text(json.dumps(res, default=float, indent=1))


if __name__ == "__main__":
    main(sys.argv[1:])
