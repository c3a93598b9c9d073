"""Live: our players' see/sense_body world model against the server's own fullstate, per cycle.

A short game of `base` against HELIOS-base on the real server with `server::fullstate_l=true`; our
players ignore fullstate for playing (`use_fullstate=False`) and record their sessions; five of them
(goalie, defender, midfielder, two attackers) are replayed and compared. The same game is
`test_real_games`'s check that `base` plays HELIOS.
"""

import pytest

from soccerdecide.soccer2d.team.rcss.realgame import ServerOptions, helios, ours, play_game
from soccerdecide.soccer2d.team.rcss.session import replay_world
from tests.rcss.world_checks import check_pose_holds
from tests.realserver.test_real_games import CYCLES, check_against_helios

pytestmark = pytest.mark.slow


def test_world_model_of_every_player_against_fullstate(real_stack, tmp_path):
    game = play_game(ours("base", "ours", record=True, use_fullstate=False), helios(), out_dir=tmp_path,
                     options=ServerOptions(cycles=CYCLES, fullstate=(True, False)))
    check_against_helios(game)
    sessions = {p.name: p for p in (tmp_path / "ours-sessions").glob("*.session.gz")}
    assert len(sessions) == 11
    errors = [e for unum in (1, 4, 7, 9, 11) for e in replay_world(sessions[f"ours_{unum}.session.gz"])]
    assert len(errors) >= 5 * (CYCLES - 20)
    check_pose_holds(errors)
