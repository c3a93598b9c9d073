"""What kind of log a file is, from its first bytes: `detect_version` (as librcsc's `Parser::create`),
`read_bytes` (the first bytes of the content, gunzipped when the file is gzip), and the patterns of
a text game log's header and of a command log's lines."""

from __future__ import annotations

import re
from pathlib import Path

from soccerdecide.soccer2d.server.logs.source import LogSource

TEXT_HEADER = re.compile(r"ULG([456])\s*$")
RCL_LINE = re.compile(rb"\d+(,\d+)?\t")  # "T,S<TAB>message" (or "T<TAB>" before version 13)


def read_bytes(path: str | Path, limit: int = 1 << 16) -> tuple[bytes, bool, list[str]]:
    """The first `limit` bytes of the file's content (gunzipped if gzip), whether it was gzip, warnings.

    For sniffing a file's kind; the readers stream (`logs.source`), they never hold the whole file."""
    src = LogSource(path)
    out: list[bytes] = []
    have = 0
    chunks = src.chunks()
    try:
        for chunk in chunks:
            out.append(chunk)
            have += len(chunk)
            if have >= limit:
                break
    finally:
        chunks.close()
    return b"".join(out)[:limit], src.compressed, src.warnings


def detect_version(head: bytes) -> int:
    """The game log version from the first bytes, as librcsc's `Parser::create` decides it.

    `ULG` + '4'..'6' (ASCII) -> text 4..6; `ULG` + byte 2 or 3 -> binary 2 or 3; '[' -> JSON (-1);
    anything else -> 1 (the headerless binary format 1). Returns 0 for an empty input.
    """
    if not head:
        return 0
    if head[:1] == b"[":
        return -1
    if head[:3] == b"ULG" and len(head) >= 4:
        c = head[3]
        if 0x30 <= c <= 0x39:
            return c - 0x30
        return c
    return 1
