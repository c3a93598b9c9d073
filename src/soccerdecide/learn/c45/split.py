"""Evaluating tests at a node, as C4.5 Release 8 does (info.c, discr.c, contin.c, subset.c).

Written by hand because no library implements Release 8's split rules: gain scaled by the known
fraction, split info with the unknown outcome, the MDL threshold cost log2(Tries)/|T|, MinSplit,
and the average-gain filter. Counts are kept in float64, but the values C4.5 stores as C `float`
(gains, split infos, MinSplit, the threshold cost) are rounded to float32 where they are compared,
because ties and near-ties decide which cut wins and those decide the printed tree.

Continuous attributes are evaluated for several attributes at once: the node keeps, per attribute,
its cases sorted by value (unknowns last), and the class counts below every cut are one cumulative
sum over the sorted weighted class indicators (the spec's performance plan).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

EPSILON = 1e-3
F32 = np.float32


def xlog2x(x: np.ndarray) -> np.ndarray:
    """x·log2(x) with C4.5's Log(x <= 0) = 0."""
    return np.where(x > 0, x * np.log2(np.maximum(x, 1e-300)), 0.0)


def total_info(counts: np.ndarray) -> np.ndarray:
    """TotalInfo over the last axis: N·log2 N − Σ n·log2 n (N times the entropy)."""
    n = counts.sum(axis=-1)
    return xlog2x(n) - xlog2x(counts).sum(axis=-1)


def worth(info: float, gain: float, min_gain: float, gain_ratio: bool) -> float:
    """Worth(): gain ratio when the gain reaches `min_gain` − ε (R8 info.c), else plain gain."""
    info32, gain32 = F32(info), F32(gain)
    if gain_ratio:
        if float(gain32) >= float(F32(min_gain)) - EPSILON and float(info32) > EPSILON:
            return float(F32(gain32 / info32))
        return -EPSILON
    return float(gain32) if (info32 > 0 and gain32 > -EPSILON) else -EPSILON


LOG2 = 0.69314718055994530942


def c_log(x: float) -> float:
    """R8's Log(x) macro: log((float)x)/Log2 in double, 0 for x <= 0."""
    return 0.0 if x <= 0 else math.log(float(F32(x))) / LOG2


def total_info32(values) -> np.float32:
    """TotalInfo() in C float arithmetic (R8 info.c), value by value."""
    s = F32(0.0)
    tot = F32(0.0)
    for n in values:
        n = F32(n)
        s = F32(float(s) + float(n) * c_log(n))
        tot = F32(tot + n)
    return F32(float(tot) * c_log(tot) - float(s))


def compute_gain(base_info: float, unknown_rate: float, freq, val_freq, known_items: float,
                 min_objs: float) -> float:
    """ComputeGain(): (1 − F)·(BaseInfo − Σ TotalInfo(T_v)/|T_k|), −ε unless 2 outcomes have ≥ MINOBJS."""
    if not known_items:
        return -EPSILON
    if sum(1 for v in val_freq if v >= min_objs) < 2:
        return -EPSILON
    this_info = F32(0.0)
    for row in freq:
        this_info = F32(this_info + total_info32(row))
    one_minus = F32(F32(1.0) - F32(unknown_rate))
    return float(F32(one_minus * F32(F32(base_info) - F32(this_info / F32(known_items)))))


def discr_known_base_info(freq: np.ndarray, known_items: float) -> float:
    """DiscrKnownBaseInfo(): entropy of the class distribution of the known-valued cases."""
    total = 0.0
    for c in range(freq.shape[1]):
        count = F32(0.0)
        for v in range(1, freq.shape[0]):
            count = F32(count + F32(freq[v, c]))
        total += float(count) * c_log(count)
    known = F32(known_items)
    return float(F32((float(known) * c_log(known) - total) / float(known)))


def value_freq(freq: np.ndarray) -> list[np.float32]:
    """ValFreq[v] = Σ_c Freq[v][c], summed in class order in float."""
    out = []
    for v in range(freq.shape[0]):
        acc = F32(0.0)
        for c in range(freq.shape[1]):
            acc = F32(acc + F32(freq[v, c]))
        out.append(acc)
    return out


@dataclass
class DiscreteEval:
    gain: float
    info: float


def eval_discrete(freq: np.ndarray, items: float, min_objs: float) -> DiscreteEval:
    """EvalDiscreteAtt(): `freq[v, c]` is the weight of class c with value v (v = 0: unknown)."""
    freq = freq.astype(F32)
    val_freq = value_freq(freq)
    items32 = F32(items)
    if items32 <= val_freq[0]:
        return DiscreteEval(-EPSILON, 0.0)
    known = F32(items32 - val_freq[0])
    unknown_rate = F32(val_freq[0] / items32)
    gain = compute_gain(discr_known_base_info(freq, known), unknown_rate, list(freq[1:]), val_freq[1:], known,
                        min_objs)
    info = float(F32(total_info32(val_freq) / items32))
    return DiscreteEval(gain, info)


@dataclass
class ContinuousEval:
    """Best cut of one continuous attribute: penalised gain, split info, and the midpoint Bar."""

    gain: float
    info: float
    bar: float


def _midpoint(a: float, b: float) -> float:
    """(a + b)/2 as C computes it on float data; plain float64 when the values are not float32."""
    fa, fb = F32(a), F32(b)
    if float(fa) == a and float(fb) == b:
        return float(F32((fa + fb) / F32(2.0)))
    return (a + b) / 2.0


def eval_continuous_batch(sv: np.ndarray, sy: np.ndarray, sw: np.ndarray, n_classes: int,
                          items: float, min_objs: float) -> list[ContinuousEval | None]:
    """EvalContinuousAtt() for a batch of attributes.

    `sv`, `sy`, `sw` have shape (attributes, cases): values (NaN = unknown, sorted ascending with
    NaN last), class indices and weights in that order. `items` is the node's total weight
    (including unknowns). Returns one `ContinuousEval` per attribute, or None when no cut is
    worth anything.
    """
    b, k = sv.shape
    known_mask = ~np.isnan(sv)
    kw = np.where(known_mask, sw, 0.0)
    low = np.cumsum(kw, axis=1)
    unknown_items = np.where(known_mask, 0.0, sw).sum(axis=1)
    onehot = np.zeros((b, k, n_classes))
    onehot.reshape(-1)[np.arange(b * k) * n_classes + sy.reshape(-1)] = kw.reshape(-1)
    cum = np.cumsum(onehot, axis=1)
    results: list[ContinuousEval | None] = []
    for a in range(b):
        known = float(F32(items - unknown_items[a]))
        if known < 2 * min_objs:
            results.append(None)
            continue
        unknown_rate = float(F32(1.0 - F32(known) / F32(items)))
        min_split = float(F32(0.10 * known / n_classes))
        if min_split <= min_objs:
            min_split = float(min_objs)
        elif min_split > 25:
            min_split = 25.0
        upper = float(F32(known) - F32(min_split))
        la = low[a, :-1]
        va = sv[a]
        cand = (la >= min_split) & (la <= upper) & (va[:-1] < va[1:] - 1e-5)
        idx = np.flatnonzero(cand)
        tries = idx.size
        if tries == 0:
            results.append(None)
            continue
        left = cum[a, idx]
        total = cum[a, -1]
        right = total - left
        s_left = la[idx]
        s_right = known - s_left
        base_info = float(F32(total_info(total) / known))
        this_info = total_info(left) + total_info(right)
        gains = ((1.0 - unknown_rate) * (base_info - this_info / known)).astype(F32)
        reasonable = (s_left >= min_objs) & (s_right >= min_objs)
        gains[~reasonable] = F32(-EPSILON)
        unknown_w = unknown_items[a]
        parts = np.stack([np.full_like(s_left, unknown_w), s_left, s_right], axis=1)
        infos = (total_info(parts) / items).astype(F32)
        thresh_cost = F32(np.log2(F32(tries)) / items) if tries > 0 else F32(0.0)
        vals = gains - thresh_cost
        best = int(np.argmax(vals))
        if not vals[best] > 0:
            results.append(None)
            continue
        i = int(idx[best])
        results.append(ContinuousEval(float(vals[best]), float(infos[best]), _midpoint(float(va[i]), float(va[i + 1]))))
    return results


@dataclass
class SubsetEval:
    gain: float
    info: float
    subsets: list[frozenset[int]]


def eval_subset(freq: np.ndarray, items: float, min_objs: float, gain_ratio: bool) -> SubsetEval | None:
    """EvalSubset(): hill-climb merging values of a discrete attribute into subsets (R8 subset.c).

    `freq[v, c]` for v = 0 (unknown) .. V. Follows the C code's block bookkeeping exactly (a merge
    moves the last block into the freed slot), since that order decides ties between merges.
    """
    save_min = min_objs
    mo = 1.0  # MINOBJS is set to 1 inside the subset search
    n_values = freq.shape[0] - 1
    freq = freq.astype(F32)
    val_freq0 = value_freq(freq)
    items = F32(items)
    known = F32(items - val_freq0[0])
    if known < EPSILON:
        return None
    unknown_rate = F32(val_freq0[0] / items)
    base = discr_known_base_info(freq, known)

    def gain_info(fr: list[np.ndarray], vf: list, n_blocks: int, minobjs: float) -> tuple[float, float]:
        g = compute_gain(base, unknown_rate, fr[1:n_blocks + 1], vf[1:n_blocks + 1], known, minobjs)
        inf = float(F32(total_info32(vf[:n_blocks + 1]) / items))
        return g, inf

    fr: list[np.ndarray] = [freq[0].copy()]
    vf: list = [val_freq0[0]]
    sub: list[set[int]] = [set()]
    missing: set[int] = set()
    prev_gain, prev_info = gain_info([freq[v] for v in range(n_values + 1)], list(val_freq0), n_values, mo)
    prev_val = worth(prev_info, prev_gain, EPSILON, gain_ratio)
    for v in range(1, n_values + 1):
        if val_freq0[v] > 0.5:
            fr.append(freq[v].copy())
            vf.append(val_freq0[v])
            sub.append({v})
        else:
            missing.add(v)
    blocks = len(fr) - 1

    def combine(x: int, y: int, last: int) -> tuple[np.ndarray, np.ndarray, float, float]:
        saved = (fr[x].copy(), fr[y].copy(), vf[x], vf[y])
        fr[x] = fr[x] + fr[y]
        fr[y] = fr[last].copy()
        vf[x] = F32(vf[x] + vf[y])
        vf[y] = vf[last]
        return saved

    def uncombine(x: int, y: int, saved: tuple[np.ndarray, np.ndarray, float, float]) -> None:
        fr[x], fr[y], vf[x], vf[y] = saved[0], saved[1], saved[2], saved[3]

    merged = False
    v1 = 1
    while v1 <= blocks - 1:
        c = 0
        while c < fr[v1].size and fr[v1][c] < 0.1:
            c += 1
        if c < fr[v1].size and not fr[v1][c] < vf[v1] - 0.1:
            v2 = v1 + 1
            while v2 <= blocks:
                if fr[v2][c] < vf[v2] - 0.1:
                    v2 += 1
                else:
                    combine(v1, v2, blocks)
                    sub[v1] = sub[v1] | sub[v2]
                    sub[v2] = sub[blocks]
                    blocks -= 1
                    merged = True
        v1 += 1
    if merged:
        prev_gain, prev_info = gain_info(fr, vf, blocks, mo)
        prev_val = worth(prev_info, prev_gain, EPSILON, gain_ratio)

    min_gain = prev_gain / 2
    while blocks > 2:
        best_val, best_v1, best_v2 = 0.0, 0, 0
        best_gain, best_info = -EPSILON, 0.0
        reasonable = sum(1 for v in range(1, blocks + 1) if vf[v] >= save_min)
        barred = 1
        for v in range(1, blocks + 1):
            if vf[v] > vf[barred]:
                barred = v
        if reasonable >= 3:
            barred = 0
        for x in range(1, blocks):
            for y in range(x + 1, blocks + 1):
                if x == barred or y == barred:
                    continue
                saved = combine(x, y, blocks)
                this_gain, this_info = gain_info(fr, vf, blocks - 1, mo)
                val = worth(this_info, this_gain, EPSILON, gain_ratio)
                if ((this_gain >= min_gain and best_gain < min_gain) or val >= best_val
                        or (not best_v1 and (not gain_ratio or reasonable < 2))):
                    best_val, best_gain, best_info, best_v1, best_v2 = val, this_gain, this_info, x, y
                uncombine(x, y, saved)
        if gain_ratio and reasonable >= 2 and (
                not best_v1 or best_val < prev_val + 1e-5 or (best_val == prev_val and best_gain < prev_gain)):
            break
        prev_gain, prev_info, prev_val = best_gain, best_info, best_val
        combine(best_v1, best_v2, blocks)
        sub[best_v1] = sub[best_v1] | sub[best_v2]
        sub[best_v2] = sub[blocks]
        blocks -= 1

    if prev_val <= 0:
        return None
    gain, _ = gain_info(fr, vf, blocks, save_min)
    subsets = [frozenset(s) for s in sub[1:blocks + 1]]
    if missing:
        subsets.append(frozenset(missing))
    return SubsetEval(gain, prev_info, subsets)
