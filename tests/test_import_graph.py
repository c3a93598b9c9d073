"""The layer rules of docs/DESIGN.md ("Boundaries") as a test: who may import whom, and no cycles.

Every module under src/soccerdecide is parsed with `ast` (nothing is imported, so lazy imports inside
functions count too: a cycle hidden by a lazy import is still a cycle). Each module belongs to a unit:
a top-level subpackage (`learn`, `data`, `engine`, ...), one of the 2D domain's three parts
(`soccer2d.server`, `soccer2d.team`, `soccer2d.labels`) or a top-level module (`errors`, `atomicio`,
...). The test fails on an import that a rule forbids, naming the file and line, and on a cycle
between units. The package root (`soccerdecide/__init__.py`: the version, the Gymnasium hook) is
imported by everything and is left out of the cycle check.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
ROOT = "soccerdecide"

SUBPACKAGES = ("learn", "data", "engine", "humanoid", "soccer2d", "web", "experiments", "cli", "codegen")
SOCCER2D_PARTS = ("soccer2d.server", "soccer2d.team", "soccer2d.labels")
DOMAINS = ("humanoid", *SOCCER2D_PARTS)
ON_TOP = ("web", "experiments", "cli")

# unit -> units it must not import (the Boundaries section of docs/DESIGN.md)
FORBIDDEN: dict[str, tuple[str, ...]] = {
    "learn": (*DOMAINS, "engine", *ON_TOP, "codegen"),
    "data": ("learn", *DOMAINS, "engine", *ON_TOP, "codegen"),
    "humanoid": (*SOCCER2D_PARTS, "engine", *ON_TOP, "codegen"),
    "soccer2d.server": ("soccer2d.team", "soccer2d.labels", "humanoid", "engine", *ON_TOP, "codegen"),
    "soccer2d.team": ("soccer2d.labels", "humanoid", "engine", *ON_TOP, "codegen"),
    "soccer2d.labels": ("humanoid", "engine", *ON_TOP, "codegen"),
    "engine": (*ON_TOP, "codegen"),
    "codegen": (*DOMAINS, "engine", *ON_TOP),
    "web": ("experiments", "cli", "codegen"),
    "experiments": ("cli", "codegen"),
}
# importers allowed for units only the command line may use
ONLY_FROM: dict[str, tuple[str, ...]] = {"cli": ("cli", "__main__"), "codegen": ("codegen", "cli")}


@dataclass(frozen=True)
class Import:
    module: str  # importing module, dotted
    target: str  # imported module (or module.name for `from package import name`), dotted
    path: Path
    line: int


def unit_of(module: str) -> str:
    """'soccerdecide.soccer2d.team.rcss.world' -> 'soccer2d.team'; 'soccerdecide.learn.c45.tree' -> 'learn';
    'soccerdecide.errors' -> 'errors'; the package root -> 'soccerdecide'."""
    parts = module.split(".")[1:]
    if not parts or parts[0].startswith("__version"):
        return ROOT
    if parts[0] == "soccer2d" and len(parts) > 1:
        return f"soccer2d.{parts[1]}"
    return parts[0]


def module_name(path: Path, src: Path) -> str:
    parts = path.relative_to(src).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(src: Path, package: str = ROOT) -> list[Import]:
    """Every import of a `package` module inside `package`, with where it is written."""
    found = []
    for path in sorted((src / package).rglob("*.py")):
        module = module_name(path, src)
        here = module if path.name == "__init__.py" else module.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = here.split(".")[: len(here.split(".")) - (node.level - 1)]
                    base = ".".join([*up, *([node.module] if node.module else [])])
                # `from soccerdecide.soccer2d.team import actions` imports the module team.actions
                targets = [f"{base}.{alias.name}" for alias in node.names]
            else:
                continue
            found += [Import(module, t, path, node.lineno) for t in targets if t.split(".")[0] == package]
    return found


def violations(imports: list[Import], src: Path) -> list[str]:
    out = []
    for imp in imports:
        src_unit, dst_unit = unit_of(imp.module), unit_of(imp.target)
        if src_unit == dst_unit or dst_unit == ROOT:
            continue
        where = f"{imp.path.relative_to(src)}:{imp.line}"
        if dst_unit in FORBIDDEN.get(src_unit, ()):
            out.append(f"{where}: {src_unit} must not import {dst_unit} ({imp.target})")
        elif dst_unit in ONLY_FROM and src_unit not in ONLY_FROM[dst_unit]:
            out.append(f"{where}: only {' and '.join(ONLY_FROM[dst_unit])} may import {dst_unit} ({imp.target})")
        elif src_unit not in SUBPACKAGES + SOCCER2D_PARTS + (ROOT, "__main__", "_gym_hook") and (
                dst_unit in SUBPACKAGES + SOCCER2D_PARTS):
            out.append(f"{where}: the shared module {src_unit} must not import the subpackage {dst_unit} ({imp.target})")
    return out


def unit_cycles(imports: list[Import]) -> list[list[str]]:
    """Cycles of the unit graph (one per strongly connected component of more than one unit), each as a
    path that starts and ends at the same unit, with the module import behind each edge."""
    graph: dict[str, dict[str, Import]] = defaultdict(dict)
    for imp in imports:
        a, b = unit_of(imp.module), unit_of(imp.target)
        if a != b and ROOT not in (a, b):
            graph[a].setdefault(b, imp)
    # Tarjan's strongly connected components
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                components.append(comp)

    for v in sorted(graph):
        if v not in index:
            visit(v)
    cycles = []
    for comp in components:  # one concrete cycle through the component, by breadth-first search
        members, start = set(comp), min(comp)
        paths = {start: [start]}
        queue = [start]
        while queue:
            v = queue.pop(0)
            for w in sorted(graph[v]):
                if w == start:
                    path = paths[v] + [start]
                    cycles.append([f"{a} ({graph[a][b].path.name}:{graph[a][b].line} imports {graph[a][b].target})"
                                   for a, b in zip(path, path[1:], strict=False)])
                    queue = []
                    break
                if w in members and w not in paths:
                    paths[w] = paths[v] + [w]
                    queue.append(w)
    return cycles


def test_no_module_imports_across_a_forbidden_boundary():
    imports = imports_of(SRC)
    assert len(imports) > 500  # the parser found the package's imports
    assert violations(imports, SRC) == []


def test_no_cycle_between_subpackages():
    assert unit_cycles(imports_of(SRC)) == []


def test_the_2d_domain_is_three_parts_and_nothing_flat():
    """soccer2d/ holds only its three parts (and its docstring): a new module goes into one of them."""
    folder = SRC / ROOT / "soccer2d"
    assert sorted(p.name for p in folder.iterdir() if p.name != "__pycache__") == [
        "__init__.py", "labels", "server", "team"]


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = tmp_path / ROOT / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


@pytest.mark.parametrize("name, text, message", [
    ("soccer2d/server/match.py", "from soccerdecide.soccer2d.team.teams import make_team\n",
     "soccer2d/server/match.py:1: soccer2d.server must not import soccer2d.team (soccerdecide.soccer2d.team.teams.make_team)"),
    ("soccer2d/team/scheme.py", "def f():\n    from soccerdecide.soccer2d.labels import replay\n",
     "soccer2d/team/scheme.py:2: soccer2d.team must not import soccer2d.labels (soccerdecide.soccer2d.labels.replay)"),
    ("learn/tree.py", "import soccerdecide.humanoid.world\n",
     "learn/tree.py:1: learn must not import humanoid (soccerdecide.humanoid.world)"),
    ("soccer2d/team/teams.py", "from ...engine import soccer2d\n",
     "soccer2d/team/teams.py:1: soccer2d.team must not import engine (soccerdecide.engine.soccer2d)"),
    ("web/app.py", "from soccerdecide.codegen import emit\n",
     "web/app.py:1: web must not import codegen (soccerdecide.codegen.emit)"),
    ("engine/x.py", "from soccerdecide.cli import main\n",
     "engine/x.py:1: engine must not import cli (soccerdecide.cli.main)"),
    ("atomicio.py", "from soccerdecide.data import io\n",
     "atomicio.py:1: the shared module atomicio must not import the subpackage data (soccerdecide.data.io)"),
])
def test_a_forbidden_import_is_reported_with_file_and_line(tmp_path, name, text, message):
    src = _package(tmp_path, {"__init__.py": "", name: text})
    assert [v.replace("\\", "/") for v in violations(imports_of(src), src)] == [f"soccerdecide/{message}"]


def test_an_allowed_import_is_not_reported(tmp_path):
    src = _package(tmp_path, {"__init__.py": "", "soccer2d/labels/replay.py":
                              "from soccerdecide.soccer2d.server.logs import rcg\nfrom soccerdecide.soccer2d.team import "
                              "attributes\nfrom soccerdecide import __version__\nfrom soccerdecide.data import io\n",
                              "cli/x_cmd.py": "from soccerdecide.codegen import emit\n"})
    assert violations(imports_of(src), src) == []


def test_a_cycle_hidden_by_a_lazy_import_is_found(tmp_path):
    """The shape of the cycle issue 21 broke: experiments.demo imported cli.main, cli imports experiments."""
    src = _package(tmp_path, {
        "__init__.py": "",
        "cli/demo_cmd.py": "def run():\n    from soccerdecide.experiments.demo import run_demo\n",
        "experiments/demo.py": "from soccerdecide.cli import main\n",
        "engine/e.py": "from soccerdecide.learn import c45\n",
    })
    cycles = unit_cycles(imports_of(src))
    assert cycles == [["cli (demo_cmd.py:2 imports soccerdecide.experiments.demo.run_demo)",
                       "experiments (demo.py:1 imports soccerdecide.cli.main)"]]
    # a chain without a way back is no cycle
    assert unit_cycles(imports_of(_package(tmp_path / "ok", {"__init__.py": "", "engine/e.py":
                                                             "from soccerdecide.learn import c45\n"}))) == []
