"""`pip install soccerdecide` (no extras) gives the learners, the data layer and the CLI; the rest needs extras.

A fresh virtual environment gets the package without extras (non-editable, as a user installs
it). The learners and the data layer work from the CLI; commands of a missing extra fail with one
line naming it; the wheel carries py.typed and the LICENSE. Slow (an install), so marked; CI runs it.
"""

import subprocess
import sys
from pathlib import Path

import pytest

from soccerdecide.extras import MODULE_EXTRA, missing_extra_message

REPO = Path(__file__).resolve().parents[1]


def test_missing_extra_message_names_the_extra():
    assert missing_extra_message("matplotlib.pyplot", "humanoid plot") == (
        "`soccerdecide humanoid plot` needs matplotlib, which the 'plots' extra installs (plots, renders and "
        "figures): pip install 'soccerdecide[plots]'")
    assert missing_extra_message("numpy") is None
    assert set(MODULE_EXTRA.values()) == {"sim", "web", "plots", "mujoco", "cluster"}


@pytest.mark.slow
def test_core_install_has_the_learners_data_and_cli_and_names_missing_extras(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py, cli = venv / "bin" / "python", venv / "bin" / "soccerdecide"
    subprocess.run([str(py), "-m", "pip", "install", "--quiet", str(REPO)], check=True, capture_output=True)
    listed = subprocess.run([str(py), "-m", "pip", "list", "--format=freeze"], check=True, capture_output=True,
                            text=True).stdout.lower()
    for optional in ("gymnasium", "matplotlib", "fastapi", "uvicorn", "rcsssmj", "dask"):
        assert f"{optional}==" not in listed

    def run(*argv, ok=True):
        r = subprocess.run([str(cli), *argv], cwd=tmp_path, capture_output=True, text=True)
        assert (r.returncode == 0) == ok, r.stderr
        return r

    run("--help")
    run("data", "sample", "iris", "-o", "iris.csv")
    run("train", "c45", "iris.csv", "-o", "tree.json")
    run("train", "frbcs", "iris.csv", "-o", "rules.json")
    run("rules", "rules.json")
    run("export", "tree.json", "--lang", "c", "-o", "tree.c")
    run("data", "sample", "golf", "-o", "golf.names")
    run("c45", "-f", "golf")
    run("c45rules", "-f", "golf")
    run("humanoid", "collect", "--rows", "300", "--seed", "0", "-o", "d.csv")
    err = run("humanoid", "plot", "d.csv", "-o", "e.png", ok=False).stderr
    assert err.strip().splitlines() == [
        "soccerdecide: error: `soccerdecide humanoid` needs matplotlib, which the 'plots' extra installs (plots, "
        "renders and figures): pip install 'soccerdecide[plots]'"]
    err = run("humanoid", "collect", "--rows", "10", "-o", "c.csv", "--cluster", "local:2", ok=False).stderr
    assert err == ("soccerdecide: error: --cluster needs Dask distributed, which the 'cluster' extra installs: "
                   "pip install 'soccerdecide[cluster]'\n")
    err = run("trainer", "--data-dir", "td", ok=False).stderr
    assert len(err.strip().splitlines()) == 1 and "'web' extra" in err and "pip install 'soccerdecide[web]'" in err
    site = subprocess.run([str(py), "-c", "import soccerdecide, pathlib; print(pathlib.Path(soccerdecide.__file__).parent)"],
                          check=True, capture_output=True, text=True).stdout.strip()
    assert (Path(site) / "py.typed").exists()
    meta = subprocess.run([str(py), "-c", "from importlib.metadata import metadata; m = metadata('soccerdecide'); "
                           "print(m['License-Expression'], m.get_all('Provides-Extra'))"],
                          check=True, capture_output=True, text=True).stdout
    assert meta.startswith("MIT") and all(e in meta for e in ("sim", "web", "plots", "mujoco", "cluster"))
