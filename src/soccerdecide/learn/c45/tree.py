"""Tree nodes and growing the tree (R8 build.c: FormTree, the collapse rule).

A node mirrors R8's `TreeRec`: its type (leaf, discrete branch, threshold cut, subset test), the
majority class, the (weighted) number of training cases, their class distribution and the errors
(training errors while growing, predicted errors after pruning).

Growing keeps, at every node, the node's cases as global row numbers with their current weights
(weights become fractional when cases with an unknown value are passed down every branch) and,
for every continuous attribute, the node's cases sorted by that attribute (unknowns last). A child
gets its sorted orders by a stable filter of the parent's, so each attribute is sorted only once.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field

import numpy as np

from soccerdecide.learn.c45 import kernels
from soccerdecide.learn.c45.split import (
    EPSILON,
    F32,
    eval_discrete,
    eval_subset,
    worth,
)

LEAF, DISCRETE, THRESHOLD, SUBSET = 0, 1, 2, 3
KIND_NAMES = {LEAF: "leaf", DISCRETE: "discrete", THRESHOLD: "threshold", SUBSET: "subset"}


@dataclass(frozen=True)
class Attribute:
    """One input column as C4.5 sees it: continuous, or discrete with its value names (codes 1..V)."""

    name: str
    kind: str  # "continuous" | "discrete"
    values: tuple[str, ...] = ()

    @property
    def is_discrete(self) -> bool:
        return self.kind == "discrete"


@dataclass(eq=False)
class Node:
    """A tree node (R8 `TreeRec`). Discrete branch v (0-based) holds value code v + 1."""

    kind: int
    leaf: int
    items: float
    class_dist: np.ndarray
    errors: float
    attribute: int = -1
    cut: float = 0.0
    subsets: list[frozenset[int]] | None = None
    branches: list[Node] = field(default_factory=list)
    gain: float = 0.0  # the test's (MDL-penalised) information gain when it was chosen
    worth: float = 0.0  # what chose it: gain ratio (or the gain with gain_ratio=False)
    soft: tuple[float, float] | None = None  # soft threshold [Lower, Upper] (c4.5 -p), printed only

    @property
    def is_leaf(self) -> bool:
        return self.kind == LEAF

    def make_leaf(self) -> None:
        self.kind = LEAF
        self.gain = self.worth = 0.0
        self.soft = None
        self.attribute = -1
        self.cut = 0.0
        self.subsets = None
        self.branches = []

    def copy(self) -> Node:
        """Deep copy (R8 CopyTree)."""
        return Node(self.kind, self.leaf, self.items, self.class_dist.copy(), self.errors, self.attribute,
                    self.cut, None if self.subsets is None else list(self.subsets),
                    [b.copy() for b in self.branches], self.gain, self.worth, self.soft)

    def assign(self, other: Node) -> None:
        """Overwrite this node with `other` (R8's memcpy when a branch replaces its parent)."""
        self.kind, self.leaf, self.items = other.kind, other.leaf, other.items
        self.class_dist, self.errors, self.attribute = other.class_dist, other.errors, other.attribute
        self.cut, self.subsets, self.branches = other.cut, other.subsets, other.branches
        self.gain, self.worth, self.soft = other.gain, other.worth, other.soft

    def size(self) -> int:
        """TreeSize(): all nodes, internal and leaves."""
        return len(self.iter_nodes())

    def n_leaves(self) -> int:
        return sum(1 for n in self.iter_nodes() if n.kind == LEAF)

    def depth(self) -> int:
        best, stack = 0, [(self, 0)]
        while stack:
            n, d = stack.pop()
            best = max(best, d)
            if n.kind != LEAF:
                stack.extend((b, d + 1) for b in n.branches)
        return best

    def iter_nodes(self) -> list[Node]:
        """All nodes in preorder (node, then its branches in order)."""
        out: list[Node] = []
        stack = [self]
        while stack:
            n = stack.pop()
            out.append(n)
            if n.kind != LEAF:
                stack.extend(reversed(n.branches))
        return out


@dataclass
class C45Tree:
    """A grown (or pruned) tree with the names needed to print it."""

    root: Node
    attributes: list[Attribute]
    class_names: list[str]

    def size(self) -> int:
        return self.root.size()

    def copy(self) -> C45Tree:
        return C45Tree(self.root.copy(), list(self.attributes), list(self.class_names))


@dataclass
class GrowOptions:
    min_objs: int = 2
    subset: bool = False
    gain_ratio: bool = True


def wsum(w: np.ndarray) -> float:
    """Σ w in case order, in double: the order every sum of case weights uses (numpy's `sum` adds
    pairwise, which the compiled kernels would have to imitate; R8 adds in case order too)."""
    return float(np.cumsum(w)[-1]) if w.size else 0.0


def branch_of_codes(node: Node, codes: np.ndarray, forks: int | None = None) -> np.ndarray:
    """Branch index (0-based) of each discrete code at a discrete or subset node; −1 = unknown/none."""
    if node.kind == DISCRETE:
        n_forks = len(node.branches) if forks is None else forks
        out = codes.astype(np.int64) - 1
        out[(codes <= 0) | (codes > n_forks)] = -1
        return out
    assert node.subsets is not None
    out = np.full(codes.shape, -1, dtype=np.int64)
    for s, values in enumerate(node.subsets):
        out[np.isin(codes, list(values)) & (out < 0)] = s
    out[codes <= 0] = -1
    return out


def branch_of_rows(node: Node, X: np.ndarray, rows: np.ndarray, forks: int | None = None) -> np.ndarray:
    """Branch index of each case at an internal node; −1 where the tested value is unknown."""
    col = X[rows, node.attribute]
    if node.kind == THRESHOLD:
        out = np.where(col <= node.cut, 0, 1)
        out[np.isnan(col)] = -1
        return out
    codes = np.where(np.isnan(col), 0, col).astype(np.int64)
    return branch_of_codes(node, codes, forks)


@dataclass
class Trace:
    """What one FormTree call did, for replaying R8's in-place reordering of the cases (windowing).

    `evaluated`: the attributes were evaluated (the node was not a leaf at once); `test`: the test
    installed (also when the subtree later collapsed to a leaf); `kids`: the calls for the branches
    that had cases, in branch order.
    """

    evaluated: bool = False
    test: Node | None = None
    forks: int = 0
    kids: list[Trace] = field(default_factory=list)


class Grower:
    """FormTree over a training matrix.

    `X` (n, F) float64: continuous values (NaN = unknown) and, for discrete attributes, value
    codes 1..V (0 = unknown). `y` int class indices in 0..n_classes−1.
    """

    def __init__(self, X: np.ndarray, y: np.ndarray, attributes: list[Attribute], n_classes: int,
                 options: GrowOptions, weights: np.ndarray | None = None, *, snap_X: np.ndarray | None = None,
                 n_cases: float | None = None) -> None:
        # −0.0 and 0.0 are one value (keeps the snapped cut independent of row order)
        X = X + 0.0
        self.X = X
        self.y = y.astype(np.int64)
        self.attributes = attributes
        self.n_classes = n_classes
        self.opt = options
        self.n_train = X.shape[0]
        kernels.use_compiled(self.n_train * max(1, len(attributes)))  # the cut scans: compiled for big jobs
        self.nlogn = kernels.nlogn_table(self.n_train)
        # R8's initial case weights are 1 (InitialiseWeights); sample weights start the same
        # fractional-case machinery from other values.
        self.weights = np.ones(self.n_train) if weights is None else np.asarray(weights, dtype=np.float64)
        # 0.3·(number of cases) in the MultiVal and average-gain tests: the weighted count (R8's
        # MaxItem+1: all training cases, also when a window of them grows the tree)
        self.n_cases = float(self.weights.sum()) if n_cases is None else float(n_cases)
        self.cont = [a for a, at in enumerate(attributes) if not at.is_discrete]
        self.disc = [a for a, at in enumerate(attributes) if at.is_discrete]
        self.Xc = np.ascontiguousarray(X[:, self.cont].T) if self.cont else np.zeros((0, self.n_train))
        self.D = np.ascontiguousarray(X[:, self.disc].T).astype(np.int64) if self.disc else None
        self.disc_pos = {a: i for i, a in enumerate(self.disc)}
        # GreatestValueBelow searches all training values of the attribute (`snap_X`: all the
        # cases when a window of them grows the tree).
        self.known_values = []
        snap = self.Xc if snap_X is None else np.ascontiguousarray((snap_X + 0.0)[:, self.cont].T)
        for i in range(len(self.cont)):
            col = snap[i]
            self.known_values.append(np.unique(col[~np.isnan(col)]))
        n_values = [len(at.values) for at in attributes]
        self.n_values = n_values
        # MultiVal: every attribute discrete with >= 0.3·N values (and no subsets)
        self.multi_val = (not options.subset) and all(
            at.is_discrete and len(at.values) >= 0.3 * self.n_cases for at in attributes)
        self.tested = np.zeros(len(attributes), dtype=np.int64)
        self.trace: Trace | None = None  # set by grow(record=True)
        self._trace_stack: list[Trace] | None = None

    def grow(self, record: bool = False) -> Node:
        """FormTree over all rows; `record` keeps a `Trace` of the calls in `self.trace`."""
        self._trace_stack = [] if record else None
        rows = np.arange(self.n_train, dtype=np.int64)
        w = self.weights.copy()
        if self.cont:
            order = np.argsort(self.Xc, axis=1, kind="stable").astype(np.int64)  # NaN sorts last
        else:
            order = np.zeros((0, self.n_train), dtype=np.int64)
        vals = np.take_along_axis(self.Xc, order, axis=1)
        limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(limit, 20000))
        try:
            return self._form_tree(rows, w, order, vals)
        finally:
            sys.setrecursionlimit(limit)

    # -- FormTree ---------------------------------------------------------------------------------
    def _form_tree(self, rows: np.ndarray, w: np.ndarray, order: np.ndarray, vals: np.ndarray) -> Node:
        C = self.n_classes
        yl = self.y[rows]
        class_freq = np.bincount(yl, weights=w, minlength=C).astype(F32).astype(np.float64)
        cases = float(F32(wsum(w)))
        best_class = int(class_freq.argmax())
        no_best = float(class_freq[best_class])
        if np.count_nonzero(class_freq) <= 1:
            cases = no_best  # all of one class (a float sum of the weights may differ in the last bit)
        node = Node(LEAF, best_class, cases, class_freq, float(F32(F32(cases) - F32(no_best))))
        tr = None
        if self._trace_stack is not None:
            tr = Trace()
            if self._trace_stack:
                self._trace_stack[-1].kids.append(tr)
            else:
                self.trace = tr
        if no_best == cases or cases < 2 * self.opt.min_objs:
            return node
        if tr is not None:
            tr.evaluated = True

        n_att = len(self.attributes)
        gain = [-EPSILON] * n_att
        info = [0.0] * n_att
        bar = [0.0] * n_att
        subsets: dict[int, list[frozenset[int]]] = {}

        # continuous attributes
        if self.cont:
            ok, g_, i_, b_ = kernels.best_cuts_at_node(vals, order, yl, w, C, cases, float(self.opt.min_objs),
                                                       self.nlogn)
            g_, i_, b_ = g_.tolist(), i_.tolist(), b_.tolist()
            for j, good in enumerate(ok.tolist()):
                if good:
                    a = self.cont[j]
                    gain[a], info[a], bar[a] = g_[j], i_[j], b_[j]

        # discrete attributes
        for a in self.disc:
            V = self.n_values[a]
            codes = self.D[self.disc_pos[a], rows]
            if self.opt.subset and V > 2:
                freq = np.bincount(codes * C + yl, weights=w, minlength=(V + 1) * C).reshape(V + 1, C)
                r = eval_subset(freq, cases, self.opt.min_objs, self.opt.gain_ratio)
                if r is not None:
                    gain[a], info[a] = r.gain, r.info
                    subsets[a] = r.subsets
            elif not self.tested[a]:
                freq = np.bincount(codes * C + yl, weights=w, minlength=(V + 1) * C).reshape(V + 1, C)
                r = eval_discrete(freq, cases, self.opt.min_objs)
                gain[a], info[a] = r.gain, r.info

        # average gain over the attributes that may take part
        av_gain = F32(0.0)
        possible = 0
        for a in range(n_att):
            if gain[a] > -EPSILON and (self.multi_val or self.n_values[a] < 0.3 * self.n_cases):
                possible += 1
                av_gain = F32(av_gain + F32(gain[a]))
        av = float(F32(av_gain / F32(possible))) if possible else 1e6

        best_val = -EPSILON
        best_att = -1
        for a in range(n_att):
            if gain[a] > -EPSILON:
                val = worth(info[a], gain[a], av, self.opt.gain_ratio)
                if val > best_val:
                    best_att, best_val = a, val
        if best_att < 0:
            return node

        # install the test
        at = self.attributes[best_att]
        if at.is_discrete:
            if self.opt.subset and self.n_values[best_att] > 2:
                node.kind, node.subsets = SUBSET, subsets[best_att]
                forks = len(node.subsets)
            else:
                node.kind = DISCRETE
                forks = self.n_values[best_att]
        else:
            node.kind = THRESHOLD
            seen = self.known_values[self.cont.index(best_att)]
            node.cut = float(seen[np.searchsorted(seen, bar[best_att], side="right") - 1])
            forks = 2
        node.attribute = best_att
        node.gain, node.worth = float(gain[best_att]), float(best_val)
        br = branch_of_rows(node, self.X, rows, forks)
        unknown = br < 0
        has_unknown = bool(unknown.any())
        known_cases = F32(F32(cases) - F32(wsum(w[unknown]))) if has_unknown else F32(cases)

        self.tested[best_att] += 1
        if tr is not None:
            tr.test = Node(node.kind, node.leaf, node.items, node.class_dist, 0.0, node.attribute, node.cut,
                           node.subsets)
            tr.forks = forks
            self._trace_stack.append(tr)
        errors = F32(0.0)
        branches: list[Node] = []
        for v in range(forks):
            in_branch = br == v
            if in_branch.any():
                if has_unknown:
                    factor = F32(F32(wsum(w[in_branch])) / known_cases)
                    mask = in_branch | unknown
                    child_w = np.where(unknown, (w.astype(F32) * factor).astype(np.float64), w)[mask]
                else:
                    mask = in_branch
                    child_w = w[mask]
                if order.shape[0]:
                    c_order, c_vals = kernels.child_order(order, vals, mask)
                else:
                    c_order = np.zeros((0, int(mask.sum())), dtype=np.int64)
                    c_vals = np.zeros((0, int(mask.sum())))
                child = self._form_tree(rows[mask], child_w, c_order, c_vals)
            else:
                child = Node(LEAF, best_class, 0.0, class_freq.copy(), 0.0)
            errors = F32(errors + F32(child.errors))
            branches.append(child)
        self.tested[best_att] -= 1
        if tr is not None:
            self._trace_stack.pop()
        node.branches = branches
        node.errors = float(errors)
        if float(errors) >= float(F32(F32(cases) - F32(no_best))) - EPSILON:  # collapse: the subtree is no better than a leaf
            node.make_leaf()
        return node


class FlatNodes:
    """A tree as the kernels hold it: one row per node in preorder (node 0 is the root).

    `ints[:, 0..3]` kind, class, attribute (−1 at leaves), forks; `floats[:, 0..4]` items, errors,
    cut, gain, worth; `dist` the class weights; `child[i, v]` branch v of node i.
    """

    def __init__(self, ints: np.ndarray, floats: np.ndarray, dist: np.ndarray, child: np.ndarray,
                 subsets: list | None = None) -> None:
        self.ints, self.floats, self.dist, self.child = ints, floats, dist, child
        self.subsets = subsets  # per row: the value subsets of a SUBSET node (else None)

    @classmethod
    def from_nodes(cls, root: Node, n_classes: int) -> FlatNodes:
        nodes = root.iter_nodes()
        index = {id(n): i for i, n in enumerate(nodes)}
        m = len(nodes)
        forks = max([len(n.branches) for n in nodes if n.kind != LEAF] or [1])
        ints = np.array([(n.kind, n.leaf, n.attribute if n.kind != LEAF else -1,
                          len(n.branches) if n.kind != LEAF else 0) for n in nodes], dtype=np.int64).reshape(m, 4)
        floats = np.array([(n.items, n.errors, n.cut, n.gain, n.worth) for n in nodes],
                          dtype=np.float64).reshape(m, 5)
        dist = np.array([n.class_dist for n in nodes], dtype=np.float64).reshape(m, n_classes)
        child = np.full((m, forks), -1, dtype=np.int64)
        for i, n in enumerate(nodes):
            if n.kind != LEAF:
                child[i, :len(n.branches)] = [index[id(b)] for b in n.branches]
        subsets = [n.subsets if n.kind == SUBSET else None for n in nodes]
        return cls(ints, floats, dist, child, subsets if any(s is not None for s in subsets) else None)

    def to_nodes(self, root: int = 0) -> Node:
        """Node objects for the tree reachable from row `root`."""
        ints = self.ints.tolist()
        floats = self.floats.tolist()
        child = self.child.tolist()
        dist = self.dist
        made: dict[int, Node] = {}
        order: list[int] = []
        stack = [root]
        while stack:
            i = stack.pop()
            order.append(i)
            kind, _, _, forks = ints[i]
            if kind != LEAF:
                stack.extend(child[i][:forks])
        for i in reversed(order):
            kind, leaf, attr, forks = ints[i]
            items, errors, cut, gain, worth = floats[i]
            node = Node(kind, leaf, items, dist[i].copy(), errors)
            if kind != LEAF:
                node.attribute, node.cut, node.gain, node.worth = attr, cut, gain, worth
                node.branches = [made[c] for c in child[i][:forks]]
                if kind == SUBSET:
                    assert self.subsets is not None and self.subsets[i] is not None
                    node.subsets = list(self.subsets[i])
            made[i] = node
        return made[root]


def _distinct_known(col: np.ndarray) -> np.ndarray:
    """np.unique of the known (non-NaN) values, without np.unique's import of numpy.ma (~15 ms a process)."""
    v = np.sort(col[~np.isnan(col)])
    if v.size < 2:
        return v
    keep = np.empty(v.size, dtype=bool)
    keep[0] = True
    np.not_equal(v[1:], v[:-1], out=keep[1:])
    return v[keep]


def grow_flat(X: np.ndarray, y: np.ndarray, attributes: list[Attribute], n_classes: int, options: GrowOptions,
              weights: np.ndarray | None = None, *, snap_X: np.ndarray | None = None,
              n_cases: float | None = None) -> FlatNodes:
    """FormTree over all cases by `kernels.grow` (no value subsets): the same tree as `Grower`.

    The kernels run compiled when the job is big enough (`kernels.use_compiled`), else as Python.
    """
    assert not options.subset, "value-subset tests are grown by Grower"
    X = X + 0.0  # −0.0 and 0.0 are one value
    n = X.shape[0]
    kernels.use_compiled(n * max(1, len(attributes)))
    w = np.ones(n) if weights is None else np.ascontiguousarray(weights, dtype=np.float64)
    n_cases = float(w.sum()) if n_cases is None else float(n_cases)
    cont = [a for a, at in enumerate(attributes) if not at.is_discrete]
    disc = [a for a, at in enumerate(attributes) if at.is_discrete]
    Xc = np.ascontiguousarray(X[:, cont].T) if cont else np.zeros((0, n))
    D = np.ascontiguousarray(X[:, disc].T).astype(np.int64) if disc else np.zeros((0, n), dtype=np.int64)
    snap = Xc if snap_X is None else np.ascontiguousarray((snap_X + 0.0)[:, cont].T)
    known = [_distinct_known(col) for col in snap]
    known_start = np.cumsum([0] + [len(k) for k in known]).astype(np.int64)
    known_vals = np.concatenate(known) if known else np.zeros(0)
    att_kind = np.array([1 if at.is_discrete else 0 for at in attributes], dtype=np.int64)
    att_pos = np.array([disc.index(a) if at.is_discrete else cont.index(a) for a, at in enumerate(attributes)],
                       dtype=np.int64)
    n_values = np.array([len(at.values) for at in attributes], dtype=np.int64)
    multi_val = all(at.is_discrete and len(at.values) >= 0.3 * n_cases for at in attributes)
    order = np.argsort(Xc, axis=1, kind="stable").astype(np.int64) if cont else np.zeros((0, n), dtype=np.int64)
    vals = np.ascontiguousarray(np.take_along_axis(Xc, order, axis=1))
    forks = max([2] + [len(at.values) for at in attributes if at.is_discrete])
    capacity = n + 64
    while True:
        ints = np.zeros((capacity, 4), dtype=np.int64)
        floats = np.zeros((capacity, 5))
        dist = np.zeros((capacity, n_classes))
        child = np.full((capacity, forks), -1, dtype=np.int64)
        counter = np.zeros(2, dtype=np.int64)
        kernels.grow(np.arange(n, dtype=np.int64), w.copy(), order, vals, Xc, D, y.astype(np.int64), int(n_classes),
                     att_kind, att_pos, n_values, np.zeros(len(attributes), dtype=np.int64), bool(options.gain_ratio),
                     bool(multi_val), float(options.min_objs), n_cases, known_vals, known_start, ints, floats, dist,
                     child, counter, kernels.nlogn_table(n))
        if not counter[1]:
            m = int(counter[0])
            return FlatNodes(ints[:m], floats[:m], dist[:m], child[:m])
        capacity *= 2  # more nodes than cases (unknown values copy cases into every branch): again, bigger


def grow_tree(X: np.ndarray, y: np.ndarray, attributes: list[Attribute], class_names: list[str],
              options: GrowOptions, weights: np.ndarray | None = None, *, snap_X: np.ndarray | None = None,
              n_cases: float | None = None) -> C45Tree:
    """Grow the unpruned tree (R8 OneTree's FormTree call); `weights` are the initial case weights.

    `snap_X` and `n_cases` are for windowing: cuts snap to the values of all cases and the 0.3·N
    tests count all of them, while (X, y) is the window. Trees without value subsets are grown by
    the kernels (`grow_flat`), value-subset trees by `Grower` (the reference for both).
    """
    if options.subset:
        root = Grower(X, y, attributes, len(class_names), options, weights, snap_X=snap_X, n_cases=n_cases).grow()
        return C45Tree(root, list(attributes), list(class_names))
    flat = grow_flat(X, y, attributes, len(class_names), options, weights, snap_X=snap_X, n_cases=n_cases)
    tree = C45Tree(flat.to_nodes(), list(attributes), list(class_names))
    return tree
