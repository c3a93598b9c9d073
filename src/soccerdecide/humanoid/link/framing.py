"""TCP framing of rcsssmj: every message prefixed by its 4-byte big-endian length."""

from __future__ import annotations

import socket


def _recv_exact(sock: socket.socket, n: int) -> bytes:
    buf = bytearray(n)
    view = memoryview(buf)
    got = 0
    while got < n:
        k = sock.recv_into(view[got:], n - got)
        if k == 0:
            raise ConnectionError("connection closed by the server")
        got += k
    return bytes(buf)


def recv_message(sock: socket.socket) -> bytes:
    """One length-prefixed message (4-byte big-endian length, then the payload)."""
    size = int.from_bytes(_recv_exact(sock, 4), "big")
    return _recv_exact(sock, size)


def send_message(sock: socket.socket, payload: bytes) -> None:
    sock.sendall(len(payload).to_bytes(4, "big") + payload)
