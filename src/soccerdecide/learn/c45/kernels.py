"""Compiled inner loops (numba): the continuous-cut scan and routing cases during pruning.

Why numba: a profile of the numpy version on the 20,000-row benchmark set spent most of its time
in per-node numpy call overhead (thousands of small nodes, about 25 numpy calls per attribute per
node); the 256,000-row tree has tens of thousands of nodes, so numpy alone could not reach the
20 s target. These loops follow R8's contin.c and prune.c statement by statement, with the same
float32 rounding points as `split.py` (which keeps the readable numpy reference version).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

EPS = 1e-3
LOG2 = 0.69314718055994530942


@njit(cache=True)
def _xlog2x(x: float) -> float:
    return x * math.log2(x) if x > 0 else 0.0


@njit(cache=True)
def _midpoint(a: float, b: float) -> float:
    fa = np.float32(a)
    fb = np.float32(b)
    if np.float64(fa) == a and np.float64(fb) == b:
        return np.float64(np.float32((fa + fb) / np.float32(2.0)))
    return (a + b) / 2.0


@njit(cache=True)
def c_log(x):
    """R8's Log(x) macro: log((float)x)/Log2 in double, 0 for x <= 0."""
    if x <= 0:
        return 0.0
    return math.log(np.float64(np.float32(x))) / LOG2


@njit(cache=True)
def _total_info_terms(counts, terms, C):
    """TotalInfo() over float counts whose N·Log(N) terms (double) are cached in `terms`."""
    s = np.float32(0.0)
    tot = np.float32(0.0)
    for c in range(C):
        s = np.float32(np.float64(s) + terms[c])
        tot = np.float32(tot + counts[c])
    return np.float32(np.float64(tot) * c_log(tot) - np.float64(s))


@njit(cache=True)
def _total_info3(a, b, c):
    """TotalInfo() of three float values (the unknown / low / high split of a cut)."""
    s = np.float32(0.0)
    s = np.float32(np.float64(s) + np.float64(a) * c_log(a))
    s = np.float32(np.float64(s) + np.float64(b) * c_log(b))
    s = np.float32(np.float64(s) + np.float64(c) * c_log(c))
    tot = np.float32(np.float32(a + b) + c)
    return np.float32(np.float64(tot) * c_log(tot) - np.float64(s))


@njit(cache=True)
def _scan(sv, sy, sw, k, C, items, min_objs, freq1, freq2, terms1, terms2, cand_pos, cand_gain, cand_info):
    """EvalContinuousAtt for one attribute: (valid, penalised gain, split info, Bar).

    Follows contin.c/info.c in C float (float32) arithmetic, operation by operation, so that
    near-ties between cuts and between attributes are decided as the C program decides them. The
    n·Log(n) terms of the two class distributions are cached per class: moving one case past the
    cut changes one class's term on each side.
    """
    items32 = np.float32(items)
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
        terms2[c] = np.float64(freq2[c]) * c_log(freq2[c])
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
        t1 = np.float64(freq1[c]) * c_log(freq1[c])
        t2 = np.float64(freq2[c]) * c_log(freq2[c])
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
                this_info = np.float64(low) * c_log(low) - sum1 + rest * c_log(rest) - sum2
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
                    terms1[cc] = np.float64(freq1[cc]) * c_log(freq1[cc])
                    terms2[cc] = np.float64(freq2[cc]) * c_log(freq2[cc])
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


@njit(cache=True)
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
    for a in range(b):
        ok, g, inf, bar = _scan(sv[a], sy[a], sw[a], k, C, items, min_objs, freq1, freq2, terms1, terms2,
                                cand_pos, cand_gain, cand_info)
        valid[a], gain_out[a], info_out[a], bar_out[a] = ok, g, inf, bar
    return valid, gain_out, info_out, bar_out


@njit(cache=True)
def best_cuts_at_node(vals, order, yl, w, n_classes, items, min_objs):
    """`best_cuts` for all continuous attributes of a node: `vals` are the sorted values, `order` the
    node-local case positions in that order; classes and weights are gathered on the fly."""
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
                                cand_pos, cand_gain, cand_info)
        valid[a], gain_out[a], info_out[a], bar_out[a] = ok, g, inf, bar
    return valid, gain_out, info_out, bar_out


@njit(cache=True)
def _add_errs_from_one(n, e, coeff):
    """AddErrs for e >= 0.9999 (the 0.67 rule and the Wilson-type bound)."""
    if e + 0.5 >= n:
        return np.float32(0.67 * np.float64(np.float32(np.float32(n) - np.float32(e))))
    pr = np.float32((e + 0.5 + coeff / 2 + math.sqrt(coeff * ((e + 0.5) * (1 - (e + 0.5) / n) + coeff / 4)))
                    / (n + coeff))
    return np.float32(np.float32(np.float32(n) * pr) - np.float32(e))


@njit(cache=True)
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


@njit(cache=True)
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


@njit(cache=True)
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


@njit(cache=True)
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
