"""Start-up: the command line builds its whole parser, and `--help` runs, without the heavy libraries."""

from __future__ import annotations

import subprocess
import sys

HEAVY = ("sklearn", "scipy", "matplotlib", "numba", "pandas", "numpy", "gymnasium", "mujoco", "fastapi")

_PROBE = """
import sys
from soccerdecide.cli import build_parser
build_parser()
print(",".join(sorted({m.split(".")[0] for m in sys.modules} & set(sys.argv[1].split(",")))))
"""


def test_building_the_parser_imports_no_heavy_library():
    out = subprocess.run([sys.executable, "-c", _PROBE, ",".join(HEAVY)], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "", f"soccerdecide's parser imports {out}"


def test_help_and_version_run():
    helped = subprocess.run([sys.executable, "-m", "soccerdecide", "--help"], capture_output=True, text=True,
                            check=True).stdout
    assert "c45" in helped and "train" in helped
    version = subprocess.run([sys.executable, "-m", "soccerdecide", "--version"], capture_output=True, text=True,
                             check=True).stdout
    assert version.startswith("soccerdecide ")


def test_c45_reader_and_kernels_load_without_scikit_learn():
    probe = ("import sys; import soccerdecide.learn.c45.kernels, soccerdecide.data.c45names, "
             "soccerdecide.learn.fuzzy.options; print('sklearn' in sys.modules, 'numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]
