"""The .rcg written by a child process (`logs.child`): the same bytes as written in the game's
process, and nothing logged lost when the game's process is killed or raises."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.logs.child import _show_payload, _show_state
from soccerdecide.soccer2d.server.logs.writer import show_line_from_physics
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_teams

SRC = Path(__file__).resolve().parents[2] / "src"


def _game(folder: Path, name: str, *, log_process: bool, cycles: int = 300, seed: int = 3) -> tuple[bytes, bytes]:
    left, right = make_teams("simple", "simple")
    rcg, rcl = folder / name, folder / "g.rcl"
    Match(left, right, seed=seed, rcg=rcg, rcl=rcl, log_process=log_process).run(cycles)
    return rcg.read_bytes(), rcl.read_bytes()


@pytest.mark.parametrize("name", ["g.rcg", "g.rcg.gz"])
def test_child_writes_the_same_bytes_as_the_game_process(tmp_path, monkeypatch, name) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    inline = _game(tmp_path / "a", name, log_process=False)
    child = _game(tmp_path / "b", name, log_process=True)
    assert child == inline
    assert sorted(os.listdir(tmp_path / "b")) == sorted([name, "g.rcl"])  # no temporary file left


def test_a_show_frame_round_trips_the_numbers_of_a_show_line() -> None:
    left, right = make_teams("simple", "simple")
    match = Match(left, right, seed=5)
    for _ in range(120):
        match.cycle()
    phys = match.phys
    phys.enabled[4] = False  # a sent-off player's bits, as a show keeps them
    phys.state[4] |= 0x40000
    for version in (4, 5, 6):
        time, v, state = _show_state(_show_payload(77, phys, version))
        assert (time, v) == (77, version)
        assert show_line_from_physics(time, state, v) == show_line_from_physics(77, phys, version)


def test_a_killed_game_keeps_every_cycle_it_logged(tmp_path, monkeypatch) -> None:
    """SIGKILL at cycle 200: the child writes all it was sent into the temporary file beside the
    log (nothing under the log's name), and that is the uninterrupted game's log up to cycle 200."""
    script = textwrap.dedent("""
        import os, signal, sys
        from pathlib import Path
        os.environ["SOURCE_DATE_EPOCH"] = "0"
        from soccerdecide.soccer2d.server.match import Match
        from soccerdecide.soccer2d.team.teams import make_teams
        left, right = make_teams("simple", "simple")
        folder = Path(sys.argv[1])
        match = Match(left, right, seed=3, rcg=folder / "g.rcg", rcl=folder / "g.rcl")
        def progress(t):
            if t == 200:
                os.kill(os.getpid(), signal.SIGKILL)
        match.run(progress=progress)
    """)
    killed = tmp_path / "killed"
    killed.mkdir()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-c", script, str(killed)], env=env, capture_output=True, timeout=600)
    assert proc.returncode == -signal.SIGKILL
    kept: list[Path] = []
    for _ in range(600):  # the child finishes writing after the game's process is gone
        kept = list(killed.glob(".tmp-g.rcg.*"))
        if kept and b"(show 200 " in kept[0].read_bytes() and kept[0].read_bytes().endswith(b"\n"):
            break
        time.sleep(0.1)
    assert not (killed / "g.rcg").exists() and len(kept) == 1
    text = kept[0].read_bytes()
    whole = tmp_path / "whole"
    whole.mkdir()
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    full, _ = _game(whole, "g.rcg", log_process=True, cycles=250)
    end = full.index(b"\n", full.index(b"(show 200 ")) + 1
    assert text == full[:end]  # every cycle up to the kill, byte for byte


@pytest.mark.parametrize("log_process", [True, False])
def test_a_game_that_raises_keeps_its_logs_up_to_that_cycle(tmp_path, monkeypatch, log_process) -> None:
    """Ctrl-C (or a bug) mid-game: the .rcg and .rcl hold every cycle played, under their own names, as
    rcssserver keeps its logs on SIGINT; the exception says where they are; no writer process is left."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    left, right = make_teams("simple", "simple")
    stopped = tmp_path / "stopped"
    stopped.mkdir()
    match = Match(left, right, seed=3, rcg=stopped / "g.rcg", rcl=stopped / "g.rcl", log_process=log_process)

    def stop(t: int) -> None:
        if t == 50:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as err:
        match.run(progress=stop)
    assert sorted(os.listdir(stopped)) == ["g.rcg", "g.rcl"]
    assert err.value.__notes__ == [f"the game stopped at cycle 50; its logs up to there: {stopped / 'g.rcg'}, "
                                   f"{stopped / 'g.rcl'}"]
    if log_process:
        assert match.rcg.file._proc.returncode == 0  # the child wrote the file and ended
    text = (stopped / "g.rcg").read_bytes()
    assert text.rstrip().endswith(b")") and b"(show 50 " in text and b"(show 51 " not in text
    assert b"(result " not in text  # the game did not end: no result line
    whole = tmp_path / "whole"
    whole.mkdir()
    full, _ = _game(whole, "g.rcg", log_process=log_process, cycles=100)
    end = full.index(b"\n", full.index(b"(show 50 ")) + 1
    assert text == full[:end]  # the uninterrupted game's log up to that cycle, byte for byte
    rcl = (stopped / "g.rcl").read_text()
    assert rcl and all(int(line.split(",")[0]) <= 50 for line in rcl.splitlines())


def test_a_missing_folder_is_one_line_before_any_child_starts(tmp_path) -> None:
    left, right = make_teams("simple", "simple")
    with pytest.raises(SoccerdecideError, match=r"cannot write, folder '.*nowhere' does not exist"):
        Match(left, right, rcg=tmp_path / "nowhere" / "g.rcg")


def test_payload_keeps_dtypes_and_shapes() -> None:
    left, right = make_teams("simple", "simple")
    phys = Match(left, right, seed=1).phys
    _, _, state = _show_state(_show_payload(0, phys, 6))
    for name in ("pos", "vel", "body", "state", "counts", "enabled", "ball_pos"):
        assert np.array_equal(getattr(state, name), getattr(phys, name))
        assert getattr(state, name).dtype == getattr(phys, name).dtype


def _writer_kind_in_this_process(folder: str) -> str:
    left, right = make_teams("simple", "simple")
    match = Match(left, right, seed=1, rcg=Path(folder) / "w.rcg")
    kind = type(match.rcg.file).__name__
    match.rcg.abort()
    return kind


def test_by_default_a_pool_worker_writes_in_process_and_a_main_process_in_a_child(tmp_path) -> None:
    """`--jobs N` workers keep the cores busy already: there the writer process would only add CPU."""
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(1) as pool:
        assert pool.submit(_writer_kind_in_this_process, str(tmp_path)).result() == "LogFile"
    assert _writer_kind_in_this_process(str(tmp_path)) == "ChildLogFile"
    assert os.listdir(tmp_path) == []


def test_a_show_frame_keeps_the_udp_servers_attention_targets() -> None:
    """The UDP server's players attending to others (`(attentionto ...)`, `(f SIDE UNUM)` in the .rcg)
    reach the child's show line as the game's process would write it."""
    left, right = make_teams("simple", "simple")
    phys = Match(left, right, seed=5).phys
    phys.attention = [-1] * 22
    phys.attention[1], phys.attention[12] = 2, 0  # l 2 attends to l 3, r 2 to l 1
    line = show_line_from_physics(9, phys, 6)
    assert "(f l 3)" in line and "(f l 1)" in line
    _, _, state = _show_state(_show_payload(9, phys, 6))
    assert show_line_from_physics(9, state, 6) == line


@pytest.mark.parametrize("to_group", [False, True], ids=["to-the-process", "to-its-group"])
def test_ctrl_c_on_the_match_command_keeps_the_game_and_says_where(tmp_path, to_group) -> None:
    """`soccerdecide soccer2d match --log g.rcg` interrupted: exit 130, one line naming the kept logs,
    and the .rcg readable up to the cycle it stopped at. A terminal's Ctrl-C signals the whole process
    group: the .rcg's writer process must not die of it (it did, and the .rcg was lost)."""
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.Popen([sys.executable, "-m", "soccerdecide", "soccer2d", "match", "--left", "simple",
                             "--right", "simple", "--seed", "3", "--quiet", "--log", str(tmp_path / "g.rcg")],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=tmp_path,
                            start_new_session=True)  # its own process group, as a terminal's foreground job
    for _ in range(1200):  # the game's logs exist (as temporary files) once the game has started
        if list(tmp_path.glob(".tmp-g.rcg.*")):
            break
        time.sleep(0.05)
    time.sleep(1.0)  # a few hundred cycles
    if to_group:
        os.killpg(proc.pid, signal.SIGINT)
    else:
        proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    lines = err.decode().strip().splitlines()
    assert proc.returncode == 130, err
    assert len(lines) == 1 and lines[0].startswith("soccerdecide: interrupted (the game stopped at cycle ")
    assert str(tmp_path / "g.rcg") in lines[0] and str(tmp_path / "g.rcl") in lines[0]
    stopped_at = int(lines[0].split("cycle ")[1].split(";")[0])
    shows = read_rcg(tmp_path / "g.rcg").shows
    assert shows and shows[-1].time == stopped_at and 0 < stopped_at < 6000
    assert not list(tmp_path.glob(".tmp-*"))


def test_an_interrupt_after_the_clock_and_before_the_show_names_the_logs_last_cycle(tmp_path, monkeypatch) -> None:
    """Ctrl-C between a step's clock tick and its show line (CI caught "cycle 1566" over a log ending at
    1565): the note names the last cycle the .rcg holds."""
    from soccerdecide.soccer2d.server.logs.reader import read_rcg

    left, right = make_teams("simple", "simple")
    match = Match(left, right, seed=3, rcg=tmp_path / "g.rcg", kick_off_wait=1)
    while match.time < 40:
        match.cycle()
    calls = {"n": 0}

    def interrupted_after_the_clock() -> None:  # `_step` calls it after `ref.time += 1`, before the show
        calls["n"] += 1
        raise KeyboardInterrupt

    monkeypatch.setattr(match.phys, "update_stamina", interrupted_after_the_clock)
    with pytest.raises(KeyboardInterrupt) as err:
        match.run()
    assert calls["n"] == 1 and match.time == 41
    note = " ".join(getattr(err.value, "__notes__", []))
    assert "the game stopped at cycle 40;" in note
    assert read_rcg(tmp_path / "g.rcg").shows[-1].time == 40
