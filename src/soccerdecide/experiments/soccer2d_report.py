"""report.md of seed B's evaluation: Tables 1-4, Figure 4 (the printed tree) and Figure 6.

Our numbers come first; seed B's published numbers stand beside them, marked "paper", for
reference only (their team, supervisor, server and opponents of 2003; nothing is tuned towards
them). Wall-clock values appear only in the "Run" section, so two reports of the same seed differ
there only.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from soccerdecide.atomicio import atomic_write
from soccerdecide.experiments import markdown as md

# Seed B (AllemaniACs, C4.5 in the simulation league), as published.
PAPER_SIZES = (500, 1000, 1500, 2000, 2500, 3000)
PAPER_TABLE2 = {500: (174, 8.40, 144, 9.74), 1000: (353, 7.82, 296, 9.40), 1500: (493, 8.76, 422, 9.94),
                2000: (672, 8.60, 588, 9.75), 2500: (846, 8.20, 722, 9.50), 3000: (979, 8.02, 847, 9.30)}
PAPER_TABLE3 = {500: 35.1, 1000: 46.3, 1500: 59.8, 2000: 64.1, 2500: 66.8, 3000: 66.5}
PAPER_TABLE4 = [("AllemaniACs : Robolog", "2 : 0"), ("AllemaniACs : VirtualWerder", "1 : 0"),
                ("AllemaniACs : UvaTrilearn", "0 : 9"), ("AllemaniACs : WrighEagle", "0 : 0")]
LEARNER_TITLES = {"c45": "C4.5 (pruned)", "frbcs": "FRBCS (seed A's learner)", "mlp": "MLP (2 layers)"}
SIZE_UNITS = {"c45": "nodes", "frbcs": "rules", "mlp": "weights"}


def _pct(x: float, digits: int = 1) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100.0 * x:.{digits}f}"


def _ms(d: dict[str, float], digits: int = 1, scale: float = 1.0) -> str:
    if d["n"] > 1:
        return f"{scale * d['mean']:.{digits}f} ± {scale * d['sd']:.{digits}f}"
    return f"{scale * d['mean']:.{digits}f}"


def _paper(size: int, value: str) -> str:
    return value if size in PAPER_SIZES else "-"


def table1(res: dict[str, Any]) -> list[str]:
    sizes = res["sizes"]
    return md.table(["Category", *(r["category"] for r in res["table1"])],
                    [["Set size", *sizes], ["Set size (paper)", *(_paper(s, str(s)) for s in sizes)]],
                    "l" + "r" * len(sizes))


def class_table(res: dict[str, Any]) -> list[str]:
    """Mean examples per action in the drawn sets, and the whole pool."""
    names = res["action_names"]
    pool = res["data"]["class_counts"]
    total = sum(pool)
    rows = [[f"{a + 1} {name}", *(f"{r['class_counts_mean'][a]:.1f}" for r in res["table1"]),
             f"{pool[a]} ({100.0 * pool[a] / total:.1f}%)"]
            for a, name in enumerate(names)
            if pool[a] != 0 or any(r["class_counts_mean"][a] != 0 for r in res["table1"])]
    return md.table(["Action", *(f"Cat. {r['category']} ({r['size']})" for r in res["table1"]), "All examples"], rows,
                    "l" + "r" * (len(res["table1"]) + 1))


def table2(res: dict[str, Any]) -> list[str]:
    rows = []
    for r in res["table2"]:
        p = PAPER_TABLE2.get(r["size"])
        paper = [p[0], f"{p[1]:.2f}", p[2], f"{p[3]:.2f}"] if p else ["-"] * 4
        rows.append([r["category"], r["size"], _ms(r["unpruned_size"]), _ms(r["unpruned_error"], 2, 100.0),
                     _ms(r["pruned_size"]), _ms(r["pruned_error"], 2, 100.0), *paper])
    return md.table(["Cat.", "Set size", "Before pruning: tree size", "Error (%)", "After pruning: tree size",
                     "Error (%)", "Paper: before, size", "error (%)", "Paper: after, size", "error (%)"], rows, "r" * 10)


METRICS = ("accuracy", "balanced_accuracy", "macro_f1")
METRIC_TITLES = {"accuracy": "accuracy", "balanced_accuracy": "balanced accuracy", "macro_f1": "macro-F1"}


def _three(d: dict[str, Any]) -> str:
    """'accuracy / balanced accuracy / macro-F1' in percent."""
    return " / ".join(_pct(d[k]) for k in METRICS)


def _three_ms(d: dict[str, Any]) -> str:
    return " / ".join(_ms(d[k], 1, 100.0) for k in METRICS)


def table3(res: dict[str, Any]) -> list[str]:
    """Each tree on its own test games: the three scores, the two baselines on the same situations, the paper."""
    rows = []
    lanes = lanes_extension(res)
    extension = [(lanes["table3"], f" ({EXTENSION_TITLE})")] if lanes else []
    for r, tag in [*((r, "") for r in res["table3"]), *extension]:
        paper = f"{PAPER_TABLE3[r['size']]:.1f}" if r["size"] in PAPER_TABLE3 and not tag else "-"
        for v in ("pruned", "unpruned"):
            c = r[v]
            b = c["baselines"]
            base = [(_three(b[k]) if k in b else "-") for k in ("majority", "prior")]
            rows.append([r["category"], r["size"], v + tag, c["situations"], _pct(c["accuracy"]),
                         _pct(c["balanced_accuracy"]), _pct(c["macro_f1"]), *base, paper if v == "pruned" else ""])
    return md.table(["Cat.", "Set size", "Tree", "Test situations", "Accuracy (%)", "Balanced accuracy (%)",
                     "Macro-F1 (%)", "Majority baseline: acc. / bal. / F1 (%)",
                     "Prior-random baseline: acc. / bal. / F1 (%)", "Paper: ratio (%)"], rows, "rrlrrrrrrr")


def figure6_table(res: dict[str, Any]) -> list[str]:
    """Every draw's trees on the held-out set: mean ± sd over draws, and the baselines."""
    rows = []
    for c, e in enumerate(res["figure6"]["curve"], start=1):
        b = e["baselines"]
        base = [(_three_ms(b[k]) if k in b else "-") for k in ("majority", "prior")]
        rows.append([c, e["size"], _three_ms(e["pruned"]), _three_ms(e["unpruned"]), *base])
    return md.table(["Cat.", "Set size", "Pruned: acc. / bal. / F1 (%)", "Unpruned: acc. / bal. / F1 (%)",
                     "Majority baseline (%)", "Prior-random baseline (%)"], rows, "r" * 6)


def teacher_note(res: dict[str, Any]) -> list[str]:
    """A warning when the trees learned from another teacher than the scheme Table 3 scores them against."""
    others = [lab for lab in res["data"].get("labellers", []) if lab != "scheme"]
    if not others:
        return []
    return ["", f"**Note:** the training examples were labelled by {', '.join(others)}, not (only) by the scheme, "
                "so this table measures how far that teacher's tree agrees with the scheme, not how well it "
                "learned its own teacher."]


def per_draw_text(res: dict[str, Any]) -> str:
    """With several tested draws: each draw's accuracy (Table 3 pools them)."""
    if res["config"]["test_draws"] < 2:
        return ""
    parts = [f"{r['size']}: " + ", ".join(_pct(x["accuracy"]) for x in r["pruned"]["per_draw"]) + " pruned, "
             + ", ".join(_pct(x["accuracy"]) for x in r["unpruned"]["per_draw"]) + " unpruned" for r in res["table3"]]
    return " (the tested draws pooled; accuracy per draw: " + "; ".join(parts) + ")"


def per_action_table(res: dict[str, Any]) -> list[str]:
    """The largest size's trees on their test games: per action (the scheme's label) support, precision, recall, F1."""
    last = res["table3"][-1]
    names = res["action_names"]
    lines = md.table(["Action", "Pruned: situations", "predicted", "precision (%)", "recall (%)", "F1 (%)",
                      "Unpruned: situations", "predicted", "precision (%)", "recall (%)", "F1 (%)"], [], "l" + "r" * 10)
    actions = sorted({int(a) for v in ("pruned", "unpruned") for a in last[v]["per_class"]})
    for a in actions:
        cells = []
        for v in ("pruned", "unpruned"):
            d = last[v]["per_class"].get(str(a))
            cells += ([str(d["support"]), str(d["predicted"]), _pct(d["precision"]), _pct(d["recall"]), _pct(d["f1"])]
                      if d else ["0", "0", "-", "-", "-"])
        lines.append(md.row([f"{a} {names[a - 1]}", *cells]))
    return lines


def labels_table(res: dict[str, Any]) -> list[str]:
    """The action distribution of each labelled set: the training examples and the test situations."""
    names = res["action_names"]
    train = res["labels"]["training"]["counts"]
    test = res["labels"]["test"]["counts"]
    nt, ns = sum(train), sum(test)
    rows = [[f"{a + 1} {name}", train[a], _pct(train[a] / nt if nt else float("nan")), test[a],
             _pct(test[a] / ns if ns else float("nan"))] for a, name in enumerate(names) if train[a] or test[a]]
    return md.table(["Action", "Training examples", "(%)", "Test situations (scheme's labels)", "(%)"],
                    [*rows, ["all", nt, "100.0", ns, "100.0"]], "lrrrr")


def rules_table(res: dict[str, Any], top: int = 12) -> list[str]:
    """Which scheme rules gave the labels (most frequent first)."""
    train = res["labels"]["training"]["rules"]
    test = res["labels"]["test"]["rules"]
    nt, ns = sum(train.values()), sum(test.values())
    order = sorted(set(train) | set(test), key=lambda r: (-(train.get(r, 0) + test.get(r, 0)), r))
    lines = md.table(["Scheme rule", "Training examples (%)", "Test situations (%)"],
                     [[rule, _pct(train.get(rule, 0) / nt) if nt else "-", _pct(test.get(rule, 0) / ns) if ns else "-"]
                      for rule in order[:top]], "lrr")
    if len(order) > top:
        rest_t = sum(train.get(r, 0) for r in order[top:])
        rest_s = sum(test.get(r, 0) for r in order[top:])
        lines.append(md.row([f"{len(order) - top} other rules", _pct(rest_t / nt) if nt else "-",
                             _pct(rest_s / ns) if ns else "-"]))
    return lines


def online_paragraph(res: dict[str, Any]) -> str:
    def total(key: str) -> int:
        return sum(r[v][key] for r in res["table3"] for v in ("pruned", "unpruned"))

    matched, agree, decisions = total("online_matched"), total("online_agree"), total("online_decisions")
    situations, last = total("situations"), total("online_unmatched_last_cycle")
    share = f"{100.0 * agree / matched:.2f}%" if matched else "n/a"
    unmatched = situations - matched
    return (f"Online check: the tree teams asked their trees {decisions} times in the test games; {matched} of the "
            f"{situations} logged test situations are one of those decisions (same cycle and player), and there "
            f"the answer re-predicted from the logged attributes equals the online choice in {agree} ({share}; "
            "the log rounds positions to 0.0001 m and angles to 0.001 deg, which can move a value across a split). "
            f"Of the {unmatched} logged situation(s) without an online decision, {last} at a game's last cycle "
            "(the log shows it, the players no longer act); the others are cycles where the team's own kickable "
            "test (full state, unrounded) and the log's differ, such as the set-play taker right after his kick (the "
            "base behaviour keeps him off the ball).")


def _gd(d: dict[str, Any], digits: int = 2) -> str:
    lo, hi = d["ci"]
    if math.isnan(lo):
        return f"{d['mean']:+.{digits}f}"
    return f"{d['mean']:+.{digits}f} [{lo:+.{digits}f}, {hi:+.{digits}f}]"


def _p(x: float) -> str:
    return "-" if x is None or math.isnan(x) else (f"{x:.3f}" if x >= 0.001 else "< 0.001")


TEAM_TITLES = {"tree": "tree (C4.5)", "scheme": "scheme (the teacher)",
               "tree_lanes": "tree_lanes (C4.5, seedb+lanes: extension)"}
EXTENSION_TITLE = "seedb+lanes: extension"


def lanes_extension(res: dict[str, Any]) -> dict[str, Any] | None:
    """The `seedb+lanes` extension's results when it ran, else None."""
    e = res.get("extensions", {}).get("seedb+lanes")
    return e if e and e.get("ran") else None


def table4_summary(res: dict[str, Any]) -> list[str]:
    """Per pairing and team: games, results, goals, the mean goal difference with its interval, the tests."""
    rows = []
    for p in res["table4"]["pairings"]:
        runner = "" if p["runner"] == "embedded" else f" ({p['runner']})"
        for team, t in p["teams"].items():
            gd = t["goal_difference"]
            rows.append([f"{p['opponent']}{runner}", TEAM_TITLES.get(team, team), t["games"], t["wins"], t["draws"],
                         t["losses"], f"{t['goals_for']} : {t['goals_against']}", _gd(gd), _p(gd["t_p"]),
                         _p(gd["wilcoxon_p"])])
    return md.table(["Opponent", "Team", "Games", "Won", "Drawn", "Lost", "Goals", "Goal difference per game [95% CI]",
                     "t test p", "Wilcoxon p"], rows, "ll" + "r" * 8)


def table4_paired(res: dict[str, Any]) -> list[str]:
    """The tree against each other team of a pairing, seed by seed."""
    rows = [(p, "tree", other, d) for p in res["table4"]["pairings"] for other, d in p["paired"].items()]
    rows += [(p, team, other, d) for p in res["table4"]["pairings"]
             for team, ds in p.get("paired_extension", {}).items() for other, d in ds.items()]
    if not rows:
        return []
    return md.table(["Opponent", "Tree - team, goal difference per game [95% CI]", "Seeds: tree better / same / worse",
                     "Paired t p", "Wilcoxon p", "Reading"],
                    [[p["opponent"], f"{team} - {other}: {_gd(d)}", f"{d['positive']} / {d['zero']} / {d['negative']}",
                      _p(d["t_p"]), _p(d["wilcoxon_p"]), d["verdict"]] for p, team, other, d in rows], "lrrrrl")


def teacher_text(res: dict[str, Any], team: str = "tree") -> str:
    """The learned team's goal, read from the teacher check (of the tree team, or of an extension team)."""
    t = res["table4"]["teacher"] if team == "tree" else res["table4"]["teacher_extension"][team]
    if team != "tree":
        return teacher_text({**res, "table4": {**res["table4"], "teacher": t}}).replace(
            "The learned team's goal", f"The extension team's ({team}) goal").replace("the tree team", f"the {team} team")
    if t["teacher"] is None:
        return ("The examples were not labelled by one of our teams, so there is no teacher team to compare the tree "
                "team with here.")
    if not t["checks"]:
        return f"No pairing compares the tree team with its teacher ({t['teacher']})."
    parts = [f"{c['what']}: {c['mean']:+.2f} goals per game, 95% CI "
             + ("n/a" if math.isnan(c["ci"][0]) else f"[{c['ci'][0]:+.2f}, {c['ci'][1]:+.2f}]")
             + f" ({c['verdict']}, {c['n']} games)" for c in t["checks"]]
    if t["met"] is None:
        verdict = "**undecided** (no interval: too few games, or every game the same goal difference)"
    elif t["met"]:
        verdict = ("**met**: no check finds the tree team worse than its teacher"
                   + (f"; the data exclude a deficit larger than {-t['worst_low']:.2f} goals per game"
                      if t["worst_low"] < 0 else "; every interval lies at or above 0"))
    else:
        verdict = "**not met**: the tree team is worse than its teacher (an interval lies below 0)"
    reduced = "" if res["table4"]["full_size"] else " (A reduced run: too few games for this to mean much.)"
    return (f"The learned team's goal, not worse than the teacher that labelled it ({t['teacher']}): {verdict}. "
            + "; ".join(parts) + "." + reduced)


def table4_games(res: dict[str, Any]) -> list[str]:
    """One row per seed: every team's score in every pairing."""
    games = res["table4"]["games"]
    columns = [(p["name"], team) for p in res["table4"]["pairings"] for team in p["teams"]]
    lines = md.table(["Game", "Seed", "Our side", *(f"{team} : {name}" for name, team in columns)], [],
                     "rrl" + "r" * len(columns))
    by_key = {(g["pairing"], g["team"], g["game"]): g for g in games}
    for k in sorted({g["game"] for g in games}):
        first = next(g for g in games if g["game"] == k)
        cells = []
        for name, team in columns:
            g = by_key.get((name, team, k))
            cells.append(f"{g['score'][0]} : {g['score'][1]}" if g else "-")
        lines.append(md.row([k + 1, first["seed"], first["side"], *cells]))
    return lines


def table4_totals(res: dict[str, Any]) -> list[str]:
    """The summary and the paired comparisons (what the CLI prints)."""
    out = table4_summary(res)
    paired = table4_paired(res)
    return out + ([""] + paired if paired else [])


def reduced_note(res: dict[str, Any]) -> str:
    n = res["config"]["match_games"]
    if res["table4"]["full_size"]:
        return ""
    return (f"**Reduced run:** {n} game(s) per pairing, fewer than the 20 of a full-size run "
            f"({res['config']['match_cycles']} cycles each): the intervals are wide and the tests have little power; "
            "this table shows the layout, not a result.")


def training_games_table(res: dict[str, Any]) -> list[str]:
    return md.table(["Game", "Left", "Right", "Score", "Examples labelled"],
                    [[g["index"] + 1, g["left"], g["right"], f"{g['score'][0]} : {g['score'][1]}", g["examples"]]
                     for g in res["training_games"]], "rllrr")


def comparison_table(res: dict[str, Any]) -> list[str]:
    comp = res["comparison"]
    if not comp:
        return ["(not run: --no-compare)"]
    sizes = res["sizes"]
    table = [[LEARNER_TITLES[kind], *(_three(r) for r in rows), f"{rows[-1]['model_size']} {SIZE_UNITS[kind]}",
              _pct(rows[-1]["train_acc"])] for kind, rows in comp.items()]
    curve = res["figure6"]["curve"]
    for name, title in (("majority", "Majority baseline"), ("prior", "Prior-random baseline")):
        if all(name in e["baselines"] for e in curve):
            table.append([title, *(_three(e["baselines"][name]["per_draw"][0]) for e in curve), "-", "-"])
    return md.table(["Learner", *(f"{s} examples" for s in sizes), "Model size (largest)", "Training accuracy (largest)"],
                    table, "l" + "r" * (len(sizes) + 2))


def classification_report_block(res: dict[str, Any]) -> list[str]:
    """scikit-learn's classification report of the largest pruned tree on its test games."""
    from soccerdecide.experiments.classmetrics import classification_report_text

    names = {a + 1: n for a, n in enumerate(res["action_names"])}
    return ["```", classification_report_text(res["table3"][-1]["pruned"], names).rstrip("\n"), "```"]


def write_report(path: Path, res: dict[str, Any], tree_text: str) -> Path:
    cfg, data = res["config"], res["data"]
    t = res["timings_s"]
    largest = res["sizes"][-1]
    f6 = res["figure6"]
    if res["training_games"]:
        data_text = (f"{data['examples']} examples: the kickable-ball situations (play_on, no goalies) of "
                     f"{'both teams' if cfg['label_sides'] == 'both' else 'the scheme team'} in {len(res['training_games'])} "
                     f"games of the scheme team against the base team ({cfg['cycles']} cycles each, seeds from "
                     f"--seed {cfg['seed']}), replayed from their logs (`logs/train_*.rcg.gz`) and labelled by the "
                     "supervision scheme, written to `examples.csv`.")
    else:
        data_text = (f"{data['examples']} examples read from `{data['source']}` ({data['logs']} logs; labelled by "
                     f"{', '.join(data['labellers']) or 'unknown'}).")
    seeds = res["seeds"]
    seed_text = ("The test and Table 4 games' seeds are disjoint from the training games' seeds (checked)."
                 if seeds["train"] else "The examples came from a file, so their games' seeds are not known here.")
    logs_text = ("Their logs are in `logs/match_*`." if cfg["match_logs"] else
                 "Their logs are not written (`--match-logs` writes them); every game is a seed and a side, listed "
                 "below and in `table4_games.csv`.")
    lines = [
        "# Seed B's evaluation, reproduced (2D simulation league, C4.5 action selection)",
        "",
        f"soccerdecide {res['version']}; seed {cfg['seed']}; training sets {', '.join(map(str, res['sizes']))} with "
        f"{cfg['draws']} random draw(s) each; {cfg['test_games']} test game(s) of {cfg['test_cycles']} cycles per tree; "
        f"{cfg['match_games']} Table 4 game(s) of {cfg['match_cycles']} cycles per team and opponent. Our embedded "
        "simulator, our base and scheme teams: seed B's numbers (marked *paper*) are shown for reference only.",
        "",
        "## Training data",
        "",
        data_text,
        "",
        *([*training_games_table(res), ""] if res["training_games"] else []),
        "## The labels: what each labelled set holds",
        "",
        "Actions in the training examples and in the test situations (the tree teams' situations in the test "
        "games, labelled by the scheme: the ground truth of Table 3 and Figure 6). One action dominating both is "
        "why every score below stands beside the chance baselines.",
        "",
        *labels_table(res),
        "",
        *(["Which rules of the supervision scheme gave these labels (docs/team2d.md lists them):", "",
           *rules_table(res), ""] if res["labels"]["training"]["rules"] or res["labels"]["test"]["rules"] else []),
        "![labels per action](class_distribution.png)",
        "",
        "## Table 1: training sets",
        "",
        *table1(res),
        "",
        f"Each set is drawn at random (without replacement) from the {data['examples']} examples, {cfg['draws']} "
        "time(s) per size. Mean number of examples per action in the drawn sets:",
        "",
        *class_table(res),
        "",
        "## Table 2: error rates on the training set",
        "",
        *table2(res),
        "",
        f"Mean ± standard deviation over the {cfg['draws']} draws (per draw: `table2_trees.csv`). Tree size = all "
        "nodes (C4.5's TreeSize); error = training examples the tree misclassifies (unknown values routed "
        "fractionally, as C4.5 does); pruning with C4.5's default confidence 25%, m = 2.",
        "",
        "## Table 3: classification of the test games' situations",
        "",
        *table3(res),
        "",
        f"Each category's tree (draw{'s 1..' + str(cfg['test_draws']) if cfg['test_draws'] > 1 else ' 1'}), pruned and "
        f"unpruned, played {cfg['test_games']} game(s) against the base team as the `model:PATH` team (the ball holder "
        "consults the tree in play_on, the base behaviour otherwise). Every situation of the tree team in those logs "
        "(a non-goalie player who can kick the ball in play_on) is labelled by the supervision scheme "
        "(\"ground truth\") and classified by the same model file from the logged attributes. Accuracy is seed B's "
        "classification ratio; balanced accuracy is the mean recall over the actions in the truth (each action "
        "counts once); macro-F1 the mean F1 over the actions in the truth or the answers (scikit-learn's "
        "metrics). The baselines answer the same situations: always the training set's most frequent action, and "
        f"a random action drawn from the training set's action shares{per_draw_text(res)}. {seed_text} Every "
        "situation: `table3_test_situations.csv`; the scores: `table3_scores.csv`.",
        *teacher_note(res),
        "",
        online_paragraph(res),
        "",
        f"Per action, the largest set's trees ({largest} examples) on their test games (the confusion matrices: "
        "`confusion_matrix.png`):",
        "",
        *per_action_table(res),
        "",
        "![confusion matrices](confusion_matrix.png)",
        "",
        "scikit-learn's classification report, pruned tree:",
        "",
        *classification_report_block(res),
        "",
        "## Figure 6: learning curve over the draws",
        "",
        f"Every draw's trees ({cfg['draws']} per size, pruned and unpruned) classify one fixed held-out set: the "
        f"{f6['situations']} situations of all {f6['games']} test games pooled (labelled by the scheme; no tree and no "
        "setting was chosen on them). Mean ± sd over the draws; the baselines are fitted on each draw's training set. "
        "Per draw: `figure6_heldout.csv`.",
        "",
        *figure6_table(res),
        "",
        "![Figure 6: learning curve](learning_curve.png)",
        "",
        "## Table 4: games that decide something",
        "",
        f"The pruned tree of {largest} examples (draw 1) as the `model:PATH` team, and the scheme team that labelled "
        f"its examples, against each opponent on the same {cfg['match_games']} seeds (game k: the same seed and side "
        "for every team; sides alternate). Goal difference = goals for - goals against per game; the interval is "
        "the t interval of the mean; the tests are the one-sample t test and the Wilcoxon signed-rank test of 0 "
        f"(scipy.stats). {logs_text}",
        "",
        *([reduced_note(res), ""] if reduced_note(res) else []),
        *table4_summary(res),
        "",
        *([("The tree team against the other team of a pairing, seed by seed (the paired t test, "
            "`scipy.stats.ttest_rel`, and the Wilcoxon signed-rank test of the per-seed differences):"), "",
           *table4_paired(res), ""] if table4_paired(res) else []),
        teacher_text(res),
        "",
        *[line for team in res["table4"].get("teacher_extension", {}) for line in (teacher_text(res, team), "")],
        "Every game:",
        "",
        *table4_games(res),
        "",
        "Seed B's Table 4 (*paper*; against 2003 league teams, for reference):",
        "",
        *md.table(["Game", "Score"], PAPER_TABLE4, "lr"),
        "",
        "## Figure 4: the learned tree",
        "",
        f"The pruned tree of {largest} examples (draw 1), printed as the c4.5 program prints it: attributes by "
        "their Figure 4 names, leaves `action (N/E)` = the action number, the training examples reaching the leaf "
        "and the (estimated) errors among them, `[Sn]` = a subtree printed below. Discrete values are codes: "
        "MyPlayerType 1 defender, 2 midfielder, 3 attacker; MyCurrentPlayingRegion 1..11; AmIClosestToBall 0/1; "
        "ClosestTeamToBall and BallPossessingTeam 0 none, 1 ours, 2 theirs. Also in `tree.txt`.",
        "",
        "```",
        tree_text.rstrip("\n"),
        "```",
        "",
        *lanes_section(res),
        "## FRBCS and MLP on the same examples",
        "",
        f"Accuracy / balanced accuracy / macro-F1 (%) on the held-out set of Figure 6 ({f6['situations']} situations), "
        "for models learned on draw 1 of each training size (offline: these learners do not play), beside the "
        "pruned C4.5 tree of the same draw and the two baselines fitted on that draw. FRBCS and MLP take no unknown "
        "values: a player or goalie not seen gets distance 150 m and angle 0.",
        "",
        *comparison_table(res),
        "",
        "## Files",
        "",
        "`examples.csv` (+ `.schema.json`) when games were played, `logs/` (the training and test games' .rcg and "
        ".rcl), `models/` (every tree as a model file), `tree.txt`, `table1_training_sets.csv`, `table2_trees.csv`, "
        "`table3_test_situations.csv`, `table3_scores.csv`, `figure6_heldout.csv`, `table4_games.csv`, `results.json`, "
        + ", ".join(f"`{p}`" for p in res["pngs"]) + ".",
        "",
        "## Run",
        "",
        f"Wall time {t['total']:.1f} s with {cfg['jobs']} job(s): training data {t['data']:.1f} s, trees "
        f"{t['trees']:.1f} s, test games {t['test_games']:.1f} s, Table 4 games, held-out scoring and the other "
        f"learners {t['table4_and_learners']:.1f} s, report and plots {t['report']:.1f} s"
        + (f" (the seedb+lanes choice and tree: {t['lanes_tree']:.1f} s; its test and Table 4 games are in those "
           "stages)." if "lanes_tree" in t else "."),
        "",
    ]
    with atomic_write(path) as fh:
        fh.write("\n".join(lines))
    return path


def lanes_section(res: dict[str, Any]) -> list[str]:
    """The `seedb+lanes` extension: what it adds, the choice on training games, its tree, its rows."""
    e = res.get("extensions", {}).get("seedb+lanes")
    if not e:
        return []
    head = ["## Extension beyond seed B: `seedb+lanes`", ""]
    if not e["ran"]:
        return [*head, f"Not run: {e['why']}.", ""]
    ch = e["choice"]
    cands = md.table(["Columns added", "CF (%)", "Balanced accuracy (%), mean ± SE", "Accuracy (%)", "Chosen"],
                     [[" + ".join(c["groups"]) + f" ({c['columns']})", f"{100 * c['cf']:.0f}",
                       f"{100 * c['mean_balanced_accuracy']:.1f} ± {100 * c['se']:.1f}", _pct(c["mean_accuracy"]),
                       "yes" if (c["groups"] == ch["chosen"]["groups"] and c["cf"] == ch["chosen"]["cf"]) else ""]
                      for c in ch["candidates"]], "lrrrl")
    tree = e["tree"]
    held = e["heldout"]
    held_rows = [[f"{v}, {who}", _three(held[v]["lanes"] if who == "seedb+lanes" else held[v]["seedb"])]
                 for v in ("pruned", "unpruned") for who in ("seedb", "seedb+lanes")] if held else []
    return [
        *head,
        "Not seed B's method: a C4.5 tree on seed B's 35 attributes **plus** what the scheme's pass, clearance and "
        "outplay rules test and the 35 lack: how free the three nearest visible team-mates are (their distance to "
        "their nearest visible opponent, m), how far ahead of me they stand (m), the lane margins of a direct pass to "
        "each and of a shot (cycles), the visible opponents toward the goal (within 20 m and 20 deg) and within 6 m "
        "(`soccer2d.team.lanes`; all from the player's own egocentric view). The tree team `tree_lanes` plays as "
        "`model:PATH` like the faithful tree. Seed B's rows above are unchanged.",
        "",
        f"**Chosen on the training games only** ({ch['held_out']} held-out folds: {ch['folds']}; {ch['rule']}):",
        "",
        *cands,
        "",
        f"Chosen: {', '.join(ch['chosen']['attributes'])} at CF {100 * ch['chosen']['cf']:.0f} %. Its tree is "
        f"fitted on the rows of Table 4's faithful tree ({tree['size']} examples, draw 1): {tree['unpruned_size']} "
        f"nodes unpruned ({_pct(tree['unpruned_error'])} % training error), {tree['pruned_size']} pruned "
        f"({_pct(tree['pruned_error'])} %); `{tree['files']['pruned']}`, printed in `{tree['text']}`. Its Table 3 "
        "rows are marked (seedb+lanes: extension); in Table 4 it is the team `tree_lanes`, head to head against "
        "its teacher on the tree's seeds.",
        "",
        *(["On Figure 6's held-out set (the same situations, the same training rows; accuracy / balanced accuracy / "
           "macro-F1, %):", "", *md.table(["Tree", "Scores"], held_rows, "lr"), ""] if held_rows else []),
    ]


def printed_summary(res: dict[str, Any]) -> list[str]:
    """What `soccerdecide soccer2d experiment` (and the demo) prints: the labelled sets, Tables 1-3,
    Figure 6's numbers, Table 4 and the teacher check, as lines (the report file has them all, and more)."""
    out = [f"{res['data']['examples']} examples ({res['data']['source']})",
           "", "Actions in the labelled sets:", "\n".join(labels_table(res)),
           "", "Table 1 (training sets):", "\n".join(table1(res)),
           "", "Table 2 (error rates on the training set):", "\n".join(table2(res)),
           "", "Table 3 (classification of the test games' situations, beside two chance baselines):", "\n".join(table3(res)),
           "", "Figure 6 (every draw's trees on the held-out situations, mean ± sd over draws):",
           "\n".join(figure6_table(res)),
           "", "Table 4 (games that decide: goal difference per game with 95% CI and tests):"]
    if reduced_note(res):
        out.append(reduced_note(res))
    extension = [teacher_text(res, team) for team in res["table4"].get("teacher_extension", {})]
    return [*out, "\n".join(table4_totals(res)), "", teacher_text(res), *(["", *extension] if extension else [])]
