"""The supervisor's web app: FastAPI around a `SupervisorSession` (which does all the work).

- `GET /` the page (`static/supervisor.html`, `.js`, `.css`; no build step);
- `GET /api/hello` the log, the situation list, the actions and their keys, the field;
- `GET /api/state` the current situation (attributes, suggestion, label), counters, save status;
- `GET /api/frame/{index}` one frame of the replay (players, ball, who can kick);
- `POST /api/command` `{"type": "label", "action": 3}`, `accept`, `undo`, `goto`, `next`, `prev`, `skip`:
  the new state, or `{"type": "error", "message": ..., "field": ...}` with status 400 (bad input) or
  500 (the file could not be saved; nothing was changed).

Plain request/response (no websocket: nothing changes unless the person acts). The handlers are
`async`, so they all run on the event loop's thread one after another and the session needs no lock.

Protections (`web.guard`): foreign Host headers are refused everywhere and foreign Origins on
commands (403 and one log line); commands must be `application/json`, at most
`guard.MAX_BODY_BYTES`, strict JSON (400 otherwise). `label`, `accept` and `undo` name the situation
they apply to; another tab or script having moved on since is a 409 (`SupervisorConflict`).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles

from soccerdecide.errors import SoccerdecideError
from soccerdecide.web.guard import LOOPBACK_HOSTS, BodyError, LocalOnlyMiddleware, read_json_body
from soccerdecide.web.supervisor_session import (
    SaveError,
    SupervisorConflict,
    SupervisorError,
    SupervisorSession,
)
from soccerdecide.web.trainer_app import STATIC_DIR

log = logging.getLogger("soccerdecide.supervisor")


def error(message: str, field: str | None = None, status: int = 400) -> JSONResponse:
    body: dict[str, Any] = {"type": "error", "message": message}
    if field is not None:
        body["field"] = field
    return JSONResponse(body, status_code=status)


def _run(fn, *args) -> JSONResponse:
    try:
        return JSONResponse(fn(*args))
    except SaveError as exc:
        return error(str(exc), None, 500)
    except SupervisorConflict as exc:
        return error(str(exc), exc.field, 409)
    except SupervisorError as exc:
        return error(str(exc), exc.field)
    except SoccerdecideError as exc:
        return error(str(exc))
    except Exception as exc:  # keep the server up; the person sees what happened
        log.exception("command failed")
        return error(f"internal error: {type(exc).__name__}: {exc}", None, 500)


def create_app(session: SupervisorSession, *, hosts: Iterable[str] = LOOPBACK_HOSTS,
               port: int | None = None) -> FastAPI:
    """The app serving `session`; `hosts`/`port` as in `trainer_app.create_app` (None: any port)."""
    app = FastAPI(title="soccerdecide supervisor")
    app.state.session = session
    app.add_middleware(LocalOnlyMiddleware, hosts=hosts, port=port, logger=log, name="soccerdecide supervisor")
    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")

    @app.get("/", include_in_schema=False)
    async def index() -> FileResponse:
        return FileResponse(STATIC_DIR / "supervisor.html")

    @app.get("/api/hello")
    async def hello() -> JSONResponse:
        return _run(session.hello)

    @app.get("/api/state")
    async def state() -> JSONResponse:
        return _run(session.state)

    @app.get("/api/frame/{index}")
    async def frame(index: str) -> JSONResponse:
        try:
            value: object = int(index)
        except ValueError:
            value = index
        return _run(session.frame, value)

    @app.post("/api/command")
    async def command(request: Request) -> JSONResponse:
        try:
            message = await read_json_body(request)
        except BodyError as exc:
            return error(exc.message, "body", exc.status)
        return _run(session.handle, message)

    return app
