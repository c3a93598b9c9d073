"""Windowing (c4.5 -t/-w/-i) and soft thresholds (c4.5 -p), as Release 8 does them (besttree.c, soften.c).

Windowing grows each trial's tree from a window of the cases: the window starts as a random
sample with a class profile as close to uniform as possible, a tree is grown from it, the cases
outside that it misclassifies are moved in (at most `increment`, at least half of them) and the
tree is grown again, until no outside case is misclassified; the trial keeps the cycle's tree
with the fewest errors on all cases, pruned with all cases. The draws are the C library's
`random()` (`crandom`), so the same trials come out as from the C program. Cuts snap to the
values of all cases, not only the window's, as R8's GreatestValueBelow does.

Soft thresholds give every cut of the best pruned tree a band [Lower, Upper]: the values at which
moving the cut would misclassify one standard error more training cases than the cut itself. R8
prints them (and its `consult` program uses them); its own evaluation still classifies with the
sharp cuts, and so do we.

`CaseOrder` holds R8's Item[] order, which the windowing swaps and soft thresholds' grouping
reorder in the C program's way, because the order decides which cases form the window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soccerdecide.learn.c45.classify import FlatTree
from soccerdecide.learn.c45.crandom import CRandom
from soccerdecide.learn.c45.export import c_g, print_tree
from soccerdecide.learn.c45.prune import add_errs, prune_tree
from soccerdecide.learn.c45.tree import (
    DISCRETE,
    LEAF,
    THRESHOLD,
    C45Tree,
    Grower,
    GrowOptions,
    Node,
    Trace,
)

F32 = np.float32


@dataclass
class Trial:
    raw: Node
    pruned: Node
    changed: bool


def _max_code(attributes) -> int:
    return max([len(a.values) for a in attributes if a.is_discrete] or [0])


def category(root: Node, Z: np.ndarray, n_classes: int, max_code: int) -> np.ndarray:
    """Category(): the class index of every row of Z under the tree at `root`."""
    if Z.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    return np.argmax(FlatTree(root, n_classes, max_code, single_case=False).class_sums(Z), axis=1)


def form_target(y: np.ndarray, n_classes: int, size: int) -> list[int]:
    """FormTarget(): how many cases of each class the initial window should hold."""
    freq = np.bincount(y, minlength=n_classes).tolist()
    target = [0] * n_classes
    left = sum(1 for f in freq if f)
    while left:
        smallest = -1
        for c in range(n_classes):
            if freq[c] and (smallest < 0 or freq[c] < freq[smallest]):
                smallest = c
        target[smallest] = min(freq[smallest], int(size // left + 0.5))
        freq[smallest] = 0
        size -= target[smallest]
        left -= 1
    return target


class CaseOrder:
    """R8's Item[] and Weight[] arrays, reordered exactly as FormTree and Prune reorder them.

    Tree growing and pruning themselves are order-independent here, but the C program's windows are
    drawn from the order its in-place sorts (Quicksort) and groupings (Group) leave behind, so the
    same operations are replayed on the case order: FormTree from the grower's `Trace`, EstimateErrors
    as a port that follows the pruner's decisions on the same numbers.
    """

    def __init__(self, Z: np.ndarray, y: np.ndarray, attributes, min_objs: int, cf: float, n_classes: int) -> None:
        self.Z, self.y = Z, y
        self.items = list(range(Z.shape[0]))
        self.weights = [F32(1.0)] * Z.shape[0]
        self.cont = [a for a, at in enumerate(attributes) if not at.is_discrete]
        self.min_objs, self.cf, self.C = min_objs, cf, n_classes

    def swap(self, a: int, b: int) -> None:
        it, w = self.items, self.weights
        it[a], it[b] = it[b], it[a]
        w[a], w[b] = w[b], w[a]

    def reset_weights(self) -> None:
        self.weights = [F32(1.0)] * len(self.items)

    def count(self, fp: int, lp: int) -> np.float32:
        s = F32(0.0)
        for i in range(fp, lp + 1):
            s = F32(s + self.weights[i])
        return s

    def _in_branch(self, node: Node, row: int, v: int) -> bool:
        x = self.Z[row, node.attribute]
        if v == 0:
            return bool(np.isnan(x)) if node.kind == THRESHOLD else (np.isnan(x) or int(x) == 0)
        if node.kind == THRESHOLD:
            return bool(x <= node.cut) == (v == 1)
        if node.kind == DISCRETE:
            return not np.isnan(x) and int(x) == v
        assert node.subsets is not None
        return not np.isnan(x) and int(x) in node.subsets[v - 1]

    def group(self, v: int, fp: int, lp: int, node: Node) -> int:
        for i in range(fp, lp + 1):
            if self._in_branch(node, self.items[i], v):
                self.swap(fp, i)
                fp += 1
        return fp - 1

    def quicksort(self, fp: int, lp: int, a: int) -> None:
        Z, it = self.Z, self.items
        while fp < lp:
            thresh = Z[it[lp], a]
            middle = fp
            for i in range(fp, lp):
                if Z[it[i], a] <= thresh:
                    if i != middle:
                        self.swap(middle, i)
                    middle += 1
            lower = middle - 1
            for i in range(lower, fp - 1, -1):
                if Z[it[i], a] == thresh:
                    if i != lower:
                        self.swap(lower, i)
                    lower -= 1
            self.quicksort(fp, lower, a)
            self.swap(middle, lp)
            fp = middle + 1  # Quicksort(Middle+1, Lp) as a loop

    def replay_form(self, tr: Trace, fp: int, lp: int) -> None:
        """The reordering of FormTree(Fp, Lp): EvalContinuousAtt's grouping and sorting, then Group."""
        if not tr.evaluated:
            return
        for a in self.cont:
            items = self.count(fp, lp)
            xp = fp
            unknown = F32(0.0)
            for i in range(fp, lp + 1):
                if np.isnan(self.Z[self.items[i], a]):
                    unknown = F32(unknown + self.weights[i])
                    self.swap(xp, i)
                    xp += 1
            if F32(items - unknown) < 2 * self.min_objs:
                continue
            self.quicksort(xp, lp, a)
        node = tr.test
        if node is None:
            return
        cases = self.count(fp, lp)
        kp = self.group(0, fp, lp, node) + 1
        known = F32(cases - self.count(fp, kp - 1))
        kids = iter(tr.kids)
        for v in range(1, tr.forks + 1):
            ep = self.group(v, kp, lp, node)
            if kp <= ep:
                factor = F32(self.count(kp, ep) / known)
                for i in range(fp, kp):
                    self.weights[i] = F32(self.weights[i] * factor)
                self.replay_form(next(kids), fp, ep)
                self.group(0, fp, ep, node)
                for i in range(fp, kp):
                    self.weights[i] = F32(self.weights[i] / factor)

    def estimate_errors(self, t: Node, fp: int, lp: int, update: bool) -> np.float32:
        """EstimateErrors(T, Fp, Lp, UpdateTree) on the case order (mutates `t` like R8's Prune)."""
        cases = self.count(fp, lp)
        dist = [F32(0.0)] * self.C
        for i in range(fp, lp + 1):
            c = int(self.y[self.items[i]])
            dist[c] = F32(dist[c] + self.weights[i])
        best = t.leaf
        for c in range(self.C):
            if dist[c] > dist[best]:
                best = c
        leaf_errors = F32(cases - dist[best])
        extra = F32(add_errs(float(cases), float(leaf_errors), self.cf))
        if update:
            t.items, t.leaf, t.class_dist = float(cases), best, np.asarray(dist, dtype=np.float64)
        if t.kind == LEAF:
            total = F32(leaf_errors + extra)
            if update:
                t.errors = float(total)
            return total
        kp = self.group(0, fp, lp, t) + 1
        known = self.count(kp, lp)
        tree_errors = F32(0.0)
        max_factor = F32(0.0)
        max_br = 1
        for v in range(1, len(t.branches) + 1):
            ep = self.group(v, kp, lp, t)
            if kp <= ep:
                factor = F32(self.count(kp, ep) / known)
                if factor >= max_factor:
                    max_br, max_factor = v, factor
                for i in range(fp, kp):
                    self.weights[i] = F32(self.weights[i] * factor)
                tree_errors = F32(tree_errors + self.estimate_errors(t.branches[v - 1], fp, ep, update))
                self.group(0, fp, ep, t)
                for i in range(fp, kp):
                    self.weights[i] = F32(self.weights[i] / factor)
        if not update:
            return tree_errors
        branch_errors = self.estimate_errors(t.branches[max_br - 1], fp, lp, False)
        leaf_total = F32(leaf_errors + extra)
        if float(leaf_total) <= float(branch_errors) + 0.1 and float(leaf_total) <= float(tree_errors) + 0.1:
            t.make_leaf()
            t.errors = float(leaf_total)
        elif float(branch_errors) <= float(tree_errors) + 0.1:
            raised = t.branches[max_br - 1]
            self.estimate_errors(raised, fp, lp, True)
            t.assign(raised)
        else:
            t.errors = float(tree_errors)
        return F32(t.errors)


class Windowing:
    """BestTree(): `trials` windowed trees over the cases Z (internal encoding), y (class indices)."""

    def __init__(self, Z: np.ndarray, y: np.ndarray, attributes, class_names: list[str], options: GrowOptions,
                 cf: float, trials: int, window: int = 0, increment: int = 0, rng: CRandom | None = None) -> None:
        self.Z, self.y = Z, np.asarray(y, dtype=np.int64)
        self.attributes, self.class_names = attributes, class_names
        self.opt, self.cf, self.trials = options, cf, trials
        n = Z.shape[0]
        self.n = n
        self.window = window or int(max(2 * math.sqrt(n + 0.0), float(n // 5)))
        self.increment = increment or max(self.window // 5, 1)
        self.rng = rng or CRandom(1)
        self.max_code = _max_code(attributes)
        self.C = len(class_names)
        self.order = CaseOrder(Z, self.y, attributes, options.min_objs, cf, self.C)

    @property
    def items(self) -> list[int]:
        """R8's Item[] order: which case sits at each position."""
        return self.order.items

    def _swap(self, a: int, b: int) -> None:
        self.order.swap(a, b)

    def _shuffle(self) -> None:
        this, left = 0, self.n
        while left:
            alt = int(this + left * self.rng.uniform())
            left -= 1
            self._swap(this, alt)
            this += 1

    def _initial_window(self, target: list[int]) -> None:
        self._shuffle()
        start = 0
        for c in range(self.C):
            more = target[c]
            i = start
            while more:
                if self.y[self.items[i]] == c:
                    self._swap(start, i)
                    start += 1
                    more -= 1
                i += 1

    def _iterate(self, out: list[str]) -> Node:
        out.append("Cycle   Tree    -----Cases----    -----------------Errors-----------------\n"
                   "        size    window   other    window  rate   other  rate   total  rate\n"
                   "-----   ----    ------  ------    ------  ----  ------  ----  ------  ----\n")
        window, n = self.window, self.n
        best: Node | None = None
        best_total = n + 1
        cycle = 0
        while True:
            rows = np.asarray(self.items[:window], dtype=np.int64)
            grower = Grower(self.Z[rows], self.y[rows], self.attributes, self.C, self.opt, snap_X=self.Z,
                            n_cases=float(n))
            tree = grower.grow(record=True)
            self.order.reset_weights()
            assert grower.trace is not None
            self.order.replay_form(grower.trace, 0, window - 1)
            errors = int(float(tree.errors) + 0.5)
            exceptions = window
            if window < n:
                rest = np.asarray(self.items[window:], dtype=np.int64)
                wrong = category(tree, self.Z[rest], self.C, self.max_code) != self.y[rest]
                for k in np.flatnonzero(wrong).tolist():
                    self._swap(exceptions, window + k)
                    exceptions += 1
            exceptions -= window
            total = errors + exceptions
            cycle += 1
            out.append("%3d  %7d  %8d  %6d  %8d%5.1f%%  %6d%5.1f%%  %6d%5.1f%%\n" % (  # noqa: UP031 - R8's format
                cycle, tree.size(), window, n - window, errors, float(F32(F32(100 * F32(errors)) / F32(window))),
                exceptions, 100 * exceptions / (n - window + 0.001), total, 100 * total / (n + 0.0)))
            if best is None or total < best_total:
                best, best_total = tree, total
            additions = min(exceptions, self.increment)
            window = min(window + max(additions, exceptions // 2), n)
            if not exceptions:
                return best

    def run(self, out: list[str]) -> tuple[list[Trial], int]:
        """The trials (printed as R8 prints them into `out`) and the index of the best one."""
        target = form_target(self.y, self.C, self.window)
        n_all = self.n
        trials: list[Trial] = []
        best = 0
        for t in range(self.trials):
            self._initial_window(target)
            out.append(f"\n--------\nTrial {t}\n--------\n\n")
            raw = self._iterate(out)
            out.append("\n")
            out.append(print_tree(C45Tree(raw, list(self.attributes), list(self.class_names))))
            order = np.asarray(self.items, dtype=np.int64)
            pruned_tree, changed = prune_tree(C45Tree(raw, list(self.attributes), list(self.class_names)),
                                              self.Z[order], self.y[order], self.cf, subset=self.opt.subset)
            self.order.reset_weights()  # Prune's InitialiseWeights, then its reordering of Item[]
            self.order.estimate_errors(raw.copy(), 0, n_all - 1, True)
            if changed:
                out.append("\nSimplified ")
                out.append(print_tree(pruned_tree))
            trials.append(Trial(raw, pruned_tree.root, changed))
            if pruned_tree.root.errors < trials[best].pruned.errors:
                best = t
        out.append("\n--------\n")
        return trials, best


# -- soften.c --------------------------------------------------------------------------------------
class Softener:
    """SoftenThresh(T): set `soft` = (Lower, Upper) at every threshold test of the tree, printing
    R8's "Test a <> cut / Lower = .., Upper = .." lines."""

    def __init__(self, Z: np.ndarray, y: np.ndarray, n_classes: int, attributes, items: list[int] | None = None):
        self.Z, self.y, self.C = Z, np.asarray(y, dtype=np.int64), n_classes
        self.attributes = attributes
        self.max_code = _max_code(attributes)
        self.items = list(range(Z.shape[0])) if items is None else list(items)

    def _outcome(self, node: Node, row: int) -> int:
        """The branch (1-based) case `row` takes at `node`; 0 = unknown."""
        v = self.Z[row, node.attribute]
        if np.isnan(v):
            return 0
        if node.kind == THRESHOLD:
            return 1 if v <= node.cut else 2
        code = int(v)
        if node.kind == DISCRETE:
            return code
        assert node.subsets is not None
        for s, values in enumerate(node.subsets):
            if code in values:
                return s + 1
        return -1

    def _group(self, v: int, fp: int, lp: int, node: Node) -> int:
        """Group(): move the cases with outcome v (0: unknown) to the front of fp..lp; the last index."""
        for i in range(fp, lp + 1):
            if self._outcome(node, self.items[i]) == v:
                self.items[fp], self.items[i] = self.items[i], self.items[fp]
                fp += 1
        return fp - 1

    def soften(self, root: Node, out: list[str]) -> None:
        self._scan(root, 0, len(self.items) - 1, out)

    def _scan(self, t: Node, fp: int, lp: int, out: list[str]) -> None:
        if t.kind == LEAF:
            return
        kp = self._group(0, fp, lp, t)
        if t.kind == THRESHOLD:
            att = self.attributes[t.attribute]
            out.append(f"\nTest {att.name} <> {c_g(t.cut)}\n")
            known = self.items[kp + 1:lp + 1]
            vals = self.Z[known, t.attribute]
            order = np.argsort(vals, kind="stable")
            known = [known[k] for k in order]
            self.items[kp + 1:lp + 1] = known
            rows = np.asarray(known, dtype=np.int64)
            cvals = self.Z[rows, t.attribute].astype(np.float32)
            cls = self.y[rows]
            lhs = (category(t.branches[0], self.Z[rows], self.C, self.max_code) != cls).astype(np.int64)
            rhs = (category(t.branches[1], self.Z[rows], self.C, self.max_code) != cls).astype(np.int64)
            cut = F32(t.cut)
            below = cvals <= float(cut) + 1e-6
            errors = int(rhs.sum())
            base = int(np.where(below, lhs, rhs).sum())
            m = len(known)  # Lp − Kp
            se = F32(math.sqrt((base + 0.5) * (m - base + 0.5) / (m + 1)))
            limit = F32(F32(base) + se)
            thresh = np.cumsum(lhs - rhs) + errors
            # indices into the known cases, 0-based (R8's Kp+1 .. Lp)
            last = 0
            lower = F32(min(cut, cvals[last]))
            upper = F32(max(cut, cvals[m - 1]))
            left_thresh = False
            while last + 1 < m and cvals[last + 1] == cvals[last]:
                last += 1
            while last < m - 1:
                i = last + 1
                while i < m - 1 and cvals[i + 1] == cvals[i]:
                    i += 1
                if (not left_thresh and thresh[last] > limit and thresh[i] <= limit
                        and cvals[i] <= float(cut) + 1e-6):
                    lower = F32(cvals[i] - F32(F32(F32(cvals[i] - cvals[last]) * F32(limit - F32(thresh[i])))
                                               / F32(thresh[last] - thresh[i])))
                    left_thresh = True
                elif thresh[last] <= limit and thresh[i] > limit and not cvals[i] <= float(cut) + 1e-6:
                    upper = F32(cvals[last] + F32(F32(F32(cvals[i] - cvals[last]) * F32(limit - F32(thresh[last])))
                                                  / F32(thresh[i] - thresh[last])))
                    if upper < cut:
                        upper = cut
                last = i
            t.soft = (float(lower), float(upper))
            out.append(f"\tLower = {c_g(float(lower))}, Upper = {c_g(float(upper))}\n")
        for v in range(1, len(t.branches) + 1):
            ep = self._group(v, kp + 1, lp, t)
            if kp < ep:
                self._scan(t.branches[v - 1], kp + 1, ep, out)
                kp = ep


