"""Parameters: version 19 defaults, the server's conf format, clear errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.params import (
    PlayerParams,
    ServerParams,
    default_player_type,
    generate_player_types,
)

from ..shared_paths import SHARED

CONF = SHARED / "rcss2d" / "server_default_conf"


def test_defaults_are_version_19() -> None:
    sp = ServerParams()
    assert (sp.ball_decay, sp.kick_power_rate, sp.stamina_max, sp.stamina_capacity) == (0.94, 0.027, 8000, 130600)
    assert sp.half_time_cycles == 3000 and sp.goal_width == 14.02
    t = default_player_type(sp)
    assert t.kickable_area == pytest.approx(1.085) and t.player_speed_max == 1.05


def test_real_conf_files_load_to_the_defaults() -> None:
    assert ServerParams.from_file(CONF / "server.conf").items() == ServerParams().items()
    assert PlayerParams.from_file(CONF / "player.conf").items() == PlayerParams().items()


def test_conf_errors_name_file_and_row(tmp_path: Path) -> None:
    f = tmp_path / "s.conf"
    f.write_text("# c\nserver::ball_decay = 0.9\nserver::bogus = 1\n")
    with pytest.raises(DataError, match=r"^.*s.conf, row 3: unknown server parameter 'bogus'$"):
        ServerParams.from_file(f)
    f.write_text("server::ball_decay = fast\n")
    with pytest.raises(DataError, match=r"s.conf, row 1: parameter ball_decay: expected a number, got 'fast'"):
        ServerParams.from_file(f)
    f.write_text("server::synch_mode = maybe\n")
    with pytest.raises(DataError, match=r"row 1: parameter synch_mode: expected true or false"):
        ServerParams.from_file(f)
    f.write_text("server::ball_decay = 0.5\n")
    assert ServerParams.from_file(f).ball_decay == 0.5


def test_options_and_heterogeneous_types() -> None:
    sp = ServerParams()
    sp.apply_options(["server::ball_rand=0", "player::pt_max=2"])
    assert sp.ball_rand == 0
    types = generate_player_types(sp, PlayerParams(), seed=3)
    assert len(types) == 18 and types[0] == default_player_type(sp)
    assert types == generate_player_types(sp, PlayerParams(), seed=3)
    for t in types[1:]:
        real_max = 100 * t.dash_power_rate * t.effort_max / (1 - t.player_decay)
        assert 0.75 - 1e-9 < real_max < t.player_speed_max + 1e-9
        assert 0.6 <= t.kickable_margin <= 0.8
