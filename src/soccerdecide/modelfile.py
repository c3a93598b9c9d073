"""Versioned JSON model files shared by every learner and read by the decision engine.

One envelope for all model kinds, so the engine can check a file before trusting it:

    {"format": "soccerdecide-model", "format_version": 1,
     "kind": "frbcs" | "c45" | "mlp", "kind_version": N,
     "written_by": "soccerdecide 0.1.0",
     "feature_names": [...], "label_names": [...], "domain": "humanoid" | "soccer2d" | null,
     "model": {...kind-specific payload...}}

The output is deterministic (no timestamps, fixed key order, repr-exact floats), so the same model
gives the same bytes. Reading validates the envelope and fails with one line naming the file.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from soccerdecide import __version__, strictjson
from soccerdecide.atomicio import atomic_write
from soccerdecide.errors import ModelFileError

FORMAT_NAME = "soccerdecide-model"
FORMAT_VERSION = 1


def is_int(value: Any) -> bool:
    """An integer of JSON, not `true`/`false` (Python's bool is an int)."""
    return isinstance(value, int) and not isinstance(value, bool)


def is_number(value: Any) -> bool:
    """A finite JSON number, not `true`/`false`."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def number_array(value: Any, where: str, source: str) -> list:
    """`value` (a number or nested lists of numbers) checked: every leaf a finite number, no booleans.

    Returns it unchanged; a bad leaf is one `ModelFileError` line naming the file and the field.
    """
    stack = [(value, where)]
    while stack:
        v, w = stack.pop()
        if isinstance(v, list):
            stack.extend((x, f"{w}[{i}]") for i, x in enumerate(v))
        elif not is_number(v):
            got = "true/false" if isinstance(v, bool) else type(v).__name__
            raise ModelFileError(f"{source}: {w}: expected a finite number, got {got}")
    return value


def _check_finite(obj: Any, where: str = "model") -> None:
    if isinstance(obj, float) and not math.isfinite(obj):
        raise ModelFileError(f"cannot save a non-finite number at {where}")
    if isinstance(obj, dict):
        for k, v in obj.items():
            _check_finite(v, f"{where}.{k}")
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _check_finite(v, f"{where}[{i}]")


def model_document(
    kind: str,
    model: dict[str, Any],
    *,
    kind_version: int,
    feature_names: list[str],
    label_names: list[str],
    domain: str | None = None,
    check: bool = True,
) -> dict[str, Any]:
    """Build the envelope dictionary (what `write_model_file` writes); `check`: refuse non-finite
    numbers now (`write_model_file` lets the serialiser find them, one pass less)."""
    doc = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "kind": kind,
        "kind_version": int(kind_version),
        "written_by": f"soccerdecide {__version__}",
        "feature_names": [str(n) for n in feature_names],
        "label_names": [str(n) for n in label_names],
        "domain": domain,
        "model": model,
    }
    if check:
        _check_finite(model)
    return doc


def dumps_model(doc: dict[str, Any]) -> str:
    """Serialise deterministically (same document, same bytes): `json.dumps(doc, indent=1,
    allow_nan=False)`, written by `_indented`, which gives the same text several times faster
    (json's indenting encoder is pure Python; a 256,000-row C4.5 tree is millions of values)."""
    out: list[str] = []
    try:
        _indented(doc, "\n", out)
    except _NotPlain:
        return json.dumps(doc, indent=1, allow_nan=False) + "\n"
    out.append("\n")
    return "".join(out)


class _NotPlain(Exception):
    """A value `_indented` leaves to the json module (a non-string key, a subclass, an unknown type)."""


_encode_string = json.encoder.encode_basestring_ascii
_float_repr = float.__repr__
_int_repr = int.__repr__
_NUMBERS = {int, float}


def _indented(obj: Any, newline: str, out: list[str]) -> None:
    """Append `obj` as json.dumps(indent=1) writes it at the depth whose line break is `newline`."""
    t = type(obj)
    if t is str:
        out.append(_encode_string(obj))
    elif t is float:
        if obj != obj or obj in (math.inf, -math.inf):
            raise ValueError("Out of range float values are not JSON compliant: " + repr(obj))
        out.append(_float_repr(obj))
    elif t is int:
        out.append(_int_repr(obj))
    elif obj is True:
        out.append("true")
    elif obj is False:
        out.append("false")
    elif obj is None:
        out.append("null")
    elif t is dict:
        if not obj:
            out.append("{}")
            return
        inner = newline + " "
        sep = "{" + inner
        for key, value in obj.items():
            if type(key) is not str:
                raise _NotPlain
            head = sep + _encode_string(key) + ": "
            vt = type(value)  # the common scalars here rather than in a call (a tree has ~10 per node)
            if vt is float and value - value == 0.0:  # finite (inf - inf and nan - nan are nan)
                out.append(head + _float_repr(value))
            elif vt is int:
                out.append(head + _int_repr(value))
            elif vt is str:
                out.append(head + _encode_string(value))
            else:
                out.append(head)
                _indented(value, inner, out)
            sep = "," + inner
        out.append(newline + "}")
    elif t is list or t is tuple:
        if not obj:
            out.append("[]")
            return
        inner = newline + " "
        kinds = set(map(type, obj))
        if kinds <= _NUMBERS:  # a list of numbers (class weights, branches) in one join
            if float in kinds and not all(map(math.isfinite, obj)):
                raise ValueError("Out of range float values are not JSON compliant: "
                                 + repr(next(v for v in obj if not math.isfinite(v))))
            out.append("[" + inner + ("," + inner).join(map(repr, obj)) + newline + "]")
            return
        sep = "[" + inner
        for value in obj:
            out.append(sep)
            _indented(value, inner, out)
            sep = "," + inner
        out.append(newline + "]")
    else:
        raise _NotPlain


def write_model_file(path: str | Path, kind: str, model: dict[str, Any], **envelope: Any) -> Path:
    """Write a model file atomically; `envelope` takes the keyword arguments of `model_document`."""
    doc = model_document(kind, model, check=False, **envelope)
    try:
        text = dumps_model(doc)
    except ValueError:
        _check_finite(model)  # the one-line error naming the field
        raise
    with atomic_write(path) as fh:
        fh.write(text)
    return Path(path)


def parse_model_document(
    text: str, source: str, *, expected_kind: str | None = None, supported_kind_version: int | None = None
) -> dict[str, Any]:
    """Validate an envelope given as text; `source` names the file in error messages."""
    try:
        doc = strictjson.loads(text)  # no NaN/Infinity, no 1e999, nesting bounded: one line, never a crash
    except strictjson.StrictJSONError as exc:
        where = f" at line {exc.lineno}, column {exc.colno}" if exc.lineno is not None else ""
        raise ModelFileError(f"{source}: not a valid model file (JSON error{where}: {exc.msg})") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT_NAME:
        raise ModelFileError(f"{source}: not a soccerdecide model file (no \"format\": \"{FORMAT_NAME}\")")
    fv = doc.get("format_version")
    if not is_int(fv):
        raise ModelFileError(f"{source}: field 'format_version' is missing or not an integer")
    if fv > FORMAT_VERSION:
        raise ModelFileError(
            f"{source}: written by a newer soccerdecide (format_version {fv} > {FORMAT_VERSION}); upgrade to read it"
        )
    for field, typ in (("kind", str), ("kind_version", int), ("feature_names", list),
                       ("label_names", list), ("model", dict)):
        if not isinstance(doc.get(field), typ) or (typ is int and not is_int(doc[field])):
            raise ModelFileError(f"{source}: field '{field}' is missing or not a {typ.__name__}")
    if expected_kind is not None and doc["kind"] != expected_kind:
        raise ModelFileError(f"{source}: holds a '{doc['kind']}' model, expected '{expected_kind}'")
    if supported_kind_version is not None and doc["kind_version"] > supported_kind_version:
        raise ModelFileError(
            f"{source}: '{doc['kind']}' model version {doc['kind_version']} is newer than this soccerdecide "
            f"supports ({supported_kind_version}); upgrade to read it"
        )
    return doc


def read_model_file(
    path: str | Path, *, expected_kind: str | None = None, supported_kind_version: int | None = None
) -> dict[str, Any]:
    """Read and validate a model file; errors are one `ModelFileError` line naming the file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelFileError(f"{p}: no such model file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{p}: cannot read model file ({exc})") from None
    return parse_model_document(
        text, str(p), expected_kind=expected_kind, supported_kind_version=supported_kind_version
    )


def rebuild(loader, doc: dict[str, Any], source: str, *args: Any) -> Any:
    """`loader(doc, source, *args)`, with any failure of a broken payload as one ModelFileError line.

    The loaders check every field they know; this is the net under them (a value of a shape no check
    foresaw must still be one line naming the file, never a traceback)."""
    try:
        return loader(doc, source, *args)
    except ModelFileError:
        raise
    except (TypeError, ValueError, KeyError, IndexError, AttributeError, OverflowError) as exc:
        text = " ".join(str(exc).split())[:160]
        raise ModelFileError(f"{source}: broken '{doc.get('kind')}' model ({type(exc).__name__}: {text})") from None


def is_label(value: Any) -> bool:
    """A class label a model file may hold: a string or a (non-boolean) number."""
    return isinstance(value, str) or is_number(value)
