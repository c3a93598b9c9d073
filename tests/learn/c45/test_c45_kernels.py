"""The C4.5 kernels (`kernels.grow`, `prune_estimate`, `classify_rows`) against the readable reference
(`tree.Grower`, `prune.Pruner`), run both as plain Python and numba-compiled: same trees, bit for bit."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from soccerdecide.learn import _jit
from soccerdecide.learn.c45 import kernels
from soccerdecide.learn.c45.classify import FlatTree
from soccerdecide.learn.c45.export import print_tree
from soccerdecide.learn.c45.prune import prune_tree, prune_tree_reference
from soccerdecide.learn.c45.tree import Attribute, C45Tree, Grower, GrowOptions, Node, grow_tree

DATA = Path(__file__).parent / "data"


@pytest.fixture(params=["plain", "compiled"])
def mode(request, monkeypatch):
    """Run the kernels as plain Python (`SOCCERDECIDE_NUMBA=0`) or compiled (`=1`)."""
    was_compiled = _jit.is_compiled(vars(kernels))
    if request.param == "plain":
        monkeypatch.setenv(_jit.ENV, "0")
        _jit.use_plain(vars(kernels))
    else:
        monkeypatch.setenv(_jit.ENV, "1")
        assert _jit.compile_module(vars(kernels))
    yield request.param
    if was_compiled:
        _jit.compile_module(vars(kernels))
    else:
        _jit.use_plain(vars(kernels))


def _fields(root: Node) -> list[tuple]:
    return [(n.kind, n.leaf, n.attribute if not n.is_leaf else -1, len(n.branches), n.items, n.errors, n.cut,
             n.gain if not n.is_leaf else 0.0, tuple(n.class_dist.tolist()),
             None if n.subsets is None else tuple(map(tuple, n.subsets))) for n in root.iter_nodes()]


def _mixed(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, list[Attribute]]:
    """Continuous and discrete attributes with unknown values (NaN, code 0) and noisy classes."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n).astype(np.float32).astype(np.float64)
    b = np.round(rng.uniform(0, 5, size=n), 1)
    c = rng.integers(1, 4, size=n).astype(np.float64)
    d = rng.integers(1, 3, size=n).astype(np.float64)
    y = ((a > 0.2).astype(int) + (c == 2) + (b > 3.1) * (d == 1) + (rng.random(n) < 0.15)) % 3
    a[rng.random(n) < 0.1] = np.nan
    b[rng.random(n) < 0.05] = np.nan
    c[rng.random(n) < 0.08] = 0
    X = np.column_stack([a, b, c, d])
    attrs = [Attribute("a", "continuous"), Attribute("b", "continuous"),
             Attribute("c", "discrete", ("u", "v", "w")), Attribute("d", "discrete", ("p", "q"))]
    return X, y.astype(np.int64), attrs


def _names_data(stem: str) -> tuple[np.ndarray, np.ndarray, list[Attribute], list[str]]:
    from soccerdecide.data.c45names import read_cases, read_names

    names = read_names(DATA / f"{stem}.names")
    cases = read_cases(DATA / f"{stem}.data", names)
    attrs = [Attribute(a.name, "continuous") if a.kind == "continuous" else Attribute(a.name, "discrete",
                                                                                         tuple(a.values))
             for a in names.used]
    X = np.column_stack([col.astype(np.float64) for col in cases.columns])
    return X, cases.y, attrs, list(names.class_names)


def _cases():
    for stem in ("iris", "wine", "golf"):
        yield (stem, *_names_data(stem), None, 2)
    X, y, attrs = _mixed(400, 3)
    yield ("mixed", X, y, attrs, ["k0", "k1", "k2"], None, 2)
    weights = np.random.default_rng(4).uniform(0.5, 2.0, size=len(y))
    yield ("mixed-weighted", X, y, attrs, ["k0", "k1", "k2"], weights, 3)


CASES = list(_cases())


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_kernels_grow_and_prune_the_reference_trees(case, mode):
    _, X, y, attrs, classes, weights, min_objs = case
    opts = GrowOptions(min_objs=min_objs)
    reference = C45Tree(Grower(X, y, attrs, len(classes), opts, weights).grow(), attrs, classes)
    grown = grow_tree(X, y, attrs, classes, opts, weights)
    assert _fields(grown.root) == _fields(reference.root)
    assert print_tree(grown) == print_tree(reference)
    ref_stats: dict = {}
    stats: dict = {}
    ref_pruned, ref_changed = prune_tree_reference(reference, X, y, 0.25, stats=ref_stats, weights=weights)
    pruned, changed = prune_tree(grown, X, y, 0.25, stats=stats, weights=weights)
    assert (changed, stats) == (ref_changed, ref_stats)
    assert _fields(pruned.root) == _fields(ref_pruned.root)
    assert print_tree(pruned) == print_tree(ref_pruned)


def test_plain_and_compiled_classify_alike(monkeypatch):
    X, y, attrs = _mixed(600, 5)
    tree = grow_tree(X, y, attrs, ["k0", "k1", "k2"], GrowOptions())
    flat = FlatTree(tree.root, 3, 3)
    monkeypatch.setenv(_jit.ENV, "0")
    was_compiled = _jit.is_compiled(vars(kernels))
    _jit.use_plain(vars(kernels))
    try:
        plain = flat.class_sums(X)
        assert _jit.compile_module(vars(kernels))
        compiled = flat.class_sums(X)
    finally:
        (_jit.compile_module if was_compiled else _jit.use_plain)(vars(kernels))
    assert np.array_equal(plain, compiled)
    assert (plain.argmax(axis=1) == y).mean() > 0.6


def test_small_jobs_stay_plain_python():
    """A small file is grown, pruned and classified without importing numba (its start-up costs more)."""
    env = {k: v for k, v in os.environ.items() if k != _jit.ENV}
    with tempfile.TemporaryDirectory() as tmp:
        for ext in ("names", "data"):
            shutil.copy(DATA / f"iris.{ext}", Path(tmp) / f"iris.{ext}")
        probe = ("import sys\nfrom soccerdecide.learn.c45.report import Option, run_report\n"
                 f"run_report({str(Path(tmp) / 'iris')!r}, [Option('f', 'iris')], date='D')\n"
                 "print('numba' in sys.modules)\n")
        out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True, env=env)
    assert out.stdout.split() == ["False"]
