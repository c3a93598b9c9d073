"""The world model holds between sensations: a recorded real session replayed against fullstate.

`data/base_vs_helios_player7.session.gz` is player 7 of our base team in a game against HELIOS-base
on rcssserver 19 (synch mode, `server::fullstate_l=true`, the player itself ignoring fullstate:
`soccerdecide soccer2d realgame --fullstate left --ignore-fullstate --record`), 260 cycles. At every
`(think)` the see/sense_body model is compared with the server's exact state of the same cycle.
The live version of this check is `tests/realserver/test_world_vs_fullstate.py`.
"""

from pathlib import Path

from soccerdecide.soccer2d.team.rcss.session import read_session, replay_world
from tests.rcss.world_checks import check_pose_holds

SESSION = Path(__file__).parent / "data" / "base_vs_helios_player7.session.gz"


def test_recorded_session_pose_ball_and_players_against_fullstate():
    errors = replay_world(SESSION)
    assert len(errors) >= 250
    # in synch mode at the normal width a see comes every second cycle, at narrow every cycle
    seen = sum(e.saw for e in errors if e.playmode == "play_on")
    assert 0.3 < seen / sum(e.playmode == "play_on" for e in errors) < 1.0
    check_pose_holds(errors)


def test_without_the_prediction_the_body_would_lag_a_turn_behind():
    """The bug this model fixes: a body updated only from see is a whole turn late on see-less cycles."""
    from soccerdecide.soccer2d.team.rcss import session as S
    from soccerdecide.soccer2d.team.rcss.world import RemoteWorld

    class SeeOnly(RemoteWorld):
        def sent_commands(self, text):  # forget what was sent: no prediction from the commands
            pass

    original = S.RemoteWorld
    S.RemoteWorld = lambda team, use_fullstate=True: (SeeOnly if not use_fullstate else original)(
        team, use_fullstate=use_fullstate)
    try:
        errors = replay_world(SESSION)
    finally:
        S.RemoteWorld = original
    unseen = [e.body for e in errors if e.playmode == "play_on" and not e.saw]
    assert max(unseen) > 20.0  # turns of tens of degrees are missed until the next see


def test_session_file_round_trip(tmp_path):
    from soccerdecide.soccer2d.team.rcss.session import SessionRecorder

    rec = SessionRecorder(tmp_path / "s.session.gz")
    rec.sent("(init T (version 19))")
    rec.received("(init l 3 before_kick_off)")
    rec.received("(hear 0 referee \"line\\nbreak\")")
    rec.close()
    assert read_session(tmp_path / "s.session.gz") == [
        ("s", "(init T (version 19))"), ("r", "(init l 3 before_kick_off)"), ("r", '(hear 0 referee "line\\nbreak")')]
