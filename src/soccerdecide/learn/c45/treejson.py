"""A tree's node list (`export.tree_to_json`) as JSON text, written straight from the nodes.

Why: `c45 -f STEM` saves every tree twice (STEM.unpruned for c45rules, STEM.tree as a model file);
a 256,000-case tree has ~30,000 nodes, and building their dicts and then encoding them through the
generic writers (`json.dumps`, the model file's indented `modelfile.dumps_model`) cost the command
about a sixth of its run. These functions give the same text, byte for byte, from one template per
node: `compact` is `json.dumps(tree_to_json(root), separators=(",", ":"))`, `indented` is the list
as `json.dumps(..., indent=1)` writes it inside a document (tests compare both with the generic
writers). A value JSON cannot hold (NaN, infinity) returns None: the caller then goes the generic
way, which refuses it with its one-line error.
"""

from __future__ import annotations

import json

import numpy as np

from soccerdecide.learn.c45.tree import KIND_NAMES, LEAF, SUBSET, THRESHOLD, Node

_repr = float.__repr__


class NodeTexts:
    """Every node's values of one tree written out once (float reprs are most of the cost), in
    preorder, for `compact` and `indented` (STEM.unpruned and STEM.tree hold the same tree)."""

    def __init__(self, root: Node) -> None:
        self.root = root
        nodes = root.iter_nodes()
        index = {id(n): i for i, n in enumerate(nodes)}
        dists = np.array([n.class_dist for n in nodes], dtype=np.float64).reshape(len(nodes), -1).tolist()
        rows = []
        for n, dist in zip(nodes, dists, strict=True):
            extra = None
            if n.kind != LEAF:
                cut = soft = subsets = None
                if n.kind == THRESHOLD:
                    cut = _repr(float(n.cut))
                    if n.soft is not None:
                        soft = [_repr(float(n.soft[0])), _repr(float(n.soft[1]))]
                if n.kind == SUBSET:
                    assert n.subsets is not None
                    subsets = [[str(v) for v in sorted(int(v) for v in s)] for s in n.subsets]
                extra = (str(int(n.attribute)), cut, soft, subsets, [str(index[id(b)]) for b in n.branches],
                         _repr(float(n.gain)), _repr(float(n.worth)))
            rows.append((KIND_NAMES[n.kind], str(int(n.leaf)), _repr(float(n.items)), _repr(float(n.errors)),
                         list(map(_repr, dist)), extra))
        self.rows = rows


def _texts(tree: Node | NodeTexts) -> NodeTexts:
    return tree if isinstance(tree, NodeTexts) else NodeTexts(tree)


def _finite(text: str) -> str | None:
    # float.__repr__ writes inf, -inf, nan; no key or kind name holds "inf" or "nan"
    return None if "inf" in text or "nan" in text else text


def compact(tree: Node | NodeTexts) -> str | None:
    """`json.dumps(tree_to_json(root), separators=(",", ":"))`."""
    parts = []
    for kind, leaf, items, errors, dist, extra in _texts(tree).rows:
        head = f'{{"kind":"{kind}","class":{leaf},"items":{items},"errors":{errors},"dist":[{",".join(dist)}]'
        if extra is None:
            parts.append(head + "}")
            continue
        attribute, cut, soft, subsets, branches, gain, worth = extra
        body = f',"attribute":{attribute}'
        if cut is not None:
            body += f',"cut":{cut}'
            if soft is not None:
                body += f',"soft":[{soft[0]},{soft[1]}]'
        if subsets is not None:
            body += ',"subsets":[' + ",".join("[" + ",".join(s) + "]" for s in subsets) + "]"
        parts.append(head + body + f',"branches":[{",".join(branches)}],"gain":{gain},"worth":{worth}}}')
    return _finite("[" + ",".join(parts) + "]")


def _block(items: list[str], outer: str) -> str:
    """A non-empty JSON list of already-written items, one per line, as indent=1 writes it."""
    inner = outer + " "
    return "[" + inner + ("," + inner).join(items) + outer + "]"


def indented(tree: Node | NodeTexts, depth: int) -> str | None:
    """The node list as `json.dumps(doc, indent=1)` writes it where its `[` ends a line indented by
    `depth` spaces (the key's line)."""
    nl0 = "\n" + " " * (depth + 1)  # a node's braces
    nl1 = nl0 + " "  # its keys
    nl2 = nl1 + " "  # the items of its lists
    k_class, k_items, k_errors = "," + nl1 + '"class": ', "," + nl1 + '"items": ', "," + nl1 + '"errors": '
    k_dist, k_attr, k_cut = "," + nl1 + '"dist": ', "," + nl1 + '"attribute": ', "," + nl1 + '"cut": '
    k_soft, k_subsets, k_branches = "," + nl1 + '"soft": ', "," + nl1 + '"subsets": ', "," + nl1 + '"branches": '
    k_gain, k_worth, end = "," + nl1 + '"gain": ', "," + nl1 + '"worth": ', nl0 + "}"
    parts = []
    for kind, leaf, items, errors, dist, extra in _texts(tree).rows:
        head = ("{" + nl1 + '"kind": "' + kind + '"' + k_class + leaf + k_items + items + k_errors + errors
                + k_dist + _block(dist, nl1))
        if extra is None:
            parts.append(head + end)
            continue
        attribute, cut, soft, subsets, branches, gain, worth = extra
        body = k_attr + attribute
        if cut is not None:
            body += k_cut + cut
            if soft is not None:
                body += k_soft + _block(soft, nl1)
        if subsets is not None:
            body += k_subsets + _block([_block(s, nl2) if s else "[]" for s in subsets], nl1)
        parts.append(head + body + k_branches + _block(branches, nl1) + k_gain + gain + k_worth + worth + end)
    return _finite(_block(parts, "\n" + " " * depth))


def splice(text: str, placeholder: str, make) -> str | None:
    """`text` with the JSON string `placeholder` (written once, as a value) replaced by
    `make(depth)`, depth = the indentation of the line it is on; None if `make` gives None or the
    placeholder is not found exactly once."""
    quoted = json.dumps(placeholder)
    if text.count(quoted) != 1:
        return None
    at = text.index(quoted)
    line_start = text.rfind("\n", 0, at) + 1
    depth = len(text[line_start:at]) - len(text[line_start:at].lstrip(" "))
    made = make(depth)
    if made is None:
        return None
    return text[:at] + made + text[at + len(quoted):]
