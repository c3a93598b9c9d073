"""numba only when it pays: a module's loops run as plain Python until a job is big enough.

Importing numba and loading compiled code from its on-disk cache costs a process about half a
second of CPU (numba's own import, its typing registries, LLVM, and the scipy it imports), which
is more than C4.5 takes in plain Python on a file of a few hundred rows (`soccerdecide c45 -f iris`
is done in a tenth of that). So the loops of a kernel module are written once, as plain Python
over numpy arrays in numba's subset with every float32 rounding spelled out, and `compile_module`
rebinds the module's kernel names to `numba.njit(cache=True)` dispatchers the first time a job is
big enough. Compiled code is cached on disk (numba's cache: the package's `__pycache__` when it is
writable, else numba's per-user cache folder, or `NUMBA_CACHE_DIR`), so only the first process
after an install or an upgrade compiles; if no cache folder is writable the kernels are compiled
in memory instead. Plain and compiled runs give identical results (tests run both).

`SOCCERDECIDE_NUMBA=0` keeps everything in plain Python, `=1` compiles for every job (tests).
Callers must look kernels up on the module at call time (`kernels.grow(...)`), not import the
names, so that they get the compiled versions once the module is compiled.
"""

from __future__ import annotations

import os
import sys
import threading

ENV = "SOCCERDECIDE_NUMBA"
_lock = threading.Lock()
_compiled: set[str] = set()
_versions: dict[str, tuple[dict, dict]] = {}  # module -> (plain functions, compiled dispatchers)


def forced() -> bool | None:
    """The environment's choice: False (`=0`), True (`=1`) or None (by job size)."""
    value = os.environ.get(ENV, "").strip().lower()
    if value in ("0", "false", "no", "off"):
        return False
    if value in ("1", "true", "yes", "on"):
        return True
    return None


def is_compiled(module_globals: dict) -> bool:
    return module_globals["__name__"] in _compiled


def wanted(module_globals: dict, work: float, threshold: float) -> bool:
    """Whether a job of `work` units should run compiled (compiling the module now if so)."""
    choice = forced()
    if choice is False:
        return False
    if is_compiled(module_globals):
        return True
    if choice is None and work < threshold:
        return False
    return compile_module(module_globals)


def compile_module(module_globals: dict) -> bool:
    """Rebind the names in the module's `KERNELS` to cached numba dispatchers (once per process).

    Returns False (and leaves the plain functions) when numba cannot be imported.
    """
    name = module_globals["__name__"]
    with _lock:
        if name in _compiled:
            return True
        if name not in _versions:
            try:
                import numba
            except ImportError:  # pragma: no cover - numba is a dependency; plain Python still works
                return False
            plain = {k: module_globals[k] for k in module_globals["KERNELS"]}
            compiled = {}
            for kernel, func in plain.items():
                try:
                    compiled[kernel] = numba.njit(cache=True)(func)
                except RuntimeError:  # pragma: no cover - no writable cache folder anywhere
                    compiled[kernel] = numba.njit(func)
            _versions[name] = (plain, compiled)
        module_globals.update(_versions[name][1])
        _compiled.add(name)
        return True


def use_plain(module_globals: dict) -> None:
    """Rebind a compiled module's kernels to their plain Python versions (tests compare the two)."""
    name = module_globals["__name__"]
    with _lock:
        if name in _compiled:
            module_globals.update(_versions[name][0])
            _compiled.discard(name)


def numba_loaded() -> bool:
    return "numba" in sys.modules
