"""Compiled kernels: weight learning (single winner, weighted vote) and batch / single-row decisions.

A profile of the 256,000-row benchmark showed the numpy version of one rule visit spending ~7 ms
in a dozen whole-array passes (gathers of the per-class best values, max/argmax/tie counts,
masked updates) over the patterns the rule fires on; three passes over 600 rules then cost about
12 s, above the 10 s target for the whole fit. These kernels do the same work in one loop per
visit; the weighted-vote visit (exact class sums, O(Q m)) went from 52 s to 17 s for the three
passes. Batch prediction (numpy: ~0.9 M rows/s of CPU time with ~150 rules, below the 1 M
target) and the single-row decision use one compiled loop as well. They are exact transcriptions
of the numpy code in `weights.py` (which stays the reference, used when no compiled code can be
had or with `use_numba=False`); tests check both give identical weights and decisions.

The functions are plain Python in numba's subset, compiled as `learn/_jit.py` describes: the entry
points in `AOT_EXPORTS` come from an ahead-of-time built extension module (`learn/_aot.py`), so a
fit or a decision engine loads them in milliseconds without importing numba (issue 22: numba's
import and its disk cache cost a fresh process ~0.8 s of CPU, a fifth of the 256,000-row fit);
numba's JIT is the fallback. The one parallel kernel (`decide_rows_parallel`, big batches) is
numba's JIT with `parallel=True` (ahead-of-time code has no threads). Callers look kernels up on
the module at call time (`_kernels.NAME`) after `available()`.
"""

from __future__ import annotations

import types

import numpy as np

from soccerdecide.learn import _jit

prange = range  # numba.prange in the parallel kernel (`parallel_kernel`)


def _compat(mu, cond, j, p):  # pragma: no cover
    """Compatibility of rule j with pattern p: float32 product of its conditions, left to right."""
    u = mu[cond[j, 0], p]
    for k in range(1, cond.shape[1]):
        u = u * mu[cond[j, k], p]
    return u


def _refresh(a1, p, g1, gc, gtie):  # pragma: no cover
    """Overall best class value of pattern p, its class (first on ties) and whether classes tie."""
    best = a1[0, p]
    bc = 0
    tie = False
    for c in range(1, a1.shape[0]):
        v = a1[c, p]
        if v > best:
            best = v
            bc = c
            tie = False
        elif v == best:
            tie = True
    g1[p] = best
    gc[p] = bc
    gtie[p] = tie


def _rule_row(mu, cond, i, out):  # pragma: no cover
    """Compatibilities of rule i with every pattern (float32, same product order as `_compat`)."""
    c0 = cond[i, 0]
    for p in range(mu.shape[1]):
        out[p] = mu[c0, p]
    for k in range(1, cond.shape[1]):
        ck = cond[i, k]
        for p in range(mu.shape[1]):
            out[p] = out[p] * mu[ck, p]
    return mu.shape[1]


def rule_fire(mu, cond, i, lead, nz_start, nz_idx, fire_idx, fire_u):  # pragma: no cover
    """The patterns rule i fires on (compatibility > 0), ascending, and its compatibility there
    (float32, the product order of `_compat`); returns how many. Only the patterns where the
    rule's condition `lead` (its rarest set) is non-zero are looked at: `nz_idx[nz_start[r]:
    nz_start[r + 1]]` are the patterns where membership row r is > 0. A pattern outside that list
    has a zero factor, so a zero product: skipping it changes nothing."""
    r = cond[i, lead]
    n = 0
    for q in range(nz_start[r], nz_start[r + 1]):
        p = nz_idx[q]
        u = mu[cond[i, 0], p]
        for k in range(1, cond.shape[1]):
            u = u * mu[cond[i, k], p]
        if u > 0:
            fire_idx[n] = p
            fire_u[n] = u
            n += 1
    return n


def sw_critical(y, a1, r1, a2, g1, gc, gtie, i, h, fire_idx, fire_u, n_fire, out_idx, out_score, out_own,
                out_u):  # pragma: no cover
    """Critical patterns of rule i (class h) under single winner; returns how many were written.

    `fire_idx[:n_fire]`, `fire_u[:n_fire]`: where rule i fires and its compatibility (`rule_fire`).
    The competitor of pattern p is the best rule other than i: the overall best (g1, gc, gtie)
    unless rule i is its class's best at p, then class h counts with its second best a2.
    """
    k = 0
    M = a1.shape[0]
    for q in range(n_fire):
        p = fire_idx[q]
        u32 = fire_u[q]
        if r1[h, p] == i:
            best = -1.0
            bc = -1
            tie = False
            for c in range(M):
                v = a2[c, p] if c == h else a1[c, p]
                if v > best:
                    best = v
                    bc = c
                    tie = False
                elif v == best:
                    tie = True
        else:
            best = g1[p]
            bc = gc[p]
            tie = gtie[p]
        correct0 = best > 0.0 and not tie and bc == y[p]
        own = y[p] == h
        if correct0 != own:
            u = np.float64(u32)
            out_idx[k] = p
            out_score[k] = max(best, 0.0) / u
            out_own[k] = own
            out_u[k] = u
            k += 1
    return k


def sw_update(i, h, old, new, a1, r1, a2, g1, gc, gtie, hard_out, fire_idx, fire_u, n_fire):  # pragma: no cover
    """Update the per-class best/second best of class h after w_i: old -> new; returns the number
    of patterns written to hard_out (whose best or second best must be recomputed). `fire_idx`,
    `fire_u` hold where rule i fires (`rule_fire`, the same visit)."""
    nh = 0
    for q in range(n_fire):
        p = fire_idx[q]
        u = np.float64(fire_u[q])
        v = new * u
        ov = old * u
        if r1[h, p] == i:
            if v >= a2[h, p]:
                a1[h, p] = v
                _refresh(a1, p, g1, gc, gtie)
            else:
                hard_out[nh] = p
                nh += 1
        elif v > a1[h, p]:
            a2[h, p] = a1[h, p]
            a1[h, p] = v
            r1[h, p] = i
            _refresh(a1, p, g1, gc, gtie)
        elif v > a2[h, p]:
            a2[h, p] = v
        elif ov == a2[h, p] and v < ov:
            hard_out[nh] = p
            nh += 1
    return nh


def sw_top2(mu, cond, active, w, cols, a1, r1, a2, g1, gc, gtie, h):  # pragma: no cover
    """Best firing strength, its rule (first on ties) and second best among the rules `active`
    (class h, weight > 0, ascending) at the patterns cols, written to a1/r1/a2[h]; refreshes
    g1/gc/gtie. Rules at weight 0 only add strengths of 0, which change no value (all strengths
    are >= 0), so skipping them gives the values of the numpy `_top2`. Rules are the outer loop so
    that each rule's membership rows are read in order."""
    nb = cols.shape[0]
    best = np.full(nb, -1.0)
    second = np.full(nb, -1.0)
    r = np.full(nb, active[0] if active.shape[0] else -1, dtype=np.int64)
    for q in range(active.shape[0]):
        j = active[q]
        wj = w[j]
        for t in range(nb):
            s = np.float64(_compat(mu, cond, j, cols[t])) * wj
            if s > best[t]:
                second[t] = best[t]
                best[t] = s
                r[t] = j
            elif s > second[t]:
                second[t] = s
    for t in range(nb):
        p = cols[t]
        a1[h, p] = max(best[t], 0.0)
        r1[h, p] = r[t]
        a2[h, p] = max(second[t], 0.0)
        _refresh(a1, p, g1, gc, gtie)
    return nb


def firing_lists(mu, cond, lead, nz_start, nz_idx, classes, n_classes):  # pragma: no cover
    """Every rule's firing list (`rule_fire`) once, rule-major, and the same entries pattern-major
    per class: (fire_start (R+1), fire_idx, fire_u, pat_start (M*m+1), pat_rule, pat_u).

    Rule i fires at `fire_idx[fire_start[i]:fire_start[i + 1]]` (ascending) with compatibilities
    `fire_u` there. The rules of class c that fire at pattern p are `pat_rule[pat_start[c*m + p]:
    pat_start[c*m + p + 1]]` (ascending, the order every other kernel visits rules in) with their
    compatibilities `pat_u`. Weights are not part of it: a weight change keeps both lists valid."""
    R = cond.shape[0]
    m = mu.shape[1]
    fire_start = np.zeros(R + 1, dtype=np.int64)
    total = 0
    for i in range(R):
        fire_start[i] = total
        r = cond[i, lead[i]]
        total += nz_start[r + 1] - nz_start[r]
    fire_idx = np.empty(total, dtype=np.int64)
    fire_u = np.empty(total, dtype=np.float32)
    n = 0
    for i in range(R):
        start = n
        n += rule_fire(mu, cond, i, lead[i], nz_start, nz_idx, fire_idx[start:], fire_u[start:])
        fire_start[i] = start
    fire_start[R] = n
    pat_start = np.zeros(n_classes * m + 1, dtype=np.int64)
    for i in range(R):
        base = classes[i] * m
        for q in range(fire_start[i], fire_start[i + 1]):
            pat_start[base + fire_idx[q] + 1] += 1
    for k in range(n_classes * m):
        pat_start[k + 1] += pat_start[k]
    fill = pat_start[:-1].copy()
    pat_rule = np.empty(n, dtype=np.int64)
    pat_u = np.empty(n, dtype=np.float32)
    for i in range(R):  # rules ascending, so each pattern's rules come out ascending
        base = classes[i] * m
        for q in range(fire_start[i], fire_start[i + 1]):
            k = base + fire_idx[q]
            pat_rule[fill[k]] = i
            pat_u[fill[k]] = fire_u[q]
            fill[k] += 1
    return fire_start, fire_idx[:n].copy(), fire_u[:n].copy(), pat_start, pat_rule, pat_u


def sw_top2_lists(pat_start, pat_rule, pat_u, w, first_active, cols, a1, r1, a2, g1, gc, gtie, h):  # pragma: no cover
    """`sw_top2` (the reference, every rule-pattern pair) at the patterns `cols` from the pattern-major firing lists (`firing_lists`): at each
    pattern only the rules of class h that fire there, ascending, skipping those at weight 0.

    The results are `sw_top2`'s: a rule that does not fire has strength 0, and best and second best
    start below 0 and end as max(., 0), so leaving such rules out changes neither; the rule of a
    pattern no active rule fires on is the first active rule (`first_active`) in both."""
    m = a1.shape[1]
    for t in range(cols.shape[0]):
        p = cols[t]
        best = -1.0
        second = -1.0
        r = first_active
        k = h * m + p
        for q in range(pat_start[k], pat_start[k + 1]):
            j = pat_rule[q]
            wj = w[j]
            if wj == 0.0:
                continue
            s = np.float64(pat_u[q]) * wj
            if s > best:
                second = best
                best = s
                r = j
            elif s > second:
                second = s
        a1[h, p] = max(best, 0.0)
        r1[h, p] = r
        a2[h, p] = max(second, 0.0)
        _refresh(a1, p, g1, gc, gtie)
    return cols.shape[0]


def best_threshold_counts(scores, own, eps_rel):  # pragma: no cover
    """`weights.best_threshold` without pattern weights, as one compiled sweep: (weight, count).

    `own[k]`: critical pattern k is of the rule's class (its score is a "pos" score, else "neg").
    Candidates are 0, the midpoints of consecutive distinct scores and max + eps, in ascending
    order (scores are >= 0); a candidate's count is the own-class scores below it plus the others'
    above it; the first best wins (the smallest weight), exactly as the numpy version."""
    n = scores.shape[0]
    n_pos = 0
    for k in range(n):
        if own[k]:
            n_pos += 1
    pos = np.empty(n_pos)
    neg = np.empty(n - n_pos)
    a = 0
    b = 0
    for k in range(n):
        if own[k]:
            pos[a] = scores[k]
            a += 1
        else:
            neg[b] = scores[k]
            b += 1
    pos.sort()
    neg.sort()
    allv = np.empty(n)  # the distinct scores, ascending: the two sorted lists merged
    u = 0
    a = 0
    b = 0
    while a < n_pos or b < n - n_pos:
        if b >= n - n_pos or (a < n_pos and pos[a] <= neg[b]):
            v = pos[a]
            a += 1
        else:
            v = neg[b]
            b += 1
        if u == 0 or v != allv[u - 1]:
            allv[u] = v
            u += 1
    if u == 0:
        return 0.0, 0
    s_max = allv[u - 1]
    top = s_max * (1.0 + eps_rel) if s_max > 0 else 1.0
    n_neg = n - n_pos
    best_gain = -1
    best_cand = 0.0
    lo = 0  # own-class scores < candidate
    hi = 0  # other-class scores <= candidate
    for c in range(u + 1):
        if c == 0:
            cand = 0.0
        elif c == u:
            cand = top
        else:
            cand = (allv[c - 1] + allv[c]) / 2.0
        while lo < n_pos and pos[lo] < cand:
            lo += 1
        while hi < n_neg and neg[hi] <= cand:
            hi += 1
        gain = lo + (n_neg - hi)
        if gain > best_gain:
            best_gain = gain
            best_cand = cand
    return best_cand, best_gain


def empty_buffers(m: int) -> tuple[np.ndarray, ...]:
    """(indices, scores, own-class flags, compatibilities, a compatibility row, firing patterns, their
    compatibilities) for m patterns."""
    return (np.empty(m, np.int64), np.empty(m, np.float64), np.empty(m, np.bool_), np.empty(m, np.float64),
            np.empty(m, np.float32), np.empty(m, np.int64), np.empty(m, np.float32))


def nonzero_lists(mu):  # pragma: no cover
    """Per membership row r, the patterns where it is > 0: `idx[start[r]:start[r + 1]]` (ascending)."""
    U, m = mu.shape
    start = np.zeros(U + 1, dtype=np.int64)
    for r in range(U):
        n = 0
        for p in range(m):
            if mu[r, p] > 0:
                n += 1
        start[r + 1] = start[r] + n
    idx = np.empty(start[U], dtype=np.int32)
    for r in range(U):
        n = start[r]
        for p in range(m):
            if mu[r, p] > 0:
                idx[n] = p
                n += 1
    return start, idx


def _decide_row(X, p, attrs, pos, lo, inv, peak, slope, cond, w, starts, ends, present, n_classes,
                weighted, mu, vals, zs):  # pragma: no cover
    """Decision for row p of X, with the same arithmetic as `CompiledRules.decide` (numpy)."""
    for a in range(attrs.shape[0]):
        z = (X[p, attrs[a]] - lo[a]) * inv[a]
        if z < 0.0:
            z = 0.0
        elif z > 1.0:
            z = 1.0
        zs[a] = np.float32(z)
    for k in range(pos.shape[0]):
        t = zs[pos[k]] - peak[k]
        t = abs(t) * slope[k]
        t = np.float32(1.0) - t
        mu[k] = t if t > np.float32(0.0) else np.float32(0.0)
    mu[pos.shape[0]] = np.float32(1.0)
    for c in range(n_classes):
        vals[c] = 0.0
    for g in range(present.shape[0]):
        acc = 0.0
        for j in range(starts[g], ends[g]):
            u = mu[cond[j, 0]]
            for q in range(1, cond.shape[1]):
                u = u * mu[cond[j, q]]
            s = np.float64(u) * w[j]
            if weighted:
                acc += s
            elif s > acc:
                acc = s
        vals[present[g]] = acc
    best = vals[0]
    bc = 0
    tie = False
    for c in range(1, n_classes):
        v = vals[c]
        if v > best:
            best = v
            bc = c
            tie = False
        elif v == best:
            tie = True
    if best <= 0.0 or tie:
        return -1
    return bc


def decide_rows(X, attrs, pos, lo, inv, peak, slope, cond, w, starts, ends, present, n_classes,
                weighted, out):  # pragma: no cover
    """Class code (-1 = reject) of every row of X (m, n) float64."""
    mu = np.empty(pos.shape[0] + 1, np.float32)
    vals = np.empty(n_classes, np.float64)
    zs = np.empty(attrs.shape[0], np.float32)
    for p in range(X.shape[0]):
        out[p] = _decide_row(X, p, attrs, pos, lo, inv, peak, slope, cond, w, starts, ends, present,
                             n_classes, weighted, mu, vals, zs)
    return X.shape[0]


def decide_rows_parallel(X, attrs, pos, lo, inv, peak, slope, cond, w, starts, ends, present, n_classes,
                         weighted, out):  # pragma: no cover
    """`decide_rows` over blocks of 2048 rows on all cores (rows are independent: same result)."""
    n_blocks = (X.shape[0] + 2047) // 2048
    for blk in prange(n_blocks):
        mu = np.empty(pos.shape[0] + 1, np.float32)
        vals = np.empty(n_classes, np.float64)
        zs = np.empty(attrs.shape[0], np.float32)
        for p in range(blk * 2048, min(X.shape[0], (blk + 1) * 2048)):
            out[p] = _decide_row(X, p, attrs, pos, lo, inv, peak, slope, cond, w, starts, ends, present,
                                 n_classes, weighted, mu, vals, zs)


def _firing(urow, P):  # pragma: no cover
    """Indices of the patterns where urow > 0, written to P; returns how many."""
    n = 0
    for p in range(urow.shape[0]):
        if urow[p] > 0:
            P[n] = p
            n += 1
    return n


def _class_sum_at(mu, cond, active, skip, w, P, n, out):  # pragma: no cover
    """Sum of w_j * mu_j over the rules `active` (ascending, weight != 0) except `skip`, added one
    rule after another at the patterns P[:n] (rules with weight 0 would add exactly +0.0, so the
    sums equal the numpy `_class_sum` over all of the class's rules)."""
    for t in range(n):
        out[t] = 0.0
    for q in range(active.shape[0]):
        j = active[q]
        if j == skip:
            continue
        wj = w[j]
        for t in range(n):
            out[t] += np.float64(_compat(mu, cond, j, P[t])) * wj


def wv_critical(mu, cond, i, y, S, w, active, h, out_idx, out_score, out_own, out_u, urow, P, own):  # pragma: no cover
    """Critical patterns of rule i (class h) under weighted vote (as the numpy code); returns the
    count, and leaves rule i's firing patterns in P[:n] (n = return value of `_firing`)."""
    _rule_row(mu, cond, i, urow)
    n = _firing(urow, P)
    if w[i] != 0.0:
        _class_sum_at(mu, cond, active, i, w, P, n, own)
    else:
        for t in range(n):
            own[t] = S[P[t], h]
    M = S.shape[1]
    k = 0
    for t in range(n):
        p = P[t]
        best = -1.0
        bc = -1
        tie = False
        other = -np.inf
        for c in range(M):
            v = own[t] if c == h else S[p, c]
            if c != h and v > other:
                other = v
            if v > best:
                best = v
                bc = c
                tie = False
            elif v == best:
                tie = True
        correct0 = best > 0.0 and not tie and bc == y[p]
        is_own = y[p] == h
        if correct0 != is_own:
            u = np.float64(urow[p])
            num = max(other, 0.0) - own[t]
            out_idx[k] = p
            out_score[k] = max(num, 0.0) / u
            out_own[k] = is_own
            out_u[k] = u
            k += 1
    return k


def wv_update(mu, cond, i, h, S, w, active, urow, P, buf):  # pragma: no cover
    """Recompute the class-h sums at rule i's firing patterns after its weight changed."""
    n = _firing(urow, P)
    _class_sum_at(mu, cond, active, -1, w, P, n, buf)
    for t in range(n):
        S[P[t], h] = buf[t]
    return n


def sw_pass(y, a1, r1, a2, g1, gc, gtie, w, classes, span_start, span_end, fire_start, fire_idx, fire_u,
            pat_start, pat_rule, pat_u, eps_rel, out_idx, out_score, out_own, out_u, hard):  # pragma: no cover
    """One pass of single-winner weight learning without pattern weights: every rule visited in
    order, as `WeightLearner.visit` does it (`sw_critical`, `best_threshold_counts`, `sw_update`,
    then `sw_top2_lists` at the patterns whose best or second best must be recomputed, from the
    class's first rule at a non-zero weight); returns how many weights changed.

    Rule i's class is classes[i], its class's rules are span_start[h]..span_end[h]-1; the firing
    lists are `firing_lists`'. One compiled call per pass instead of four Python calls per rule."""
    changed = 0
    for i in range(w.shape[0]):
        h = classes[i]
        lo = fire_start[i]
        hi = fire_start[i + 1]
        k = sw_critical(y, a1, r1, a2, g1, gc, gtie, i, h, fire_idx[lo:hi], fire_u[lo:hi], hi - lo, out_idx,
                        out_score, out_own, out_u)
        new = 0.0
        if k > 0:
            new, _ = best_threshold_counts(out_score[:k], out_own[:k], eps_rel)
        old = w[i]
        if new == old:
            continue
        w[i] = new
        changed += 1
        nh = sw_update(i, h, old, new, a1, r1, a2, g1, gc, gtie, hard, fire_idx[lo:hi], fire_u[lo:hi], hi - lo)
        if nh > 0:
            first = -1
            for j in range(span_start[h], span_end[h]):
                if w[j] != 0.0:
                    first = j
                    break
            sw_top2_lists(pat_start, pat_rule, pat_u, w, first, hard[:nh], a1, r1, a2, g1, gc, gtie, h)
    return changed


def memberships_rows(X, attrs, pos, lo, inv, peak, slope, mu):  # pragma: no cover
    """Memberships (U+1, m) float32 of the raw rows X (m, n) in the used conditions, written to mu
    (the last row is 1): `CompiledRules.memberships`' arithmetic (float64 normalisation clipped to
    [0, 1], then float32 triangles), without its temporary arrays. Returns m."""
    m = X.shape[0]
    n_attrs = attrs.shape[0]
    Z = np.empty((n_attrs, m), np.float32)
    for p in range(m):
        for a in range(n_attrs):
            z = (X[p, attrs[a]] - lo[a]) * inv[a]
            if z < 0.0:
                z = 0.0
            elif z > 1.0:
                z = 1.0
            Z[a, p] = np.float32(z)
    U = pos.shape[0]
    for k in range(U):
        r = pos[k]
        b = peak[k]
        sl = slope[k]
        for p in range(m):
            t = abs(Z[r, p] - b) * sl
            t = np.float32(1.0) - t
            mu[k, p] = t if t > np.float32(0.0) else np.float32(0.0)
    for p in range(m):
        mu[U, p] = np.float32(1.0)
    return m


def triangles(Z, peaks, inv_w, out):  # pragma: no cover
    """`partitions.membership_tensor` of normalised rows Z (m, n) float64 as (m, n*14), written to
    out: the same float64 operations (|z - peak| * (1/halfwidth), 1 - that, at least 0) in one pass
    instead of five whole-array numpy passes. Returns m."""
    S = peaks.shape[0]
    for p in range(Z.shape[0]):
        for i in range(Z.shape[1]):
            z = Z[p, i]
            for s in range(S):
                t = abs(z - peaks[s]) * inv_w[s]
                t = 1.0 - t
                out[p, i * S + s] = t if t > 0.0 else 0.0
    return Z.shape[0]


KERNELS = ["_compat", "_refresh", "_rule_row", "rule_fire", "sw_critical", "sw_update", "sw_top2", "firing_lists",
           "sw_top2_lists", "best_threshold_counts", "nonzero_lists", "_decide_row", "decide_rows", "_firing",
           "_class_sum_at", "wv_critical", "wv_update", "sw_pass", "memberships_rows",
           "triangles"]

_MU, _I8, _F8, _F4, _B1 = "f4[:,::1]", "i8[::1]", "f8[::1]", "f4[::1]", "b1[::1]"
_SW_STATE = "f8[:,::1] i8[:,::1] f8[:,::1] f8[::1] i8[::1] b1[::1]"  # a1 r1 a2 g1 gc gtie
_RULES = "i8[::1] i8[::1] f8[::1] f8[::1] f4[::1] f4[::1] i8[:,::1] f8[::1] i8[::1] i8[::1] i8[::1] i8 b1"

# the entry points called from Python, as `_aot` builds them ahead of time (return, arguments)
AOT_EXPORTS = {
    "_rule_row": ("i8", f"{_MU} i8[:,::1] i8 {_F4}"),
    "rule_fire": ("i8", f"{_MU} i8[:,::1] i8 i8 {_I8} i4[::1] {_I8} {_F4}"),
    "sw_critical": ("i8", f"{_I8} {_SW_STATE} i8 i8 {_I8} {_F4} i8 {_I8} {_F8} {_B1} {_F8}"),
    "sw_update": ("i8", f"i8 i8 f8 f8 {_SW_STATE} {_I8} {_I8} {_F4} i8"),
    "sw_top2": ("i8", f"{_MU} i8[:,::1] {_I8} {_F8} {_I8} {_SW_STATE} i8"),
    "firing_lists": ([_I8, _I8, _F4, _I8, _I8, _F4], f"{_MU} i8[:,::1] {_I8} {_I8} i4[::1] {_I8} i8"),
    "sw_top2_lists": ("i8", f"{_I8} {_I8} {_F4} {_F8} i8 {_I8} {_SW_STATE} i8"),
    "best_threshold_counts": (["f8", "i8"], f"{_F8} {_B1} f8"),
    "nonzero_lists": ([_I8, "i4[::1]"], _MU),
    "decide_rows": ("i8", f"f8[:,::1] {_RULES} {_I8}"),
    "wv_critical": ("i8", f"{_MU} i8[:,::1] i8 {_I8} f8[:,::1] {_F8} {_I8} i8 {_I8} {_F8} {_B1} {_F8} {_F4} "
                          f"{_I8} {_F8}"),
    "sw_pass": ("i8", f"i1[::1] {_SW_STATE} {_F8} {_I8} {_I8} {_I8} {_I8} {_I8} {_F4} {_I8} {_I8} {_F4} f8 {_I8} {_F8} "
                      f"{_B1} {_F8} {_I8}"),
    "memberships_rows": ("i8", f"f8[:,::1] {_I8} {_I8} {_F8} {_F8} {_F4} {_F4} {_MU}"),
    "triangles": ("i8", "f8[:,::1] f8[::1] f8[::1] f8[:,::1]"),
    "wv_update": ("i8", f"{_MU} i8[:,::1] i8 i8 f8[:,::1] {_F8} {_I8} {_F4} {_I8} {_F8}"),
}

_PLAIN = {name: globals()[name] for name in KERNELS}
_PLAIN["decide_rows_parallel"] = decide_rows_parallel
_parallel: list = []


def available() -> bool:
    """Compile the kernels (load the ahead-of-time module, else numba's JIT) once per process;
    False when `SOCCERDECIDE_NUMBA=0` or neither can be had (callers then use the numpy reference)."""
    if _jit.forced() is False:
        return False
    return _jit.compile_module(globals())


def raw(name: str):
    """The compiled entry point `name` without `_aot`'s argument-type guard (callers whose arguments
    always have the exported types: `CompiledRules.decide_one`); the guarded one if there is none."""
    from soccerdecide.learn import _aot

    built = _aot.load(globals(), build=False) if _aot.enabled() and name in AOT_EXPORTS else None
    return getattr(built, name) if built is not None else globals()[name]


def parallel_kernel():
    """`decide_rows_parallel` as a numba `parallel=True` kernel (JIT, cached on disk); None without numba."""
    if not _parallel:
        try:
            import numba
        except ImportError:  # pragma: no cover - numba is a dependency
            _parallel.append(None)
            return None
        row = numba.njit(cache=True, nogil=True)(_PLAIN["_decide_row"])
        plain = _PLAIN["decide_rows_parallel"]
        scope = {**plain.__globals__, "prange": numba.prange, "_decide_row": row}
        func = types.FunctionType(plain.__code__, scope, plain.__name__)
        _parallel.append(numba.njit(cache=True, nogil=True, parallel=True)(func))
    return _parallel[0]
