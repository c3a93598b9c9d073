"""Live: our players' see/sense_body world model against the server's own fullstate, per cycle.

A short game on the real server with `server::fullstate_l=true`; our players ignore fullstate for
playing (`use_fullstate=False`) and record their sessions; every session is replayed and compared.
"""

import pytest

from soccerdecide.soccer2d.rcss.realgame import ServerOptions, helios, ours, play_game
from soccerdecide.soccer2d.rcss.session import replay_world
from tests.rcss.world_checks import check_pose_holds

pytestmark = pytest.mark.slow


def test_world_model_of_every_player_against_fullstate(real_stack, tmp_path):
    game = play_game(ours("base", "ours", record=True, use_fullstate=False), helios(), out_dir=tmp_path,
                     options=ServerOptions(cycles=300, fullstate=(True, False)))
    sessions = sorted((tmp_path / "ours-sessions").glob("*.session.gz"))
    assert len(sessions) == 11 and game.left.connected == 11
    errors = [e for path in sessions for e in replay_world(path)]
    assert len(errors) >= 11 * 280
    check_pose_holds(errors)
