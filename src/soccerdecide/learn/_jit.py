"""numba only when it pays: a module's loops run as plain Python until a job is big enough.

Importing numba and loading compiled code from its on-disk cache costs a process about half a
second of CPU (numba's own import, its typing registries, LLVM), which
is more than C4.5 takes in plain Python on a file of a few hundred rows (`soccerdecide c45 -f iris`
is done in a tenth of that). So the loops of a kernel module are written once, as plain Python
over numpy arrays in numba's subset with every float32 rounding spelled out, and `compile_module`
rebinds the module's kernel names to `numba.njit(cache=True)` dispatchers the first time a job is
big enough. Compiled code is cached on disk (numba's cache: the package's `__pycache__` when it is
writable, else numba's per-user cache folder, or `NUMBA_CACHE_DIR`), so only the first process
after an install or an upgrade compiles; if no cache folder is writable the kernels are compiled
in memory instead. A module that lists `AOT_EXPORTS` gets them from its ahead-of-time built
extension module instead (`_aot`: no numba in the process at all), numba's JIT being the fallback
for other argument types and where no module can be built. Plain and compiled runs give identical
results (tests run both).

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
_versions: dict[str, tuple[dict, dict]] = {}  # module -> (plain functions, compiled versions)
_jit_done: dict[str, dict] = {}  # module -> its numba dispatchers, once made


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
    """Rebind the module's kernels to compiled code (once per process): its ahead-of-time built
    extension module (`_aot`, for the names in `AOT_EXPORTS`) when there is or can be one, else
    numba dispatchers over numba's disk cache.

    Returns False (and leaves the plain functions) when neither can be had.
    """
    name = module_globals["__name__"]
    with _lock:
        if name in _compiled:
            return True
        if name not in _versions:
            bound = _ahead_of_time(module_globals)
            if bound is None:
                return _compile_jit_locked(module_globals)
            _versions[name] = ({k: module_globals[k] for k in module_globals["KERNELS"]}, bound)
        module_globals.update(_versions[name][1])
        _compiled.add(name)
        return True


def _ahead_of_time(module_globals: dict) -> dict | None:
    """The module's exported kernels from its built extension module (built now if missing), each
    behind a type check that hands other argument types to numba's JIT; None if there is none."""
    exports = module_globals.get("AOT_EXPORTS")
    if not exports or forced() is False:
        return None
    from soccerdecide.learn import _aot

    if not _aot.enabled():
        return None
    built = _aot.load(module_globals, build=True)
    if built is None:
        return None

    def jit(kernel: str):
        compile_jit(module_globals)
        return module_globals[kernel]

    bound = {k: _aot.guarded(k, getattr(built, k), args, jit) for k, (_, args) in exports.items()}
    for kernel in module_globals.get("JIT_ENTRY_POINTS", ()):  # called from Python, not exported
        bound[kernel] = _on_jit(kernel, jit)
    return bound


def _on_jit(kernel: str, jit):
    """A stand-in for a kernel that is not exported ahead of time: numba's JIT on its first call."""
    def call(*values):
        return jit(kernel)(*values)

    call.__name__ = call.__qualname__ = kernel
    return call


def compile_jit(module_globals: dict) -> bool:
    """Rebind the names in the module's `KERNELS` to cached numba dispatchers (replacing any
    ahead-of-time code). Returns False (and leaves the plain functions) when numba cannot be imported."""
    with _lock:
        return _compile_jit_locked(module_globals)


def _compile_jit_locked(module_globals: dict) -> bool:
    name = module_globals["__name__"]
    if name in _jit_done:
        _versions[name] = (_versions[name][0], _jit_done[name])
        module_globals.update(_jit_done[name])
        _compiled.add(name)
        return True
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a dependency; plain Python still works
        return False
    _load_numpy_support_without_scipy()
    plain = _versions[name][0] if name in _versions else {k: module_globals[k] for k in module_globals["KERNELS"]}
    compiled = {}
    for kernel, func in plain.items():
        try:
            compiled[kernel] = numba.njit(cache=True)(func)
        except RuntimeError:  # pragma: no cover - no writable cache folder anywhere
            compiled[kernel] = numba.njit(func)
    _versions[name] = (plain, compiled)
    _jit_done[name] = compiled
    module_globals.update(compiled)
    _compiled.add(name)
    return True


def _load_numpy_support_without_scipy() -> None:
    """Import numba's numpy support (`numba.np.arraymath`) without importing scipy.linalg, if not loaded yet.

    arraymath asks at import time whether BLAS is there by importing `scipy.linalg.cython_blas`,
    which costs a process about 0.2 s of CPU (scipy.linalg, its array-API layer, numpy.f2py): a third
    of numba's start-up, paid by every `soccerdecide c45` run on a big file though no kernel of
    ours calls BLAS. The answer is only used to choose np.correlate/np.convolve's inner product,
    so the import is answered "not there" while arraymath loads and the flag is then set to
    whether scipy is installed; numba's linear algebra still imports scipy itself when a kernel
    compiles np.dot (`numba.np.linalg.ensure_blas` runs per compilation).
    """
    blas = "scipy.linalg.cython_blas"
    if "scipy.linalg" in sys.modules or "numba.np.arraymath" in sys.modules:
        return
    import importlib.util

    sys.modules[blas] = None  # type: ignore[assignment]  # makes `import scipy.linalg.cython_blas` fail
    try:
        import numba.np.arraymath as arraymath
    except ImportError:  # pragma: no cover - a numba without this module: nothing to avoid
        return
    finally:
        if sys.modules.get(blas, 0) is None:
            del sys.modules[blas]
    try:
        arraymath._HAVE_BLAS = importlib.util.find_spec("scipy") is not None
    except (ImportError, ValueError):  # pragma: no cover - a broken scipy install
        arraymath._HAVE_BLAS = False


def use_plain(module_globals: dict) -> None:
    """Rebind a compiled module's kernels to their plain Python versions (tests compare the two)."""
    name = module_globals["__name__"]
    with _lock:
        if name in _compiled:
            module_globals.update(_versions[name][0])
            _compiled.discard(name)


def numba_loaded() -> bool:
    return "numba" in sys.modules
