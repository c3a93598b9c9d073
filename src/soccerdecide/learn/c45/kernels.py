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
def best_cuts(sv, sy, sw, n_classes, items, min_objs):
    """EvalContinuousAtt for each row of the (attributes, cases) arrays sorted by value, NaN last.

    Returns (valid, gain, info, bar) per attribute.
    """
    b, k = sv.shape
    C = n_classes
    valid = np.zeros(b, dtype=np.bool_)
    gain_out = np.full(b, -EPS)
    info_out = np.zeros(b)
    bar_out = np.zeros(b)
    low_counts = np.zeros(C)
    tot = np.zeros(C)
    cand_pos = np.empty(k, dtype=np.int64)
    cand_gain = np.empty(k, dtype=np.float32)
    cand_info = np.empty(k, dtype=np.float32)
    items32 = np.float32(items)
    for a in range(b):
        kk = 0
        known = 0.0
        for c in range(C):
            tot[c] = 0.0
            low_counts[c] = 0.0
        for i in range(k):
            if math.isnan(sv[a, i]):
                break
            kk += 1
            known += sw[a, i]
            tot[sy[a, i]] += sw[a, i]
        known32 = np.float32(known)
        if known32 < 2 * min_objs:
            continue
        known = np.float64(known32)
        unknown_rate = np.float64(np.float32(1.0 - np.float32(known32 / items32)))
        ti = _xlog2x(known)
        for c in range(C):
            ti -= _xlog2x(tot[c])
        base_info = np.float64(np.float32(ti / known))
        min_split = np.float64(np.float32(0.10 * known / C))
        if min_split <= min_objs:
            min_split = np.float64(min_objs)
        elif min_split > 25:
            min_split = 25.0
        upper = np.float64(known32 - np.float32(min_split))
        unknown_w = items - known
        low = 0.0
        tries = 0
        for i in range(kk - 1):
            c = sy[a, i]
            wt = sw[a, i]
            low += wt
            low_counts[c] += wt
            if low < min_split:
                continue
            if low > upper:
                break
            if sv[a, i] < sv[a, i + 1] - 1e-5:
                high = known - low
                if low >= min_objs and high >= min_objs:
                    this_info = _xlog2x(low) + _xlog2x(high)
                    for cc in range(C):
                        this_info -= _xlog2x(low_counts[cc]) + _xlog2x(tot[cc] - low_counts[cc])
                    g = np.float32((1.0 - unknown_rate) * (base_info - this_info / known))
                else:
                    g = np.float32(-EPS)
                si = _xlog2x(unknown_w + low + high) - _xlog2x(unknown_w) - _xlog2x(low) - _xlog2x(high)
                cand_pos[tries] = i
                cand_gain[tries] = g
                cand_info[tries] = np.float32(si / items)
                tries += 1
        if tries == 0:
            continue
        cost = np.float32(math.log2(np.float32(tries)) / items)
        best_val = np.float32(0.0)
        best = -1
        for t in range(tries):
            val = np.float32(cand_gain[t] - cost)
            if val > best_val:
                best_val = val
                best = t
        if best < 0:
            continue
        i = cand_pos[best]
        valid[a] = True
        gain_out[a] = np.float64(best_val)
        info_out[a] = np.float64(cand_info[best])
        bar_out[a] = _midpoint(sv[a, i], sv[a, i + 1])
    return valid, gain_out, info_out, bar_out


@njit(cache=True)
def add_errs(n, e, cf, coeff):
    """AddErrs(N, e) of R8 stats.c (see prune.add_errs)."""
    if n <= 0:
        return 0.0
    if e < 1e-6:
        return np.float64(np.float32(n * (1 - math.exp(math.log(cf) / n))))
    if e < 0.9999:
        val0 = np.float64(np.float32(n * (1 - math.exp(math.log(cf) / n))))
        return np.float64(np.float32(val0 + e * (add_errs(n, 1.0, cf, coeff) - val0)))
    if e + 0.5 >= n:
        return np.float64(np.float32(0.67 * (n - e)))
    pr = np.float64(np.float32((e + 0.5 + coeff / 2 + math.sqrt(coeff * ((e + 0.5) * (1 - (e + 0.5) / n) + coeff / 4)))
                               / (n + coeff)))
    return np.float64(np.float32(n * pr - e))


@njit(cache=True)
def route_errors(X, y, w, rows, start, kind, attr, cut, children, vbranch, leaf_class, n_classes, cf, coeff,
                 scratch, touched_flag):
    """EstimateErrors(start, cases, UpdateTree=false) when no case meets an unknown value on its way.

    Each case follows its branch to a leaf; per reached leaf the class weights give
    LeafErrors + AddErrs. Returns NaN if some case meets an unknown value (the caller then uses the
    set-at-a-time Python version, which splits such cases by the known cases' weights).
    `scratch` (nodes, classes) and `touched_flag` (nodes) must be zero and are left zero.
    """
    n = rows.size
    touched = np.empty(n, dtype=np.int64)
    n_touched = 0
    max_code = vbranch.shape[1] - 2
    failed = False
    for r in range(n):
        i = rows[r]
        node = start
        while kind[node] != 0:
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
        if touched_flag[node] == 0:
            touched_flag[node] = 1
            touched[n_touched] = node
            n_touched += 1
        scratch[node, y[i]] += w[r]
    total = 0.0
    for t in range(n_touched):
        node = touched[t]
        cases = 0.0
        for c in range(n_classes):
            cases += scratch[node, c]
        best = leaf_class[node]
        for c in range(n_classes):
            if scratch[node, c] > scratch[node, best]:
                best = c
        e = cases - scratch[node, best]
        total += e + add_errs(cases, e, cf, coeff)
        for c in range(n_classes):
            scratch[node, c] = 0.0
        touched_flag[node] = 0
    if failed:
        return np.nan
    return np.float64(np.float32(total))


@njit(cache=True)
def gather_sorted(Xc, rows, order, yl, w, start, stop):
    """Values, classes and weights of attributes start..stop−1 in each attribute's sorted order."""
    b = stop - start
    k = order.shape[1]
    sv = np.empty((b, k))
    sy = np.empty((b, k), dtype=np.int64)
    sw = np.empty((b, k))
    for a in range(b):
        for i in range(k):
            j = order[start + a, i]
            sv[a, i] = Xc[start + a, rows[j]]
            sy[a, i] = yl[j]
            sw[a, i] = w[j]
    return sv, sy, sw


@njit(cache=True)
def child_order(order, mask):
    """The child's sorted orders: the parent's orders filtered by `mask`, renumbered to child positions."""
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
    for a in range(f):
        p = 0
        for i in range(k):
            j = order[a, i]
            if mask[j]:
                out[a, p] = new_index[j]
                p += 1
    return out
