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
    lines = ["| Category | " + " | ".join(str(r["category"]) for r in res["table1"]) + " |",
             "|---|" + "---:|" * len(sizes),
             "| Set size | " + " | ".join(str(s) for s in sizes) + " |",
             "| Set size (paper) | " + " | ".join(_paper(s, str(s)) for s in sizes) + " |"]
    return lines


def class_table(res: dict[str, Any]) -> list[str]:
    """Mean examples per action in the drawn sets, and the whole pool."""
    names = res["action_names"]
    pool = res["data"]["class_counts"]
    total = sum(pool)
    head = "| Action | " + " | ".join(f"Cat. {r['category']} ({r['size']})" for r in res["table1"]) + " | All examples |"
    lines = [head, "|---|" + "---:|" * (len(res["table1"]) + 1)]
    for a, name in enumerate(names):
        if pool[a] == 0 and all(r["class_counts_mean"][a] == 0 for r in res["table1"]):
            continue
        cells = [f"{r['class_counts_mean'][a]:.1f}" for r in res["table1"]]
        lines.append(f"| {a + 1} {name} | " + " | ".join(cells) + f" | {pool[a]} ({100.0 * pool[a] / total:.1f}%) |")
    return lines


def table2(res: dict[str, Any]) -> list[str]:
    lines = ["| Cat. | Set size | Before pruning: tree size | Error (%) | After pruning: tree size | Error (%) | "
             "Paper: before, size | error (%) | Paper: after, size | error (%) |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in res["table2"]:
        p = PAPER_TABLE2.get(r["size"])
        paper = (f"{p[0]} | {p[1]:.2f} | {p[2]} | {p[3]:.2f}" if p else "- | - | - | -")
        lines.append(f"| {r['category']} | {r['size']} | {_ms(r['unpruned_size'])} | "
                     f"{_ms(r['unpruned_error'], 2, 100.0)} | {_ms(r['pruned_size'])} | "
                     f"{_ms(r['pruned_error'], 2, 100.0)} | {paper} |")
    return lines


def table3(res: dict[str, Any]) -> list[str]:
    names = res["action_names"]
    lines = ["| Category | Set size | Classification ratio (%), pruned | Unpruned | Test situations (pruned / "
             "unpruned) | Most frequent action's share (%) | Mean ratio per action (%), pruned / unpruned | "
             "Paper (%) |", "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in res["table3"]:
        p, u = r["pruned"], r["unpruned"]
        paper = f"{PAPER_TABLE3[r['size']]:.1f}" if r["size"] in PAPER_TABLE3 else "-"
        maj = p["majority_action"]
        share = f"{_pct(p['majority_ratio'])} / {_pct(u['majority_ratio'])}" + (f" ({names[maj - 1]})" if maj else "")
        lines.append(f"| {r['category']} | {r['size']} | {_pct(p['ratio'])} | {_pct(u['ratio'])} | "
                     f"{p['situations']} / {u['situations']} | {share} | "
                     f"{_pct(p['mean_per_action'])} / {_pct(u['mean_per_action'])} | {paper} |")
    return lines


def teacher_note(res: dict[str, Any]) -> list[str]:
    """A warning when the trees learned from another teacher than the scheme Table 3 scores them against."""
    others = [lab for lab in res["data"].get("labellers", []) if lab != "scheme"]
    if not others:
        return []
    return ["", f"**Note:** the training examples were labelled by {', '.join(others)}, not (only) by the scheme, "
                "so this table measures how far that teacher's tree agrees with the scheme, not how well it "
                "learned its own teacher."]


def per_draw_text(res: dict[str, Any]) -> str:
    """With several tested draws: each draw's ratio (Table 3 pools them)."""
    if res["config"]["test_draws"] < 2:
        return ""
    parts = [f"{r['size']}: " + ", ".join(_pct(x) for x in r["pruned"]["per_draw"]) + " pruned, "
             + ", ".join(_pct(x) for x in r["unpruned"]["per_draw"]) + " unpruned" for r in res["table3"]]
    return " (the tested draws pooled; per draw: " + "; ".join(parts) + ")"


def per_action_table(res: dict[str, Any]) -> list[str]:
    """The largest size's trees: per action (the scheme's label), situations and the share matched."""
    last = res["table3"][-1]
    names = res["action_names"]
    lines = ["| Action (scheme) | Situations (pruned) | Matched by the tree (%) | Situations (unpruned) | "
             "Matched (%) |", "|---|---:|---:|---:|---:|"]
    actions = sorted({int(a) for v in ("pruned", "unpruned") for a in last[v]["per_action"]})
    for a in actions:
        cells = []
        for v in ("pruned", "unpruned"):
            d = last[v]["per_action"].get(str(a))
            cells += [str(d["situations"]), _pct(d["ratio"])] if d else ["0", "-"]
        lines.append(f"| {a} {names[a - 1]} | " + " | ".join(cells) + " |")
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


def table4(res: dict[str, Any]) -> list[str]:
    lines = ["| Game | Tree team side | tree : opponent | Score |", "|---|---|---|---:|"]
    for m in res["table4"]:
        lines.append(f"| {m['game'] + 1} | {m['tree_side']} | tree : {m['opponent']} | "
                     f"{m['score'][0]} : {m['score'][1]} |")
    return lines


def table4_totals(res: dict[str, Any]) -> list[str]:
    lines = ["| Opponent | Games | Goals (tree : opponent) | Won | Drawn | Lost |", "|---|---:|---:|---:|---:|---:|"]
    for opp, t in res["table4_totals"].items():
        lines.append(f"| {opp} | {t['games']} | {t['goals_for']} : {t['goals_against']} | {t['wins']} | "
                     f"{t['draws']} | {t['losses']} |")
    return lines


def training_games_table(res: dict[str, Any]) -> list[str]:
    lines = ["| Game | Left | Right | Score | Examples labelled |", "|---:|---|---|---:|---:|"]
    for g in res["training_games"]:
        lines.append(f"| {g['index'] + 1} | {g['left']} | {g['right']} | {g['score'][0]} : {g['score'][1]} | "
                     f"{g['examples']} |")
    return lines


def comparison_table(res: dict[str, Any]) -> list[str]:
    comp = res["comparison"]
    if not comp:
        return ["(not run: --no-compare)"]
    sizes = res["sizes"]
    lines = ["| Learner | " + " | ".join(f"{s} examples" for s in sizes) + " | Model size (largest) | "
             "Training accuracy (largest) |", "|---|" + "---:|" * (len(sizes) + 2)]
    for kind, rows in comp.items():
        cells = [_pct(r["ratio"]) for r in rows]
        last = rows[-1]
        lines.append(f"| {LEARNER_TITLES[kind]} | " + " | ".join(cells) + f" | {last['model_size']} "
                     f"{SIZE_UNITS[kind]} | {_pct(last['train_acc'])} |")
    maj = res["comparison_majority"]
    if maj["action"]:
        lines.append(f"| Always action {maj['action']} ({res['action_names'][maj['action'] - 1]}) | "
                     + " | ".join(_pct(maj["ratio"]) for _ in sizes) + " | - | - |")
    return lines


def write_report(path: Path, res: dict[str, Any], tree_text: str) -> Path:
    cfg, data = res["config"], res["data"]
    t = res["timings_s"]
    largest = res["sizes"][-1]
    n_test = res["comparison_situations"]
    if res["training_games"]:
        data_text = (f"{data['examples']} examples: the kickable-ball situations (play_on, no goalies) of "
                     f"{'both teams' if cfg['label_sides'] == 'both' else 'the scheme team'} in {len(res['training_games'])} "
                     f"games of the scheme team against the base team ({cfg['cycles']} cycles each, seeds from "
                     f"--seed {cfg['seed']}), replayed from their logs (`logs/train_*.rcg.gz`) and labelled by the "
                     "supervision scheme, written to `examples.csv`.")
    else:
        data_text = (f"{data['examples']} examples read from `{data['source']}` ({data['logs']} logs; labelled by "
                     f"{', '.join(data['labellers']) or 'unknown'}).")
    lines = [
        "# Seed B's evaluation, reproduced (2D simulation league, C4.5 action selection)",
        "",
        f"soccerdecide {res['version']}; seed {cfg['seed']}; training sets {', '.join(map(str, res['sizes']))} with "
        f"{cfg['draws']} random draw(s) each; {cfg['test_games']} test game(s) of {cfg['test_cycles']} cycles per tree; "
        f"{cfg['match_games']} Table 4 game(s) of {cfg['match_cycles']} cycles per opponent. Our embedded simulator, "
        "our base and scheme teams: seed B's numbers (marked *paper*) are shown for reference only.",
        "",
        "## Training data",
        "",
        data_text,
        "",
        *([*training_games_table(res), ""] if res["training_games"] else []),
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
        "## Table 3 and Figure 6: classification of the test games' situations",
        "",
        *table3(res),
        "",
        f"Each category's tree (draw{'s 1..' + str(cfg['test_draws']) if cfg['test_draws'] > 1 else ' 1'}), pruned and "
        f"unpruned, played {cfg['test_games']} game(s) against the base team as the `model:PATH` team (the ball holder "
        "consults the tree in play_on, the base behaviour otherwise). Every situation of the tree team in those logs "
        "(a non-goalie player who can kick the ball in play_on) is labelled by the supervision scheme "
        "(\"ground truth\") and classified by the same model file from the logged attributes; the ratio is the share "
        f"where the two agree{per_draw_text(res)}. The scheme's most frequent action and its share in the same "
        "situations (what always "
        "answering that action would score) and the mean of the per-action ratios (each action counts once) stand "
        "beside it, because the scheme's labels are far from balanced. Every situation: "
        "`table3_test_situations.csv`.",
        *teacher_note(res),
        "",
        online_paragraph(res),
        "",
        "![Figure 6: learning curve](learning_curve.png)",
        "",
        f"Per action, the largest set ({largest} examples):",
        "",
        *per_action_table(res),
        "",
        "## Table 4: games of the tree team",
        "",
        f"The pruned tree of {largest} examples (draw 1) as the `model:PATH` team against the base team and the "
        "scheme team (sides alternate; seeds from --seed):",
        "",
        *table4(res),
        "",
        *table4_totals(res),
        "",
        "Seed B's Table 4 (*paper*; against 2003 league teams, for reference):",
        "",
        "| Game | Score |",
        "|---|---:|",
        *[f"| {a} | {b} |" for a, b in PAPER_TABLE4],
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
        "## FRBCS and MLP on the same examples",
        "",
        f"Agreement (%) with the scheme on the {n_test} test situations of the largest pruned tree's test games, for "
        "models learned on draw 1 of each training size (offline: these learners do not play). C4.5's row is the "
        "same protocol, so its last cell equals Table 3's pruned ratio for the largest set. FRBCS and MLP take no "
        "unknown values: a player or goalie not seen gets distance 150 m and angle 0.",
        "",
        *comparison_table(res),
        "",
        "## Files",
        "",
        "`examples.csv` (+ `.schema.json`) when games were played, `logs/` (every game's .rcg and .rcl), `models/` "
        "(the tested trees as model files), `tree.txt`, `table1_training_sets.csv`, `table2_trees.csv`, "
        "`table3_test_situations.csv`, `table4_games.csv`, `results.json`, "
        + ", ".join(f"`{p}`" for p in res["pngs"]) + ".",
        "",
        "## Run",
        "",
        f"Wall time {t['total']:.1f} s with {cfg['jobs']} job(s): training data {t['data']:.1f} s, trees "
        f"{t['trees']:.1f} s, test games {t['test_games']:.1f} s, Table 4 games and the other learners "
        f"{t['table4_and_learners']:.1f} s, report and plots {t['report']:.1f} s.",
        "",
    ]
    with atomic_write(path) as fh:
        fh.write("\n".join(lines))
    return path
