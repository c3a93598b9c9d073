"""report.md of the humanoid experiment: seed A's Tables 2, 4 and 5 from a results dictionary.

Our numbers come first; seed A's published numbers stand beside them for reference only (a
different simulator, robot and people; nothing is tuned towards them). Wall-clock values are the
only cells written with a unit ("s", "us"), so reports of two runs with the same seed differ in those
cells only. The verdict on seed A's claim (the engine beats the operator it learned from on time,
action changes and falls) is computed from the paired trials, whichever way it falls.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from soccerdecide.atomicio import atomic_write
from soccerdecide.experiments import markdown as md
from soccerdecide.learn.kinds import SIZE_UNITS, TITLES

# Seed A (Nasrollahi et al. 2013), as published.
SEED_A_TABLE2 = {"frbcs": ("73.8", "72.3 (± 1.3)"), "mlp": ("72.62", "70.96 (± 2.2)"), "c45": ("68.41", "65.96 (± 3.2)")}
SEED_A_TABLE4 = [("Expert Sys.", "40.1", "31 (±12)", "38.4 (±15.8)"), ("Expert 1", "39.2", "32 (±13)", "36.8 (±22.3)"),
                 ("Expert 2", "41.6", "36 (±10)", "38.2 (±23.2)"), ("Footballer 1", "48.3", "34 (±14)", "45.2 (±16.7)"),
                 ("Footballer 2", "50.3", "37 (±13)", "46.9 (±20.5)"), ("Footballer 3", "52.5", "40 (±12)", "48.5 (±22)"),
                 ("Regular Person", "61.95", "30 (±18)", "59.4 (±16.8)"), ("Delta3d 2011", "81.2", "7 (±3)", "80.4 (±28.8)")]
SEED_A_TABLE5 = [("Expert Sys.", "23", "2"), ("Expert 1", "29", "6"), ("Expert 2", "33", "8")]
COUNTERPART = {"frbcs_engine": "Expert Sys.", "frbcs_engine_per_cycle": "Expert Sys. (as specified)",
               "expert": "Expert 1, Expert 2", "footballer": "Footballer 1-3",
               "regular": "Regular Person", "naive": "Delta3d 2011"}


def _ms(d: dict[str, Any], digits: int = 1, total: int | None = None) -> str:
    if d["n"] == 0:
        return "n/a"
    text = f"{d['mean']:.{digits}f} ± {d['std']:.{digits}f}"
    if total is not None and d["n"] < total:
        text += f" (n={d['n']})"
    return text


def _pct(x: float) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100.0 * x:.2f}"


def _title(name: str, every: int | dict[str, int] | None = None) -> str:
    """A learner's name in the tables; `every`: the rows extensions' chosen N (one, or learner -> N)."""
    from soccerdecide.experiments import rows_every
    from soccerdecide.experiments.humanoid_experiment import feature_set_of_learner

    kind, _, ext = name.partition("_")
    if name in rows_every.LEARNERS:
        n = rows_every.every_of(name, every)
        fs = rows_every.LEARNERS[name]
        inputs = "" if fs == "seed" else f" + {fs} inputs"
        return f"{TITLES[kind]}{inputs}, {rows_every.describe(n) if n else 'critical + every N-th row'} (extension)"
    return TITLES[kind] if not ext else f"{TITLES[kind]} + {feature_set_of_learner(name)} inputs (extension)"


def _every(res: dict[str, Any]) -> dict[str, int]:
    """rows learner -> its chosen N (the rows extensions that ran)."""
    from soccerdecide.experiments import rows_every

    return {learner: res[key]["chosen"] for learner, _, key in rows_every.VARIANTS.values() if res.get(key)}


def rows_every_lines(res: dict[str, Any]) -> list[str]:
    """How the rows extensions' N was chosen (empty when neither ran)."""
    from soccerdecide.experiments import rows_every

    out = []
    for ext, (_, fs, key) in rows_every.VARIANTS.items():
        if res.get(key):
            inputs = "seed A's 8 columns" if fs == "seed" else f"the `{fs}` inputs"
            out += _rows_every_lines(res[key], ext, inputs)
    return out


def _rows_every_lines(r: dict[str, Any], ext: str, inputs: str) -> list[str]:
    text = (f"**Critical + every N-th row** (extension `{ext}`): the FRBCS on {inputs}, trained on the "
            f"critical rows plus every N-th row of the rest. N = {r['chosen']}, ")
    if not r["scores"]:
        return [text + "given (no choice).", ""]
    text += (f"chosen on the training episodes only: the grouped folds taken {r['inner_folds']} at a time (fold f in "
             f"inner fold f mod {r['inner_folds']}), every candidate trained on the other inner folds' selected rows "
             "and scored on every row of the held-out episodes; rule: the largest N whose mean accuracy is within "
             "one standard error of the best (the fewest rows added to seed A's). Its Table 2 row cross-validates "
             "the chosen N on the experiment's grouped folds (not nested with respect to N).")
    rows = [[n, v["train_rows"], f"{_pct(v['critical_acc'])}", f"{_pct(v['all_rows_acc'])} (± {_pct(v['all_rows_se'])})",
             "**yes**" if int(n) == r["chosen"] else ""] for n, v in r["scores"].items()]
    return [text, "", *md.table(["N", "Training rows (all episodes)", "Inner held-out: critical rows (%)",
                                 "Inner held-out: all rows (%, ± s.e.)", "Chosen"], rows, "rrrrc"), ""]


def _settings(c: dict[str, Any]) -> str:
    """The settings the nested search chose per fold, as 'value xN' (most frequent first)."""
    from collections import Counter

    counts = Counter(json.dumps(f.get("params", {}), sort_keys=True) for f in c["folds"])
    parts = []
    for text, n in counts.most_common():
        p = json.loads(text)
        parts.append(("defaults" if not p else ", ".join(f"{k}={v}" for k, v in p.items())) + f" x{n}")
    return "; ".join(parts)


def table2(res: dict[str, Any]) -> list[str]:
    k = res["config"]["folds"]
    rows = []
    for name, c in res["cv_by_episode"].items():
        r = res["cv"].get(name)
        sa = SEED_A_TABLE2.get(name, ("-", "-"))
        kind = name.split("_")[0]
        row_level = ([_pct(r["train_acc"]), f"{_pct(r['test_acc'])} (± {_pct(r['test_std'])})"] if r else ["-", "-"])
        rows.append([_title(name, _every(res)), _pct(c["train_acc"]), f"{_pct(c['test_acc'])} (± {_pct(c['test_std'])})",
                     f"{_pct(c.get('all_rows_acc'))} (± {_pct(c.get('all_rows_std'))})", *row_level,
                     f"{c['fit_s']:.2f} s", f"{c['size']:.0f} {SIZE_UNITS[kind]}", *sa])
    return md.table(["Method", "Grouped: train (%)", "Grouped: test, critical rows (%)",
                     "Grouped: test, all rows of the held-out episodes (%)", "Row-level (seed A's protocol): train (%)",
                     f"Row-level: test (%), {k}-fold", "Fit time (mean per fold)", "Model size (mean per fold)",
                     "Seed A: train", "Seed A: test"], rows, "l" + "r" * 9)


def settings_table(res: dict[str, Any]) -> list[str]:
    rows = []
    for name, c in res["cv_by_episode"].items():
        r = res["cv"].get(name)
        fin = res["final_models"].get(name, {}).get("params", {})
        rows.append([_title(name, _every(res)), _settings(c), _settings(r) if r else "-",
                     ", ".join(f"{k}={v}" for k, v in fin.items()) or "defaults"])
    return md.table(["Method", "Grouped folds: settings chosen (per fold)", "Row-level folds", "Final model"], rows,
                    "llll")


def recall_table(res: dict[str, Any], key: str) -> list[str]:
    from soccerdecide.humanoid.skills import SKILL_NAMES

    return md.table(["Method", *SKILL_NAMES], [[_title(name, _every(res)), *(_pct(v) for v in c[key])]
                                               for name, c in res["cv_by_episode"].items()],
                    "l" + "r" * len(SKILL_NAMES))


def _config_text(c: dict[str, Any]) -> str:
    ec = c.get("engine_config")
    if not ec:
        return "-"
    rows = ec.get("training_rows", "critical")
    confirm = f", confirm {ec['confirm']}" if "confirm" in ec else ""
    return (f"hold {ec['hold']}, period {ec['period']}{confirm}, {ec['features']}"
            + ("" if rows == "critical" else f", {rows}"))


def table4(res: dict[str, Any]) -> list[str]:
    n = res["config"]["trials"]
    return md.table(["Examiner", "Time total (s)", "Angle (deg)", "Time dis (s)", "Success", "Engine config",
                     "Seed A counterpart"],
                    [[c["label"], _ms(c["time_total"], 1, n), _ms(c["angle"], 0, n), _ms(c["time_dis"], 1, n),
                      f"{c['successes']}/{c['trials']}", _config_text(c), COUNTERPART.get(c["name"], "-")]
                     for c in res["controllers"]], "lrrrrll")


def table5(res: dict[str, Any]) -> list[str]:
    return md.table(["Examiner", "Action changes", "Falls", "Seed A counterpart"],
                    [[c["label"], _ms(c["action_changes"], 1), _ms(c["falls"], 2), COUNTERPART.get(c["name"], "-")]
                     for c in res["controllers"]], "lrrl")


def controller_tables(label: str, summary: dict[str, Any]) -> tuple[list[str], list[str]]:
    """Tables 4 and 5 for one controller's trials (`humanoid run`), from `summarise_trials`' summary."""
    n = summary["trials"]
    table_4 = md.table(["Examiner", "Time total (s)", "Angle (deg)", "Time dis (s)", "Success"],
                       [[label, _ms(summary["time_total"], 1, n), _ms(summary["angle"], 0, n),
                         _ms(summary["time_dis"], 1, n), f"{summary['successes']}/{n}"]], "lrrrr")
    table_5 = md.table(["Examiner", "Action changes", "Falls"],
                       [[label, _ms(summary["action_changes"], 1, n), _ms(summary["falls"], 2, n)]], "lrr")
    return table_4, table_5


def validation_table(res: dict[str, Any]) -> list[str]:
    n = res["config"]["validation_trials"]
    lines = md.table(["Engine", "Hold", "Period", f"Success (of {n})", "Action changes", "Falls",
                      "Time total / operator's (seed A's, not a criterion)", "End time (s)", "Goal criteria met", "Chosen"], [], "l" + "r" * 8 + "c")
    for engine, rows in res["validation"].items():
        for r in rows:
            ratio = "n/a" if not math.isfinite(r["time_ratio"]) else f"{r['time_ratio']:.2f}"
            period = r["period"] if r.get("confirm", r["period"]) == r["period"] else f"{r['period']} (confirm {r['confirm']})"
            lines.append(md.row([engine, r["hold"], period, r["successes"], f"{r['changes']:.1f}",
                                 f"{r['falls']:.2f}", ratio, f"{r['end_time']:.1f}", f"{r['criteria_met']}/4",
                                 "**yes**" if r["chosen"] else ""]))
    return lines


def goal_table(res: dict[str, Any]) -> list[str]:
    op = res["learned_from"]
    by = {c["name"]: c for c in res["controllers"]}
    lines = md.table(["Engine", "Success (>= 95%)", f"Action changes (<= {op}'s)", f"Falls (<= {op}'s)",
                      "Time to the goal state / operator's (every placement; <= 1.15)", "Goal",
                      "Time total / operator's (seed A's measure, where both have it; not a criterion)"],
                     [], "lrrrrcr")

    def mark(ok: bool) -> str:
        return "ok" if ok else "**no**"

    for name, g in res["goal"].items():
        ratio = "n/a" if not math.isfinite(g["time_ratio"]) else f"{g['time_ratio']:.2f} (n={g['time_n']})"
        lines.append(md.row([by[name]["label"], f"{g['successes']}/{g['trials']} {mark(g['success_ok'])}",
                             f"{g['changes']:.1f} vs {g['operator_changes']:.1f} {mark(g['changes_ok'])}",
                             f"{g['falls']:.2f} vs {g['operator_falls']:.2f} {mark(g['falls_ok'])}",
                             ("n/a" if not math.isfinite(g["end_time_ratio"]) else f"{g['end_time_ratio']:.2f}")
                             + f" {mark(g['time_ok'])}", "**met**" if g["met"] else "not met", ratio]))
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


def claim_paragraph(res: dict[str, Any], engine: str = "frbcs_engine") -> str:
    """Whether one engine (default: the recommended FRBCS engine) beats the operator it learned from."""
    op = res["learned_from"]
    by_name = {c["name"]: c for c in res["controllers"]}
    eng, opr = by_name[engine], by_name[op]
    comp = res["comparisons"][engine]
    parts = [_verdict("time total", comp["time_total"], " s"), _verdict("action changes", comp["action_changes"], ""),
             _verdict("falls", comp["falls"], "")]
    wins = [comp[m]["n"] > 0 and comp[m]["a"] < comp[m]["b"] for m in ("time_total", "action_changes", "falls")]
    if all(wins):
        head = f"Yes: in this run the {eng['label']} beats"
    elif any(wins):
        head = f"Partly: in this run the {eng['label']} beats, on some measures only,"
    else:
        head = f"No: in this run the {eng['label']} does not beat"
    text = (f"{head} the operator it learned from ({opr['label']}). It reached the goal state in "
            f"{eng['successes']}/{eng['trials']} trials against {opr['successes']}/{opr['trials']}. "
            + "; ".join(parts) + ".")
    if engine == "frbcs_engine":
        text += (" Seed A reports its engine beating its experts on action changes (23 vs 29 and 33) and falls "
                 "(2 vs 6 and 8) at about the same time (40.1 s vs 39.2 and 41.6 s).")
    return text


def goal_paragraph(res: dict[str, Any]) -> str:
    """Issue 16's goal for the recommended FRBCS engine, and which configurations meet it."""
    g = res["goal"].get("frbcs_engine")
    if g is None:
        return "No FRBCS engine ran."
    by = {c["name"]: c for c in res["controllers"]}
    met = [n for n, v in res["goal"].items() if v["met"]]
    head = ("**Met** by the seed-faithful FRBCS engine" if g["met"] else
            "**Not met** by the seed-faithful FRBCS engine")
    ratio = "n/a" if not math.isfinite(g["end_time_ratio"]) else f"{g['end_time_ratio']:.2f}"
    text = (f"{head} ({by['frbcs_engine']['label']}): {g['successes']}/{g['trials']} successes, "
            f"{g['changes']:.1f} action changes and {g['falls']:.2f} falls per trial against the operator's "
            f"{g['operator_changes']:.1f} and {g['operator_falls']:.2f}, time to the goal state {ratio} x the "
            "operator's.")
    others = [n for n in met if n != "frbcs_engine"]
    text += (" Configurations that meet it: " + ", ".join(f"{by[n]['label']}" for n in others) + "."
             if others else " No other configuration of this run meets it.")
    return text
def write_report(path: Path, res: dict[str, Any]) -> Path:
    cfg, ds, cr = res["config"], res["dataset"], res["critical"]
    th = cfg["thresholds"]
    from soccerdecide.humanoid.trials import TrialThresholds

    thresholds = TrialThresholds(**th).describe()
    t = res["timings_s"]
    op = res["learned_from"]
    cands = ", ".join("x".join(map(str, c[:2])) + (f"c{c[2]}" if len(c) > 2 and c[2] != c[1] else "")
                      for c in cfg["consistency_candidates"])
    lines = [
        "# Seed A's evaluation, reproduced (humanoid, go behind the ball)",
        "",
        f"soccerdecide {res['version']}; world `{cfg['world']}` (profile `{cfg['profile']}`, field `{cfg['field']}`); "
        f"seed {cfg['seed']}; {cfg['folds']}-fold CV; {cfg['validation_trials']} validation placements; "
        f"{cfg['trials']} test placements per controller. Operators are **simulated** people (docs/humanoid.md), "
        "not the paper's humans; seed A's numbers are shown for reference only.",
        "",
        "## Data",
        "",
        f"{ds['rows']} rows from {ds['episodes']} episodes, driven by the {ds['operator']} operator (simulated) "
        f"(`{ds['file']}`). Critical rows (alpha = {cr['alpha']} rows before and after each of the "
        f"{cr['changes']} skill changes, within episodes): {cr['rows_after']} of {cr['rows_before']}.",
        "",
        *md.table(["Skill", "Rows before", "Critical rows"], cr["histogram"], "lrr"),
        "",
        *([f"Skills absent from the critical rows (the learners never see them): {', '.join(absent)}.", ""]
          if (absent := [name for name, _, a in cr["histogram"] if a == 0]) else []),
        f"## Table 2: {cfg['folds']}-fold cross-validation, two protocols",
        "",
        *table2(res),
        "",
        f"**Grouped** (the primary protocol): folds of whole episodes (scikit-learn's StratifiedGroupKFold, seed "
        f"{cfg['seed']}): no episode has rows in two folds, classes stratified as far as whole episodes allow; the "
        "learners are scored on the critical rows of the held-out episodes and on *every* row of them (what an "
        "engine meets when it drives). **Row-level** (seed A's protocol, for comparison only): random stratified "
        "folds of the critical rows, so neighbouring 20 ms cycles of one episode (near-duplicates) sit on both "
        "sides of a split; the gap between the two protocols is that leakage. The same folds for every learner; "
        "accuracy in % (mean ± standard deviation over folds); FRBCS rejects (no rule fires) count as its "
        "majority class. Extensions (other inputs than seed A's 8 columns, or other training rows than its critical "
        "rows) are scored on the grouped folds only. "
        "Seed A's columns are the paper's numbers (SimSpark NAO, human operators).",
        "",
        "Settings: " + ("grouped folds: chosen inside every fold on that fold's training rows only (nested): an "
                        "inner split by episode of the training rows, the grid of `experiments/search.py` (FRBCS: "
                        "seed A's method as published, not searched); the final models use the same search on "
                        "all critical rows. Row-level folds: the learners' default settings, as seed A ran its "
                        "protocol." if cfg["search"] else "the learners' defaults (no search)."),
        "",
        *settings_table(res),
        "",
        *rows_every_lines(res),
        "Recall per class, grouped folds, critical rows of the held-out episodes (%):",
        "",
        *recall_table(res, "recall"),
        "",
        "Recall per class, grouped folds, every row of the held-out episodes (%):",
        "",
        *recall_table(res, "recall_all_rows"),
        "",
        "Confusion matrices (grouped folds, out of fold): `confusion.png`; accuracy vs rows collected (grouped "
        "fold 0 held out, default settings): `learning_curve.png`.",
        "",
        "## Engine options chosen on validation placements",
        "",
        f"Every engine ran every (hold, period) candidate ({cands}) on {cfg['validation_trials']} validation "
        "placements (a seed namespace of their own: no test placement among them), beside the operator it "
        f"learned from ({op}, simulated). Hold k: a new decision must win k consecutive consultations; period p: "
        "the model is consulted every p cycles (20 ms); `HxPcC` (confirm c, where tried): while a new decision is "
        "pending, the model is asked again after c cycles instead of p. **Rule**: the candidate with the most successes on the "
        "validation placements; ties: the most of the goal's four criteria met against the operator there "
        "(successes >= 95 %, action changes and falls per trial no more than the operator's, mean time to the "
        "goal state, the timeout where it was not reached, <= 1.15 x the operator's), then the lower mean end time (the timeout where the goal state was not "
        "reached), then fewer action changes. The test placements below were not used for any choice.",
        "",
        *validation_table(res),
        "",
        "## Table 4: time and angle, the same test placements for every controller",
        "",
        *table4(res),
        "",
        thresholds + " Mean ± standard deviation over trials; (n=...) = trials where the event happened when "
        "fewer than all. Engines decide from the world model; `<engine>` rows use the options chosen above, "
        "`per cycle` rows the same model consulted every cycle with no hold (seed A's protocol). Simulated "
        "people decide with reaction times, perception error, hesitation and slips (docs/humanoid.md); in "
        "trials they do not press STOP (it ends the trial).",
        "",
        "Seed A's Table 4 for reference (human examiners, SimSpark):",
        "",
        *md.table(["Examiner", "Time total", "Angle (deg)", "Time dis (sec)"], SEED_A_TABLE4, "lrrr"),
        "",
        "## Table 5: action changes and falls",
        "",
        *table5(res),
        "",
        thresholds + " Action changes = changes of the commanded skill during the trial; falls = falls during "
        "the trial (kinematic world: a fall probability that grows with abrupt switches at speed).",
        "",
        "Seed A's Table 5 for reference:",
        "",
        *md.table(["Examiner", "Average number of action changes", "Average number of robot falls"], SEED_A_TABLE5,
                  "lrr"),
        "",
        "## The goal: drive as well as the person it learned from",
        "",
        goal_paragraph(res),
        "",
        *goal_table(res),
        "",
        f"Goal (issue 16), on the {cfg['trials']} test placements against the operator the engine learned from: "
        "success in >= 95 % of the trials, no more action changes and falls per trial (means), and a mean time to "
        "the goal state (the timeout where it was not reached) no more than 15 % above the operator's, over every "
        "placement (paired; faster is fine). The last column is seed A's time total (the first time the robot "
        "stands at the ball lined up within the tolerance), shown and not a criterion: it is missing in a trial "
        "whose goal state came before such a moment (the trial ends at the goal state), and its mean over the "
        "placements that have it (n=...) favours the engines that end that way.",
        "",
        "## Does the engine beat the operator it learned from?",
        "",
        claim_paragraph(res),
        "",
        "Per configuration:",
        "",
        *[f"- {claim_paragraph(res, name)}" for name in res["comparisons"] if name != "frbcs_engine"],
        "",
        "## Decision latency",
        "",
        *md.table(["Engine", "Decisions", "Median", "p99"],
                  [[name, v["decisions"], f"{v['median_us']:.1f} us", f"{v['p99_us']:.1f} us"]
                   for name, v in res["latency"].items()], "lrrr"),
        "",
        "Time inside `DecisionEngine.decide` (the model's fast path), per consultation, measured during the "
        "trials; an engine with period p consults its model on one cycle in p and costs nothing in between.",
        "",
        "## Files",
        "",
        "`trials.csv` (every test trial), `validation.csv` (every candidate on the validation placements), "
        "`cv.csv` (row-level folds), `cv_by_episode.csv` (grouped folds), `learning_curve.csv`, `results.json`, "
        "`models/*.json`, and the plots: " + ", ".join(f"`{p}`" for p in res["pngs"]) + ".",
        "",
        "![trajectories](trajectories.png)",
        "",
        "![metrics](metrics.png)",
        "",
        "## Run",
        "",
        f"Wall time {t['total']:.1f} s with {cfg['jobs']} job(s): data {t['data']:.1f} s, cross-validation "
        f"{t['cross_validation']:.1f} s, learning curve {t['learning_curve']:.1f} s, final models "
        f"{t['final_models']:.1f} s, validation {t['validation']:.1f} s, trials {t['trials']:.1f} s, report and "
        f"plots {t['report']:.1f} s.",
        "",
    ]
    with atomic_write(path) as fh:
        fh.write("\n".join(lines))
    return path


def printed_summary(res: dict[str, Any]) -> list[str]:
    """What `soccerdecide humanoid experiment` (and the demo) prints: Tables 2, 4 and 5, the goal check and
    the claim, as lines (the report file has them all, and more)."""
    return ["Table 2 (cross-validation; grouped by episode = primary, row-level = seed A's protocol):",
            "\n".join(table2(res)),
            "", "Table 4 (time and angle, test placements):", "\n".join(table4(res)),
            "", "Table 5 (action changes and falls):", "\n".join(table5(res)),
            "", "Goal: " + goal_paragraph(res),
            "", claim_paragraph(res)]
