"""The 2D experiment's PNGs: Figure 6 (the learning curve) and the class distribution of the data.

Matplotlib with the Agg backend; files written atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.experiments.humanoid_plots import _plt, _save
from soccerdecide.experiments.soccer2d_report import PAPER_TABLE3

LEARNER_STYLE = {"c45": ("#ff7f0e", "C4.5 pruned, offline"), "frbcs": ("#d62728", "FRBCS, offline"),
                 "mlp": ("#9467bd", "MLP, offline")}


def plot_learning_curve(path: Path, res: dict[str, Any]) -> Path:
    """Figure 6's layout: classification ratio (%) per category (training-set size). Solid: each tree on
    the situations of its own test games (Table 3); dotted: models of each size on one fixed set of
    situations (the largest pruned tree's test games), for the learner comparison."""
    plt = _plt()
    sizes = res["sizes"]
    fig, ax = plt.subplots(figsize=(7.2, 4.6))
    x = np.arange(1, len(sizes) + 1)
    for variant, colour, marker in (("pruned", "#ff7f0e", "o"), ("unpruned", "#1f77b4", "s")):
        y = [100.0 * r[variant]["ratio"] for r in res["table3"]]
        ax.plot(x, y, marker=marker, color=colour, lw=2, label=f"C4.5 {variant}, own test games")
    for kind, (colour, label) in LEARNER_STYLE.items():
        rows = res["comparison"].get(kind)
        if rows:
            ax.plot(x, [100.0 * r["ratio"] for r in rows], marker="v" if kind == "c45" else "^", ls=":", color=colour,
                    label=label)
    paper = [(i, PAPER_TABLE3[s]) for i, s in zip(x, sizes, strict=True) if s in PAPER_TABLE3]
    if paper:
        ax.plot([p[0] for p in paper], [p[1] for p in paper], marker="x", ls="--", color="#7f7f7f",
                label="seed B (paper), for reference")
    maj = res["comparison_majority"]
    if maj["action"]:
        ax.axhline(100.0 * maj["ratio"], color="#2ca02c", lw=1, ls="-.",
                   label=f"always {res['action_names'][maj['action'] - 1]} (offline test situations)")
    ax.set_xticks(x, [f"{c}\n({s})" for c, s in zip(x, sizes, strict=True)])
    ax.set_xlabel("category (training examples)")
    ax.set_ylabel("classification ratio (%)")
    ax.set_ylim(0, 100)
    ax.set_title("Learning curve of the agent (Figure 6 layout)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return _save(fig, path)


def plot_class_distribution(path: Path, res: dict[str, Any]) -> Path:
    """Examples per action in the whole training pool (what the scheme chose)."""
    plt = _plt()
    counts = np.asarray(res["data"]["class_counts"])
    names = [f"{a + 1} {n}" for a, n in enumerate(res["action_names"])]
    fig, ax = plt.subplots(figsize=(7.2, 4.2))
    ax.barh(np.arange(len(counts)), counts, color="#1f77b4")
    ax.set_yticks(np.arange(len(counts)), names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("symlog", linthresh=10)
    ax.set_xlabel("examples (symmetric log scale)")
    ax.set_title(f"Training examples per action ({int(counts.sum())} in all)")
    for i, c in enumerate(counts):
        ax.text(max(c, 1) * 1.05, i, str(int(c)), va="center", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def write_all(out: Path, res: dict[str, Any]) -> list[Path]:
    return [plot_learning_curve(out / "learning_curve.png", res),
            plot_class_distribution(out / "class_distribution.png", res)]
