"""Showing a C4.5 tree: the exact Release 8 text (trees.c), versioned JSON, and a matplotlib plot.

`tree_text` reproduces PrintTree/Show/ShowBranch character for character: leaves before
subtrees, `|   ` indentation, `attr <= %g :` with the space before the colon for cuts, `attr = v:`
for discrete branches, `attr in {a,b}:` for subsets (wrapped at 80 columns), ` class (N/E)` leaf
labels, and subtrees broken out as `[S1]`.. when a line would pass 80 columns.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.errors import ModelFileError
from soccerdecide.learn.c45.tree import (
    DISCRETE,
    KIND_NAMES,
    LEAF,
    SUBSET,
    THRESHOLD,
    Attribute,
    C45Tree,
    Node,
)
from soccerdecide.modelfile import is_label

TAB = "|   "
TAB_SIZE = 4
WIDTH = 80


def c_g(x: float) -> str:
    """C's printf("%g")."""
    return format(x, "g")


class _Printer:
    def __init__(self, tree: C45Tree) -> None:
        self.tree = tree
        self.out: list[str] = []
        self.subdef: list[Node] = []

    def w(self, s: str) -> None:
        self.out.append(s)

    def indent(self, sh: int) -> None:
        self.w("\n" + TAB * sh)

    def value_name(self, a: int, v: int) -> str:
        vals = self.tree.attributes[a].values
        return vals[v - 1] if 1 <= v <= len(vals) else ""

    def max_line(self, st: Node) -> int:
        a = st.attribute
        max_ll = 0
        for v, b in enumerate(st.branches, start=1):
            ll = (4 if st.kind == THRESHOLD else len(self.value_name(a, v))) + 1
            if b.is_leaf:
                ll += len(self.tree.class_names[b.leaf]) + 6
            max_ll = max(max_ll, ll)
        return len(self.tree.attributes[a].name) + 4 + max_ll

    def show(self, t: Node, sh: int) -> None:
        if not t.is_leaf:
            if sh and sh * TAB_SIZE + self.max_line(t) > WIDTH:
                if len(self.subdef) < 99:
                    self.subdef.append(t)
                    self.w(f"[S{len(self.subdef)}]")
                else:
                    self.w("[S??]")
                return
            for v, b in enumerate(t.branches):
                if b.is_leaf:
                    self.show_branch(sh, t, v)
            for v, b in enumerate(t.branches):
                if not b.is_leaf:
                    self.show_branch(sh, t, v)
        else:
            self.w(f" {self.tree.class_names[t.leaf]} ({t.items:.1f}")
            if t.errors > 0:
                self.w(f"/{t.errors:.1f}")
            self.w(")")

    def show_branch(self, sh: int, t: Node, v: int) -> None:
        att = self.tree.attributes[t.attribute]
        if t.kind == DISCRETE:
            self.indent(sh)
            self.w(f"{att.name} = {att.values[v]}:")
        elif t.kind == THRESHOLD:
            self.indent(sh)
            soft = f"[{c_g(t.soft[0])},{c_g(t.soft[1])}]" if t.soft is not None and t.soft[0] != t.soft[1] else ""
            self.w(f"{att.name} {'<=' if v == 0 else '>'} {c_g(t.cut)} {soft}:")
        elif t.kind == SUBSET:
            assert t.subsets is not None
            members = sorted(t.subsets[v])
            if not members:
                return
            self.indent(sh)
            if len(members) == 1:
                self.w(f"{att.name} = {att.values[members[0] - 1]}:")
            else:
                self.w(f"{att.name} in {{")
                first = True
                skip = text_width = len(att.name) + 5
                last = members[-1]
                for pv in members:
                    name = att.values[pv - 1]
                    if not first and text_width + len(name) + 11 > WIDTH:
                        self.indent(sh)
                        self.w(" " * skip)
                        text_width = skip
                        first = True
                    self.w(name + ("}" if pv == last else ","))
                    text_width += len(name) + 1
                    first = False
                self.w(":")
        self.show(t.branches[v], sh + 1)

    def print_tree(self) -> str:
        self.w("Decision Tree:\n")
        self.show(self.tree.root, 0)
        self.w("\n")
        s = 0
        while s < len(self.subdef):
            self.w(f"\n\nSubtree [S{s + 1}]\n")
            self.show(self.subdef[s], 0)
            self.w("\n")
            s += 1
        self.w("\n")
        return "".join(self.out)


def print_tree(tree: C45Tree) -> str:
    """R8 PrintTree(): "Decision Tree:" and the tree, as the C program prints it."""
    return _Printer(tree).print_tree()


def tree_text(tree: C45Tree) -> str:
    """The tree part only (what follows "Decision Tree:"), without the heading's blank lines."""
    text = print_tree(tree)[len("Decision Tree:\n"):]
    if text.startswith("\n"):
        text = text[1:]
    return text.rstrip("\n") + "\n"


# -- JSON -------------------------------------------------------------------------------------------
def tree_to_json(root: Node) -> list[dict[str, Any]]:
    """Flat node list in preorder; branches refer to later list positions."""
    nodes = list(root.iter_nodes())
    index = {id(n): i for i, n in enumerate(nodes)}
    out = []
    for n in nodes:
        d: dict[str, Any] = {"kind": KIND_NAMES[n.kind], "class": int(n.leaf), "items": float(n.items),
                             "errors": float(n.errors), "dist": [float(x) for x in n.class_dist]}
        if not n.is_leaf:
            d["attribute"] = int(n.attribute)
            if n.kind == THRESHOLD:
                d["cut"] = float(n.cut)
                if n.soft is not None:
                    d["soft"] = [float(n.soft[0]), float(n.soft[1])]
            if n.kind == SUBSET:
                assert n.subsets is not None
                d["subsets"] = [sorted(int(v) for v in s) for s in n.subsets]
            d["branches"] = [index[id(b)] for b in n.branches]
            d["gain"], d["worth"] = float(n.gain), float(n.worth)
        out.append(d)
    return out


def tree_from_json(data: Any, attributes: list[Attribute], n_classes: int, source: str, what: str) -> Node:
    """Rebuild and validate a node list written by `tree_to_json`; errors name the file and node."""
    kinds = {v: k for k, v in KIND_NAMES.items()}
    if not isinstance(data, list) or not data:
        raise ModelFileError(f"{source}: {what} must be a non-empty list of nodes")

    def bad(i: int, msg: str) -> ModelFileError:
        return ModelFileError(f"{source}: {what} node {i}: {msg}")

    nodes: list[Node] = []
    for i, d in enumerate(data):
        if not isinstance(d, dict):
            raise bad(i, "not an object")
        kind = kinds.get(d["kind"]) if isinstance(d.get("kind"), str) else None
        if kind is None:
            raise bad(i, f"unknown kind {d.get('kind')!r} (expected one of {sorted(kinds)})")
        for key in ("items", "errors"):
            if not isinstance(d.get(key), (int, float)) or isinstance(d.get(key), bool) or d[key] < 0:
                raise bad(i, f"'{key}' must be a number >= 0")
        c = d.get("class")
        if not isinstance(c, int) or isinstance(c, bool) or not 0 <= c < n_classes:
            raise bad(i, f"'class' must be an integer in 0..{n_classes - 1}")
        dist = d.get("dist")
        if (not isinstance(dist, list) or len(dist) != n_classes
                or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and x >= 0 for x in dist)):
            raise bad(i, f"'dist' must be a list of {n_classes} numbers >= 0")
        node = Node(kind, c, float(d["items"]), np.asarray(dist, dtype=np.float64), float(d["errors"]))
        if kind != LEAF:
            a = d.get("attribute")
            if not isinstance(a, int) or isinstance(a, bool) or not 0 <= a < len(attributes):
                raise bad(i, f"'attribute' must be an integer in 0..{len(attributes) - 1}")
            node.attribute = a
            for key in ("gain", "worth"):  # optional (files before feature_importances_ lack them)
                g = d.get(key, 0.0)
                if not isinstance(g, (int, float)) or isinstance(g, bool) or not np.isfinite(g):
                    raise bad(i, f"'{key}' must be a finite number")
                setattr(node, key, float(g))
            if (kind == THRESHOLD) == attributes[a].is_discrete:
                raise bad(i, f"a {KIND_NAMES[kind]} test cannot use {attributes[a].kind} attribute {attributes[a].name!r}")
            if kind == THRESHOLD:
                if not isinstance(d.get("cut"), (int, float)) or isinstance(d.get("cut"), bool):
                    raise bad(i, "'cut' must be a number")
                node.cut = float(d["cut"])
                soft = d.get("soft")
                if soft is not None:
                    if (not isinstance(soft, list) or len(soft) != 2 or not all(
                            isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) for v in soft)):
                        raise bad(i, "'soft' must be [lower, upper]")
                    node.soft = (float(soft[0]), float(soft[1]))
            if kind == SUBSET:
                subs = d.get("subsets")
                nv = len(attributes[a].values)
                if not isinstance(subs, list) or not all(
                        isinstance(s, list) and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= nv for v in s) for s in subs):
                    raise bad(i, f"'subsets' must be lists of value codes in 1..{nv}")
                node.subsets = [frozenset(s) for s in subs]
            br = d.get("branches")
            if not isinstance(br, list) or not br or not all(isinstance(b, int) and not isinstance(b, bool) and i < b < len(data) for b in br):
                raise bad(i, "'branches' must list later node positions")
            expected = {THRESHOLD: 2, DISCRETE: len(attributes[a].values)}.get(kind, len(node.subsets or []))
            if len(br) != expected:
                raise bad(i, f"has {len(br)} branches, expected {expected}")
        nodes.append(node)
    used = [0] * len(data)
    for i, d in enumerate(data):
        if nodes[i].kind != LEAF:
            nodes[i].branches = [nodes[b] for b in d["branches"]]
            for b in d["branches"]:
                used[b] += 1
    if any(u != 1 for u in used[1:]):
        raise ModelFileError(f"{source}: {what}: every node but the root must be the branch of exactly one node")
    return nodes[0]


# -- plot -------------------------------------------------------------------------------------------
def plot_tree(tree: C45Tree, ax=None, fontsize: float = 8.0):
    """Draw the tree with matplotlib (Agg-safe); returns the Axes. Leaves show `class (N/E)`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if ax is None:
        n_leaves = sum(1 for n in tree.root.iter_nodes() if n.is_leaf)
        fig, ax = plt.subplots(figsize=(max(6.0, 1.4 * n_leaves), max(3.0, 1.3 * (tree.root.depth() + 1))))
    positions: dict[int, tuple[float, float]] = {}
    counter = [0]

    def layout(n: Node, depth: int) -> float:
        if n.is_leaf:
            x = float(counter[0])
            counter[0] += 1
        else:
            xs = [layout(b, depth + 1) for b in n.branches]
            x = (xs[0] + xs[-1]) / 2
        positions[id(n)] = (x, -depth)
        return x

    layout(tree.root, 0)

    def label(n: Node) -> str:
        if n.is_leaf:
            s = f"{tree.class_names[n.leaf]}\n({n.items:.1f}"
            return s + (f"/{n.errors:.1f})" if n.errors > 0 else ")")
        return tree.attributes[n.attribute].name

    def edge_label(n: Node, v: int) -> str:
        att = tree.attributes[n.attribute]
        if n.kind == THRESHOLD:
            return f"{'<=' if v == 0 else '>'} {c_g(n.cut)}"
        if n.kind == DISCRETE:
            return f"= {att.values[v]}"
        assert n.subsets is not None
        return "in {" + ",".join(att.values[c - 1] for c in sorted(n.subsets[v])) + "}"

    def draw(n: Node) -> None:
        x, y = positions[id(n)]
        box = dict(boxstyle="round", fc="#e8f1fb" if n.is_leaf else "#fdf3e1", ec="#555555")
        ax.text(x, y, label(n), ha="center", va="center", fontsize=fontsize, bbox=box, zorder=3)
        if not n.is_leaf:
            for v, b in enumerate(n.branches):
                bx, by = positions[id(b)]
                ax.plot([x, bx], [y, by], color="#888888", lw=1, zorder=1)
                ax.text((x + bx) / 2, (y + by) / 2, edge_label(n, v), ha="center", va="center",
                        fontsize=fontsize * 0.9, color="#224466", zorder=2,
                        bbox=dict(fc="white", ec="none", alpha=0.8, pad=0.5))
                draw(b)

    draw(tree.root)
    xs = [p[0] for p in positions.values()]
    ys = [p[1] for p in positions.values()]
    ax.set_xlim(min(xs) - 0.8, max(xs) + 0.8)
    ax.set_ylim(min(ys) - 0.6, max(ys) + 0.6)
    ax.axis("off")
    return ax


# -- model files ------------------------------------------------------------------------------------
KIND = "c45"
KIND_VERSION = 1


def _json_scalar(v: Any) -> Any:
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, (bool, int, float, str)) or v is None:
        return v
    return str(v)


def model_payload(model, tree: str = "default") -> dict[str, Any]:
    """The kind-specific part of a "c45" model file. The file holds both trees; `tree` ("pruned",
    "unpruned", or "default": the model's own `prune`) is the one it predicts with when loaded. The
    fitted model is not touched."""
    if tree not in ("default", "pruned", "unpruned"):
        raise ValueError(f"tree must be 'default', 'pruned' or 'unpruned', got {tree!r}")
    prune = bool(model.prune) if tree == "default" else tree == "pruned"
    return tree_payload(model.attributes_, model.category_values_, list(model.classes_), model.input_kind_,
                        {"min_objs": model.min_objs, "cf": model.cf, "subset": model.subset,
                         "gain_ratio": model.gain_ratio, "prune": prune},
                        model.pruning_changed_, model.tree_pruned_.root, model.tree_unpruned_.root)


def payload_head(attributes, category_values, classes: list, input_kind: str, params: dict[str, Any],
                 pruning_changed: bool) -> dict[str, Any]:
    """`tree_payload` without the two node lists."""
    features = []
    for j, a in enumerate(attributes):
        d: dict[str, Any] = {"name": a.name, "type": a.kind}
        if a.is_discrete:
            d["values"] = list(a.values)
            d["raw_values"] = [_json_scalar(v) for v in category_values[j]]
        features.append(d)
    return {
        "params": {"min_objs": int(params["min_objs"]), "cf": float(params["cf"]), "subset": bool(params["subset"]),
                   "gain_ratio": bool(params["gain_ratio"]), "prune": bool(params["prune"])},
        "input": input_kind,
        "classes": [_json_scalar(c) for c in classes],
        "features": features,
        "pruning_changed": bool(pruning_changed),
    }


def tree_payload(attributes, category_values, classes: list, input_kind: str, params: dict[str, Any],
                 pruning_changed: bool, pruned: Node, unpruned: Node,
                 unpruned_json: list[dict[str, Any]] | None = None) -> dict[str, Any]:
    """`model_payload` from its parts (the c45 command writes its STEM.tree without an estimator);
    `unpruned_json`: `tree_to_json(unpruned)` if made already."""
    return {
        **payload_head(attributes, category_values, classes, input_kind, params, pruning_changed),
        "pruned_tree": tree_to_json(pruned),
        "unpruned_tree": tree_to_json(unpruned) if unpruned_json is None else unpruned_json,
    }


def write_tree_model(path, payload: dict[str, Any], attributes, label_names: list[str], domain: str | None = None):
    """Write a `tree_payload` through the shared versioned envelope."""
    from soccerdecide.modelfile import write_model_file

    return write_model_file(path, KIND, payload, kind_version=KIND_VERSION, feature_names=[a.name for a in attributes],
                            label_names=list(label_names), domain=domain)


_PRUNED, _UNPRUNED = "\x00soccerdecide pruned tree\x00", "\x00soccerdecide unpruned tree\x00"


def write_tree_model_nodes(path, head: dict[str, Any], pruned: Node, unpruned: Node, attributes,
                           label_names: list[str], domain: str | None = None):
    """`write_tree_model(path, {**head, "pruned_tree": tree_to_json(pruned), "unpruned_tree":
    tree_to_json(unpruned)}, ...)`, the same bytes, with the node lists written straight from the
    nodes (`treejson`: the generic indented writer spends most of a big tree's save on them)."""
    from soccerdecide.atomicio import atomic_write
    from soccerdecide.learn.c45 import treejson
    from soccerdecide.modelfile import dumps_model, model_document

    doc = model_document(KIND, {**head, "pruned_tree": _PRUNED, "unpruned_tree": _UNPRUNED}, check=False,
                         kind_version=KIND_VERSION, feature_names=[a.name for a in attributes],
                         label_names=list(label_names), domain=domain)
    text: str | None = dumps_model(doc)
    for placeholder, root in ((_PRUNED, pruned), (_UNPRUNED, unpruned)):
        text = treejson.splice(text, placeholder, lambda depth, r=root: treejson.indented(r, depth)) \
            if text is not None else None
    if text is None:  # a value JSON cannot hold: the generic writer names it
        return write_tree_model(path, {**head, "pruned_tree": tree_to_json(pruned),
                                       "unpruned_tree": tree_to_json(unpruned)}, attributes, label_names, domain)
    with atomic_write(path) as fh:
        fh.write(text)
    return Path(path)


def save_model(model, path, domain: str | None = None, tree: str = "default"):
    """Write `model` (a fitted C45Classifier) through the shared versioned envelope; `tree` as in
    `model_payload` (which of its trees the file predicts with)."""
    from sklearn.utils.validation import check_is_fitted

    check_is_fitted(model, "tree_")
    return write_tree_model(path, model_payload(model, tree), model.attributes_, list(model.tree_.class_names),
                            domain)


def model_from_document(doc: dict[str, Any], source: str):
    """Rebuild a fitted C45Classifier from a validated envelope; errors name `source`."""
    from soccerdecide.learn.c45.classifier import C45Classifier

    m = doc["model"]

    def need(key: str, typ: type | tuple[type, ...]):
        if not isinstance(m.get(key), typ):
            raise ModelFileError(f"{source}: model field '{key}' is missing or of the wrong type")
        return m[key]

    params = need("params", dict)
    classes = need("classes", list)
    features = need("features", list)
    input_kind = need("input", str)
    if input_kind not in ("array", "dataframe"):
        raise ModelFileError(f"{source}: model field 'input' must be 'array' or 'dataframe'")
    if not classes:
        raise ModelFileError(f"{source}: model field 'classes' is empty")
    if not all(is_label(c) for c in classes) or len(set(map(repr, classes))) != len(classes):
        raise ModelFileError(f"{source}: model field 'classes' must hold distinct strings or numbers")
    kinds = {"min_objs": "int", "cf": "number", "subset": "bool", "gain_ratio": "bool", "prune": "bool"}
    for key, kind in kinds.items():  # `true` is no integer and 1 is no boolean
        v = params.get(key)
        ok = (isinstance(v, bool) if kind == "bool" else isinstance(v, int | float) and not isinstance(v, bool)
              and (kind == "number" or isinstance(v, int)))
        if key in params and not ok:
            raise ModelFileError(f"{source}: model field 'params.{key}' must be a{'n' if kind == 'int' else ''} "
                                 f"{'integer' if kind == 'int' else kind}, got {v!r}")
    try:
        model = C45Classifier(min_objs=int(params["min_objs"]), cf=float(params["cf"]),
                              subset=bool(params["subset"]), gain_ratio=bool(params["gain_ratio"]),
                              prune=bool(params["prune"]))
    except (KeyError, TypeError, ValueError):
        raise ModelFileError(f"{source}: model field 'params' needs min_objs, cf, subset, gain_ratio, prune") from None
    attrs: list[Attribute] = []
    raw: list[Any] = []
    for i, f in enumerate(features):
        if not isinstance(f, dict) or not isinstance(f.get("name"), str) or f.get("type") not in ("continuous", "discrete"):
            raise ModelFileError(f"{source}: feature {i} needs a 'name' and a 'type' of continuous or discrete")
        if f["type"] == "discrete":
            vals, rv = f.get("values"), f.get("raw_values")
            if not isinstance(vals, list) or not isinstance(rv, list) or len(vals) != len(rv):
                raise ModelFileError(f"{source}: discrete feature {f['name']!r} needs 'values' and 'raw_values' of equal length")
            attrs.append(Attribute(f["name"], "discrete", tuple(str(v) for v in vals)))
            raw.append(list(rv))
        else:
            attrs.append(Attribute(f["name"], "continuous"))
            raw.append(None)
    if [a.name for a in attrs] != list(doc["feature_names"]):
        raise ModelFileError(f"{source}: 'feature_names' do not match the model's features")
    n_classes = len(classes)
    class_names = [str(c) for c in doc["label_names"]]
    if len(class_names) != n_classes:
        raise ModelFileError(f"{source}: 'label_names' has {len(class_names)} names for {n_classes} classes")
    pruned = tree_from_json(m.get("pruned_tree"), attrs, n_classes, source, "pruned_tree")
    unpruned = tree_from_json(m.get("unpruned_tree"), attrs, n_classes, source, "unpruned_tree")
    model.classes_ = np.asarray(classes)
    model.input_kind_ = input_kind
    model.n_features_in_ = len(attrs)
    if input_kind == "dataframe":
        model.feature_names_in_ = np.asarray([a.name for a in attrs], dtype=object)
    model.feature_is_discrete_ = np.asarray([a.is_discrete for a in attrs], dtype=bool)
    model.category_values_ = raw
    model._set_attributes([a.name for a in attrs])
    model.attributes_ = attrs
    model.tree_unpruned_ = C45Tree(unpruned, list(attrs), class_names)
    model.tree_pruned_ = C45Tree(pruned, list(attrs), class_names)
    model.pruning_changed_ = bool(m.get("pruning_changed", True))
    model._finish()
    return model


def load_model(path):
    """Read and validate a "c45" model file; returns a fitted C45Classifier."""
    from soccerdecide.modelfile import read_model_file, rebuild

    doc = read_model_file(path, expected_kind=KIND, supported_kind_version=KIND_VERSION)
    return rebuild(model_from_document, doc, str(path))


class _EngineDecider:
    """`decide_one(x)` -> class index, the decision engine's contract."""

    def __init__(self, model) -> None:
        self.model = model

    def decide_one(self, x) -> int:
        return self.model.decide_index(x)


def engine_loader(doc: dict[str, Any], source: str):
    """Decision-engine loader for "c45" model files: (decider, class codes into label_names)."""
    model = model_from_document(doc, source)
    return _EngineDecider(model), np.arange(len(model.classes_), dtype=np.int64)
