"""Rule sets from C4.5 trees, as Release 8's `c4.5rules` forms them (genrules.c, makerules.c,
prunerule.c, siftrules.c, testrules.c).

Every path from the root of an unpruned tree to a leaf with at least one case is a rule; its
conditions are dropped one at a time while that lowers the pessimistic error estimate (AddErrs,
the same upper confidence bound as tree pruning) or the actual error (optionally also when
Fisher's exact test says a condition is not significant, `-F`). Rules no better than guessing
the class are dropped, duplicates keep the larger error. For each class, the subset of its rules
with the smallest MDL coding cost (rule bits x 0.5 + exception bits, Quinlan 1995's biased
exception coding) is searched: all subsets for up to 10 rules, else greedy hill-climbing from
11 random starts (or simulated annealing, `-a`). Classes are ordered by their false positives,
rules within a class by error; the default class covers most of the uncovered cases. A case
takes the class of the first rule that fires (rules with a pessimistic error above 70 % never
fire), else the default class. With several trees (windowing trials) a composite rule set is
sifted from all their rules.

Written by hand: no library implements c4.5rules. Counts are integers as in the C program (rule
formation ignores case weights, as c4.5rules reads plain cases); rates, bits and values are C
`float`s, rounded operation by operation where the C code stores them, because ties between
subsets and between rules decide which rules are printed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from soccerdecide.learn.c45.crandom import CRandom
from soccerdecide.learn.c45.export import c_g
from soccerdecide.learn.c45.prune import add_errs
from soccerdecide.learn.c45.tree import DISCRETE, LEAF, SUBSET, THRESHOLD, Attribute, Node

F32 = np.float32
LOG2 = 0.69314718055994530942


def c_log(x: float) -> float:
    """R8's Log(x): log((float)x)/Log2, 0 for x <= 0."""
    return 0.0 if x <= 0 else math.log(float(F32(x))) / LOG2


@dataclass(frozen=True)
class Test:
    """A tree test as c4.5rules keeps it (TestRec): one per distinct test across all trees."""

    kind: int
    attribute: int
    cut: float = 0.0
    subsets: tuple[frozenset[int], ...] | None = None
    origin: int = 0  # subset tests are the same only when they come from the same tree node


@dataclass(frozen=True)
class Condition:
    test: int  # index into RuleSet.tests
    value: int  # branch 1..forks


@dataclass
class Rule:
    number: int  # as printed ("Rule 4:"): the order rules were formed in
    conditions: list[Condition]
    rhs: int  # class index
    error: float  # pessimistic error rate (printed as 100·(1 − error) % accuracy)
    bits: float = 0.0
    used: int = 0
    incorrect: int = 0


@dataclass
class RuleSet:
    """An ordered rule set: `order` lists the rules in the order they are tried, then the default class."""

    rules: list[Rule]
    order: list[int]  # indices into rules (RuleIndex)
    default: int
    tests: list[Test]
    attributes: list[Attribute]
    class_names: list[str]

    @property
    def indexed(self) -> list[Rule]:
        return [self.rules[i] for i in self.order]

    def condition_text(self, c: Condition) -> str:
        t = self.tests[c.test]
        att = self.attributes[t.attribute]
        out = f"\t{att.name}"
        if c.value < 0:
            return out + " is unknown\n"
        if t.kind == DISCRETE:
            return out + f" = {att.values[c.value - 1]}\n"
        if t.kind == THRESHOLD:
            return out + f" {'<=' if c.value == 1 else '>'} {c_g(t.cut)}\n"
        assert t.subsets is not None
        values = sorted(t.subsets[c.value - 1])
        if len(values) == 1:
            return out + f" = {att.values[values[0] - 1]}\n"
        return out + " in {" + ", ".join(att.values[v - 1] for v in values) + "}\n"

    def rule_text(self, r: Rule) -> str:
        """PrintRule(): the rule as c4.5rules prints it."""
        lines = [f"\nRule {r.number}:\n"]
        lines.extend("    " + self.condition_text(c) for c in r.conditions)
        accuracy = float(F32(100 * F32(F32(1.0) - F32(r.error))))
        lines.append(f"\t->  class {self.class_names[r.rhs]}  [{accuracy:.1f}%]\n")
        return "".join(lines)

    def text(self) -> str:
        """PrintIndexedRules(): the rules in order, then the default class."""
        return "".join(self.rule_text(r) for r in self.indexed) + \
            f"\nDefault class: {self.class_names[self.default]}\n"

    # -- using the rules ---------------------------------------------------------------------------
    def outcomes(self, X: np.ndarray) -> list[np.ndarray]:
        return [test_outcome(t, X) for t in self.tests]

    def fires(self, X: np.ndarray, outcomes: list[np.ndarray] | None = None) -> np.ndarray:
        """(rules in order, cases) booleans: Strength(rule, case) > 0.1."""
        outs = self.outcomes(X) if outcomes is None else outcomes
        out = np.zeros((len(self.order), X.shape[0]), dtype=bool)
        for k, r in enumerate(self.indexed):
            out[k] = rule_matches(r, outs, X.shape[0])
        return out

    def predict_codes(self, X: np.ndarray) -> np.ndarray:
        """Class index per case: the first rule that fires, else the default class (BestRuleIndex)."""
        fire = self.fires(X)
        out = np.full(X.shape[0], self.default, dtype=np.int64)
        undecided = np.ones(X.shape[0], dtype=bool)
        for k, r in enumerate(self.indexed):
            hit = fire[k] & undecided
            out[hit] = r.rhs
            undecided &= ~hit
        return out


def test_outcome(t: Test, X: np.ndarray) -> np.ndarray:
    """The branch (1..forks) each case takes at test t; −1 where the value is unknown (Satisfies)."""
    col = X[:, t.attribute]
    if t.kind == THRESHOLD:
        out = np.where(col <= t.cut, 1, 2)
        out[np.isnan(col)] = -1
        return out
    codes = np.where(np.isnan(col), 0, col).astype(np.int64)
    if t.kind == DISCRETE:
        return np.where(codes == 0, -1, codes)
    assert t.subsets is not None
    out = np.full(codes.shape, -1, dtype=np.int64)
    for s in range(len(t.subsets) - 1, -1, -1):  # the first subset holding the value wins
        out[np.isin(codes, list(t.subsets[s]))] = s + 1
    return out


def rule_matches(r: Rule, outcomes: list[np.ndarray], n: int) -> np.ndarray:
    """Strength(r, case) > 0.1: every condition holds and the rule's error is at most 70 %."""
    if r.error > 0.7 or not float(F32(F32(1.0) - F32(r.error))) > 0.1:
        return np.zeros(n, dtype=bool)
    ok = np.ones(n, dtype=bool)
    for c in r.conditions:
        ok &= outcomes[c.test] == c.value
    return ok


@dataclass
class RuleOptions:
    cf: float = 0.25  # -c 25
    redundancy: float = 1.0  # -r
    sig_threshold: float | None = None  # -F (as a fraction), None = no significance test
    anneal: bool = False  # -a


def _before(a: Test, b: Test) -> bool:
    """R8's Before(n1, n2) macro, with its C precedence: A || B || (C && D)."""
    return a.attribute < b.attribute or a.kind < b.kind or (a.attribute == b.attribute and a.cut < b.cut)


class RuleBuilder:
    """The state of one c4.5rules run over one set of cases (Item[]), for one or more trees."""

    def __init__(self, X: np.ndarray, y: np.ndarray, attributes: list[Attribute], class_names: list[str],
                 options: RuleOptions | None = None, rng: CRandom | None = None) -> None:
        self.X = X
        self.y = np.asarray(y, dtype=np.int64)
        self.n = X.shape[0]
        self.attributes = attributes
        self.class_names = class_names
        self.n_classes = len(class_names)
        self.opt = options or RuleOptions()
        self.rng = rng or CRandom(1)
        self.tests: list[Test] = []
        self._test_index: dict[Test, int] = {}
        self._outcomes: list[np.ndarray] = []
        self._generate_logs()
        self._find_test_codes()

    # -- genlogs.c, FindTestCodes ------------------------------------------------------------------
    def _generate_logs(self) -> None:
        size = self.n + 100
        self.log_item = np.zeros(size, dtype=np.float32)
        self.log_fact = np.zeros(size, dtype=np.float64)
        self.log_item[0] = F32(-1e38)
        for i in range(2, size):
            self.log_item[i] = F32(math.log(float(F32(i))) / LOG2)
            self.log_fact[i] = self.log_fact[i - 1] + float(self.log_item[i])

    def _find_test_codes(self) -> None:
        L = self.log_item
        n = self.n
        bits = []
        for a, att in enumerate(self.attributes):
            col = self.X[:, a]
            if att.is_discrete:
                codes = np.where(np.isnan(col), 0, col).astype(np.int64)
                freq = np.bincount(codes, minlength=len(att.values) + 1)
                s = F32(0.0)
                for v in range(1, len(att.values) + 1):
                    if freq[v]:
                        s = F32(float(s) + (freq[v] / float(n)) * float(F32(L[n] - L[freq[v]])))
                bits.append(s)
            else:
                vals = np.sort(np.where(np.isnan(col), -999.0, col))
                cuts = 1 + int(np.count_nonzero(vals[1:] > vals[:-1]))
                bits.append(F32(F32(1.0) + F32(L[cuts] / F32(2.0))) if cuts > 1 else F32(0.0))
        self.branch_bits = bits
        total = F32(0.0)
        for b in bits:
            total = F32(total + b)
        att_bits = F32(0.0)
        for b in bits:
            p = F32(b / total) if total else F32(0.0)
            if p > 0:
                att_bits = F32(float(att_bits) - float(p) * math.log(float(p)) / math.log(2.0))
        self.att_test_bits = att_bits

    # -- tests -------------------------------------------------------------------------------------
    def find_test(self, node: Node, tree_no: int) -> int:
        """FindTest(): the index of an equal test seen before, or a new one."""
        if node.kind == SUBSET:
            assert node.subsets is not None
            t = Test(SUBSET, node.attribute, 0.0, tuple(node.subsets), origin=id(node))
        elif node.kind == THRESHOLD:
            t = Test(THRESHOLD, node.attribute, float(F32(node.cut)))
        else:
            t = Test(DISCRETE, node.attribute)
        got = self._test_index.get(t)
        if got is None:
            got = self._test_index[t] = len(self.tests)
            self.tests.append(t)
            self._outcomes.append(test_outcome(t, self.X))
        return got

    # -- makerules.c: FormRules, Scan --------------------------------------------------------------
    def form_rules(self, root: Node, tree_no: int = 0) -> list[Rule]:
        rules: list[Rule] = []
        stack: list[tuple[int, int]] = []

        def scan(t: Node) -> None:
            if t.kind != LEAF:
                test = self.find_test(t, tree_no)
                for v in range(1, len(t.branches) + 1):
                    stack.append((test, v))
                    scan(t.branches[v - 1])
                    stack.pop()
            elif t.items >= 1:
                self.prune_rule([Condition(ti, v) for ti, v in stack], t.leaf, rules)

        scan(root)
        return rules

    # -- prunerule.c ---------------------------------------------------------------------------------
    def prune_rule(self, conds: list[Condition], target: int, rules: list[Rule]) -> None:
        n_cond = len(conds)
        cond: list[Condition | None] = [None, *conds]
        deleted = [False] * (n_cond + 1)
        sat = [None] + [self._outcomes[c.test] == c.value for c in conds]
        is_target = self.y == target
        wrong = ~is_target
        default_error = F32(1.0 - (int(is_target.sum()) + 1.0) / (self.n + 3.0))
        actual = [F32(0.0)] * (n_cond + 1)
        pess = [F32(0.0)] * (n_cond + 1)
        sig = [0.0] * (n_cond + 1)
        remaining = n_cond
        cf = self.opt.cf
        while True:
            alter = False
            total, errors = self._find_tables(sat, deleted, n_cond, wrong)
            bestd = ident = best_ident = 0
            for d in range(n_cond + 1):
                if deleted[d]:
                    continue
                if total[d]:
                    actual[d] = F32(F32(errors[d]) / F32(total[d]))
                    extra = F32(add_errs(float(total[d]), float(errors[d]), cf))
                    pess[d] = F32(F32(F32(errors[d]) + extra) / F32(total[d]))
                else:
                    actual[d] = F32(0.0)
                    pess[d] = default_error
                if d == 0:
                    continue
                ident += 1
                if self.opt.sig_threshold is not None:
                    sig[d] = float(F32(self._table_prob(errors[0], errors[d] - errors[0], total[0] - errors[0],
                                                        total[d] - total[0] - errors[d] + errors[0])))
                if not bestd or pess[d] <= pess[bestd]:
                    bestd, best_ident = d, ident
                if pess[d] <= pess[0] or actual[d] <= actual[0] or (
                        self.opt.sig_threshold is not None and sig[d] > float(F32(self.opt.sig_threshold))):
                    alter = True
            if alter:
                deleted[bestd] = True
                remaining -= 1
            if not (alter and remaining):
                break
        del best_ident
        if not remaining or not total[0]:
            return
        if pess[0] >= default_error:
            return  # too inaccurate
        for d in range(1, remaining + 1):
            dd = 0
            for i in range(d, n_cond + 1):
                if not deleted[i] and (not dd or _before(self.tests[cond[i].test], self.tests[cond[dd].test])):
                    dd = i
            if dd != d:
                cond[d], cond[dd] = cond[dd], cond[d]
                deleted[dd] = deleted[d]
            deleted[d] = True
        self.new_rule([c for c in cond[1:remaining + 1]], target, float(pess[0]), rules)

    @staticmethod
    def _find_tables(sat, deleted, n_cond, wrong) -> tuple[list[int], list[int]]:
        """Total[d]/Errors[d]: cases meeting all non-deleted conditions (d = 0) or all but d."""
        live = [d for d in range(1, n_cond + 1) if not deleted[d]]
        n = wrong.shape[0]
        misses = np.zeros(n, dtype=np.int64)
        for d in live:
            misses += ~sat[d]
        all_ok = misses == 0
        total = [0] * (n_cond + 1)
        errors = [0] * (n_cond + 1)
        total[0] = int(all_ok.sum())
        errors[0] = int((all_ok & wrong).sum())
        one = misses == 1
        for d in live:
            only = one & ~sat[d]
            total[d] = int(only.sum()) + total[0]
            errors[d] = int((only & wrong).sum()) + errors[0]
        return total, errors

    def _hypergeom(self, a: int, r: int, A: int, B: int) -> float:
        lf = self.log_fact
        return math.exp(lf[A] + lf[B] + lf[r] + lf[A + B - r] - (lf[a] + lf[r - a] + lf[A - a] + lf[B - (r - a)]
                                                                  + lf[A + B]))

    def _table_prob(self, t11: int, t12: int, t21: int, t22: int) -> float:
        """TableProb(): Fisher's exact test on a 2x2 table, as R8 computes it."""
        if t11 + t12 > t21 + t22:
            A, B = t11 + t12, t21 + t22
            if t11 * (t21 + t22) > t21 * (t11 + t12):
                a0, r = t11, t11 + t21
            else:
                a0, r = t12, t12 + t22
        else:
            A, B = t21 + t22, t11 + t12
            if t21 * (t11 + t12) > t11 * (t21 + t22):
                a0, r = t21, t21 + t11
            else:
                a0, r = t22, t22 + t12
        return sum(self._hypergeom(a, r, A, B) for a in range(a0, min(r, A) + 1))

    # -- rules.c: NewRule, SameRule -------------------------------------------------------------------
    def _same_rule(self, r: Rule, conds: list[Condition], target: int) -> bool:
        if len(r.conditions) != len(conds) or r.rhs != target:
            return False
        for a, b in zip(r.conditions, conds, strict=True):
            ta, tb = self.tests[a.test], self.tests[b.test]
            if ta.kind != tb.kind or ta.attribute != tb.attribute:
                return False
            if ta.kind == DISCRETE and a.value != b.value:
                return False
            # R8 compares only the cut of threshold tests (not the side) and the subsets of subset tests
            if ta.kind == THRESHOLD and ta.cut != tb.cut:
                return False
            if ta.kind == SUBSET and ta.origin != tb.origin:
                return False
        return True

    def new_rule(self, conds: list[Condition], target: int, error: float, rules: list[Rule]) -> bool:
        for r in rules:
            if self._same_rule(r, conds, target):
                if error > r.error:
                    r.error = error  # keep the most pessimistic estimate
                return False
        rules.append(Rule(len(rules) + 1, list(conds), target, float(F32(error))))
        return True

    # -- siftrules.c: ConstructRuleset ----------------------------------------------------------------
    def construct_ruleset(self, rules: list[Rule]) -> RuleSet:
        s = _Sifter(self, rules)
        return s.run()

    def ruleset_from_tree(self, root: Node, tree_no: int = 0) -> RuleSet:
        return self.construct_ruleset(self.form_rules(root, tree_no))

    def composite(self, rulesets: list[RuleSet]) -> RuleSet:
        """CompositeRuleset(): the indexed rules of every rule set, merged, sifted again."""
        rules: list[Rule] = []
        for rs in rulesets:
            for r in rs.indexed:
                self.new_rule(r.conditions, r.rhs, r.error, rules)
        return self.construct_ruleset(rules)


class _Sifter:
    """ConstructRuleset() over one list of rules (siftrules.c)."""

    CODE_WEIGHT = F32(0.5)

    def __init__(self, b: RuleBuilder, rules: list[Rule]) -> None:
        self.b = b
        self.rules = rules
        self.n = b.n
        self.y = b.y
        n_rules = len(rules)
        self.match = np.zeros((n_rules, self.n), dtype=bool)
        self.class_freq = np.bincount(b.y, minlength=b.n_classes)
        for k, r in enumerate(rules):
            self.match[k] = rule_matches(r, b._outcomes, self.n)
            r.used = int(self.match[k].sum())
            r.incorrect = int((self.match[k] & (b.y != r.rhs)).sum())
        for r in rules:
            cbits = F32(0.0)
            for c in r.conditions:
                t = b.tests[c.test]
                if t.kind == SUBSET:
                    add = F32(F32(b.att_test_bits / F32(b.opt.redundancy)) + F32(len(b.attributes[t.attribute].values)))
                else:
                    add = F32(F32(b.att_test_bits / F32(b.opt.redundancy)) + b.branch_bits[t.attribute])
                cbits = F32(cbits + add)
            k = len(r.conditions)
            r.bits = float(F32(float(F32(cbits + b.log_item[k])) - b.log_fact[k]))
        self.rule_in = np.zeros(n_rules, dtype=bool)
        self.covered = np.zeros(self.n, dtype=np.int64)
        self.value = [F32(0.0)] * n_rules

    # bits ------------------------------------------------------------------------------------------
    def _biased(self, n: int, e: int, exp_e: np.float32) -> np.float32:
        if exp_e <= 1e-6:
            return F32(0.0) if e == 0 else F32(1e6)
        if exp_e >= n - 1e-6:
            return F32(0.0) if e == n else F32(1e6)
        rate = F32(exp_e / F32(n))
        return F32(-e * c_log(rate) - (n - e) * c_log(F32(F32(1.0) - rate)))

    def _exception_bits(self, fires: int, fp: int, fn: int) -> np.float32:
        n = self.n
        if fires > 0.5 * n:
            v = c_log(n) + float(self._biased(fires, fp, F32(0.5 * (fp + fn)))) + float(
                self._biased(n - fires, fn, F32(fn)))
        else:
            v = c_log(n) + float(self._biased(fires, fp, F32(fp))) + float(
                self._biased(n - fires, fn, F32(0.5 * (fp + fn))))
        return F32(v)

    def _calculate_value(self) -> None:
        focus_mask = self.y == self.focus
        cov = self.covered > 0
        sum_cover = int(cov.sum())
        fpos = int((cov & ~focus_mask).sum())
        fneg = int((~cov & focus_mask).sum())
        rule_bits = F32(0.0)
        selected = 0
        right: dict[int, int] = {}
        wrong: dict[int, int] = {}
        once = self.covered == 1
        free = self.covered == 0
        for r in self.class_rules:
            if self.rule_in[r]:
                rule_bits = F32(rule_bits + F32(self.rules[r].bits))
                selected += 1
            m = self.match[r] & (free | (once & self.rule_in[r]))
            right[r] = int((m & focus_mask).sum())
            wrong[r] = int((m & ~focus_mask).sum())
        rule_bits = F32(float(rule_bits) - self.b.log_fact[selected])
        L = self.b.log_item
        cw = self.CODE_WEIGHT
        base_bits = F32(F32(cw * rule_bits) + self._exception_bits(sum_cover, fpos, fneg))
        for r in self.class_rules:
            bits = F32(self.rules[r].bits)
            if self.rule_in[r]:
                new_bits = F32(self._exception_bits(sum_cover - right[r] - wrong[r], fpos - wrong[r], fneg + right[r])
                               + F32(cw * F32(F32(rule_bits - bits) + L[selected])))
                self.value[r] = F32(new_bits - base_bits)
            else:
                new_bits = F32(self._exception_bits(sum_cover + right[r] + wrong[r], fpos + wrong[r], fneg - right[r])
                               + F32(cw * F32(F32(rule_bits + bits) - L[selected + 1])))
                self.value[r] = F32(base_bits - new_bits)
        if base_bits < self.subset_value:
            self.subset_value = base_bits
            self.subset = self.rule_in.copy()

    def _add(self, r: int) -> None:
        self.rule_in[r] = True
        self.covered += self.match[r]

    def _delete(self, r: int) -> None:
        self.rule_in[r] = False
        self.covered -= self.match[r]

    # searches ---------------------------------------------------------------------------------------
    def _all_combinations(self, k: int) -> None:
        if not k:
            self._calculate_value()
            return
        r = self.class_rules[k - 1]
        self._all_combinations(k - 1)
        self._add(r)
        self._all_combinations(k - 1)
        self._delete(r)

    def _hill_climb(self) -> None:
        self.covered[:] = 0
        for r in self.class_rules:
            if self.rule_in[r]:
                self.covered += self.match[r]
        while True:
            self._calculate_value()
            best_r, best_delta = -1, F32(0.0)
            for r in self.class_rules:
                delta = F32(-self.value[r]) if self.rule_in[r] else self.value[r]
                if delta > best_delta:
                    best_r, best_delta = r, delta
            if best_r < 0:
                break
            if self.rule_in[best_r]:
                self._delete(best_r)
            else:
                self._add(best_r)

    def _spot_search(self) -> None:
        rng = self.b.rng
        for trial in range(11):
            prob_in = F32(trial / 10.0)
            for r in self.class_rules:
                self.rule_in[r] = rng.uniform() < prob_in
            self._hill_climb()

    def _sim_anneal(self) -> None:
        rng = self.b.rng
        count = len(self.class_rules)
        temp = F32(1000.0)
        while temp > 0.001:
            self._calculate_value()
            changed = False
            tries = 100
            while not changed and tries > 0:
                ri = int(count * rng.uniform() + 1)
                r = self.class_rules[ri - 1]
                delta = F32(-self.value[r]) if self.rule_in[r] else self.value[r]
                if delta > 0 or rng.uniform() < math.exp(float(delta) / float(temp)):
                    if self.rule_in[r]:
                        self._delete(r)
                    else:
                        self._add(r)
                    changed = True
                tries -= 1
            if not changed:
                break
            temp = F32(float(temp) * 0.95)
        self.rule_in = self.subset.copy()
        self._hill_climb()

    def _cover_class(self) -> None:
        self.covered[:] = 0
        self.class_rules = [k for k, r in enumerate(self.rules) if r.rhs == self.focus]
        if not self.class_rules:
            return
        self.subset_value = F32(1e10)
        self.subset = self.rule_in.copy()
        if len(self.class_rules) <= 10:
            self._all_combinations(len(self.class_rules))
        elif self.b.opt.anneal:
            self._sim_anneal()
        else:
            self._spot_search()
        self.rule_in = self.subset.copy()

    # ordering ---------------------------------------------------------------------------------------
    def _make_index(self) -> list[int]:
        n_classes = self.b.n_classes
        included = [False] * n_classes
        covered = np.zeros(self.n, dtype=bool)
        order: list[int] = []
        false_pos = [0] * n_classes
        rule_in = self.rule_in.copy()
        for _ in range(n_classes):
            for c in range(n_classes):
                if included[c]:
                    continue
                mine = [k for k, r in enumerate(self.rules) if r.rhs == c and rule_in[k]]
                fires = np.zeros(self.n, dtype=bool)
                for k in mine:
                    fires |= self.match[k]
                false_pos[c] = int((fires & ~covered & (self.y != c)).sum())
            best_c = -1
            for c in range(n_classes):
                if not included[c] and (best_c < 0 or false_pos[c] < false_pos[best_c]):
                    best_c = c
            included[best_c] = True
            while True:
                best_r = -1
                for k, r in enumerate(self.rules):
                    if rule_in[k] and r.rhs == best_c and (best_r < 0 or r.error < self.rules[best_r].error):
                        best_r = k
                if best_r < 0:
                    break
                order.append(best_r)
                rule_in[best_r] = False
                covered |= self.match[best_r]
        self._index_covered = covered
        return order

    def _find_default(self) -> int:
        no_rule = np.bincount(self.y[~self._index_covered], minlength=self.b.n_classes)
        default = 0
        for c in range(1, self.b.n_classes):
            if no_rule[c] > no_rule[default] or (no_rule[c] == no_rule[default]
                                                 and self.class_freq[c] > self.class_freq[default]):
                default = c
        return default

    def run(self) -> RuleSet:
        for focus in range(self.b.n_classes):
            self.focus = focus
            self._cover_class()
        order = self._make_index()
        default = self._find_default()
        return RuleSet(self.rules, order, default, self.b.tests, self.b.attributes, self.b.class_names)


# -- testrules.c: Interpret, EvaluateRulesets ----------------------------------------------------------
@dataclass
class Evaluation:
    text: str
    errors: int
    n_rules: int
    confusion: np.ndarray | None = field(default=None)


def confusion_text(mat: np.ndarray, class_names: list[str]) -> str:
    """PrintConfusionMatrix() (confmat.c): nothing for more than 21 classes."""
    k = len(class_names)
    if k > 21:
        return ""
    out = ["\n\n\t" + "".join(f"  ({chr(97 + c)})" for c in range(k)) + "\t<-classified as\n\t",
           " ----" * k + "\n"]
    for r in range(k):
        cells = "".join(f"{mat[r, c]:5d}" if mat[r, c] else "     " for c in range(k))
        out.append(f"\t{cells}\t({chr(97 + r)}): class {class_names[r]}\n")
    out.append("\n")
    return "".join(out)


def interpret(rs: RuleSet, X: np.ndarray, y: np.ndarray, delete_rules: bool, cm_info: bool, arrow: bool) -> Evaluation:
    """Interpret(): the rule table (Used, Wrong, Advantage), errors, confusion matrix; with
    `delete_rules`, a rule that does more harm than good (Worse > Better) is dropped and the rule
    set evaluated again, as R8 does on the training cases. Changes `rs.order` in place."""
    out: list[str] = []
    while True:
        outs = rs.outcomes(X)
        fire = rs.fires(X, outs)
        n = X.shape[0]
        k_rules = len(rs.order)
        first = np.full(n, -1, dtype=np.int64)
        second = np.full(n, -1, dtype=np.int64)
        for k in range(k_rules - 1, -1, -1):
            hit = fire[k]
            second = np.where(hit, first, second)
            first = np.where(hit, k, first)
        rules = rs.indexed
        rhs = np.array([r.rhs for r in rules] + [rs.default], dtype=np.int64)
        assigned = np.where(first >= 0, rhs[first], rs.default)
        alt = np.where(second >= 0, rhs[second], rs.default)
        better = np.zeros(k_rules, dtype=np.int64)
        worse = np.zeros(k_rules, dtype=np.int64)
        for r in rules:
            r.used = r.incorrect = 0
        wrong_case = assigned != y
        for k, r in enumerate(rules):
            mine = first == k
            r.used = int(mine.sum())
            r.incorrect = int((mine & wrong_case).sum())
            differ = mine & (alt != assigned)
            better[k] = int((differ & (assigned == y)).sum())
            worse[k] = int((differ & (assigned != y) & (alt == y)).sum())
        errors = int(wrong_case.sum())
        out.append("\nRule  Size  Error  Used  Wrong\t          Advantage\n")
        out.append("----  ----  -----  ----  -----\t          ---------\n")
        drop = -1
        for k, r in enumerate(rules):
            if r.used > 0:
                rate = F32(F32(r.incorrect) / F32(r.used))
                out.append("%4d%6d%6.1f%%%6d%7d (%.1f%%)\t%6d (%d|%d) \t%s\n" % (  # noqa: UP031 - R8's format
                    r.number, len(r.conditions), float(F32(100 * F32(r.error))), r.used, r.incorrect,
                    float(F32(100 * rate)), better[k] - worse[k], better[k], worse[k], rs.class_names[r.rhs]))
                if delete_rules and drop < 0 and worse[k] > better[k]:
                    drop = k
        if drop >= 0:
            out.append(f"\nDrop rule {rules[drop].number}\n")
            del rs.order[drop]
            cm_info = True  # R8's recursive call asks for the confusion matrix
            continue
        out.append("\nTested %d, errors %d (%.1f%%)%s\n" % (  # noqa: UP031
            n, errors, float(F32(F32(100 * errors) / F32(n))) if n else 0.0, "   <<" if arrow else ""))
        mat = None
        if cm_info:
            mat = np.zeros((len(rs.class_names),) * 2, dtype=np.int64)
            np.add.at(mat, (y, assigned), 1)
            out.append(confusion_text(mat, rs.class_names))
        return Evaluation("".join(out), errors, len(rs.order), mat)


def evaluate_rulesets(rulesets: list[RuleSet], X: np.ndarray, y: np.ndarray, delete_rules: bool) -> str:
    """EvaluateRulesets(): one rule set (no composite), or every trial's and the composite one,
    then the trial table with average size and errors."""
    if len(rulesets) == 1:
        return interpret(rulesets[0], X, y, delete_rules, True, True).text
    out: list[str] = []
    trials = len(rulesets) - 1
    errors: list[int] = []
    sizes: list[int] = []
    av_size = F32(0.0)
    av_errs = F32(0.0)
    for t, rs in enumerate(rulesets):
        out.append(f"\nRuleset {t}:\n" if t < trials else "\nComposite ruleset:\n")
        final = t == trials
        ev = interpret(rs, X, y, delete_rules, final, final)
        out.append(ev.text)
        av_size = F32(av_size + F32(len(rs.order)))
        av_errs = F32(av_errs + F32(ev.errors))
        errors.append(ev.errors)
        sizes.append(len(rs.order))
    n = X.shape[0]
    out.append("\nTrial   Size      Errors\n-----   ----      ------\n")
    for t in range(trials + 1):
        out.append(("%4d" % t if t < trials else "  **")  # noqa: UP031
                   + "    %4d  %3d(%4.1f%%)\n" % (sizes[t], errors[t], 100 * errors[t] / (n + 0.0)))  # noqa: UP031
    av_size = F32(av_size / F32(trials + 1))
    av_errs = F32(av_errs / F32(trials + 1))
    out.append("\t\t\t\tAv size = %.1f,  av errors = %.1f (%.1f%%)\n" % (  # noqa: UP031
        float(av_size), float(av_errs), 100 * float(av_errs) / (n + 0.0)))
    return "".join(out)


class C45Rules:
    """A fitted C4.5 tree's rule set (`C45Classifier.to_rules`): `text()` as c4.5rules prints it,
    `predict(X)` takes the first rule that fires, else the default class."""

    def __init__(self, ruleset: RuleSet, model) -> None:
        self.ruleset = ruleset
        self.model = model
        self.classes_ = model.classes_

    @property
    def rules(self) -> list[Rule]:
        """The rules in the order they are tried."""
        return self.ruleset.indexed

    @property
    def default_class(self):
        return self.classes_[self.ruleset.default]

    def __len__(self) -> int:
        return len(self.ruleset.order)

    def text(self) -> str:
        return self.ruleset.text()

    def predict(self, X) -> np.ndarray:
        return self.classes_[self.ruleset.predict_codes(self.model._encode(X))]

    def score(self, X, y) -> float:
        return float(np.mean(self.predict(X) == np.asarray(y)))
