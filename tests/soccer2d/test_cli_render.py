"""`soccerdecide soccer2d match|render` and the pictures."""

from __future__ import annotations

from pathlib import Path

from soccerdecide.cli import main
from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.render import render_gif, render_png

from ..shared_paths import SHARED

ULG6 = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"


def test_match_command_writes_logs_and_prints_the_score(tmp_path: Path, capsys) -> None:
    log = tmp_path / "game.rcg"
    assert main(["soccer2d", "match", "--left", "simple", "--right", "simple", "--seed", "2",
                 "--log", str(log), "--cycles", "60", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("simple_A ") and " simple_B  (cycle 60, " in out and "seed 2)" in out
    assert "bad commands: unknown 0, out_of_range 0, repeated 0, not_allowed" in out
    assert (tmp_path / "game.rcl").exists()
    assert read_rcg(log).shows[-1].time == 60


def test_match_command_errors(tmp_path: Path, capsys) -> None:
    assert main(["soccer2d", "match", "--left", "nobody", "--cycles", "5", "--quiet"]) == 2
    assert capsys.readouterr().err.strip() == "soccerdecide: error: unknown team 'nobody' (known: base, calib, cutback, eager, formation, keeper, model, scheme, simple, talk, wary)"
    assert main(["soccer2d", "match", "--cycles", "0", "--quiet"]) == 2
    assert capsys.readouterr().err.strip() == "soccerdecide: error: --cycles must be positive, got 0"
    assert main(["soccer2d", "match", "--cycles", "5", "--quiet", "--log", str(tmp_path / "no" / "g.rcg")]) == 2
    assert "cannot write, folder" in capsys.readouterr().err


def test_render_png_and_gif(tmp_path: Path, capsys) -> None:
    log = tmp_path / "g.rcg"
    main(["soccer2d", "match", "--seed", "1", "--log", str(log), "--cycles", "30", "--quiet"])
    png = tmp_path / "s.png"
    assert main(["soccer2d", "render", str(log), "--cycle", "20", "-o", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    gif = tmp_path / "a.gif"
    assert main(["soccer2d", "render", str(log), "--cycle", "5", "--gif", "--frames", "6", "-o", str(gif)]) == 0
    assert gif.read_bytes()[:6] == b"GIF89a"
    assert main(["soccer2d", "render", str(log), "--cycle", "999", "-o", str(png)]) == 2
    assert "no show for cycle 999 in the log (cycles 1..30)" in capsys.readouterr().err


def test_render_the_real_servers_log(tmp_path: Path) -> None:
    out = render_png(ULG6, 157, tmp_path / "real.png")
    assert out.stat().st_size > 10_000
    assert render_gif(ULG6, 150, 3, tmp_path / "real.gif").exists()
