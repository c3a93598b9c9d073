"""Ahead-of-time compiled kernels (`learn/_aot.py`): the signature spelling, each kernel module's
exports, the type guard that hands other argument types to numba's JIT, and a C4.5 process that
runs its kernels compiled without numba."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soccerdecide.learn import _aot
from soccerdecide.learn.c45 import kernels
from soccerdecide.learn.fuzzy import _kernels as fuzzy_kernels

DATA = Path(__file__).parent / "c45" / "data"


def test_signature_spelling():
    assert _aot.numba_signature("f8", "i8 f8[::1] b1 f4[:,::1]") == "float64(int64, float64[::1], bool, float32[:,::1])"
    assert _aot.numba_signature(["i8[:,::1]", "f8[:,::1]"], "b1[::1]") == \
        "Tuple((int64[:,::1], float64[:,::1]))(bool[::1])"


@pytest.mark.parametrize("module", [kernels, fuzzy_kernels], ids=["c45", "fuzzy"])
def test_every_export_is_a_kernel_with_its_arity(module):
    import ast
    import inspect

    # arity from the kernels' source: once the compiled module is loaded the module attribute is the
    # type guard (`*values`), whatever ran before this test in the process
    defs = {node.name: len(node.args.args) for node in ast.walk(ast.parse(inspect.getsource(module)))
            if isinstance(node, ast.FunctionDef)}
    for name, (_, args) in module.AOT_EXPORTS.items():
        assert name in module.KERNELS
        assert len(args.split()) == defs[name], name


def test_the_guard_calls_the_compiled_code_only_with_the_exported_types():
    calls = []

    def compiled(*values):
        calls.append("aot")
        return "aot"

    def fallback(name):
        def jit(*values):
            calls.append("jit")
            return "jit"
        return jit

    f = _aot.guarded("k", compiled, "i8 f8 b1 f8[:,::1] i8[::1]", fallback)
    good = (3, 0.5, True, np.zeros((2, 3)), np.arange(4, dtype=np.int64))
    assert f(*good) == "aot"
    assert f(np.int64(3), 1, np.bool_(False), *good[3:]) == "aot"  # numpy scalars; an int for a float
    for bad in ((3.0, *good[1:]),  # a float for an int
                (True, *good[1:]),  # a bool for an int
                (3, 0.5, 1, *good[3:]),  # an int for a bool
                (*good[:3], np.zeros((3, 2)).T, good[4]),  # not C-contiguous
                (*good[:3], np.zeros((2, 3), np.float32), good[4]),  # another dtype
                (*good[:3], np.zeros(6), good[4]),  # another number of dimensions
                (*good[:4], np.arange(8, dtype=np.int64)[::2]),  # a strided view
                (*good[:4], [0, 1, 2]),  # not an array
                good[:4]):  # another number of arguments
        calls.clear()
        assert f(*bad) == "jit", bad
        assert calls == ["jit"]


def test_a_c45_process_runs_the_kernels_compiled_without_importing_numba(tmp_path):
    """Compiled for every job (`SOCCERDECIDE_NUMBA=1`), a `soccerdecide c45` process loads the built
    extension module and never imports numba or scipy; its report is the plain-Python one."""
    module = vars(kernels)
    if _aot.load(module, build=True) is None:  # builds it once per install (like numba's cache)
        where = _aot.folder(module)
        note = where / f"{_aot.module_name(module)}.failed"
        pytest.skip(f"no ahead-of-time kernels on this machine: {note.read_text()[-300:] if note.is_file() else ''}")
    for ext in ("names", "data"):
        (tmp_path / f"iris.{ext}").write_bytes((DATA / f"iris.{ext}").read_bytes())
    probe = ("import sys; from soccerdecide.cli import main; sys.argv = ['soccerdecide', 'c45', '-f', 'iris', "
             "'--date', 'X']; main(); print('loaded', 'numba' in sys.modules, 'scipy' in sys.modules)")
    reports = {}
    for numba in ("1", "0"):
        env = {**os.environ, "SOCCERDECIDE_NUMBA": numba}
        reports[numba] = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, env=env, capture_output=True,
                                        text=True, check=True).stdout
    assert reports["1"].rstrip().endswith("loaded False False")
    assert reports["1"] == reports["0"]


def test_a_build_keeps_only_the_newest_versions_of_its_kernel_module(tmp_path):
    suffix = _aot._suffix()
    names = [f"_aot_kernels_{i:016x}" for i in range(5)]
    for age, name in enumerate(names):  # names[0] oldest ... names[4] newest
        for ending in (suffix, ".failed") if age == 1 else (suffix,):
            f = tmp_path / f"{name}{ending}"
            f.write_bytes(b"x")
            os.utime(f, (1000 + age, 1000 + age))
    other_module = tmp_path / f"_aot__kernels_{0:016x}{suffix}"  # the fuzzy module's: not this one's
    other_module.write_bytes(b"x")
    unrelated = tmp_path / "notes.txt"
    unrelated.write_text("keep")

    removed = _aot.remove_old_builds(tmp_path, names[0], keep=3)  # just built: names[0] (oldest mtime)

    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == sorted([f"{names[0]}{suffix}", f"{names[4]}{suffix}", f"{names[3]}{suffix}",
                           other_module.name, unrelated.name])
    assert len(removed) == 3  # names[1] (.so and .failed) and names[2]
