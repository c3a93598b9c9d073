"""Kernels compiled ahead of time: machine code a process loads in milliseconds, without numba.

Why: loading numba-compiled kernels from numba's disk cache still costs every process about 0.6 s
of CPU (numba's import, its typing and lowering registries, LLVM, linking the cached objects),
more than the original C program needs for all of C4.5 on 20,000 cases. numba's ahead-of-time
compiler (`numba.pycc`, pending deprecation since numba 0.57 but shipped and working; no other
library compiles these numba-subset loops into a plain extension module) turns a kernel module's
entry points into a CPython extension module that imports like any other: no numba, no LLVM.

How: a module lists its entry points and their exact argument types in `AOT_EXPORTS` (name ->
(return type, argument types) in numba's short spelling: `i8`, `f8`, `b1`, `f8[:,::1]`, spaces
between arguments; arrays C-contiguous). The first big job of a process finds no built module, builds it in a child
process (`python -m soccerdecide.learn._aot MODULE FOLDER NAME`; about as long as numba's JIT
compilation, which it replaces; compiler output stays in the child) and loads it. The file name
holds a hash of the kernel module's source, Python's and numba's versions, so an edit or an upgrade
builds afresh. Folder: `SOCCERDECIDE_AOT_DIR`, else the module's `__pycache__` if writable, else
`~/.cache/soccerdecide`. After a build, only the newest `KEEP_BUILDS` versions of that kernel module
stay in the folder (older source versions' files and notes are removed, so edits do not pile files
up; a few are kept so that trees of different versions sharing a folder do not rebuild each other's). A failed build (no C compiler, no setuptools) leaves a `.failed` note so
later processes go straight to numba's JIT (`_jit`) instead of trying again; `SOCCERDECIDE_AOT=0`
skips ahead-of-time code altogether. A call whose arguments do not match the exported types (a
non-contiguous array, another dtype) goes to numba's JIT dispatcher, so results never depend on it.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ENV = "SOCCERDECIDE_AOT"
DIR_ENV = "SOCCERDECIDE_AOT_DIR"
BUILD_TIMEOUT_S = 1800
STALE_LOCK_S = 1800
KEEP_BUILDS = 3  # built versions kept per kernel module; older ones are removed after a build
_DTYPES = {"i8": "int64", "i4": "int32", "i1": "int8", "f8": "float64", "f4": "float32", "b1": "bool"}
_loaded: dict[str, object] = {}  # extension modules imported by this process, by name


def enabled() -> bool:
    return os.environ.get(ENV, "").strip().lower() not in ("0", "false", "no", "off")


def _numba_version_text() -> bytes:
    """numba's `_version.py` (its version), read without importing numba."""
    spec = importlib.util.find_spec("numba")
    if spec is None or spec.origin is None:
        return b""
    try:
        return (Path(spec.origin).parent / "_version.py").read_bytes()
    except OSError:
        return b""


def module_name(module_globals: dict) -> str:
    """The extension module's name: the kernel module's last name part and a hash of what it is built from."""
    digest = hashlib.sha256()
    digest.update(Path(module_globals["__file__"]).read_bytes())
    digest.update(Path(__file__).read_bytes())
    digest.update(sys.version.encode())
    digest.update(_numba_version_text())
    return f"_aot_{module_globals['__name__'].rsplit('.', 1)[-1]}_{digest.hexdigest()[:16]}"


def folder(module_globals: dict) -> Path:
    """Where built modules live (see the module docstring)."""
    chosen = os.environ.get(DIR_ENV)
    if chosen:
        return Path(chosen)
    own = Path(module_globals["__file__"]).parent / "__pycache__"
    try:
        own.mkdir(exist_ok=True)
        if os.access(own, os.W_OK):
            return own
    except OSError:
        pass
    return Path.home() / ".cache" / "soccerdecide"


def _suffix() -> str:
    return importlib.machinery.EXTENSION_SUFFIXES[0]


def _import_file(name: str, path: Path):
    loader = importlib.machinery.ExtensionFileLoader(name, str(path))
    spec = importlib.util.spec_from_file_location(name, str(path), loader=loader)
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def load(module_globals: dict, build: bool) -> object | None:
    """The built extension module of a kernel module, building it first if `build` and none is there.

    None when there is none and it is not to be built now, or the build failed (once: noted).
    """
    name = module_name(module_globals)
    if name in _loaded:
        return _loaded[name]
    where = folder(module_globals)
    path = where / f"{name}{_suffix()}"
    missing = not path.is_file()
    if missing and (not build or (where / f"{name}.failed").is_file() or not _build(module_globals, where, name)):
        return None
    try:
        _loaded[name] = _import_file(name, path)
    except (ImportError, OSError):  # a damaged file: note it, go to the JIT
        _note_failure(where, name, f"cannot import {path}")
        return None
    return _loaded[name]


def _note_failure(where: Path, name: str, text: str) -> None:
    with contextlib.suppress(OSError):
        (where / f"{name}.failed").write_text(text[-4000:])


def _build(module_globals: dict, where: Path, name: str) -> bool:
    """Build the extension module in a child process; True if it is there afterwards."""
    try:
        where.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    lock = where / f"{name}.lock"
    try:
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        try:
            if time.time() - lock.stat().st_mtime > STALE_LOCK_S:
                lock.unlink()  # left by a killed build; the next process tries again
        except OSError:
            pass
        return False  # another process is building it: this one uses the JIT
    except OSError:
        return False
    os.close(fd)
    try:
        done = subprocess.run([sys.executable, "-m", "soccerdecide.learn._aot", module_globals["__name__"],
                               str(where), name], capture_output=True, text=True, timeout=BUILD_TIMEOUT_S,
                              env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})
        ok = done.returncode == 0 and (where / f"{name}{_suffix()}").is_file()
        if not ok:
            _note_failure(where, name, done.stdout + done.stderr)
        else:
            remove_old_builds(where, name)
        return ok
    except (OSError, subprocess.SubprocessError) as exc:
        _note_failure(where, name, repr(exc))
        return False
    finally:
        with contextlib.suppress(OSError):
            lock.unlink()


def remove_old_builds(where: Path, name: str, keep: int = KEEP_BUILDS) -> list[Path]:
    """Remove all but the newest `keep` built versions of `name`'s kernel module from `where`; the removed files.

    Versions are the files `<stem>_<hash><suffix>` (and their `.failed` notes) with the same stem as
    `name`; `name` itself is always kept. A process that has one loaded keeps using it (Linux unlinks
    lazily).
    """
    stem = name.rsplit("_", 1)[0] + "_"
    suffix = _suffix()
    versions: dict[str, list[Path]] = {}
    with contextlib.suppress(OSError):
        for entry in where.iterdir():
            for ending in (suffix, ".failed"):
                if entry.name.startswith(stem) and entry.name.endswith(ending):
                    version = entry.name[: -len(ending)]
                    if version[len(stem):].isalnum():
                        versions.setdefault(version, []).append(entry)

    def newest(version: str) -> float:
        times = []
        for f in versions[version]:
            with contextlib.suppress(OSError):
                times.append(f.stat().st_mtime)
        return max(times, default=0.0)

    others = sorted((v for v in versions if v != name), key=newest, reverse=True)
    removed = []
    for version in others[max(keep - 1, 0):]:
        for f in versions[version]:
            with contextlib.suppress(OSError):
                f.unlink()
                removed.append(f)
    return removed


def numba_signature(ret: str | list[str], args: str) -> str:
    """`f8(i8, f8[::1])` from the short spelling of `AOT_EXPORTS` (a list return is a tuple)."""
    def full(t: str) -> str:
        base, _, dims = t.partition("[")
        return _DTYPES[base] + ("[" + dims if dims else "")

    out = "Tuple((" + ", ".join(full(t) for t in ret) + ("," if len(ret) == 1 else "") + "))" \
        if isinstance(ret, list) else full(ret)
    return out + "(" + ", ".join(full(t) for t in args.split()) + ")"


def guarded(name: str, compiled: Callable, args: str, fallback: Callable[[str], Callable]) -> Callable:
    """`compiled` behind a check that the arguments have the exported types, else `fallback(name)(...)`."""
    import numpy as np

    checks = []
    for t in args.split():
        base, _, dims = t.partition("[")
        if dims:
            checks.append((np.dtype(_DTYPES[base]), dims.count(",") + 1))
        else:
            checks.append((base, -1))
    n_args = len(checks)

    def call(*values):
        if len(values) == n_args:
            for v, (want, ndim) in zip(values, checks, strict=True):
                if ndim < 0:
                    if want == "b1":
                        if not isinstance(v, (bool, np.bool_)):
                            break
                    elif want == "i8":
                        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
                            break
                    elif not isinstance(v, (float, int, np.floating, np.integer)) or isinstance(v, (bool, np.bool_)):
                        break
                elif not (isinstance(v, np.ndarray) and v.dtype == want and v.ndim == ndim
                          and v.flags.c_contiguous and v.flags.aligned):
                    break
            else:
                return compiled(*values)
        return fallback(name)(*values)

    call.__name__ = call.__qualname__ = name
    call.__doc__ = getattr(compiled, "__doc__", None)
    return call


def _main(argv: list[str]) -> int:
    """Child process: build the extension module `name` of kernel module `module` into `where`."""
    import importlib
    import warnings

    module, where, name = argv
    kernels = importlib.import_module(module)
    from soccerdecide.learn import _jit

    os.environ["SOCCERDECIDE_NUMBA"] = "1"
    if not _jit.compile_jit(kernels.__dict__):
        print("numba is not importable", file=sys.stderr)
        return 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from numba.pycc import CC
    with tempfile.TemporaryDirectory(dir=where, prefix=f".{name}.") as tmp:
        cc = CC(name)
        cc.output_dir = tmp
        cc.verbose = False
        from numba.core.sigutils import normalize_signature

        for entry, (ret, args) in kernels.AOT_EXPORTS.items():
            signature = numba_signature(ret, args)
            dispatcher = getattr(kernels, entry)
            dispatcher.compile(normalize_signature(signature)[0])  # a recursive kernel needs its own type first
            cc.export(entry, signature)(dispatcher.py_func)
        cc.compile()
        built = Path(tmp) / f"{name}{_suffix()}"
        _import_file(name, built)  # it loads
        os.replace(built, Path(where) / built.name)
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
