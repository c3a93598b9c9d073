"""Dataset schema: which columns are features (with units), which is the label, which are bookkeeping.

The schema travels with the data (a sidecar `.json` next to a CSV, Parquet file metadata, ARFF and
C4.5 headers), so a file read back is the same table with the same meaning.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any, Literal

from soccerdecide.errors import DataError

ColumnKind = Literal["continuous", "discrete"]
BookkeepingKind = Literal["int", "float", "str"]


@dataclass(frozen=True)
class Feature:
    """A feature column: numeric (continuous) or discrete with declared integer-coded values."""

    name: str
    unit: str = ""
    description: str = ""
    kind: ColumnKind = "continuous"
    values: tuple[str, ...] = ()  # discrete only: value names; the data hold codes 0..len-1

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["values"] = list(self.values)
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Feature:
        if d.get("kind", "continuous") not in ("continuous", "discrete"):
            raise ValueError(f"feature kind {d.get('kind')!r} is not continuous or discrete")
        if d.get("kind") == "discrete" and not d.get("values"):
            raise ValueError(f"discrete feature {d.get('name')!r} lists no values")
        return cls(
            name=str(d["name"]),
            unit=str(d.get("unit", "")),
            description=str(d.get("description", "")),
            kind=d.get("kind", "continuous"),
            values=tuple(str(v) for v in d.get("values", ())),
        )


@dataclass(frozen=True)
class Bookkeeping:
    """A column that is not a feature (episode, cycle, time, operator, ...)."""

    name: str
    kind: BookkeepingKind = "int"
    unit: str = ""

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Bookkeeping:
        if d.get("kind", "int") not in ("int", "float", "str"):
            raise ValueError(f"bookkeeping kind {d.get('kind')!r} is not int, float or str")
        return cls(name=str(d["name"]), kind=d.get("kind", "int"), unit=str(d.get("unit", "")))


@dataclass(frozen=True)
class Schema:
    """Column layout and label set of a dataset.

    `classes` are the label values exactly as written in files (e.g. "0".."5" for seed A's skills);
    `class_names` are readable names (e.g. "FORWARD_WALK"); the in-memory labels are codes into both.
    """

    features: tuple[Feature, ...]
    label: str
    classes: tuple[str, ...]
    class_names: tuple[str, ...] = ()
    bookkeeping: tuple[Bookkeeping, ...] = ()
    allow_nan: bool = False  # NaN in a feature = unknown value (C4.5 semantics); inf never allowed
    name: str = ""

    def __post_init__(self) -> None:
        if not self.class_names:
            object.__setattr__(self, "class_names", tuple(self.classes))
        names = [f.name for f in self.features] + [self.label] + [b.name for b in self.bookkeeping]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise DataError(f"schema has duplicate column names: {', '.join(dupes)}")
        if len(self.class_names) != len(self.classes):
            raise DataError("schema: class_names and classes differ in length")
        if len(set(self.classes)) != len(self.classes):
            raise DataError("schema: duplicate class values")

    @property
    def feature_names(self) -> list[str]:
        return [f.name for f in self.features]

    @property
    def bookkeeping_names(self) -> list[str]:
        return [b.name for b in self.bookkeeping]

    @property
    def column_order(self) -> list[str]:
        """Column order in files: features, then label, then bookkeeping (seed A's Figure 3 order)."""
        return self.feature_names + [self.label] + self.bookkeeping_names

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "features": [f.to_dict() for f in self.features],
            "label": self.label,
            "classes": list(self.classes),
            "class_names": list(self.class_names),
            "bookkeeping": [b.to_dict() for b in self.bookkeeping],
            "allow_nan": self.allow_nan,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any], source: str = "schema") -> Schema:
        try:
            return cls(
                features=tuple(Feature.from_dict(f) for f in d["features"]),
                label=str(d["label"]),
                classes=tuple(str(c) for c in d["classes"]),
                class_names=tuple(str(c) for c in d.get("class_names", ())),
                bookkeeping=tuple(Bookkeeping.from_dict(b) for b in d.get("bookkeeping", ())),
                allow_nan=bool(d.get("allow_nan", False)),
                name=str(d.get("name", "")),
            )
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            reason = exc.reason if isinstance(exc, DataError) else f"{type(exc).__name__}: {exc}"
            raise DataError(f"schema is incomplete or malformed ({reason})", file=source) from None


@dataclass(frozen=True)
class Provenance:
    """Where a dataset came from: enough to make it again."""

    source: str = ""
    seed: int | None = None
    tool_version: str = ""
    created_at: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"source": self.source, "seed": self.seed, "tool_version": self.tool_version,
                "created_at": self.created_at, "extra": dict(self.extra)}

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> Provenance:
        d = d or {}
        if not isinstance(d, dict) or not isinstance(d.get("extra", {}), dict):
            raise DataError("provenance must be an object (with an object 'extra')")
        seed = d.get("seed")
        if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool)):
            raise DataError(f"provenance seed must be an integer, got {seed!r}")
        return cls(source=str(d.get("source", "")), seed=None if seed is None else int(seed),
                   tool_version=str(d.get("tool_version", "")), created_at=str(d.get("created_at", "")),
                   extra=dict(d.get("extra", {})))


def schema_document(text: str | bytes, source: str, what: str = "schema") -> tuple[Schema, Provenance]:
    """The schema and provenance stored as JSON in a file (a sidecar, an ARFF/C4.5 comment, Parquet
    metadata), validated: anything malformed is one `DataError` naming `source`."""
    from soccerdecide import strictjson

    try:
        doc = strictjson.loads(text)
    except strictjson.StrictJSONError as exc:
        where = f"line {exc.lineno}: " if exc.lineno is not None else ""
        raise DataError(f"{what} is not valid JSON ({where}{exc.msg})", file=source) from None
    if not isinstance(doc, dict) or not isinstance(doc.get("schema"), dict):
        raise DataError(f"{what} has no 'schema' object", file=source)
    schema = Schema.from_dict(doc["schema"], source=source)
    try:
        prov = Provenance.from_dict(doc.get("provenance"))
    except DataError as exc:
        raise DataError(exc.reason, file=source) from None
    return schema, prov
