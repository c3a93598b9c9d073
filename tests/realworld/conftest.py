"""Fixtures of the real-world (rcsssmj) tests: the policy file, rcsssmj, a shared in-process world.

Locally a test that needs rcsssmj or the policy skips with the reason; in CI (`CI=true`) it FAILS,
because CI installs the `mujoco` extra and `.ci/run` points SOCCERDECIDE_T1_POLICY at the shared file.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
# CI clones beside `shared/`; a developer's worktree may sit one level deeper (/work/wt/<branch>).
_CANDIDATES = [base / "shared" / "rcsssmj" / "locomotion_nn.pth" for base in (REPO.parent, REPO.parent.parent)]
SHARED_POLICY = next((c for c in _CANDIDATES if c.is_file()), _CANDIDATES[0])
DATA = Path(__file__).resolve().parent / "data"


def _missing(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI must run the real-world tests, but {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def policy_path() -> Path:
    env = os.environ.get("SOCCERDECIDE_T1_POLICY")
    path = Path(env) if env else SHARED_POLICY
    if not path.is_file():
        _missing(f"the T1 policy file is missing ({path}); set SOCCERDECIDE_T1_POLICY")
    return path


@pytest.fixture(scope="session")
def have_rcsssmj() -> None:
    if importlib.util.find_spec("rcsssmj") is None:
        _missing("rcsssmj is not installed (pip install -e '.[mujoco]')")


@pytest.fixture(scope="session")
def world(policy_path, have_rcsssmj):
    from soccerdecide.humanoid.mujoco import MujocoWorld

    w = MujocoWorld(policy_path)
    yield w
    w.close()
