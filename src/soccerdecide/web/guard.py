"""What keeps other web pages away from our local apps (Trainer, supervisor), shared by both.

A page on any web site the user visits can send requests to `http://127.0.0.1:PORT` (a "simple"
cross-site POST needs no permission), and a site whose DNS name is re-pointed at 127.0.0.1 (DNS
rebinding) can even read the answers. So every request passes `LocalOnlyMiddleware`:

- **Host allowlist**: the `Host` header must name this server: `127.0.0.1`, `localhost` or `[::1]`
  (plus the `--host` address when it is a specific one) *with the server's port*. A rebound DNS name
  sends its own name, and is refused.
- **Origin check** on every state-changing request (any method but GET/HEAD/OPTIONS) and on every
  WebSocket upgrade: a browser always sends `Origin` there; it must be one of the allowed hosts
  with the port (same origin). `Origin: null` (sandboxed frames, files) is refused too. Without an
  `Origin` (curl, scripts), `Sec-Fetch-Site: cross-site` is refused; nothing else is asked.

A refusal is a 403 (`{"type": "error", "message": ...}`; a WebSocket handshake gets the 403 before
it is accepted) and one line in the server's log naming the method, path and the header refused.

Bodies (`read_json_body`): `Content-Type: application/json` is required (415 otherwise: the form
and `text/plain` bodies a foreign page can send without asking are not JSON to us), at most
`MAX_BODY_BYTES` (413), strict JSON nested at most `strictjson.MAX_DEPTH` deep (400).

Why by hand: Starlette's `TrustedHostMiddleware` checks the host name only (no port), answers 400
without a log line and has no Origin check; `CORSMiddleware` *grants* cross-origin access, it does
not refuse it. Both checks together are this one small ASGI middleware.
"""

from __future__ import annotations

import ipaddress
import json
import logging
from collections.abc import Iterable
from typing import Any
from urllib.parse import urlsplit

from starlette.datastructures import Headers
from starlette.requests import Request
from starlette.types import ASGIApp, Receive, Scope, Send

from soccerdecide import strictjson

LOOPBACK_HOSTS: tuple[str, ...] = ("127.0.0.1", "localhost", "[::1]")
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
#: Largest request body (and WebSocket message) accepted: commands are a few hundred bytes.
MAX_BODY_BYTES = 64 * 1024
_DEFAULT_PORTS = {"http": 80, "ws": 80, "https": 443, "wss": 443}


class BodyError(Exception):
    """A request body we do not take: `status` (400, 413, 415) and a one-line message."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


def host_name(address: str) -> str:
    """An address as it appears in a Host header: IPv6 in brackets, names lower case."""
    address = address.strip().lower()
    try:
        if ipaddress.ip_address(address.strip("[]")).version == 6:
            return f"[{address.strip('[]')}]"
    except ValueError:
        pass
    return address


def allowed_hosts(bind_host: str | None = None, extra: Iterable[str] = ()) -> tuple[str, ...]:
    """The loopback names, the address the server binds to (unless it is a wildcard), and `extra`."""
    names = list(LOOPBACK_HOSTS)
    candidates = [bind_host] if bind_host else []
    for h in [*candidates, *extra]:
        name = host_name(h)
        if name not in ("0.0.0.0", "[::]", "") and name not in names:
            names.append(name)
    return tuple(names)


def split_host(value: str, scheme: str) -> tuple[str, int] | None:
    """`'127.0.0.1:8000'` -> `('127.0.0.1', 8000)`; the scheme's default port when none is given."""
    value = value.strip().lower()
    if not value or any(c in value for c in "/@ \t"):
        return None
    if value.startswith("["):
        end = value.find("]")
        if end < 0:
            return None
        host, rest = value[:end + 1], value[end + 1:]
    else:
        host, _, port_text = value.partition(":")
        rest = ":" + port_text if port_text or value.endswith(":") else ""
    if rest:
        if not rest.startswith(":") or not rest[1:].isdigit():
            return None
        port = int(rest[1:])
    else:
        port = _DEFAULT_PORTS.get(scheme, 80)
    return host, port


class LocalOnlyMiddleware:
    """ASGI middleware: refuse foreign Host headers, and foreign Origins where state can change."""

    def __init__(self, app: ASGIApp, *, hosts: Iterable[str] = LOOPBACK_HOSTS, port: int | None = None,
                 logger: logging.Logger | None = None, name: str = "soccerdecide") -> None:
        self.app = app
        self.hosts = frozenset(host_name(h) for h in hosts)
        self.port = port
        self.log = logger or logging.getLogger("soccerdecide.web")
        self.name = name

    def _allowed(self, host: str, port: int) -> bool:
        return host in self.hosts and (self.port is None or port == self.port)

    def refusal(self, scope: Scope) -> str | None:
        """Why this request is refused, or None."""
        headers = Headers(scope=scope)
        scheme = scope.get("scheme", "http")
        host_header = headers.get("host", "")
        parsed = split_host(host_header, scheme)
        if parsed is None or not self._allowed(*parsed):
            return f"foreign Host header {host_header[:80]!r}"
        websocket = scope["type"] == "websocket"
        if not websocket and scope.get("method", "GET") in SAFE_METHODS:
            return None
        origin = headers.get("origin")
        if origin is not None:
            parts = urlsplit(origin.strip()) if origin.strip() != "null" else None
            ok = (parts is not None and parts.scheme in ("http", "https") and not parts.path.strip("/")
                  and (where := split_host(parts.netloc, parts.scheme)) is not None and self._allowed(*where))
            return None if ok else f"foreign Origin {origin[:80]!r}"
        if headers.get("sec-fetch-site", "").lower() == "cross-site":
            return "cross-site request (Sec-Fetch-Site: cross-site)"
        return None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        reason = self.refusal(scope)
        if reason is None:
            await self.app(scope, receive, send)
            return
        what = "WebSocket" if scope["type"] == "websocket" else scope.get("method", "?")
        self.log.warning("%s: refused %s %s: %s (403)", self.name, what, scope.get("path", ""), reason)
        body = json.dumps({"type": "error", "message": f"refused: {reason}"}).encode()
        if scope["type"] == "http":
            await send({"type": "http.response.start", "status": 403,
                        "headers": [(b"content-type", b"application/json"),
                                    (b"content-length", str(len(body)).encode())]})
            await send({"type": "http.response.body", "body": body})
        elif "websocket.http.response" in scope.get("extensions", {}):
            await send({"type": "websocket.http.response.start", "status": 403,
                        "headers": [(b"content-type", b"application/json")]})
            await send({"type": "websocket.http.response.body", "body": body})
        else:  # the server answers a handshake closed before it is accepted with 403
            await send({"type": "websocket.close", "code": 1008})


def parse_json_text(raw: str | bytes, limit: int = MAX_BODY_BYTES) -> Any:
    """One JSON message (a body or a WebSocket text): BodyError 413 if longer than `limit` bytes,
    400 if it is not strict JSON (syntax, too deep, non-finite numbers, not UTF-8)."""
    size = len(raw.encode("utf-8", "surrogatepass") if isinstance(raw, str) else raw)
    if size > limit:
        raise BodyError(413, f"message too large ({size} bytes; at most {limit})")
    try:
        return strictjson.loads(raw)
    except strictjson.StrictJSONError as exc:
        raise BodyError(400, f"malformed JSON: {exc}") from None


async def read_json_body(request: Request, limit: int = MAX_BODY_BYTES) -> Any:
    """The request's JSON body, checked: content type, size (read no further than `limit`), syntax."""
    ctype = request.headers.get("content-type", "")
    if ctype.split(";", 1)[0].strip().lower() != "application/json":
        raise BodyError(415, f"Content-Type must be application/json (got {ctype[:60] or 'none'!r})")
    declared = request.headers.get("content-length")
    if declared is not None and (not declared.strip().isdigit() or int(declared) > limit):
        raise BodyError(413, f"body too large ({declared.strip()[:20]} bytes; at most {limit})")
    chunks: list[bytes] = []
    total = 0
    async for chunk in request.stream():
        total += len(chunk)
        if total > limit:
            raise BodyError(413, f"body too large (more than {limit} bytes)")
        chunks.append(chunk)
    return parse_json_text(b"".join(chunks), limit)
