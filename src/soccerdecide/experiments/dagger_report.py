"""The DAgger run as a table (Markdown, and rich in the terminal) and a plot (matplotlib, PNG).

One line per round beside the operator: successes on the test placements, mean time total (over
the trials that have it), action changes and falls per trial, the rows the round's engine was
trained on and, from round 1, how often the engine's proposal matched the operator's label on the
states it visited (before it was retrained on them).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from soccerdecide.atomicio import atomic_write

COLUMNS = ("round", "rows (trained on)", "agreement", "successes", "time total (s)", "action changes", "falls")


def _num(v: Any, fmt: str) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def table_rows(results: dict[str, Any]) -> list[list[str]]:
    """The table's cells, operator first."""
    op = results["operator"]
    rows = [[op["label"], "-", "-", f"{op['successes']}/{op['trials']}",
             f"{_num(op['time_total'], '.1f')} (n={op['time_total_n']})", _num(op["action_changes"], ".1f"),
             _num(op["falls"], ".2f")]]
    for r in results["rounds"]:
        rows.append([f"round {r['round']}", f"{r['rows']} ({r['train_rows']})",
                     _num(r.get("agreement"), ".0%") if r["round"] else "-", f"{r['successes']}/{r['trials']}",
                     f"{_num(r['time_total'], '.1f')} (n={r['time_total_n']})", _num(r["action_changes"], ".1f"),
                     _num(r["falls"], ".2f")])
    return rows


def markdown_table(results: dict[str, Any]) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|---|" + "---:|" * (len(COLUMNS) - 1)]
    lines += ["| " + " | ".join(r) + " |" for r in table_rows(results)]
    return "\n".join(lines)


_LISTS = {"trial": "test placements", "validation": "validation placements"}


def describe(results: dict[str, Any]) -> str:
    cfg = results["config"]
    c = results["consistency"]
    mix = ", ".join(f"{m:g}" for m in cfg["mixing"])
    return (f"{results['learner_title']} engine (hold {c['hold']}, period {c['period']}) taught by "
            f"{results['operator']['label']}; {cfg['world']} world, profile {cfg['profile']}; "
            f"round 0: {cfg['initial_episodes'] or cfg['episodes']} operator episodes; then "
            f"{cfg['episodes']} engine episodes per round, engine share of the driving {mix}; "
            f"alpha {cfg['alpha']}; {cfg['trials']} {_LISTS[cfg.get('placements', 'trial')]}, seed {cfg['seed']}.")


def write_table(path: Path, results: dict[str, Any]) -> Path:
    text = (f"# DAgger: {results['learner_title']}\n\n{describe(results)}\n\n{markdown_table(results)}\n\n"
            "rows: rows in the dataset after the round (in brackets: the rows the engine was trained on; "
            "fewer than all with alpha > 0, the critical rows). "
            "agreement: share of the visited states where the engine's proposal was the operator's label. "
            "time total: mean over the trials that reached it (n). action changes, falls: means per trial.\n")
    with atomic_write(path) as fh:
        fh.write(text)
    return path


def print_table(results: dict[str, Any], console) -> None:
    from rich import box
    from rich.table import Table

    console.print(describe(results), highlight=False)
    table = Table(box=box.SIMPLE_HEAD)
    for c in COLUMNS:
        table.add_column(c, justify="left" if c == "round" else "right")
    for r in table_rows(results):
        table.add_row(*r)
    console.print(table)


def write_plot(path: Path, results: dict[str, Any]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rounds = [r["round"] for r in results["rounds"]]
    op = results["operator"]
    panels = (("successes", "successes / trials", lambda d: d["successes"] / d["trials"]),
              ("time_total", "time total (s)", lambda d: d["time_total"]),
              ("action_changes", "action changes per trial", lambda d: d["action_changes"]),
              ("falls", "falls per trial", lambda d: d["falls"]))
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.2))
    for ax, (_key, title, get) in zip(axes, panels, strict=True):
        ys = [get(r) for r in results["rounds"]]
        ax.plot(rounds, [float("nan") if y is None else y for y in ys], "o-", label=f"{results['learner']} engine")
        v = get(op)
        if v is not None and math.isfinite(v):
            ax.axhline(v, color="grey", ls="--", label=op["label"])
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("round")
        ax.set_xticks(rounds)
        if _key == "successes":
            ax.set_ylim(0, 1.05)
    axes[0].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"DAgger, {results['learner_title']}: {results['config']['trials']} "
                 f"{_LISTS[results['config'].get('placements', 'trial')]} per round",
                 fontsize=11)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=100, metadata={"Software": None})
    plt.close(fig)
    tmp.replace(path)
    return path
