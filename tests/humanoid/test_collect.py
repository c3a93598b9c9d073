"""Data collection: rows, schema, provenance, --jobs invariance, interruption, CLI errors."""

from __future__ import annotations

import math
import os
import re

import numpy as np
import pytest

from soccerdecide.cli import main
from soccerdecide.data.io import read_dataset
from soccerdecide.data.recorder import journal_path
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.collect import CollectConfig, Collection, collect, episode_seed
from soccerdecide.humanoid.features import features_from_pose
from soccerdecide.humanoid.field import get_field


def test_collect_rows_schema_and_provenance(tmp_path):
    out = tmp_path / "d.parquet"
    s = collect(CollectConfig(rows=3000, operator="expert", seed=3), out)
    assert (s.rows, s.interrupted) == (3000, False) and s.episodes >= 2
    ds = read_dataset(out)
    assert ds.n_rows == 3000
    assert ds.schema.column_order[:9] == ["distance_to_ball", "theta_to_ball", "ball_x", "ball_y", "my_x", "my_y",
                                          "theta_to_opp_goal", "distance_to_opp_goal", "current_skill"]
    extra = ds.provenance.extra
    assert ds.provenance.seed == 3 and ds.provenance.tool_version.startswith("soccerdecide ")
    assert (extra["world"], extra["profile"], extra["field"], extra["operator"]) == ("kinematic", "t1", "simspark",
                                                                                     "expert")
    assert extra["operator_label"] == "expert (simulated)" and extra["simulated_operator"] is True
    assert set(ds.meta["operator"]) == {"expert (simulated)"} and set(ds.meta["world"]) == {"kinematic"}
    # Episodes in order, cycles increasing within each, time = cycle * 20 ms.
    ep = ds.meta["episode"].astype(int)
    assert list(np.unique(ep)) == list(range(ep.max() + 1)) and np.all(np.diff(ep) >= 0)
    cyc = ds.meta["cycle"].astype(int)
    assert np.all(np.diff(cyc)[np.diff(ep) == 0] > 0)
    assert np.allclose(ds.meta["time_s"].astype(float), cyc * 0.02)
    # The features are consistent: recompute distance / angles from the position columns.
    goal = get_field("simspark").opp_goal
    for row in ds.X[::97]:
        dist, th_ball, bx, by, mx, my, th_goal, dgoal = row
        heading = math.radians(math.degrees(math.atan2(goal[1] - my, goal[0] - mx)) - th_goal)
        assert features_from_pose((mx, my, heading), (bx, by), goal) == pytest.approx(tuple(row), abs=1e-9)
        assert -180 < th_ball <= 180 and -180 < th_goal <= 180
    # All six skills occur in an expert's data (turns, walks, final side/back steps).
    assert set(ds.y.tolist()) >= {0, 1, 2}
    assert ds.class_histogram()["FORWARD_WALK"] > ds.n_rows / 3


def test_jobs_give_identical_bytes(tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    a, b = tmp_path / "a.parquet", tmp_path / "b.parquet"
    collect(CollectConfig(rows=4000, operator="footballer", seed=1, jobs=1), a)
    collect(CollectConfig(rows=4000, operator="footballer", seed=1, jobs=2), b)
    assert a.read_bytes() == b.read_bytes()
    c = tmp_path / "c.parquet"
    collect(CollectConfig(rows=4000, operator="footballer", seed=2, jobs=1), c)
    assert c.read_bytes() != a.read_bytes()


def test_episode_seeds_are_stable():
    assert episode_seed(0, 0) == episode_seed(0, 0) != episode_seed(0, 1) != episode_seed(1, 0)
    assert episode_seed(0, 0) == 4418027453944717345  # pinned: changing it changes every dataset


def test_interrupted_run_keeps_what_it_logged(tmp_path):
    out = tmp_path / "d.csv"
    run = Collection(CollectConfig(rows=100_000, seed=0), out)
    calls = []

    def progress(rows, episodes):
        calls.append(rows)
        if episodes == 2:
            raise KeyboardInterrupt

    s = run.run(progress)
    assert s.interrupted and s.episodes == 2 and s.rows == calls[-1]
    ds = read_dataset(out)
    assert ds.n_rows == s.rows and set(ds.meta["episode"].astype(int)) == {0, 1}
    assert not journal_path(out).exists()


def test_cli_collect_and_messages(tmp_path, capsys):
    out = tmp_path / "d.parquet"
    assert main(["humanoid", "collect", "--rows", "500", "--operator", "regular", "--field", "rcsssmj",
                 "--profile", "nao2012", "-o", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert stdout.startswith("wrote 500 rows (1 episodes,") and stdout.rstrip().endswith(str(out))
    prov = read_dataset(out).provenance.extra
    assert (prov["field"], prov["profile"], prov["operator"]) == ("rcsssmj", "nao2012", "regular")


@pytest.mark.parametrize("args,message", [
    (["--rows", "0"], "--rows must be at least 1 (got 0)"),
    (["--rows", "-5"], "--rows must be at least 1 (got -5)"),
    (["--rows", "10", "--jobs", "0"], "--jobs must be at least 1 (got 0)"),
    (["--rows", "10", "--operator", "pro"],
     "unknown operator 'pro' (expected one of: expert, footballer, regular, naive)"),
    (["--rows", "10", "--field", "moon"], "unknown field 'moon' (expected one of: simspark, rcsssmj)"),
    (["--rows", "10", "--world", "unity"], "unknown world 'unity' (expected one of: kinematic, mujoco)"),
    (["--rows", "10", "--profile", "x9"],
     "unknown profile 'x9' (shipped: nao2012, t1; or give a path to a .json file)"),
])
def test_cli_bad_input_one_line(tmp_path, capsys, args, message):
    out = tmp_path / "d.parquet"
    assert main(["humanoid", "collect", *args, "-o", str(out)]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {message}\n"
    assert not out.exists()


def test_cli_unwritable_output(tmp_path, capsys):
    out = tmp_path / "missing" / "d.parquet"
    assert main(["humanoid", "collect", "--rows", "10", "-o", str(out)]) == 2
    assert capsys.readouterr().err == f"soccerdecide: error: {out}: cannot write: folder '{out.parent}' does not exist\n"
    if os.geteuid() != 0:  # root ignores permissions
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        assert main(["humanoid", "collect", "--rows", "10", "-o", str(ro / "d.parquet")]) == 2
        assert "cannot write (Permission denied)" in capsys.readouterr().err
    assert main(["humanoid", "collect", "--rows", "10", "-o", str(tmp_path / "d.xlsx")]) == 2
    assert capsys.readouterr().err.startswith(f"soccerdecide: error: {tmp_path / 'd.xlsx'}: unknown file type '.xlsx'")


def test_cli_walk_and_episodes(capsys):
    assert main(["humanoid", "walk", "--skill", "TURN_RIGHT", "--seconds", "5"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("TURN_RIGHT for 5 s (kinematic world, profile t1): moved ")
    assert re.match(r"profile t1 predicts: 0\.00 m, -\d+\.\d deg", out[1])
    assert main(["humanoid", "walk", "--skill", "9"]) == 2
    assert capsys.readouterr().err.startswith("soccerdecide: error: unknown skill '9' (expected 0-5 or one of")
    assert main(["humanoid", "episodes", "-n", "3", "--operator", "expert"]) == 0
    assert "3/3" in capsys.readouterr().out
    assert main(["humanoid", "episodes", "-n", "0"]) == 2
    assert capsys.readouterr().err == "soccerdecide: error: --episodes must be at least 1 (got 0)\n"


def test_collect_config_errors():
    with pytest.raises(SoccerdecideError, match=r"^--timeout must be positive \(got 0\)$"):
        CollectConfig(rows=1, timeout_s=0).check()
