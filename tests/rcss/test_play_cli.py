"""`soccerdecide soccer2d play` against a replaying peer on 127.0.0.1."""

from soccerdecide.cli import main
from tests.rcss.conftest import recorded


def test_play_one_player_until_the_server_goes_away(replay_server, capsys):
    server = replay_server(recorded("player_protocol_v19.txt"))
    rc = main(["soccer2d", "play", "--server", f"127.0.0.1:{server.port}", "--team", "PROBE",
               "--policy", "simple", "--players", "1"])
    err = capsys.readouterr()
    assert rc == 2
    assert err.err.strip().startswith("soccerdecide: error: no message from the server 127.0.0.1:")
    assert err.err.strip().endswith("for 2 s: it has gone away")
    assert server.init_text == "(init PROBE (version 19))"


def test_play_bad_arguments_are_one_line(capsys):
    assert main(["soccer2d", "play", "--server", "nohost", "--team", "T"]) == 2
    assert "--server must be HOST:PORT, got 'nohost'" in capsys.readouterr().err
    assert main(["soccer2d", "play", "--team", "T", "--policy", "nosuch"]) == 2
    assert "unknown team 'nosuch'" in capsys.readouterr().err
    assert main(["soccer2d", "play", "--team", "T", "--players", "12"]) == 2
    assert "--players must be 1..11, got 12" in capsys.readouterr().err
    assert main(["soccer2d", "play", "--team", "T", "--oracle", "ball,goalie"]) == 2
    assert "--oracle: unknown part 'goalie' (known: ball, mates, opponents, self, types, plan, hold, defend)" in capsys.readouterr().err


def test_realgame_oracle_without_fullstate_is_one_line(capsys):
    assert main(["soccer2d", "realgame", "--left", "base", "--oracle", "ball"]) == 2
    err = capsys.readouterr().err
    assert "--oracle needs the server's fullstate for our side" in err and err.count("\n") == 1
