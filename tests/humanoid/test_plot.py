"""Episode plots from a collected dataset, and the CLI's plot command."""

from __future__ import annotations

import numpy as np

from soccerdecide.cli import main
from soccerdecide.data.io import read_dataset
from soccerdecide.humanoid.collect import CollectConfig, collect, episode_seed
from soccerdecide.humanoid.episode import run_episode
from soccerdecide.humanoid.field import SIMSPARK_2012
from soccerdecide.humanoid.kinematic import KinematicWorld
from soccerdecide.humanoid.operators import make_controller
from soccerdecide.humanoid.plot import episode_path


def _png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_episode_path_recovers_believed_heading(tmp_path):
    out = tmp_path / "d.parquet"
    collect(CollectConfig(rows=800, seed=5), out)
    ds = read_dataset(out)
    path = episode_path(ds, 0, SIMSPARK_2012)
    # Re-run episode 0: the recovered heading equals the world model's believed heading.
    world = KinematicWorld("t1")
    res = run_episode(world, make_controller("expert"), episode_seed(5, 0), keep_trace=True)
    believed = np.array([st.believed.theta for st, _ in res.trace[: len(path.x)] if not st.fallen])
    diff = np.angle(np.exp(1j * (path.heading - believed[: len(path.heading)])))
    assert np.max(np.abs(diff)) < 1e-9


def test_cli_plot(tmp_path, capsys):
    data = tmp_path / "d.parquet"
    collect(CollectConfig(rows=2500, seed=0), data)
    assert set(read_dataset(data).meta["episode"].astype(int)) == {0, 1}
    png = tmp_path / "ep.png"
    assert main(["humanoid", "plot", str(data), "-o", str(png)]) == 0
    assert capsys.readouterr().out.startswith(f"wrote {png} (episode 0, ")
    w, h = _png_size(png)
    assert w > 1000 and h > 400
    assert main(["humanoid", "plot", str(data), "--episode", "77", "-o", str(png)]) == 2
    assert capsys.readouterr().err == "soccerdecide: error: episode 77 is not in the file (episodes in it: 0, 1)\n"
    assert main(["humanoid", "plot", str(data), "-o", str(tmp_path / "no" / "x.png")]) == 2
    assert "cannot write: folder" in capsys.readouterr().err
    assert main(["humanoid", "plot", str(tmp_path / "none.parquet"), "-o", str(png)]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {tmp_path / 'none.parquet'}: no such file\n"
