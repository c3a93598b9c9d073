"""report.md of the humanoid experiment: seed A's Tables 2, 4 and 5 from a results dictionary.

Our numbers come first; seed A's published numbers stand beside them for reference only (a
different simulator, robot and people; nothing is tuned towards them). Wall-clock values are the
only cells written with a unit ("s", "us"), so reports of two runs with the same seed differ in those
cells only. The verdict on seed A's claim (the engine beats the operator it learned from on time,
action changes and falls) is computed from the paired trials, whichever way it falls.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from soccerdecide.atomicio import atomic_write
from soccerdecide.experiments.learners import SIZE_UNITS, TITLES

# Seed A (Nasrollahi et al. 2013), as published.
SEED_A_TABLE2 = {"frbcs": ("73.8", "72.3 (± 1.3)"), "mlp": ("72.62", "70.96 (± 2.2)"), "c45": ("68.41", "65.96 (± 3.2)")}
SEED_A_TABLE4 = [("Expert Sys.", "40.1", "31 (±12)", "38.4 (±15.8)"), ("Expert 1", "39.2", "32 (±13)", "36.8 (±22.3)"),
                 ("Expert 2", "41.6", "36 (±10)", "38.2 (±23.2)"), ("Footballer 1", "48.3", "34 (±14)", "45.2 (±16.7)"),
                 ("Footballer 2", "50.3", "37 (±13)", "46.9 (±20.5)"), ("Footballer 3", "52.5", "40 (±12)", "48.5 (±22)"),
                 ("Regular Person", "61.95", "30 (±18)", "59.4 (±16.8)"), ("Delta3d 2011", "81.2", "7 (±3)", "80.4 (±28.8)")]
SEED_A_TABLE5 = [("Expert Sys.", "23", "2"), ("Expert 1", "29", "6"), ("Expert 2", "33", "8")]
COUNTERPART = {"frbcs_engine": "Expert Sys.", "expert": "Expert 1, Expert 2", "footballer": "Footballer 1-3",
               "regular": "Regular Person", "naive": "Delta3d 2011"}


def _ms(d: dict[str, Any], digits: int = 1, total: int | None = None) -> str:
    if d["n"] == 0:
        return "n/a"
    text = f"{d['mean']:.{digits}f} ± {d['std']:.{digits}f}"
    if total is not None and d["n"] < total:
        text += f" (n={d['n']})"
    return text


def _pct(x: float) -> str:
    return f"{100.0 * x:.2f}"


def table2(res: dict[str, Any]) -> list[str]:
    k = res["config"]["folds"]
    lines = [f"| Method | Train accuracy (%) | Test accuracy (%), {k}-fold | Fit time (mean per fold) | "
             "Model size (mean per fold) | Seed A: train | Seed A: test |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for kind in ("frbcs", "mlp", "c45"):
        c = res["cv"][kind]
        sa = SEED_A_TABLE2[kind]
        lines.append(f"| {TITLES[kind]} | {_pct(c['train_acc'])} | {_pct(c['test_acc'])} (± {_pct(c['test_std'])}) | "
                     f"{c['fit_s']:.2f} s | {c['size']:.0f} {SIZE_UNITS[kind]} | {sa[0]} | {sa[1]} |")
    return lines


def table4(res: dict[str, Any]) -> list[str]:
    n = res["config"]["trials"]
    lines = ["| Examiner | Time total (s) | Angle (deg) | Time dis (s) | Success | Seed A counterpart |",
             "|---|---:|---:|---:|---:|---|"]
    for c in res["controllers"]:
        lines.append(f"| {c['label']} | {_ms(c['time_total'], 1, n)} | {_ms(c['angle'], 0, n)} | "
                     f"{_ms(c['time_dis'], 1, n)} | {c['successes']}/{c['trials']} | "
                     f"{COUNTERPART.get(c['name'], '-')} |")
    return lines


def table5(res: dict[str, Any]) -> list[str]:
    lines = ["| Examiner | Action changes | Falls | Seed A counterpart |", "|---|---:|---:|---|"]
    for c in res["controllers"]:
        lines.append(f"| {c['label']} | {_ms(c['action_changes'], 1)} | {_ms(c['falls'], 2)} | "
                     f"{COUNTERPART.get(c['name'], '-')} |")
    return lines


def _verdict(metric: str, comp: dict[str, Any], unit: str) -> str:
    if comp["n"] == 0:
        return f"{metric}: cannot be compared (no placement where both have it)"
    a, b = comp["a"], comp["b"]
    diff = a - b
    rel = f", {100.0 * diff / b:+.0f}%" if b else ""
    word = "better (lower)" if diff < 0 else "worse (higher)" if diff > 0 else "equal"
    p = comp["p"]
    ptxt = "" if math.isnan(p) else f", Wilcoxon signed-rank p = {p:.2g}"
    return (f"{metric}: {word}, {a:.2f}{unit} vs {b:.2f}{unit} ({diff:+.2f}{unit}{rel}; mean over the "
            f"{comp['n']} placement{'s' if comp['n'] != 1 else ''} where both have it{ptxt})")


def claim_paragraph(res: dict[str, Any]) -> str:
    """Whether the FRBCS engine beats the operator it learned from, as measured."""
    op = res["learned_from"]
    by_name = {c["name"]: c for c in res["controllers"]}
    eng, opr = by_name["frbcs_engine"], by_name[op]
    comp = res["comparison"]
    parts = [_verdict("time total", comp["time_total"], " s"), _verdict("action changes", comp["action_changes"], ""),
             _verdict("falls", comp["falls"], "")]
    wins = [comp[m]["n"] > 0 and comp[m]["a"] < comp[m]["b"] for m in ("time_total", "action_changes", "falls")]
    if all(wins):
        head = "Yes: in this run the FRBCS engine beats"
    elif any(wins):
        head = "Partly: in this run the FRBCS engine beats, on some measures only,"
    else:
        head = "No: in this run the FRBCS engine does not beat"
    return (f"{head} the operator it learned from ({opr['label']}). It reached the goal state in "
            f"{eng['successes']}/{eng['trials']} trials against {opr['successes']}/{opr['trials']}. "
            + "; ".join(parts) + ". Seed A reports its engine beating its experts on action changes (23 vs 29 and "
            "33) and falls (2 vs 6 and 8) at about the same time (40.1 s vs 39.2 and 41.6 s).")


def write_report(path: Path, res: dict[str, Any]) -> Path:
    cfg, ds, cr = res["config"], res["dataset"], res["critical"]
    th = cfg["thresholds"]
    from soccerdecide.humanoid.trials import TrialThresholds

    thresholds = TrialThresholds(**th).describe()
    t = res["timings_s"]
    lines = [
        "# Seed A's evaluation, reproduced (humanoid, go behind the ball)",
        "",
        f"soccerdecide {res['version']}; world `{cfg['world']}` (profile `{cfg['profile']}`, field `{cfg['field']}`); "
        f"seed {cfg['seed']}; {cfg['folds']}-fold CV; {cfg['trials']} trials per controller. Operators are "
        "**simulated** (scripted people, not the paper's humans); seed A's numbers are shown for reference only.",
        "",
        "## Data",
        "",
        f"{ds['rows']} rows from {ds['episodes']} episodes, driven by the {ds['operator']} operator (simulated) "
        f"(`{ds['file']}`). Critical rows (alpha = {cr['alpha']} rows before and after each of the "
        f"{cr['changes']} skill changes, within episodes): {cr['rows_after']} of {cr['rows_before']}.",
        "",
        "| Skill | Rows before | Critical rows |",
        "|---|---:|---:|",
        *[f"| {name} | {b} | {a} |" for name, b, a in cr["histogram"]],
        "",
        *([f"Skills absent from the critical rows (the learners never see them): {', '.join(absent)}.", ""]
          if (absent := [name for name, _, a in cr["histogram"] if a == 0]) else []),
        f"## Table 2: {cfg['folds']}-fold cross-validation on the critical rows",
        "",
        *table2(res),
        "",
        f"Stratified {cfg['folds']}-fold CV with seed {cfg['seed']}, the same folds for the three learners; "
        "accuracy in % (test: mean ± standard deviation over folds); FRBCS rejects (no rule fires) count as its "
        "majority class. Seed A's columns are the paper's numbers (SimSpark NAO, human operators). "
        "Confusion matrices: `confusion.png`; accuracy vs rows collected: `learning_curve.png`. Caveat: rows are "
        "consecutive 20 ms cycles, so neighbouring rows of an episode are near-duplicates, and random row-level "
        "folds (seed A's protocol) put such neighbours on both sides of a split; this favours learners that "
        "memorise (C4.5's train-test gap shows it). At the learning curve's smaller sizes most test rows come from "
        "episodes that were not collected yet.",
        "",
        "## Table 4: time and angle, the same placements for every controller",
        "",
        *table4(res),
        "",
        thresholds + " Mean ± standard deviation over trials; (n=...) = trials where the event happened when "
        "fewer than all. Engines decide every cycle (20 ms) from the world model.",
        "",
        "Seed A's Table 4 for reference (human examiners, SimSpark):",
        "",
        "| Examiner | Time total | Angle (deg) | Time dis (sec) |",
        "|---|---:|---:|---:|",
        *[f"| {a} | {b} | {c} | {d} |" for a, b, c, d in SEED_A_TABLE4],
        "",
        "## Table 5: action changes and falls",
        "",
        *table5(res),
        "",
        thresholds + " Action changes = changes of the commanded skill during the trial; falls = falls during "
        "the trial (kinematic world: a fall probability that grows with abrupt switches at speed). The engines "
        "decide every cycle with no hysteresis or reaction interval (as specified); the simulated operators "
        "decide every 150-800 ms with hysteresis, which by itself keeps their changes low.",
        "",
        "Seed A's Table 5 for reference:",
        "",
        "| Examiner | Average number of action changes | Average number of robot falls |",
        "|---|---:|---:|",
        *[f"| {a} | {b} | {c} |" for a, b, c in SEED_A_TABLE5],
        "",
        "## Does the engine beat the operator it learned from?",
        "",
        claim_paragraph(res),
        "",
        "## Decision latency",
        "",
        "| Engine | Decisions | Median | p99 |",
        "|---|---:|---:|---:|",
        *[f"| {name} | {v['decisions']} | {v['median_us']:.1f} us | {v['p99_us']:.1f} us |"
          for name, v in res["latency"].items()],
        "",
        "Time inside `DecisionEngine.decide` (the model's fast path), per cycle, measured during the trials.",
        "",
        "## Files",
        "",
        "`trials.csv` (every trial), `cv.csv` (every fold), `learning_curve.csv`, `results.json`, "
        "`models/frbcs.json`, `models/c45.json`, `models/mlp.json`, and the plots: "
        + ", ".join(f"`{p}`" for p in res["pngs"]) + ".",
        "",
        "![trajectories](trajectories.png)",
        "",
        "![metrics](metrics.png)",
        "",
        "## Run",
        "",
        f"Wall time {t['total']:.1f} s with {cfg['jobs']} job(s): data {t['data']:.1f} s, cross-validation "
        f"{t['cross_validation']:.1f} s, learning curve {t['learning_curve']:.1f} s, final models "
        f"{t['final_models']:.1f} s, trials {t['trials']:.1f} s, report and plots {t['report']:.1f} s.",
        "",
    ]
    with atomic_write(path) as fh:
        fh.write("\n".join(lines))
    return path
