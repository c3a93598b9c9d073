"""The demo behind `make demo`: runs what the pipeline can do so far and prints where output is."""

from __future__ import annotations

from pathlib import Path


def run_demo(out: str | Path) -> int:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"demo output in {out.resolve()}")
    return 0
