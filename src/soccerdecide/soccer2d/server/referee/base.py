"""What every referee is: a listener of the physics (kicks, touches, catches, punches) that also hears
each play-mode change and analyses the game once per cycle (rcssserver's abstract `Referee`).

The reactions default to nothing, as the empty overrides of rcssserver's referees; each referee
overrides only what it rules on. The shared game (play mode, clock, score, the awards that place
the ball) is the `Referee` that holds them all (`referee.game`), as rcssserver's `Stadium`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from soccerdecide.soccer2d.server.playmodes import PlayMode

if TYPE_CHECKING:
    from soccerdecide.soccer2d.server.referee.game import Referee


class BaseReferee:
    """One of the server's referees (the `PhysicsListener` protocol plus `analyse`, `play_mode_change`)."""

    def __init__(self, game: Referee) -> None:
        self.game = game
        self.phys = game.phys
        self.sp = game.sp

    def kick_taken(self, player: int) -> None:
        """A kick that moved the ball (the kicker's accel is `phys.last_kick_accel`)."""

    def failed_kick(self, player: int) -> None:
        """A kick command with the ball out of reach."""

    def tackle_taken(self, player: int, foul: bool) -> None:
        """A tackle that moved the ball; every referee but the foul referee rules on it as on a kick
        (their `tackleTaken` calls their `kickTaken`)."""
        self.kick_taken(player)

    def failed_tackle(self, player: int, foul: bool) -> None:
        """A tackle that missed the ball; ruled on as a failed kick (`failedTackleTaken`)."""
        self.failed_kick(player)

    def ball_touched(self, player: int) -> None:
        """The ball bumped into a player."""

    def ball_caught(self, player: int) -> None:
        """A goalie caught the ball."""

    def ball_punched(self, player: int) -> None:
        """A goalie's catch failed, the ball was punched away."""

    def analyse(self) -> None:
        """Once per cycle, after the objects moved."""

    def play_mode_change(self, mode: PlayMode) -> None:
        """The play mode is now `mode` (called before the referee message goes out)."""
