"""The 2D experiment's PNGs: Figure 6 (the learning curve over draws), the confusion matrices of the
largest trees, and the action distribution of the labelled sets.

Matplotlib with the Agg backend; files written atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.experiments.humanoid_plots import _plt, _save
from soccerdecide.experiments.soccer2d_report import PAPER_TABLE3

VARIANT_STYLE = {"pruned": ("#ff7f0e", "o"), "unpruned": ("#1f77b4", "s")}
BASELINE_STYLE = {"majority": ("#2ca02c", "-.", "always the most frequent action"),
                  "prior": ("#8c564b", ":", "random by the class prior")}
PANELS = (("accuracy", "accuracy = classification ratio (%)"), ("balanced_accuracy", "balanced accuracy (%)"))


def plot_learning_curve(path: Path, res: dict[str, Any]) -> Path:
    """Figure 6's layout, two panels (accuracy, balanced accuracy) per category (training-set size):
    every draw's trees on the held-out set, mean ± sd over the draws as error bars, pruned and
    unpruned; the two chance baselines as lines; hollow markers: each tested tree on its own test
    games (Table 3); the paper's curve (accuracy) for reference."""
    plt = _plt()
    sizes = res["sizes"]
    curve = res["figure6"]["curve"]
    x = np.arange(1, len(sizes) + 1)
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.6), sharey=True)
    for ax, (metric, ylabel) in zip(axes, PANELS, strict=True):
        for k, (variant, (colour, marker)) in enumerate(VARIANT_STYLE.items()):
            mean = [100.0 * e[variant][metric]["mean"] for e in curve]
            sd = [100.0 * e[variant][metric]["sd"] for e in curve]
            ax.errorbar(x + (k - 0.5) * 0.08, mean, yerr=sd, marker=marker, color=colour, lw=2, capsize=4,
                        label=f"C4.5 {variant}, held-out set (mean ± sd over {res['config']['draws']} draws)")
            own = [100.0 * r[variant][metric] for r in res["table3"]]
            ax.plot(x + (k - 0.5) * 0.08, own, marker=marker, ls="none", mfc="none", color=colour, ms=8,
                    label=f"C4.5 {variant}, its own test games")
        for name, (colour, ls, label) in BASELINE_STYLE.items():
            if all(name in e["baselines"] for e in curve):
                ax.plot(x, [100.0 * e["baselines"][name][metric]["mean"] for e in curve], color=colour, ls=ls, lw=1.5,
                        label=label)
        if metric == "accuracy":
            paper = [(i, PAPER_TABLE3[s]) for i, s in zip(x, sizes, strict=True) if s in PAPER_TABLE3]
            if paper:
                ax.plot([p[0] for p in paper], [p[1] for p in paper], marker="x", ls="--", color="#7f7f7f",
                        label="seed B (paper), for reference")
        ax.set_xticks(x, [f"{c}\n({s})" for c, s in zip(x, sizes, strict=True)])
        ax.set_xlabel("category (training examples)")
        ax.set_ylabel(ylabel)
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower right")
    fig.suptitle("Learning curve of the agent (Figure 6 layout): trees against the scheme's labels")
    fig.tight_layout()
    return _save(fig, path)


def plot_confusion(path: Path, res: dict[str, Any]) -> Path:
    """The largest trees' confusion matrices on their test games: rows = the scheme's action, share of
    the row (%) as colour and number; the row's situations in its label."""
    plt = _plt()
    names = res["action_names"]
    last = res["table3"][-1]
    fig, axes = plt.subplots(1, 2, figsize=(13.0, 6.0))
    for ax, variant in zip(axes, ("pruned", "unpruned"), strict=True):
        cm = np.asarray(last[variant]["confusion"], dtype=np.float64)
        used = [k for k in range(len(cm)) if cm[k, :].sum() or cm[:, k].sum()]
        sub = cm[np.ix_(used, used)]
        rows = sub.sum(axis=1, keepdims=True)
        share = np.divide(100.0 * sub, rows, out=np.zeros_like(sub), where=rows > 0)
        ax.imshow(share, cmap="Blues", vmin=0, vmax=100)
        for i in range(len(used)):
            for j in range(len(used)):
                if sub[i, j]:
                    ax.text(j, i, f"{share[i, j]:.0f}", ha="center", va="center", fontsize=6,
                            color="white" if share[i, j] > 60 else "black")
        ax.set_xticks(range(len(used)), [str(k + 1) for k in used], fontsize=7)
        ax.set_yticks(range(len(used)), [f"{k + 1} {names[k]} ({int(cm[k].sum())})" for k in used], fontsize=7)
        ax.set_xlabel("the tree's action")
        ax.set_ylabel("the scheme's action (situations)")
        ax.set_title(f"{variant}, {res['sizes'][-1]} examples: balanced accuracy "
                     f"{100.0 * last[variant]['balanced_accuracy']:.1f}%, accuracy {100.0 * last[variant]['accuracy']:.1f}%",
                     fontsize=9)
    fig.suptitle("Confusion matrices on the test games (row share, %)")
    fig.tight_layout()
    return _save(fig, path)


def plot_class_distribution(path: Path, res: dict[str, Any]) -> Path:
    """Situations per action in the training examples and in the test situations (the scheme's labels)."""
    plt = _plt()
    sets = [("training examples", res["labels"]["training"]["counts"], "#1f77b4"),
            ("test situations", res["labels"]["test"]["counts"], "#ff7f0e")]
    names = [f"{a + 1} {n}" for a, n in enumerate(res["action_names"])]
    fig, ax = plt.subplots(figsize=(7.6, 4.8))
    y = np.arange(len(names))
    for k, (label, counts, colour) in enumerate(sets):
        c = np.asarray(counts, dtype=np.float64)
        share = 100.0 * c / c.sum() if c.sum() else c
        ax.barh(y + (k - 0.5) * 0.38, np.where(share > 0, share, np.nan), height=0.38, color=colour,
                label=f"{label} ({int(c.sum())})")
        for i, v in enumerate(share):
            if counts[i]:
                ax.text(v * 1.1, i + (k - 0.5) * 0.38, f"{v:.2g} ({int(counts[i])})", va="center", fontsize=6)
    ax.set_yticks(y, names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlim(0.005, 300.0)
    ax.set_xlabel("share of the set (%, log scale)")
    ax.set_title("Actions in the labelled sets")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return _save(fig, path)


def write_all(out: Path, res: dict[str, Any]) -> list[Path]:
    return [plot_learning_curve(out / "learning_curve.png", res),
            plot_confusion(out / "confusion_matrix.png", res),
            plot_class_distribution(out / "class_distribution.png", res)]
