"""The two teams: `Side` as the server's sign convention and the player-index helpers.

The embedded server keeps all 22 players in one array, the left team first (indices 0-10), the
right team after (11-21). `side_of(index)` says which team an index belongs to, so that nobody
writes `index < 11` again; `Side` is an `IntEnum` with the server's signs (left +1, right -1,
neutral 0: a mirrored x is `x * side`) and the letters the server writes (`l`, `r`).
"""

from __future__ import annotations

from enum import IntEnum

TEAM_SIZE = 11


class Side(IntEnum):
    """A team as rcssserver's `Side` enum: LEFT = 1, RIGHT = -1, NEUTRAL = 0."""

    LEFT = 1
    RIGHT = -1
    NEUTRAL = 0

    @property
    def char(self) -> str:
        """The letter of the side in server messages and logs: 'l', 'r' (neutral: 'n')."""
        return _CHARS[self]

    @classmethod
    def from_char(cls, char: str) -> Side:
        """'l' -> LEFT, 'r' -> RIGHT (anything else is a ValueError naming it)."""
        try:
            return _FROM_CHAR[char]
        except KeyError:
            raise ValueError(f"side must be 'l' or 'r', not {char!r}") from None


_CHARS = {Side.LEFT: "l", Side.RIGHT: "r", Side.NEUTRAL: "n"}
_FROM_CHAR = {"l": Side.LEFT, "r": Side.RIGHT}


def side_of(index: int) -> Side:
    """The team of player `index` (0-21): LEFT for 0-10, RIGHT for 11-21."""
    return Side.LEFT if index < TEAM_SIZE else Side.RIGHT


def team_of(index: int) -> int:
    """The team's position in (left, right) pairs: 0 for the left team, 1 for the right."""
    return 0 if index < TEAM_SIZE else 1


def unum_of(index: int) -> int:
    """The uniform number (1-11) of player `index` in its team."""
    return index % TEAM_SIZE + 1


def same_team(a: int, b: int) -> bool:
    """Both indices name players (>= 0) of one team."""
    return a >= 0 and b >= 0 and team_of(a) == team_of(b)


# the same, looked up by index: for the loops over all 22 players every cycle (no call per player)
N_PLAYERS = 2 * TEAM_SIZE
SIDE_CHARS: tuple[str, ...] = tuple(side_of(i).char for i in range(N_PLAYERS))
UNUMS: tuple[int, ...] = tuple(unum_of(i) for i in range(N_PLAYERS))
FIRST_TEAM: tuple[bool, ...] = tuple(team_of(i) == 0 for i in range(N_PLAYERS))
