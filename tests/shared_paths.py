"""Where the read-only shared inputs (`shared/`: seeds, specs, reference outputs, real logs) live.

CI clones the repository into a folder with `shared/` beside it; developers have it at /work/shared.
`SOCCERDECIDE_SHARED` overrides both. Tests that need it fail (not skip) when it is missing.
"""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def shared_dir() -> Path:
    env = os.environ.get("SOCCERDECIDE_SHARED")
    candidates = [Path(env)] if env else []
    candidates += [REPO.parent / "shared", REPO.parent.parent / "shared", Path("/work/shared")]
    for c in candidates:
        if (c / "specs").is_dir():
            return c
    raise FileNotFoundError("shared/ not found beside the repository; set SOCCERDECIDE_SHARED")


SHARED = shared_dir()
