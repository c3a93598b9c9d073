"""Fixtures of the real-server tests: the shared rcssserver 19 / HELIOS-base stack and short games.

Locally a test that needs the stack (or a private network namespace) skips with one line saying how
to get it; in CI (`CI=true`) it FAILS: CI has `shared/` beside the clone and runs as root.
"""

from __future__ import annotations

import os

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.stack import HOW_TO_GET, RealStack, find_stack


def _missing(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI must play the real server, but {reason}")
    pytest.skip(f"{reason} ({HOW_TO_GET})")


@pytest.fixture(scope="session")
def real_stack() -> RealStack:
    try:
        stack = find_stack()
    except SoccerdecideError as exc:
        _missing(str(exc).split(":")[0])
    problem = stack.check()
    if problem:
        _missing(problem)
    return stack
