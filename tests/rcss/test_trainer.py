"""The trainer client against a peer replaying the recorded offline-trainer session."""

import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.rcss.trainer import TrainerClient
from tests.rcss.conftest import recorded


def test_trainer_commands_in_the_recorded_order(replay_server):
    server = replay_server(recorded("trainer_protocol.txt"))
    trainer = TrainerClient("127.0.0.1", server.port, loss_timeout=1.0)
    trainer.move_ball(10, 5)
    trainer.change_mode("play_on")
    look = trainer.look()
    ball = next(o for o in look.objects if o.kind == "ball")
    assert (look.time, ball.x, ball.y) == (1, 10.0, 5.0)
    trainer.move_player("PROBE", 1, 9.5, 5)
    assert trainer.look().time == 3
    trainer.eye(True)
    trainer.close()
    assert server.init_text == "(init (version 19))"


def test_trainer_without_coach_mode_is_refused(replay_server):
    server = replay_server(["(init ok)", "(error connected_offline_coach_without_coach_mode)"])
    trainer = TrainerClient("127.0.0.1", server.port, loss_timeout=1.0)
    with pytest.raises(SoccerdecideError, match="refused: connected_offline_coach_without_coach_mode"):
        trainer.move_ball(0, 0)
    trainer.close()
