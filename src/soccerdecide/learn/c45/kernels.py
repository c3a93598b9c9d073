"""The loops of C4.5, compiled with numba for big jobs: growing, pruning and classifying.

Why numba: a profile of the numpy version on the 20,000-row benchmark set spent most of its time
in per-node numpy call overhead (thousands of small nodes, about 25 numpy calls per attribute per
node), and the per-node Python of `tree.Grower` and `prune.Pruner` (which stay as the readable
reference versions) still cost the 256,000-row tree (tens of thousands of nodes) about 5 s. So
`grow` is the whole of FormTree (build.c) for trees without value subsets, `prune_estimate` the
whole of EstimateErrors (prune.c), and `classify_rows` Classify (classify.c), statement by
statement, with the float32 rounding points of the reference (`split.py`, `tree.py`, `prune.py`).

The functions are plain Python in numba's subset: `_jit.compile_module` compiles them (cached on
disk) only when a job is big enough to pay for numba's start-up, so small files never import it.
Every float32 operand is cast explicitly, which keeps plain-Python runs (numpy scalars) and
compiled runs bit for bit the same. Callers use `kernels.NAME` at call time.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.learn import _jit

EPS = 1e-3
LOG2 = 0.69314718055994530942


def _midpoint(a: float, b: float) -> float:
    fa = np.float32(a)
    fb = np.float32(b)
    if np.float64(fa) == a and np.float64(fb) == b:
        return np.float64(np.float32((fa + fb) / np.float32(2.0)))
    return (a + b) / 2.0


def c_log(x):
    """R8's Log(x) macro: log((float)x)/Log2 in double, 0 for x <= 0."""
    if x <= 0:
        return np.float64(0.0)
    return np.float64(math.log(np.float64(np.float32(x))) / LOG2)


def nlogn_table(n):
    """N·Log(N) (double, as `_scan` forms it) for the whole numbers 0..n, the class counts of
    unit-weight cases: a lookup instead of a logarithm for every case moved past a cut."""
    out = np.empty(n + 1)
    for i in range(n + 1):
        f = np.float32(i)
        out[i] = np.float64(f) * c_log(f)
    return out


def _nlogn(f, table):
    """np.float64(f) * c_log(f) for a count f (float32, or a float64 that float32 holds exactly when
    it is a whole number below 2**24), looked up when f is a whole number in the table."""
    if f < table.size and f == math.floor(f):
        return table[int(f)]
    return np.float64(f) * c_log(f)


def _total_info_terms(counts, terms, C):
    """TotalInfo() over float counts whose N·Log(N) terms (double) are cached in `terms`."""
    s = np.float32(0.0)
    tot = np.float32(0.0)
    for c in range(C):
        s = np.float32(np.float64(s) + terms[c])
        tot = np.float32(tot + counts[c])
    return np.float32(np.float64(tot) * c_log(tot) - np.float64(s))


def _total_info3(a, b, c):
    """TotalInfo() of three float values (the unknown / low / high split of a cut)."""
    s = np.float32(0.0)
    s = np.float32(np.float64(s) + np.float64(a) * c_log(a))
    s = np.float32(np.float64(s) + np.float64(b) * c_log(b))
    s = np.float32(np.float64(s) + np.float64(c) * c_log(c))
    tot = np.float32(np.float32(a + b) + c)
    return np.float32(np.float64(tot) * c_log(tot) - np.float64(s))


def _scan(sv, sy, sw, k, C, items, min_objs, freq1, freq2, terms1, terms2, cand_pos, cand_gain, cand_info, table):
    """EvalContinuousAtt for one attribute: (valid, penalised gain, split info, Bar).

    Follows contin.c/info.c in C float (float32) arithmetic, operation by operation, so that
    near-ties between cuts and between attributes are decided as the C program decides them. The
    n·Log(n) terms of the two class distributions are cached per class: moving one case past the
    cut changes one class's term on each side (looked up in `table`, `nlogn_table`, for whole counts).
    """
    items32 = np.float32(items)
    min_objs = np.float64(min_objs)
    unknown_freq = np.zeros(C, dtype=np.float32)
    kk = 0
    for c in range(C):
        freq1[c] = 0.0
        freq2[c] = 0.0
    for i in range(k):
        if math.isnan(sv[i]):
            unknown_freq[sy[i]] = np.float32(unknown_freq[sy[i]] + np.float32(sw[i]))
        else:
            kk += 1
            freq2[sy[i]] = np.float32(freq2[sy[i]] + np.float32(sw[i]))
    val_freq0 = np.float32(0.0)
    for c in range(C):
        val_freq0 = np.float32(val_freq0 + unknown_freq[c])
    known = np.float32(items32 - val_freq0)
    unknown_rate = np.float32(1.0 - np.float64(np.float32(known / items32)))
    if known < 2 * min_objs:
        return False, -EPS, 0.0, 0.0
    for c in range(C):
        terms1[c] = 0.0
        terms2[c] = _nlogn(freq2[c], table)
    base_info = np.float32(_total_info_terms(freq2, terms2, C) / known)
    min_split = np.float32(0.10 * np.float64(known) / C)
    if min_split <= min_objs:
        min_split = np.float32(min_objs)
    elif min_split > 25:
        min_split = np.float32(25.0)
    upper = np.float32(known - min_split)
    one_minus = np.float32(np.float32(1.0) - unknown_rate)
    # Pass 1: every candidate cut with a float64 gain from running sums of the cached terms.
    start2 = np.empty(C, dtype=np.float32)
    sum1 = 0.0
    sum2 = 0.0
    for c in range(C):
        start2[c] = freq2[c]
        sum2 += terms2[c]
    tot_sum = np.float32(0.0)
    for c in range(C):
        tot_sum = np.float32(tot_sum + freq2[c])
    low = np.float32(0.0)
    tries = 0
    for i in range(kk - 1):
        c = sy[i]
        wt = np.float32(sw[i])
        low = np.float32(low + wt)
        freq1[c] = np.float32(freq1[c] + wt)
        freq2[c] = np.float32(freq2[c] - wt)
        t1 = _nlogn(freq1[c], table)
        t2 = _nlogn(freq2[c], table)
        sum1 += t1 - terms1[c]
        sum2 += t2 - terms2[c]
        terms1[c] = t1
        terms2[c] = t2
        if low < min_split:
            continue
        if low > upper:
            break
        if sv[i] < sv[i + 1] - 1e-5:
            high = np.float32(known - low)
            if low >= min_objs and high >= min_objs:
                rest = np.float64(tot_sum) - np.float64(low)
                this_info = _nlogn(low, table) - sum1 + _nlogn(rest, table) - sum2
                cand_gain[tries] = one_minus * (base_info - this_info / known)
            else:
                cand_gain[tries] = -EPS
            cand_pos[tries] = i
            tries += 1
    cost = np.float32(c_log(np.float32(tries)) / np.float64(items32))
    approx_best = -1e30
    for t in range(tries):
        if cand_gain[t] > approx_best:
            approx_best = cand_gain[t]
    if tries == 0 or approx_best - cost < -1e-4:
        return False, -EPS, 0.0, 0.0
    # Pass 2: the exact C float gain for the candidates that can be the best.
    for c in range(C):
        freq1[c] = 0.0
        freq2[c] = start2[c]
    low = np.float32(0.0)
    t = 0
    best_val = np.float32(0.0)
    best = -1
    best_info = np.float32(0.0)
    for i in range(kk - 1):
        if t >= tries:
            break
        c = sy[i]
        wt = np.float32(sw[i])
        low = np.float32(low + wt)
        freq1[c] = np.float32(freq1[c] + wt)
        freq2[c] = np.float32(freq2[c] - wt)
        if i != cand_pos[t]:
            continue
        if cand_gain[t] >= approx_best - 1e-4:
            high = np.float32(known - low)
            if low >= min_objs and high >= min_objs:
                for cc in range(C):
                    terms1[cc] = _nlogn(freq1[cc], table)
                    terms2[cc] = _nlogn(freq2[cc], table)
                this_info = np.float32(0.0)
                this_info = np.float32(this_info + _total_info_terms(freq1, terms1, C))
                this_info = np.float32(this_info + _total_info_terms(freq2, terms2, C))
                g = np.float32(one_minus * np.float32(base_info - np.float32(this_info / known)))
            else:
                g = np.float32(-EPS)
            val = np.float32(g - cost)
            if val > best_val:
                best_val = val
                best = i
                best_info = np.float32(_total_info3(val_freq0, low, high) / items32)
        t += 1
    if best < 0:
        return False, -EPS, 0.0, 0.0
    return True, np.float64(best_val), np.float64(best_info), _midpoint(sv[best], sv[best + 1])


def best_cuts(sv, sy, sw, n_classes, items, min_objs):
    """EvalContinuousAtt for each row of (attributes, cases) arrays sorted by value, NaN last.

    Returns (valid, gain, info, bar) per attribute.
    """
    b, k = sv.shape
    C = n_classes
    valid = np.zeros(b, dtype=np.bool_)
    gain_out = np.full(b, -EPS)
    info_out = np.zeros(b)
    bar_out = np.zeros(b)
    freq1, freq2 = np.zeros(C, dtype=np.float32), np.zeros(C, dtype=np.float32)
    terms1, terms2 = np.zeros(C), np.zeros(C)
    cand_pos = np.empty(k, dtype=np.int64)
    cand_gain = np.empty(k)
    cand_info = np.empty(k, dtype=np.float32)
    table = nlogn_table(k)
    for a in range(b):
        ok, g, inf, bar = _scan(sv[a], sy[a], sw[a], k, C, items, min_objs, freq1, freq2, terms1, terms2,
                                cand_pos, cand_gain, cand_info, table)
        valid[a], gain_out[a], info_out[a], bar_out[a] = ok, g, inf, bar
    return valid, gain_out, info_out, bar_out


def best_cuts_at_node(vals, order, yl, w, n_classes, items, min_objs, table):
    """`best_cuts` for all continuous attributes of a node: `vals` are the sorted values, `order` the
    node-local case positions in that order; classes and weights are gathered on the fly. `table`:
    `nlogn_table` of at least the node's cases."""
    b, k = order.shape
    C = n_classes
    valid = np.zeros(b, dtype=np.bool_)
    gain_out = np.full(b, -EPS)
    info_out = np.zeros(b)
    bar_out = np.zeros(b)
    freq1, freq2 = np.zeros(C, dtype=np.float32), np.zeros(C, dtype=np.float32)
    terms1, terms2 = np.zeros(C), np.zeros(C)
    cand_pos = np.empty(k, dtype=np.int64)
    cand_gain = np.empty(k)
    cand_info = np.empty(k, dtype=np.float32)
    sy = np.empty(k, dtype=np.int64)
    sw = np.empty(k)
    for a in range(b):
        for i in range(k):
            j = order[a, i]
            sy[i] = yl[j]
            sw[i] = w[j]
        ok, g, inf, bar = _scan(vals[a], sy, sw, k, C, items, min_objs, freq1, freq2, terms1, terms2,
                                cand_pos, cand_gain, cand_info, table)
        valid[a], gain_out[a], info_out[a], bar_out[a] = ok, g, inf, bar
    return valid, gain_out, info_out, bar_out


def _add_errs_from_one(n, e, coeff):
    """AddErrs for e >= 0.9999 (the 0.67 rule and the Wilson-type bound)."""
    if e + 0.5 >= n:
        return np.float32(0.67 * np.float64(np.float32(np.float32(n) - np.float32(e))))
    pr = np.float32((e + 0.5 + coeff / 2 + math.sqrt(coeff * ((e + 0.5) * (1 - (e + 0.5) / n) + coeff / 4)))
                    / (n + coeff))
    return np.float32(np.float32(np.float32(n) * pr) - np.float32(e))


def add_errs(n_in, e_in, cf, coeff):
    """AddErrs(N, e) of R8 stats.c in C float arithmetic (see prune.add_errs)."""
    n = np.float64(np.float32(n_in))
    e = np.float64(np.float32(e_in))
    if n <= 0:
        return 0.0
    if e < 1e-6:
        return np.float64(np.float32(n * (1 - math.exp(math.log(cf) / n))))
    if e < 0.9999:
        val0 = np.float32(n * (1 - math.exp(math.log(cf) / n)))
        one = _add_errs_from_one(n, 1.0, coeff)
        return np.float64(np.float32(val0 + np.float32(np.float32(e) * np.float32(one - val0))))
    return np.float64(_add_errs_from_one(n, e, coeff))


def route_errors(X, y, w, rows, start, kind, attr, cut, children, vbranch, leaf_class, n_classes, cf, coeff,
                 scratch, reached, node_val):
    """EstimateErrors(start, cases, UpdateTree=false) when no case meets an unknown value on its way.

    Each case follows its branch to a leaf; per reached leaf the class weights give
    LeafErrors + AddErrs, and the subtree sums them branch by branch in C float arithmetic, in
    R8's order. Returns NaN if some case meets an unknown value (the caller then uses the
    set-at-a-time version, which splits such cases by the known cases' weights).
    `scratch` (nodes, classes) and `reached` (nodes) must be zero and are left zero.
    """
    n = rows.size
    m = kind.size
    touched = np.empty(m, dtype=np.int64)
    n_touched = 0
    max_code = vbranch.shape[1] - 2
    failed = False
    for r in range(n):
        i = rows[r]
        node = start
        while True:
            if reached[node] == 0:
                reached[node] = 1
                touched[n_touched] = node
                n_touched += 1
            if kind[node] == 0:
                break
            v = X[i, attr[node]]
            if math.isnan(v):
                failed = True
                break
            if kind[node] == 2:
                node = children[node, 0] if v <= cut[node] else children[node, 1]
            else:
                code = int(v)
                br = vbranch[node, code] if 0 <= code <= max_code else -1
                if br < 0:
                    failed = True
                    break
                node = children[node, br]
        if failed:
            break
        scratch[node, y[i]] += np.float32(w[r])
    total = np.float32(0.0)
    if not failed:
        # preorder of the reached part of the subtree, then sums from the leaves up
        order = np.empty(n_touched, dtype=np.int64)
        stack = np.empty(n_touched + 1, dtype=np.int64)
        sp = 0
        stack[sp] = start
        sp += 1
        p = 0
        while sp > 0:
            sp -= 1
            node = stack[sp]
            order[p] = node
            p += 1
            if kind[node] != 0:
                for v in range(children.shape[1] - 1, -1, -1):
                    ch = children[node, v]
                    if ch >= 0 and reached[ch] == 1:
                        stack[sp] = ch
                        sp += 1
        for q in range(p - 1, -1, -1):
            node = order[q]
            if kind[node] == 0:
                cases = np.float32(0.0)
                for c in range(n_classes):
                    cases = np.float32(cases + np.float32(scratch[node, c]))
                best = leaf_class[node]
                for c in range(n_classes):
                    if scratch[node, c] > scratch[node, best]:
                        best = c
                e = np.float32(cases - np.float32(scratch[node, best]))
                node_val[node] = np.float32(e + np.float32(add_errs(cases, e, cf, coeff)))
            else:
                s = np.float32(0.0)
                for v in range(children.shape[1]):
                    ch = children[node, v]
                    if ch >= 0 and reached[ch] == 1:
                        s = np.float32(s + node_val[ch])
                node_val[node] = s
        total = node_val[start]
    for t in range(n_touched):
        node = touched[t]
        reached[node] = 0
        for c in range(n_classes):
            scratch[node, c] = 0.0
    if failed:
        return np.nan
    return np.float64(total)


def child_order(order, vals, mask):
    """The child's sorted orders and values: the parent's filtered by `mask`, renumbered to child positions."""
    f, k = order.shape
    new_index = np.empty(k, dtype=np.int64)
    kc = 0
    for i in range(k):
        if mask[i]:
            new_index[i] = kc
            kc += 1
        else:
            new_index[i] = -1
    out = np.empty((f, kc), dtype=np.int64)
    out_vals = np.empty((f, kc))
    for a in range(f):
        p = 0
        for i in range(k):
            j = order[a, i]
            if mask[j]:
                out[a, p] = new_index[j]
                out_vals[a, p] = vals[a, i]
                p += 1
    return out, out_vals


def classify_rows(X, kind, attr, cut, children, n_forks, vbranch, items, dist, leaf_class, n_classes):
    """ClassSum for every row: R8 Classify() in its recursion order, in C float arithmetic.

    A known value follows its branch; an unknown value (NaN, or a discrete code without a branch)
    sends the case down every branch with weight·Items(branch)/Items(node). A leaf adds
    weight·ClassDist/Items per class (all the weight to its class if it saw no cases).
    """
    n = X.shape[0]
    m = kind.size
    out = np.zeros((n, n_classes), dtype=np.float32)
    max_code = vbranch.shape[1] - 2
    stack_node = np.empty(m + 1, dtype=np.int64)
    stack_w = np.empty(m + 1, dtype=np.float32)
    for r in range(n):
        sp = 0
        stack_node[0] = 0
        stack_w[0] = np.float32(1.0)
        sp = 1
        while sp > 0:
            sp -= 1
            node = stack_node[sp]
            w = stack_w[sp]
            k = kind[node]
            if k == 0:
                it = np.float32(items[node])
                if it > 0:
                    for c in range(n_classes):
                        d = np.float32(dist[node, c])
                        if d != 0:
                            out[r, c] = np.float32(out[r, c] + np.float32(np.float32(w * d) / it))
                else:
                    out[r, leaf_class[node]] = np.float32(out[r, leaf_class[node]] + w)
                continue
            v = X[r, attr[node]]
            b = -1
            if not math.isnan(v):
                if k == 2:
                    b = 0 if v <= cut[node] else 1
                else:
                    code = int(v)
                    if 0 <= code <= max_code:
                        b = vbranch[node, code]
            if b >= 0:
                stack_node[sp] = children[node, b]
                stack_w[sp] = w
                sp += 1
            else:
                it = np.float32(items[node])
                for q in range(n_forks[node] - 1, -1, -1):
                    ch = children[node, q]
                    stack_node[sp] = ch
                    stack_w[sp] = np.float32(np.float32(w * np.float32(items[ch])) / it)
                    sp += 1
    return out


# -- FormTree (build.c) for trees without value subsets ----------------------------------------------
# Node table columns: ints (kind, class, attribute, forks), floats (items, errors, cut, gain, worth).
LEAF, DISCRETE, THRESHOLD, SUBSET = 0, 1, 2, 3
I_KIND, I_CLASS, I_ATTR, I_FORKS = 0, 1, 2, 3
F_ITEMS, F_ERRORS, F_CUT, F_GAIN, F_WORTH = 0, 1, 2, 3, 4


def seq_sum(w):
    """Σ w in index order, in double (the reference's sums; numpy's `sum` would add pairwise)."""
    s = np.float64(0.0)
    for i in range(w.size):
        s += w[i]
    return s


def _total_info32(values, n):
    """TotalInfo() of values[0..n) in C float arithmetic (split.total_info32)."""
    s = np.float32(0.0)
    tot = np.float32(0.0)
    for i in range(n):
        v = np.float32(values[i])
        s = np.float32(np.float64(s) + np.float64(v) * c_log(v))
        tot = np.float32(tot + v)
    return np.float32(np.float64(tot) * c_log(tot) - np.float64(s))


def _eval_discrete(freq64, n_values, C, items, min_objs):
    """EvalDiscreteAtt() (split.eval_discrete): (gain, split info) from freq[v, c], v = 0 unknown."""
    freq = np.empty((n_values + 1, C), dtype=np.float32)
    for v in range(n_values + 1):
        for c in range(C):
            freq[v, c] = np.float32(freq64[v, c])
    val_freq = np.empty(n_values + 1, dtype=np.float32)
    for v in range(n_values + 1):
        acc = np.float32(0.0)
        for c in range(C):
            acc = np.float32(acc + freq[v, c])
        val_freq[v] = acc
    items32 = np.float32(items)
    if items32 <= val_freq[0]:
        return np.float64(-EPS), np.float64(0.0)
    known = np.float32(items32 - val_freq[0])
    unknown_rate = np.float32(val_freq[0] / items32)
    # DiscrKnownBaseInfo
    total = np.float64(0.0)
    for c in range(C):
        count = np.float32(0.0)
        for v in range(1, n_values + 1):
            count = np.float32(count + freq[v, c])
        total += np.float64(count) * c_log(count)
    base_info = np.float32((np.float64(known) * c_log(known) - total) / np.float64(known))
    # ComputeGain
    gain = np.float64(-EPS)
    if known != 0:
        reasonable = 0
        for v in range(1, n_values + 1):
            if np.float64(val_freq[v]) >= min_objs:
                reasonable += 1
        if reasonable >= 2:
            this_info = np.float32(0.0)
            for v in range(1, n_values + 1):
                this_info = np.float32(this_info + _total_info32(freq[v], C))
            one_minus = np.float32(np.float32(1.0) - unknown_rate)
            gain = np.float64(np.float32(one_minus * np.float32(base_info - np.float32(this_info / known))))
    info = np.float64(np.float32(_total_info32(val_freq, n_values + 1) / items32))
    return gain, info


def _worth(info, gain, min_gain, gain_ratio):
    """Worth() (split.worth): gain ratio when the gain reaches min_gain − ε, else −ε; or plain gain."""
    info32 = np.float32(info)
    gain32 = np.float32(gain)
    if gain_ratio:
        if np.float64(gain32) >= np.float64(np.float32(min_gain)) - EPS and np.float64(info32) > EPS:
            return np.float64(np.float32(gain32 / info32))
        return np.float64(-EPS)
    if np.float64(info32) > 0 and np.float64(gain32) > -EPS:
        return np.float64(gain32)
    return np.float64(-EPS)


def _new_node(node_i, node_f, dist, counter, kind, leaf, items, class_freq, errors):
    """Append a node; returns its index, or −1 (and sets the overflow flag) when the table is full."""
    me = counter[0]
    if me >= node_i.shape[0]:
        counter[1] = 1
        return -1
    counter[0] = me + 1
    node_i[me, I_KIND] = kind
    node_i[me, I_CLASS] = leaf
    node_i[me, I_ATTR] = -1
    node_i[me, I_FORKS] = 0
    node_f[me, F_ITEMS] = items
    node_f[me, F_ERRORS] = errors
    node_f[me, F_CUT] = 0.0
    node_f[me, F_GAIN] = 0.0
    node_f[me, F_WORTH] = 0.0
    for c in range(class_freq.size):
        dist[me, c] = class_freq[c]
    return me


def grow(rows, w, order, vals, Xc, D, y, C, att_kind, att_pos, n_values, tested, gain_ratio, multi_val,
         min_objs, n_cases, known_vals, known_start, node_i, node_f, dist, child, counter, table):
    """FormTree(rows) as `tree.Grower._form_tree` does it; returns the node's index (preorder).

    `rows` are global case numbers with weights `w`; `order`/`vals` the node's cases sorted by each
    continuous attribute (node-local positions) and their values. `Xc` (continuous attributes,
    cases) and `D` (discrete attributes, cases; 0 = unknown) hold the training cases; `att_kind`
    (0 continuous, 1 discrete) and `att_pos` (row in Xc or D) describe each attribute.
    `known_vals[known_start[j]:known_start[j + 1]]` are the sorted distinct values of continuous
    attribute j (GreatestValueBelow). The tree goes into `node_i`, `node_f`, `dist`, `child`;
    `counter` = [nodes used, overflow flag].
    """
    if counter[1]:
        return -1
    k = rows.size
    min_objs = np.float64(min_objs)
    yl = np.empty(k, dtype=np.int64)
    acc = np.zeros(C)
    for i in range(k):
        yl[i] = y[rows[i]]
        acc[yl[i]] += w[i]
    class_freq = np.empty(C)
    nonzero = 0
    for c in range(C):
        class_freq[c] = np.float64(np.float32(acc[c]))
        if class_freq[c] != 0:
            nonzero += 1
    cases = np.float64(np.float32(seq_sum(w)))
    best_class = 0
    for c in range(1, C):
        if class_freq[c] > class_freq[best_class]:
            best_class = c
    no_best = class_freq[best_class]
    if nonzero <= 1:
        cases = no_best
    leaf_err = np.float64(np.float32(np.float32(cases) - np.float32(no_best)))
    me = _new_node(node_i, node_f, dist, counter, LEAF, best_class, cases, class_freq, leaf_err)
    if me < 0:
        return -1
    if no_best == cases or cases < 2 * min_objs:
        return me

    n_att = att_kind.size
    gain = np.full(n_att, -EPS)
    info = np.zeros(n_att)
    bar = np.zeros(n_att)
    if order.shape[0] > 0:
        ok, g_, i_, b_ = best_cuts_at_node(vals, order, yl, w, C, cases, min_objs, table)
    for a in range(n_att):
        if att_kind[a] == 0:
            j = att_pos[a]
            if ok[j]:
                gain[a] = g_[j]
                info[a] = i_[j]
                bar[a] = b_[j]
        elif tested[a] == 0:
            V = n_values[a]
            freq = np.zeros((V + 1, C))
            drow = D[att_pos[a]]
            for i in range(k):
                freq[drow[rows[i]], yl[i]] += w[i]
            gain[a], info[a] = _eval_discrete(freq, V, C, cases, min_objs)

    av_gain = np.float32(0.0)
    possible = 0
    for a in range(n_att):
        if gain[a] > -EPS and (multi_val or n_values[a] < 0.3 * n_cases):
            possible += 1
            av_gain = np.float32(av_gain + np.float32(gain[a]))
    av = np.float64(1e6)
    if possible:
        av = np.float64(np.float32(av_gain / np.float32(possible)))
    best_val = np.float64(-EPS)
    best_att = -1
    for a in range(n_att):
        if gain[a] > -EPS:
            val = _worth(info[a], gain[a], av, gain_ratio)
            if val > best_val:
                best_att = a
                best_val = val
    if best_att < 0:
        return me

    # install the test
    if att_kind[best_att] == 1:
        kind = DISCRETE
        forks = n_values[best_att]
    else:
        kind = THRESHOLD
        forks = 2
        j = att_pos[best_att]
        lo = known_start[j]
        hi = known_start[j + 1]
        # searchsorted(seen, bar, "right") − 1: the greatest value <= bar (the last if none)
        left = lo
        right = hi
        while left < right:
            mid = (left + right) // 2
            if known_vals[mid] <= bar[best_att]:
                left = mid + 1
            else:
                right = mid
        pick = left - 1
        if pick < lo:
            pick = hi - 1
        node_f[me, F_CUT] = known_vals[pick]
    node_i[me, I_KIND] = kind
    node_i[me, I_ATTR] = best_att
    node_i[me, I_FORKS] = forks
    node_f[me, F_GAIN] = gain[best_att]
    node_f[me, F_WORTH] = best_val
    br = np.empty(k, dtype=np.int64)
    has_unknown = False
    unknown_w = np.float64(0.0)
    cut = node_f[me, F_CUT]
    for i in range(k):
        if kind == THRESHOLD:
            v = Xc[att_pos[best_att], rows[i]]
            if math.isnan(v):
                br[i] = -1
            elif v <= cut:
                br[i] = 0
            else:
                br[i] = 1
        else:
            code = D[att_pos[best_att], rows[i]]
            br[i] = code - 1 if 1 <= code <= forks else -1
        if br[i] < 0:
            has_unknown = True
            unknown_w += w[i]
    known_cases = np.float32(cases)
    if has_unknown:
        known_cases = np.float32(np.float32(cases) - np.float32(unknown_w))
    tested[best_att] += 1
    errors = np.float32(0.0)
    mask = np.empty(k, dtype=np.bool_)
    for v in range(forks):
        n_in = 0
        in_w = np.float64(0.0)
        for i in range(k):
            if br[i] == v:
                n_in += 1
                in_w += w[i]
        if n_in > 0:
            factor = np.float32(1.0)
            if has_unknown:
                factor = np.float32(np.float32(in_w) / known_cases)
            kc = 0
            for i in range(k):
                mask[i] = br[i] == v or (has_unknown and br[i] < 0)
                if mask[i]:
                    kc += 1
            c_rows = np.empty(kc, dtype=np.int64)
            c_w = np.empty(kc)
            p = 0
            for i in range(k):
                if mask[i]:
                    c_rows[p] = rows[i]
                    if br[i] < 0:
                        c_w[p] = np.float64(np.float32(np.float32(w[i]) * factor))
                    else:
                        c_w[p] = w[i]
                    p += 1
            c_order, c_vals = child_order(order, vals, mask)
            ch = grow(c_rows, c_w, c_order, c_vals, Xc, D, y, C, att_kind, att_pos, n_values, tested, gain_ratio,
                      multi_val, min_objs, n_cases, known_vals, known_start, node_i, node_f, dist, child, counter,
                      table)
        else:
            ch = _new_node(node_i, node_f, dist, counter, LEAF, best_class, 0.0, class_freq, 0.0)
        if ch < 0:
            return -1
        child[me, v] = ch
        errors = np.float32(errors + np.float32(node_f[ch, F_ERRORS]))
    tested[best_att] -= 1
    node_f[me, F_ERRORS] = np.float64(errors)
    if np.float64(errors) >= np.float64(np.float32(np.float32(cases) - np.float32(no_best))) - EPS:
        # collapse: the subtree is no better than a leaf (its nodes are dropped from the table)
        node_i[me, I_KIND] = LEAF
        node_i[me, I_ATTR] = -1
        node_i[me, I_FORKS] = 0
        node_f[me, F_CUT] = 0.0
        node_f[me, F_GAIN] = 0.0
        node_f[me, F_WORTH] = 0.0
        counter[0] = me + 1
    return me


# -- EstimateErrors (prune.c) --------------------------------------------------------------------------
def _branches_of(X, rows, node, kind, attr, cut, vbranch):
    """Branch index of each case at an internal node (prune.branch_of_rows); −1 = unknown value."""
    k = rows.size
    br = np.empty(k, dtype=np.int64)
    a = attr[node]
    max_code = vbranch.shape[1] - 2
    for i in range(k):
        v = X[rows[i], a]
        if math.isnan(v):
            br[i] = -1
        elif kind[node] == THRESHOLD:
            br[i] = 0 if v <= cut[node] else 1
        else:
            code = int(v)
            br[i] = vbranch[node, code] if 1 <= code <= max_code else -1
    return br


def _branch_cases(rows, w, br, v, has_unknown, known_cases):
    """The cases of branch v (those with an unknown value too, weighted by the branch's share)."""
    k = rows.size
    kc = 0
    in_w = np.float64(0.0)
    for i in range(k):
        if br[i] == v:
            in_w += w[i]
        if br[i] == v or (has_unknown and br[i] < 0):
            kc += 1
    factor = np.float32(np.float32(in_w) / known_cases)
    c_rows = np.empty(kc, dtype=np.int64)
    c_w = np.empty(kc)
    p = 0
    for i in range(k):
        if br[i] == v:
            c_rows[p] = rows[i]
            c_w[p] = w[i]
            p += 1
        elif has_unknown and br[i] < 0:
            c_rows[p] = rows[i]
            c_w[p] = np.float64(np.float32(np.float32(w[i]) * factor))
            p += 1
    return factor, c_rows, c_w


def _leaf_stats(rows, w, y, C, leaf):
    """prune.Pruner._leaf_stats: (cases, class weights, best class, leaf errors)."""
    d = np.zeros(C)
    for i in range(rows.size):
        d[y[rows[i]]] += w[i]
    for c in range(C):
        d[c] = np.float64(np.float32(d[c]))
    cases = np.float64(np.float32(seq_sum(w)))
    best = leaf
    for c in range(C):
        if d[c] > d[best]:
            best = c
    leaf_errors = np.float64(np.float32(np.float32(cases) - np.float32(d[best])))
    return cases, d, best, leaf_errors


def _known_cases(w, br):
    known = np.float64(0.0)
    has_unknown = False
    for i in range(w.size):
        if br[i] < 0:
            has_unknown = True
        else:
            known += w[i]
    return has_unknown, np.float32(known)


def evaluate_sets(node, rows, w, X, y, C, cf, coeff, kind, attr, cut, child, n_forks, vbranch, leaf_class):
    """EstimateErrors(T, cases, UpdateTree=false), set at a time (prune.Pruner._evaluate_sets)."""
    if kind[node] == LEAF:
        cases, d, best, leaf_errors = _leaf_stats(rows, w, y, C, leaf_class[node])
        return np.float64(np.float32(np.float32(leaf_errors) + np.float32(add_errs(cases, leaf_errors, cf, coeff))))
    br = _branches_of(X, rows, node, kind, attr, cut, vbranch)
    has_unknown, known_cases = _known_cases(w, br)
    total = np.float32(0.0)
    for v in range(n_forks[node]):
        n_in = 0
        for i in range(rows.size):
            if br[i] == v:
                n_in += 1
        if n_in == 0:
            continue
        factor, c_rows, c_w = _branch_cases(rows, w, br, v, has_unknown, known_cases)
        total = np.float32(total + np.float32(evaluate_sets(child[node, v], c_rows, c_w, X, y, C, cf, coeff, kind, attr,
                                                            cut, child, n_forks, vbranch, leaf_class)))
    return np.float64(total)


def prune_estimate(node, rows, w, X, y, C, cf, coeff, kind, attr, cut, child, n_forks, vbranch, leaf_class,
                   items, dist, errors, gain, worth, origin, scratch, reached, node_val, stats):
    """EstimateErrors(T, cases, UpdateTree=true) as `prune.Pruner.estimate`: prunes the flat tree in
    place (subtree replacement and raising) and returns the node's predicted errors.
    `stats` = [replaced, raised]."""
    cases, d, best, leaf_errors = _leaf_stats(rows, w, y, C, leaf_class[node])
    items[node] = cases
    for c in range(C):
        dist[node, c] = d[c]
    leaf_class[node] = best
    extra = add_errs(cases, leaf_errors, cf, coeff)
    if kind[node] == LEAF:
        errors[node] = np.float64(np.float32(leaf_errors + extra))
        return errors[node]
    br = _branches_of(X, rows, node, kind, attr, cut, vbranch)
    has_unknown, known_cases = _known_cases(w, br)
    tree_errors = np.float32(0.0)
    max_factor = np.float64(0.0)
    max_br = -1
    for v in range(n_forks[node]):
        n_in = 0
        for i in range(rows.size):
            if br[i] == v:
                n_in += 1
        if n_in == 0:
            continue
        factor, c_rows, c_w = _branch_cases(rows, w, br, v, has_unknown, known_cases)
        if np.float64(factor) >= max_factor:
            max_br = v
            max_factor = np.float64(factor)
        e = prune_estimate(child[node, v], c_rows, c_w, X, y, C, cf, coeff, kind, attr, cut, child, n_forks, vbranch,
                           leaf_class, items, dist, errors, gain, worth, origin, scratch, reached, node_val, stats)
        tree_errors = np.float32(tree_errors + np.float32(e))
    tree_total = np.float64(tree_errors)
    leaf_total = np.float64(np.float32(leaf_errors + extra))
    branch_errors = np.inf
    if max_br >= 0:
        big = child[node, max_br]
        branch_errors = route_errors(X, y, w, rows, big, kind, attr, cut, child, vbranch, leaf_class, C, cf, coeff,
                                     scratch, reached, node_val)
        if math.isnan(branch_errors):
            branch_errors = evaluate_sets(big, rows, w, X, y, C, cf, coeff, kind, attr, cut, child, n_forks, vbranch,
                                          leaf_class)
    if leaf_total <= branch_errors + 0.1 and leaf_total <= tree_total + 0.1:
        kind[node] = LEAF
        attr[node] = 0
        cut[node] = 0.0
        n_forks[node] = 0
        gain[node] = 0.0
        worth[node] = 0.0
        errors[node] = leaf_total
        stats[0] += 1
    elif branch_errors <= tree_total + 0.1:
        src = child[node, max_br]
        prune_estimate(src, rows, w, X, y, C, cf, coeff, kind, attr, cut, child, n_forks, vbranch, leaf_class,
                       items, dist, errors, gain, worth, origin, scratch, reached, node_val, stats)
        kind[node] = kind[src]
        attr[node] = attr[src]
        cut[node] = cut[src]
        n_forks[node] = n_forks[src]
        leaf_class[node] = leaf_class[src]
        items[node] = items[src]
        errors[node] = errors[src]
        gain[node] = gain[src]
        worth[node] = worth[src]
        origin[node] = origin[src]
        for c in range(C):
            dist[node, c] = dist[src, c]
        for v in range(child.shape[1]):
            child[node, v] = child[src, v]
        for v in range(vbranch.shape[1]):
            vbranch[node, v] = vbranch[src, v]
        stats[1] += 1
    else:
        errors[node] = tree_total
    return errors[node]


KERNELS = ["_midpoint", "c_log", "nlogn_table", "_nlogn", "_total_info_terms", "_total_info3", "_scan", "best_cuts", "best_cuts_at_node",
           "_add_errs_from_one", "add_errs", "route_errors", "child_order", "classify_rows", "seq_sum",
           "_total_info32", "_eval_discrete", "_worth", "_new_node", "grow", "_branches_of", "_branch_cases",
           "_leaf_stats", "_known_cases", "evaluate_sets", "prune_estimate"]


# the entry points called from Python, as `_aot` builds them ahead of time (return, arguments)
AOT_EXPORTS = {
    "nlogn_table": ("f8[::1]", "i8"),
    "classify_rows": ("f4[:,::1]", "f8[:,::1] i8[::1] i8[::1] f8[::1] i8[:,::1] i8[::1] i8[:,::1] f8[::1] "
                                    "f8[:,::1] i8[::1] i8"),
    "grow": ("i8", "i8[::1] f8[::1] i8[:,::1] f8[:,::1] f8[:,::1] i8[:,::1] i8[::1] i8 i8[::1] i8[::1] i8[::1] "
                   "i8[::1] b1 b1 f8 f8 f8[::1] i8[::1] i8[:,::1] f8[:,::1] f8[:,::1] i8[:,::1] i8[::1] f8[::1]"),
    "prune_estimate": ("f8", "i8 i8[::1] f8[::1] f8[:,::1] i8[::1] i8 f8 f8 i8[::1] i8[::1] f8[::1] i8[:,::1] "
                             "i8[::1] i8[:,::1] i8[::1] f8[::1] f8[:,::1] f8[::1] f8[::1] f8[::1] i8[::1] "
                             "f8[:,::1] i8[::1] f4[::1] i8[::1]"),
    "best_cuts_at_node": (["b1[::1]", "f8[::1]", "f8[::1]", "f8[::1]"],
                          "f8[:,::1] i8[:,::1] i8[::1] f8[::1] i8 f8 f8 f8[::1]"),
    "child_order": (["i8[:,::1]", "f8[:,::1]"], "i8[:,::1] f8[:,::1] b1[::1]"),
}
# called from Python but only by the reference pruner (tests): numba's JIT when compiled
JIT_ENTRY_POINTS = ["route_errors"]


def use_compiled(work: float) -> bool:
    """Compile (or load from the cache) the kernels when `work` (cases x attributes) is worth it."""
    return _jit.wanted(globals(), work, COMPILE_ABOVE)


# cases x attributes above which compiling pays (plain Python grows a 150 x 4 tree in ~20 ms and a
# 2,000 x 8 one in ~1 s; numba's start-up costs ~0.5 s of CPU)
COMPILE_ABOVE = 5_000
