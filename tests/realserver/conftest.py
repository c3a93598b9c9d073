"""Fixtures of the real-server tests: the shared rcssserver 19 / HELIOS-base stack and short games.

Locally a test that needs the stack (or a private network namespace) skips with one line saying how
to get it; in CI (`CI=true`) it FAILS: CI has `shared/` beside the clone and runs as root.
"""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.c45.export import save_model
from soccerdecide.soccer2d.labels.labelling import label_logs
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES
from soccerdecide.soccer2d.team.rcss.stack import HOW_TO_GET, RealStack, find_stack
from tests.shared_paths import SHARED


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


@pytest.fixture(scope="session")
def helios_tree(tmp_path_factory) -> str:
    """A C4.5 tree taught by HELIOS: the shared real HELIOS vs HELIOS log labelled `--by observed`."""
    rcg = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
    examples = label_logs([rcg], "observed")
    X = pd.DataFrame(np.array([e.attributes for e in examples]), columns=list(ATTRIBUTE_NAMES))
    y = np.array([str(int(e.action)) for e in examples])
    path = tmp_path_factory.mktemp("helios_tree") / "tree.json"
    save_model(C45Classifier().fit(X, y), path, domain="soccer2d")
    return str(path)
