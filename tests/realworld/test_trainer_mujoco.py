"""The Trainer drives the real humanoid (rcsssmj) the same way as the kinematic one."""

import pytest

from soccerdecide.data.io import read_dataset
from soccerdecide.web.session import TrainerConfig, TrainerSession


@pytest.mark.slow
def test_trainer_session_on_the_mujoco_world(tmp_path, policy_path, have_rcsssmj, monkeypatch):
    monkeypatch.setenv("SOCCERDECIDE_T1_POLICY", str(policy_path))
    s = TrainerSession(TrainerConfig(data_dir=tmp_path, world="mujoco", field="rcsssmj"))
    s.handle({"type": "connect", "operator": "Ann"})
    s.handle({"type": "drop"})
    start = s.world.state.robot
    s.handle({"type": "action", "skill": "FORWARD_WALK"})
    for _ in range(150):  # 3 s of real-world cycles
        s.tick()
    s.handle({"type": "stop"})
    end = s.world.state.robot
    reply = s.handle({"type": "disconnect"})
    assert reply["rows"] == 150
    assert ((end.x - start.x) ** 2 + (end.y - start.y) ** 2) ** 0.5 > 0.6  # it walked
    ds = read_dataset(tmp_path / reply["file"])
    assert ds.n_rows == 150 and set(ds.meta["world"]) == {"mujoco"}
