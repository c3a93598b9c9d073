"""STEM.unpruned: the trees a `c45` run grew, which `c45rules` turns into rules (R8's SaveTree/GetTree).

R8's c4.5 writes every trial's unpruned tree to STEM.unpruned (binary) and c4.5rules reads them
all back; ours is JSON with the attributes and classes the trees were grown from, so that
c45rules can refuse, in one line, trees that do not belong to the names file it reads.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from soccerdecide.errors import DataError
from soccerdecide.learn.c45.tree import Attribute, Node

FORMAT = "soccerdecide-c45-trees"
VERSION = 1


def save_trees(path: str | Path, trees: list[Node], attributes: list[Attribute], class_names: list[str],
               node_lists: list[list] | None = None) -> Path:
    """Write the trees (in trial order) atomically; `node_lists`: their `tree_to_json` if made already
    (else the node lists are written straight from the nodes, `treejson.compact`: the same bytes)."""
    from soccerdecide.atomicio import atomic_write
    from soccerdecide.learn.c45 import treejson
    from soccerdecide.learn.c45.export import tree_to_json

    doc = {"format": FORMAT, "version": VERSION,
           "attributes": [{"name": a.name, "type": a.kind, **({"values": list(a.values)} if a.is_discrete else {})}
                          for a in attributes],
           "classes": list(class_names),
           "trees": node_lists if node_lists is not None else _TREES}
    text = json.dumps(doc, separators=(",", ":"))  # dumps: json's C encoder (dump's is Python)
    if node_lists is None:
        texts = [treejson.compact(t) for t in trees]
        spliced = None if None in texts else treejson.splice(text, _TREES, lambda _depth: "[" + ",".join(texts) + "]")
        if spliced is None:  # a value JSON cannot hold: json names it
            doc["trees"] = [tree_to_json(t) for t in trees]
            spliced = json.dumps(doc, separators=(",", ":"))
        text = spliced
    p = Path(path)
    with atomic_write(p) as fh:
        fh.write(text + "\n")
    return p


_TREES = "\x00soccerdecide trees\x00"


def load_trees(path: str | Path, attributes: list[Attribute], class_names: list[str]) -> list[Node]:
    """Read the trees back, checking they were grown from these attributes and classes."""
    from soccerdecide.errors import ModelFileError
    from soccerdecide.learn.c45.export import tree_from_json

    p = Path(path)
    stem = p.with_suffix("")
    hint = f"run `soccerdecide c45 -f {stem}` first (c4.5rules reads the trees c4.5 saved)"
    try:
        doc: Any = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DataError(f"cannot open file (not found): {hint}", file=p) from None
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise DataError(f"not a tree file of soccerdecide c45 (R8's binary trees are not read): {hint}",
                        file=p) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise DataError(f"not a tree file of soccerdecide c45: {hint}", file=p)
    if doc.get("version") != VERSION:
        raise DataError(f"tree file version {doc.get('version')!r} is not {VERSION}: {hint}", file=p)
    mine = [{"name": a.name, "type": a.kind, **({"values": list(a.values)} if a.is_discrete else {})}
            for a in attributes]
    theirs = doc.get("attributes")
    if isinstance(theirs, list) and len(theirs) == len(mine):
        # "discrete N" values are collected from the data: the saved trees must know at least as many
        theirs = [t if not (isinstance(t, dict) and "values" in t and "values" in m
                            and m["values"][:len(t["values"])] == t["values"]) else {**t, "values": m["values"]}
                  for t, m in zip(theirs, mine, strict=True)]
    if theirs != mine or doc.get("classes") != list(class_names):
        raise DataError(f"the trees were grown from other attributes or classes than {stem}.names: {hint}", file=p)
    trees = doc.get("trees")
    if not isinstance(trees, list) or not trees:
        raise DataError(f"holds no trees: {hint}", file=p)
    try:
        return [tree_from_json(t, attributes, len(class_names), str(p), f"tree {i}") for i, t in enumerate(trees)]
    except ModelFileError as exc:
        raise DataError(str(exc)) from None
