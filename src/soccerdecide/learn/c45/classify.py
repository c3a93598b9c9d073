"""Classifying cases with a C4.5 tree (R8 classify.c: Category, Classify).

A case with a known value follows its branch. A case whose tested value is unknown (NaN) or a
discrete value the node has no branch for goes down every branch, with weight scaled by
branch.Items / node.Items; a leaf adds weight·ClassDist/Items (or all the weight to its class when
it saw no cases). The class is the first index with the largest sum (R8 ties).

`FlatTree` compiles a tree to flat arrays once: `class_sums` routes many cases at once (vectorised,
one tree level per step), and `decide_one` walks plain Python lists for a single case, the
decision engine's fast path (no validation, no numpy per step).
"""

from __future__ import annotations

import numpy as np

from soccerdecide.learn.c45 import kernels
from soccerdecide.learn.c45.tree import DISCRETE, LEAF, SUBSET, THRESHOLD, Node


class FlatTree:
    """A tree as arrays: node kind, attribute, cut, children table, per-value branch table, leaf output."""

    def __init__(self, root: Node, n_classes: int, max_code: int, *, single_case: bool = True) -> None:
        """`single_case=False`: only what `class_sums` needs (no `decide_one` tables), for a one-off
        evaluation of a big tree."""
        nodes: list[Node] = list(root.iter_nodes())
        index = {id(n): i for i, n in enumerate(nodes)}
        m = len(nodes)
        forks = max([len(n.branches) for n in nodes if not n.is_leaf] or [1])
        self.n_classes = n_classes
        self.kind = np.array([n.kind for n in nodes], dtype=np.int64)
        self.attribute = np.array([max(n.attribute, 0) for n in nodes], dtype=np.int64)
        self.cut = np.array([n.cut for n in nodes], dtype=np.float64)
        self.items = np.array([n.items for n in nodes], dtype=np.float64)
        self.n_forks = np.array([0 if n.is_leaf else len(n.branches) for n in nodes], dtype=np.int64)
        # children[i, v] = node index of branch v (-1 past the node's branches)
        pad = [-1] * forks
        self.children = np.array([([index[id(b)] for b in n.branches] + pad)[:forks] for n in nodes],
                                 dtype=np.int64).reshape(m, forks)
        # value_branch[i, code] = branch taken by discrete code at a discrete/subset node, −1 = all
        self.max_code = max_code
        self.value_branch = np.full((m, max_code + 2), -1, dtype=np.int64)
        self.class_dist = np.array([n.class_dist for n in nodes], dtype=np.float64).reshape(m, n_classes)
        self.leaf_class = np.array([n.leaf for n in nodes], dtype=np.int64)
        # a leaf's output: ClassDist / Items, or all to its class when it saw no cases
        self.leaf_out = np.zeros((m, n_classes))
        leaves = np.flatnonzero(self.kind == LEAF)
        seen = self.items[leaves] > 0
        self.leaf_out[leaves[seen]] = self.class_dist[leaves[seen]] / self.items[leaves[seen]][:, None]
        self.leaf_out[leaves[~seen], self.leaf_class[leaves[~seen]]] = 1.0
        for i, n in enumerate(nodes):
            if n.kind == DISCRETE:
                for v in range(len(n.branches)):
                    if v + 1 <= max_code:
                        self.value_branch[i, v + 1] = v
            elif n.kind == SUBSET:
                assert n.subsets is not None
                for v, values in enumerate(n.subsets):
                    for code in values:
                        if code <= max_code and self.value_branch[i, code] < 0:
                            self.value_branch[i, code] = v
        if single_case:
            self._single_case_tables(m)

    def _single_case_tables(self, m: int) -> None:
        # the single-case path: Python lists, and the class each leaf decides
        # one tuple per node: (attribute, cut, left, right) for cuts; a leaf is ~class (negative).
        # Discrete and subset nodes carry cut = NaN so both comparisons fail and the slow step runs.
        leaf_class = np.argmax(self.leaf_out, axis=1).tolist()
        kinds = self.kind.tolist()
        child = self.children.tolist()
        ref = [~leaf_class[i] if kinds[i] == LEAF else i for i in range(m)]
        self._nodes = []
        for i in range(m):
            if kinds[i] == THRESHOLD:
                self._nodes.append((int(self.attribute[i]), float(self.cut[i]), ref[child[i][0]], ref[child[i][1]]))
            else:
                self._nodes.append((int(self.attribute[i]), float("nan"), i, i))
        self._root = ref[0]
        self._vb = self.value_branch.tolist()
        self._child_ref = [[ref[c] if c >= 0 else -1 for c in row] for row in child]

    def class_sums(self, X: np.ndarray) -> np.ndarray:
        """ClassSum for every row of `X` (internal encoding: discrete codes 1..V, 0/NaN unknown)."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        kernels.use_compiled(X.shape[0] * len(self.kind))
        return kernels.classify_rows(X, self.kind, self.attribute, self.cut, self.children, self.n_forks,
                             self.value_branch, self.items, self.class_dist, self.leaf_class,
                             self.n_classes).astype(np.float64)

    def decide_one(self, x) -> int:
        """Class index for one case given as a list/sequence of floats (internal encoding)."""
        nodes = self._nodes
        i = self._root
        while i >= 0:
            a, c, left, right = nodes[i]
            v = x[a]
            if v <= c:
                i = left
            elif v > c:
                i = right
            else:  # a discrete test, or an unknown value
                i = self._slow_step(i, v, x)
                if i is None:
                    return int(np.argmax(self.class_sums(np.asarray([x], dtype=np.float64))[0]))
        return ~i

    def _slow_step(self, i: int, v: float, x) -> int | None:
        if v != v or self.kind[i] == THRESHOLD:
            return None  # unknown value: fractional routing over the whole tree
        code = int(v)
        b = self._vb[i][code] if 0 <= code <= self.max_code else -1
        return None if b < 0 else self._child_ref[i][b]


def category(flat: FlatTree, X: np.ndarray) -> np.ndarray:
    """Category(): class index per row (first index wins ties)."""
    return np.argmax(flat.class_sums(X), axis=1)


def predict_proba(flat: FlatTree, X: np.ndarray) -> np.ndarray:
    """ClassSum normalised to sum 1 per row."""
    s = flat.class_sums(X)
    tot = s.sum(axis=1, keepdims=True)
    tot[tot == 0] = 1.0
    return s / tot
