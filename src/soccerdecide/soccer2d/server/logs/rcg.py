"""Game logs (.rcg): write text formats 4, 5, 6; read text 4, 5, 6 and (via `rcg3`) binary 3.

The writer lays lines out as rcssserver 19.0.0 does (`Logger::writeGameLogImpl`,
`DispSenderLoggerV4::sendShow`, `SerializerMonitorStdv3/v4/v5`, `InitSenderLoggerV4/5/6`):

    ULG6
    (server_param (name value)...)      all parameters, alphabetical, bools as 0/1, strings quoted
    (player_param (name value)...)
    (player_type (id N)(name value)...) one per type
    (playmode T mode)                   when the mode changed since the last show
    (team T left right score_l score_r) when names or score changed
    (show T ((b) X Y VX VY) ((l 1) TYPE STATE X Y VX VY BODY NECK (v h W) (fp D DIR)
             (s STA EFF REC CAP) (c kick dash turn catch move turn_neck change_view say tackle
             pointto attentionto change_focus)) ...)

Numbers: positions and velocities `Quantize(v, 0.0001)`, angles `Quantize(v, 0.001)`, printed like
C++ `ostream` (`%g`, 6 significant digits; `-0` kept); STATE in hex with `0x`; version 5 has no
`(fp ...)` and 11 counters; version 4 has no capacity either. Shows are written outside
before_kick_off, plus one at time_over.

`read_rcg` detects the format from the first bytes (gzip or not) as librcsc's `Parser::create`
does and reads ours and the real server's logs into `RcgLog`; every parsed show line can be
written back byte for byte (tested on the real ULG6 and ULG5 logs). It never stops at a bad
line: unknown lines and known lines that do not parse are kept in `RcgLog.unknown_lines` with the
reason. Each show gets its bookkeeping (playmode, score, team names in force; its `stoppage`
index among the shows of the same cycle). Parsing is by hand (split / partition on the fixed
layout): no maintained Python library reads these logs, and the hand parser can say which part of
a line is wrong.

The concepts live in their own modules, re-exported here (the import path users know):
`model` (PlayerShow, Show, UnknownLine, RcgLog), `lines` (the text layout), `writer` (RcgWriter,
LogFile, atomic_bytes), `detect` (detect_version, read_bytes), `reader` (read_rcg, parse_show, ...).
"""

from __future__ import annotations

from soccerdecide.soccer2d.server.logs.detect import detect_version, read_bytes
from soccerdecide.soccer2d.server.logs.lines import (
    format_param_value,
    format_params_line,
    format_player,
    format_show,
    g,
    quantize,
)
from soccerdecide.soccer2d.server.logs.model import PlayerShow, RcgLog, Show, UnknownLine
from soccerdecide.soccer2d.server.logs.reader import (
    _stopped,
    finish_stoppage,
    parse_lines,
    parse_player,
    parse_show,
    parse_text,
    read_rcg,
)
from soccerdecide.soccer2d.server.logs.writer import LogFile, RcgWriter, atomic_bytes, show_from_physics

__all__ = [
    "LogFile", "PlayerShow", "RcgLog", "RcgWriter", "Show", "UnknownLine", "_stopped", "atomic_bytes",
    "detect_version", "finish_stoppage", "format_param_value", "format_params_line", "format_player",
    "format_show", "g", "parse_lines", "parse_player", "parse_show", "parse_text", "quantize", "read_bytes",
    "read_rcg", "show_from_physics",
]
