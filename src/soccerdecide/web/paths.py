"""Names given by a browser become files only inside the data folder.

A name is a relative path of plain components (no `..`, no absolute path, no drive, no NUL or
control characters); once joined to the folder and resolved (symlinks followed), it must still lie
inside the resolved folder, so a symlink pointing out of the folder is refused as well.
"""

from __future__ import annotations

import re
from pathlib import Path, PurePosixPath, PureWindowsPath

from soccerdecide.errors import SoccerdecideError

_MAX_NAME = 200
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")
_SLUG = re.compile(r"[^A-Za-z0-9_.-]+")


class PathError(SoccerdecideError):
    """A file name that would leave the data folder, or is not a usable file name."""


def resolve_in_folder(root: str | Path, name: str) -> Path:
    """`root / name`, resolved, if it stays inside `root`; PathError (one line) otherwise."""
    if not isinstance(name, str) or not name.strip():
        raise PathError("file name is empty")
    if len(name) > _MAX_NAME:
        raise PathError(f"file name is longer than {_MAX_NAME} characters")
    if _CONTROL.search(name):
        raise PathError(f"file name {name!r} contains control characters")
    posix, windows = PurePosixPath(name), PureWindowsPath(name)
    if posix.is_absolute() or windows.is_absolute() or windows.drive or name.startswith(("/", "\\")):
        raise PathError(f"file name '{name}' is an absolute path (give a name inside the data folder)")
    parts = [p for p in re.split(r"[\\/]", name) if p not in ("", ".")]
    if ".." in parts:
        raise PathError(f"file name '{name}' leaves the data folder ('..' is not allowed)")
    if not parts:
        raise PathError(f"file name '{name}' names no file")
    base = Path(root).resolve()
    target = base.joinpath(*parts).resolve()
    if target != base and base not in target.parents:
        raise PathError(f"file name '{name}' leaves the data folder (through a symbolic link)")
    if target == base or target.is_dir():
        raise PathError(f"file name '{name}' is a folder, not a file")
    return target


def slug(text: str, fallback: str = "operator") -> str:
    """A file-name-safe form of `text` (letters, digits, `_.-`), at most 40 characters."""
    s = _SLUG.sub("-", text.strip()).strip("-.")[:40]
    return s or fallback
