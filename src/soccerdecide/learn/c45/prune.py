"""Pessimistic pruning with subtree replacement and subtree raising (R8 prune.c, stats.c).

`add_errs` is R8's AddErrs: the upper confidence bound on a leaf's errors, with the normal
deviate interpolated from Quinlan's small table (not the exact quantile) and its special cases
for E = 0, E < 1 and E + 0.5 >= N. `prune_tree` is EstimateErrors(): bottom-up, each subtree is
replaced by a leaf or by its largest branch when that is not worse by more than 0.1 errors.

Evaluating "how would the largest branch fare with all of this node's cases" routes the cases
through that branch as R8 does (unknown values split by the known cases' weights at each node),
vectorised over cases, one tree level at a time.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from soccerdecide.learn.c45 import kernels
from soccerdecide.learn.c45.split import F32
from soccerdecide.learn.c45.tree import DISCRETE, LEAF, SUBSET, C45Tree, FlatNodes, Node, branch_of_rows, wsum

_VAL = [0.0, 0.001, 0.005, 0.01, 0.05, 0.10, 0.20, 0.40, 1.00]
_DEV = [4.0, 3.09, 2.58, 2.33, 1.65, 1.28, 0.84, 0.25, 0.00]


@functools.lru_cache(maxsize=64)
def coefficient(cf: float) -> float:
    """z² for confidence `cf` (0 < cf <= 1), z interpolated in the R8 table (float arithmetic)."""
    cf32 = F32(cf)
    i = 0
    while cf32 > F32(_VAL[i]):
        i += 1
    i = max(i, 1)
    v0, v1, d0, d1 = (F32(_VAL[i - 1]), F32(_VAL[i]), F32(_DEV[i - 1]), F32(_DEV[i]))
    z = F32(d0 + (d1 - d0) * (cf32 - v0) / (v1 - v0))
    return float(F32(z * z))


def add_errs(n: float, e: float, cf: float) -> float:
    """AddErrs(N, e): extra errors so that e + AddErrs(N, e) = N·U_CF(e, N) (C float arithmetic)."""
    n, e = float(F32(n)), float(F32(e))
    if n <= 0:
        return 0.0
    cf = float(F32(cf))
    coeff = coefficient(cf)
    if e < 1e-6:
        return float(F32(n * (1 - math.exp(math.log(cf) / n))))
    if e < 0.9999:
        val0 = F32(n * (1 - math.exp(math.log(cf) / n)))
        return float(F32(val0 + F32(F32(e) * F32(F32(add_errs(n, 1.0, cf)) - val0))))
    if e + 0.5 >= n:
        return float(F32(0.67 * float(F32(F32(n) - F32(e)))))
    pr = F32((e + 0.5 + coeff / 2 + math.sqrt(coeff * ((e + 0.5) * (1 - (e + 0.5) / n) + coeff / 4)))
             / (n + coeff))
    return float(F32(F32(F32(n) * pr) - F32(e)))


def predicted_errors(n: float, e: float, cf: float) -> float:
    """E + AddErrs(N, E): the figure printed after the slash in a pruned tree's leaf."""
    return float(F32(F32(e) + F32(add_errs(n, e, cf))))


class Pruner:
    """EstimateErrors over the training cases; mutates the tree it is given."""

    def __init__(self, X: np.ndarray, y: np.ndarray, n_classes: int, cf: float, root: Node, max_code: int) -> None:
        self.X, self.y, self.C, self.cf = X, y.astype(np.int64), n_classes, cf
        kernels.use_compiled(X.shape[0] * max(1, X.shape[1]))  # route_errors: compiled for big jobs
        self.changed = False
        self.replaced = 0  # subtrees replaced by a leaf
        self.raised = 0  # subtrees replaced by their largest branch
        self.coeff = coefficient(cf)
        # flat mirror of the tree for the compiled router, kept in step with every change
        nodes = list(root.iter_nodes())
        self.index = {id(n): i for i, n in enumerate(nodes)}
        m = len(nodes)
        forks = max([len(n.branches) for n in nodes if not n.is_leaf] or [1])
        self.kind = np.array([n.kind for n in nodes], dtype=np.int64)
        self.attr = np.array([max(n.attribute, 0) for n in nodes], dtype=np.int64)
        self.cut = np.array([n.cut for n in nodes], dtype=np.float64)
        self.children = np.full((m, forks), -1, dtype=np.int64)
        self.vbranch = np.full((m, max_code + 2), -1, dtype=np.int64)
        self.leaf_class = np.array([n.leaf for n in nodes], dtype=np.int64)
        for i, n in enumerate(nodes):
            for v, b in enumerate(n.branches if not n.is_leaf else []):
                self.children[i, v] = self.index[id(b)]
                if n.kind == DISCRETE and v + 1 <= max_code:
                    self.vbranch[i, v + 1] = v
            if n.kind == SUBSET:
                assert n.subsets is not None
                for v, values in enumerate(n.subsets):
                    for code in values:
                        if self.vbranch[i, code] < 0:
                            self.vbranch[i, code] = v
        self.scratch = np.zeros((m, n_classes))
        self.touched = np.zeros(m, dtype=np.int64)
        self.node_val = np.zeros(m, dtype=np.float32)

    def _leaf_stats(self, node: Node, yl: np.ndarray, w: np.ndarray) -> tuple[float, np.ndarray, int, float, float]:
        dist = np.bincount(yl, weights=w, minlength=self.C).astype(F32).astype(np.float64)
        cases = float(F32(wsum(w)))
        best = node.leaf
        for c in range(self.C):
            if dist[c] > dist[best]:
                best = c
        leaf_errors = float(F32(F32(cases) - F32(dist[best])))
        return cases, dist, best, leaf_errors, add_errs(cases, leaf_errors, self.cf)

    def _partition(self, node: Node, rows: np.ndarray, w: np.ndarray):
        """Yield (branch index, factor, child rows, child weights) for branches with known cases."""
        br = branch_of_rows(node, self.X, rows)
        unknown = br < 0
        if not unknown.any():
            known_cases = F32(wsum(w))
            for v in range(len(node.branches)):
                in_branch = br == v
                if in_branch.any():
                    cw = w[in_branch]
                    yield v, float(F32(F32(wsum(cw)) / known_cases)), rows[in_branch], cw
            return
        known_cases = F32(wsum(w[~unknown]))
        for v in range(len(node.branches)):
            in_branch = br == v
            if in_branch.any():
                factor = F32(F32(wsum(w[in_branch])) / known_cases)
                mask = in_branch | unknown
                yield v, float(factor), rows[mask], np.where(unknown, (w.astype(F32) * factor).astype(np.float64), w)[mask]

    def estimate(self, node: Node, rows: np.ndarray, w: np.ndarray) -> float:
        """EstimateErrors(T, cases, UpdateTree=true): prune `node` in place, return its errors."""
        cases, dist, best, leaf_errors, extra = self._leaf_stats(node, self.y[rows], w)
        node.items, node.leaf, node.class_dist = cases, best, dist
        me = self.index[id(node)]
        self.leaf_class[me] = best
        if node.kind == LEAF:
            node.errors = float(F32(leaf_errors + extra))
            return node.errors
        tree_errors = F32(0.0)
        max_factor, max_br = 0.0, -1
        for v, factor, crow, cw in self._partition(node, rows, w):
            if factor >= max_factor:
                max_br, max_factor = v, factor
            tree_errors = F32(tree_errors + F32(self.estimate(node.branches[v], crow, cw)))
        tree_errors = float(tree_errors)
        leaf_total = float(F32(leaf_errors + extra))
        # (max_br < 0: no case has a known value here, so there is no branch to raise)
        branch_errors = math.inf if max_br < 0 else self.evaluate(node.branches[max_br], rows, w)
        if leaf_total <= branch_errors + 0.1 and leaf_total <= tree_errors + 0.1:
            node.make_leaf()
            node.errors = leaf_total
            self.kind[me] = LEAF
            self.replaced += 1
            self.changed = True
        elif branch_errors <= tree_errors + 0.1:
            raised = node.branches[max_br]
            self.estimate(raised, rows, w)
            node.assign(raised)
            src = self.index[id(raised)]
            for arr in (self.kind, self.attr, self.cut, self.children, self.vbranch, self.leaf_class):
                arr[me] = arr[src]
            self.raised += 1
            self.changed = True
        else:
            node.errors = tree_errors
        return node.errors

    def evaluate(self, node: Node, rows: np.ndarray, w: np.ndarray) -> float:
        """EstimateErrors(T, cases, UpdateTree=false): predicted errors of `node` on these cases."""
        fast = kernels.route_errors(self.X, self.y, w, rows, self.index[id(node)], self.kind, self.attr, self.cut,
                                    self.children, self.vbranch, self.leaf_class, self.C, float(F32(self.cf)),
                                    self.coeff, self.scratch, self.touched, self.node_val)
        if not math.isnan(fast):
            return float(fast)
        return self._evaluate_sets(node, rows, w)

    def _evaluate_sets(self, node: Node, rows: np.ndarray, w: np.ndarray) -> float:
        """The set-at-a-time version (cases with unknown values split by the known cases' weights)."""
        if node.kind == LEAF:
            _, _, _, leaf_errors, extra = self._leaf_stats(node, self.y[rows], w)
            return float(F32(F32(leaf_errors) + F32(extra)))
        total = F32(0.0)
        for v, _, crow, cw in self._partition(node, rows, w):
            total = F32(total + F32(self._evaluate_sets(node.branches[v], crow, cw)))
        return float(total)


def check_possible_values(node: Node, possible: dict[int, frozenset[int]], n_values: list[int]) -> None:
    """CheckPossibleValues(): drop a subset node's last (default) branch when no value can reach it."""
    if node.kind == SUBSET:
        a = node.attribute
        assert node.subsets is not None
        allowed = possible.get(a, frozenset(range(1, n_values[a] + 1)))
        node.subsets[-1] = node.subsets[-1] & allowed
        if not node.subsets[-1]:
            node.subsets.pop()
            node.branches.pop()
        for v, b in enumerate(node.branches):
            check_possible_values(b, {**possible, a: node.subsets[v]}, n_values)
    elif node.kind != LEAF:
        for b in node.branches:
            check_possible_values(b, possible, n_values)


def prune_flat(flat: FlatNodes, X: np.ndarray, y: np.ndarray, n_classes: int, cf: float, max_code: int,
               weights: np.ndarray | None = None) -> tuple[FlatNodes, int, int]:
    """EstimateErrors over all cases by `kernels.prune_estimate` on a copy of the flat tree (the same
    pruning as `Pruner`); returns the pruned tree and the numbers of subtrees replaced and raised."""
    n = X.shape[0]
    kernels.use_compiled(n * max(1, X.shape[1]))
    m = flat.ints.shape[0]
    kind = np.ascontiguousarray(flat.ints[:, 0])
    leaf_class = np.ascontiguousarray(flat.ints[:, 1])
    attr = np.maximum(flat.ints[:, 2], 0)
    n_forks = np.ascontiguousarray(flat.ints[:, 3])
    items = np.ascontiguousarray(flat.floats[:, 0])
    errors = np.ascontiguousarray(flat.floats[:, 1])
    cut = np.ascontiguousarray(flat.floats[:, 2])
    gain = np.ascontiguousarray(flat.floats[:, 3])
    worth = np.ascontiguousarray(flat.floats[:, 4])
    dist = flat.dist.copy()
    child = flat.child.copy()
    vbranch = np.full((m, max_code + 2), -1, dtype=np.int64)
    for i in np.flatnonzero(kind == DISCRETE).tolist():
        f = min(int(n_forks[i]), max_code)
        vbranch[i, 1:f + 1] = np.arange(f)
    for i in np.flatnonzero(kind == SUBSET).tolist():
        for v, values in enumerate(flat.subsets[i]):
            for code in values:
                if vbranch[i, code] < 0:
                    vbranch[i, code] = v
    origin = np.arange(m, dtype=np.int64)
    stats = np.zeros(2, dtype=np.int64)
    cf32 = float(F32(cf))
    w = np.ones(n) if weights is None else np.ascontiguousarray(weights, dtype=np.float64)
    kernels.prune_estimate(0, np.arange(n, dtype=np.int64), w, np.ascontiguousarray(X, dtype=np.float64),
                           y.astype(np.int64), int(n_classes), cf32, coefficient(cf32), kind, attr, cut, child, n_forks,
                           vbranch, leaf_class, items, dist, errors, gain, worth, origin,
                           np.zeros((m, n_classes)), np.zeros(m, dtype=np.int64), np.zeros(m, dtype=np.float32), stats)
    ints = np.column_stack([kind, leaf_class, np.where(kind == LEAF, -1, attr), np.where(kind == LEAF, 0, n_forks)])
    floats = np.column_stack([items, errors, cut, gain, worth])
    subsets = None if flat.subsets is None else [flat.subsets[o] for o in origin.tolist()]
    return FlatNodes(ints, floats, dist, child, subsets), int(stats[0]), int(stats[1])


def prune_tree(tree: C45Tree, X: np.ndarray, y: np.ndarray, cf: float, subset: bool = False,
               stats: dict | None = None, weights: np.ndarray | None = None,
               flat: FlatNodes | None = None) -> tuple[C45Tree, bool]:
    """Prune a copy of `tree` (R8 Prune); returns the pruned tree and whether anything changed.

    `weights` are the initial case weights (R8: 1 for every case), as given to `grow_tree`;
    `flat` the tree's rows if the caller has them. The kernels prune (`prune_flat`); `Pruner`
    is the reference.

    `stats`, if given, receives the number of subtrees "replaced" by leaves and "raised".
    """
    max_code = max([len(a.values) for a in tree.attributes if a.is_discrete] or [0])
    if flat is None:
        flat = FlatNodes.from_nodes(tree.root, len(tree.class_names))
    pruned_flat, replaced, raised = prune_flat(flat, X, y, len(tree.class_names), cf, max_code, weights)
    pruned = C45Tree(pruned_flat.to_nodes(), list(tree.attributes), list(tree.class_names))
    pruned.flat = pruned_flat
    if stats is not None:
        stats.update(replaced=replaced, raised=raised)
    if subset:
        check_possible_values(pruned.root, {}, [len(a.values) for a in tree.attributes])
    return pruned, bool(replaced or raised)


def prune_tree_reference(tree: C45Tree, X: np.ndarray, y: np.ndarray, cf: float, subset: bool = False,
                         stats: dict | None = None, weights: np.ndarray | None = None) -> tuple[C45Tree, bool]:
    """`prune_tree` by `Pruner` (the Python reference the kernels are tested against)."""
    pruned = tree.copy()
    max_code = max([len(a.values) for a in tree.attributes if a.is_discrete] or [0])
    pruner = Pruner(X, y, len(tree.class_names), cf, pruned.root, max_code)
    n = X.shape[0]
    w = np.ones(n) if weights is None else np.asarray(weights, dtype=np.float64)
    pruner.estimate(pruned.root, np.arange(n, dtype=np.int64), w)
    if stats is not None:
        stats.update(replaced=pruner.replaced, raised=pruner.raised)
    if subset:
        check_possible_values(pruned.root, {}, [len(a.values) for a in tree.attributes])
    return pruned, pruner.changed
