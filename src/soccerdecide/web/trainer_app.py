"""The Trainer's web app: FastAPI around a `TrainerSession` (which does all the work).

- `GET /` the page (static HTML/JS/CSS shipped in `web/static/`, no build step);
- `WS /ws` the page's channel: the server sends `hello` once, then `state` every 20 ms cycle (50 Hz);
  the page sends commands (`{"type": "action", "skill": "FORWARD_WALK"}`, ...) and gets `reply` or
  `error` messages (echoing the command's `id` when it has one);
- `GET /api/hello`, `GET /api/state`, `POST /api/command` the same, as plain JSON (scripts, tests).

`retrain` (correction mode) fits a model: it runs in a worker thread (`retrain`), so the clock keeps
stepping the world with the old engine until the new one is loaded in place; its reply comes when it
is done.

The clock is an asyncio task: one `session.tick()` per 20 ms of real time (it resynchronises instead
of catching up in a burst after a stall), then the snapshot goes to every page. Each page has its own
sender with a one-slot mailbox for states (a slow page skips states, never delays the world) and a
bounded queue for replies (`MAX_PENDING_REPLIES`; replies are never dropped: a page that lets more
pile up unread is disconnected, with one line in the log). Everything runs on the event loop's
thread, so the session needs no locks.

Protections (`web.guard`): foreign Host headers are refused everywhere, foreign Origins on commands
and on the WebSocket upgrade (403 and one log line); commands must be `application/json`, at most
`guard.MAX_BODY_BYTES`, strict JSON (400 otherwise); a WebSocket message is held to the same rules.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
from collections import deque
from collections.abc import AsyncIterator, Iterable
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles

from soccerdecide.errors import SoccerdecideError
from soccerdecide.web.guard import (
    LOOPBACK_HOSTS,
    BodyError,
    LocalOnlyMiddleware,
    parse_json_text,
    read_json_body,
)
from soccerdecide.web.session import TrainerSession

STATIC_DIR = Path(__file__).parent / "static"
CYCLE_S = 0.02
#: Replies a page may leave unread before it is disconnected (it sends commands but reads nothing).
MAX_PENDING_REPLIES = 256
log = logging.getLogger("soccerdecide.trainer")


class _Page:
    """One connected page: replies in order, plus the latest state (older ones are skipped)."""

    def __init__(self, ws: WebSocket, max_pending: int = MAX_PENDING_REPLIES) -> None:
        self.ws = ws
        self.replies: deque[str] = deque()
        self.max_pending = max_pending
        self.overflowed = False
        self.state: str | None = None
        self.wake = asyncio.Event()

    def reply(self, text: str) -> None:
        if len(self.replies) >= self.max_pending:
            if not self.overflowed:
                log.warning("trainer: a page left %d replies unread: disconnected", len(self.replies))
            self.overflowed = True  # the pump closes the socket; nothing more is queued
        else:
            self.replies.append(text)
        self.wake.set()

    def offer_state(self, text: str) -> None:
        self.state = text
        self.wake.set()

    async def pump(self) -> None:
        while True:
            await self.wake.wait()
            self.wake.clear()
            if self.overflowed:
                await self.ws.close(code=1008, reason="too many unread replies")
                return
            while self.replies:
                await self.ws.send_text(self.replies.popleft())
            if self.state is not None:
                text, self.state = self.state, None
                await self.ws.send_text(text)


def process(session: TrainerSession, text: str | bytes) -> tuple[bool, dict[str, Any]]:
    """Parse one command and hand it to the session: (ok, reply or error message)."""
    try:
        message = parse_json_text(text)
    except BodyError as exc:
        return False, {"type": "error", "message": exc.message}
    return handle(session, message)


def handle(session: TrainerSession, message: Any) -> tuple[bool, dict[str, Any]]:
    """Hand one parsed command to the session: (ok, reply or error message)."""
    ident = message.get("id") if isinstance(message, dict) else None
    try:
        reply = session.handle(message)
    except SoccerdecideError as exc:
        return False, {"type": "error", "message": str(exc), "id": ident}
    except Exception as exc:  # keep the server up; the operator sees what happened
        log.exception("command failed")
        return False, {"type": "error", "message": f"internal error: {type(exc).__name__}: {exc}", "id": ident}
    return True, {**reply, "type": "reply", "command": reply.get("type"), "id": ident}


async def retrain(session: TrainerSession, message: Any) -> tuple[bool, dict[str, Any]]:
    """`retrain` off the event loop: check and start on the loop, fit in a thread, load on the loop."""
    ident = message.get("id") if isinstance(message, dict) else None
    try:
        job = session.begin_retrain()
    except SoccerdecideError as exc:
        return False, {"type": "error", "message": str(exc), "id": ident}
    try:
        result = await asyncio.to_thread(job)
    except Exception as exc:
        session.finish_retrain(None)
        if not isinstance(exc, SoccerdecideError):
            log.exception("retrain failed")
        return False, {"type": "error", "message": f"retrain failed: {exc}", "id": ident}
    reply = session.finish_retrain(result)
    return True, {"ok": True, **reply, "type": "reply", "command": "retrain", "id": ident}


def _is_retrain(message: Any) -> bool:
    return isinstance(message, dict) and message.get("type") == "retrain"


def create_app(session: TrainerSession, realtime: bool = True, *, hosts: Iterable[str] = LOOPBACK_HOSTS,
               port: int | None = None) -> FastAPI:
    """The app serving `session`; with `realtime=False` no clock runs (tests tick by hand).

    `hosts` and `port`: what a request's Host (and a command's Origin) may name; `port=None` takes
    any port (the CLI gives the one it listens on)."""
    pages: set[_Page] = set()
    seq = 0

    def broadcast_state() -> None:
        nonlocal seq
        seq += 1
        if not pages:
            return
        snap = session.snapshot()
        snap["seq"] = seq
        text = json.dumps(snap)
        for page in pages:
            page.offer_state(text)

    def broadcast(message: dict[str, Any]) -> None:
        text = json.dumps(message)
        for page in pages:
            page.reply(text)

    async def clock() -> None:
        loop = asyncio.get_running_loop()
        next_t = loop.time()
        while True:
            try:
                session.tick()
            except Exception as exc:  # e.g. the disk is full: stop, say so, keep serving
                if isinstance(exc, SoccerdecideError):
                    log.error("trainer: cycle failed, stopped: %s", exc)  # one line: it says what to do
                else:
                    log.exception("cycle failed")
                with contextlib.suppress(Exception):
                    session.handle({"type": "stop"})
                broadcast({"type": "error", "message": f"cycle failed, stopped: {exc}"})
            broadcast_state()
            next_t += CYCLE_S
            delay = next_t - loop.time()
            if delay < -0.25:  # stalled (suspended laptop, debugger): resynchronise
                next_t = loop.time()
                delay = 0.0
            await asyncio.sleep(max(0.0, delay))

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        task = asyncio.create_task(clock()) if realtime else None
        try:
            yield
        finally:
            if task is not None:
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    await task
            session.close()

    app = FastAPI(title="soccerdecide Trainer", lifespan=lifespan)
    app.state.session = session
    app.state.broadcast_state = broadcast_state
    app.add_middleware(LocalOnlyMiddleware, hosts=hosts, port=port, logger=log, name="soccerdecide trainer")
    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")

    @app.get("/", include_in_schema=False)
    async def index() -> FileResponse:
        return FileResponse(STATIC_DIR / "index.html")

    @app.get("/api/hello")
    async def hello() -> dict[str, Any]:
        return session.hello()

    @app.get("/api/state")
    async def state() -> dict[str, Any]:
        return session.snapshot()

    @app.post("/api/command")
    async def command(request: Request) -> JSONResponse:
        try:
            message = await read_json_body(request)
        except BodyError as exc:
            return JSONResponse({"type": "error", "message": exc.message, "id": None}, status_code=exc.status)
        ok, reply = await retrain(session, message) if _is_retrain(message) else handle(session, message)
        return JSONResponse(reply, status_code=200 if ok else 400)

    @app.websocket("/ws")
    async def websocket(ws: WebSocket) -> None:
        await ws.accept()
        page = _Page(ws)
        pages.add(page)
        session.viewer_joined()
        page.reply(json.dumps(session.hello()))
        page.offer_state(json.dumps(session.snapshot()))
        sender = asyncio.create_task(page.pump())
        jobs: set[asyncio.Task] = set()

        async def retrain_for_page(message: Any) -> None:
            ok, reply = await retrain(session, message)
            page.reply(json.dumps(reply))

        try:
            while True:
                msg = await ws.receive()
                if msg["type"] == "websocket.disconnect":
                    break
                data = msg.get("text")
                if data is None:
                    data = msg.get("bytes") or b""
                try:
                    parsed = parse_json_text(data)
                except BodyError:
                    parsed = None
                if _is_retrain(parsed):  # the page keeps talking (and the world moving) while it fits
                    task = asyncio.create_task(retrain_for_page(parsed))
                    jobs.add(task)
                    task.add_done_callback(jobs.discard)
                    continue
                ok, reply = process(session, data)
                page.reply(json.dumps(reply))
                if ok and reply.get("command") == "connect":
                    page.reply(json.dumps(session.hello()))  # the world's camera and field
        except (WebSocketDisconnect, RuntimeError):  # gone, or closed by the pump (too many unread replies)
            pass
        finally:
            pages.discard(page)
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await sender
            session.viewer_left()

    return app
