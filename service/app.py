"""App assembly: settings, lifespan (catalog, planner registry, Redis), middleware, errors, routes."""

from __future__ import annotations

import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import FastAPI
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from oraclenet import __version__
from oraclenet.kernels import warm_kernels
from oraclenet.threads import limit_blas_threads
from runtime.catalog import Catalog
from runtime.settings import Settings, get_settings
from service import errors
from service.registry import PlannerRegistry, settle
from service.routes import environments, health, jobs, plan, viewer


class BodyLimit:
    """Refuse request bodies over `limit` bytes with 413, whether or not they declare a length."""

    def __init__(self, app: ASGIApp, limit: int) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await self._refuse(send)
            return
        seen = 0

        async def limited() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    raise _TooLarge(self.limit)
            return message

        try:
            await self.app(scope, limited, send)
        except _TooLarge:
            await self._refuse(send)

    async def _refuse(self, send: Send) -> None:
        response = errors.error_response("PAYLOAD_TOO_LARGE", f"request bodies are limited to {self.limit} bytes")
        await send({"type": "http.response.start", "status": 413, "headers": response.raw_headers})
        await send({"type": "http.response.body", "body": response.body})


class _TooLarge(StarletteHTTPException):
    """An HTTPException, so that FastAPI, reading the body, re-raises it rather than answering 400."""

    def __init__(self, limit: int) -> None:
        super().__init__(413, f"request bodies are limited to {limit} bytes")


class ServerTiming:
    """`Server-Timing: app;dur=<ms>` on every response: the time spent in the app, for clients and
    benchmarks to tell server time from network and client time."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        t0 = time.perf_counter()

        async def timed(message: Message) -> None:
            if message["type"] == "http.response.start":
                ms = (time.perf_counter() - t0) * 1e3
                message["headers"] = [*message.get("headers", []), (b"server-timing", f"app;dur={ms:.3f}".encode())]
            await send(message)

        await self.app(scope, receive, timed)


DESCRIPTION = """Motion planning that learns, per static environment, to imitate an optimal oracle planner
(OracleNet, Bency, Qureshi, Yip), then answers path requests in near-fixed time.

**Versions.** `info.version` is the package's version. Within one major version the contract only
grows: new operations, new optional fields, new error codes in `ErrorCode`; clients should ignore
fields they do not know. Removing or renaming anything takes a new major version.

**Errors.** Every error has one body, `{"error": {"code", "message", "field"}}`; `code` is one of
`ErrorCode`, and each operation lists the codes it can answer with under each status.

**Auth.** With `ORACLENET_API_KEY` set, the routes that create, delete or enqueue need it as a bearer
token; without it, none does, and this document then declares no security at all."""

TAGS = [
    {"name": "planning", "description": "Paths between configurations: one query, or a batch."},
    {"name": "environments", "description": "Built-in and user environments: specs, models, drawings."},
    {"name": "jobs", "description": "Datasets, training, benchmarks and pipelines on the rq workers."},
    {"name": "health", "description": "Liveness and readiness, for load balancers."},
]


def _connect(settings: Settings) -> Any:
    if settings.redis_url is None:
        return None
    from runtime.queue import connect

    return connect(settings.redis_url)


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or get_settings()
    limit_blas_threads(settings.blas_threads)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        if settings.warm_kernels:
            warm_kernels()  # before the first request: nothing is served yet, so it blocks no one
        settle()  # what importing and assembling the app made lives as long as the process
        yield
        if app.state.redis is not None:
            app.state.redis.close()

    app = FastAPI(
        title="OracleNet Service",
        version=__version__,
        description=DESCRIPTION,
        openapi_tags=TAGS,
        lifespan=lifespan,
        telemetry=None if settings.telemetry else {"tracing": False, "metrics": False, "logs": False},
    )
    app.state.settings = settings
    app.state.started = time.monotonic()
    app.state.catalog = Catalog(settings)
    app.state.registry = PlannerRegistry(app.state.catalog)
    app.state.redis = _connect(settings)
    app.state.plan_limiters = {}  # made on first use, inside the event loop
    app.state.batcher = None
    errors.install(app)
    for module in (health, environments, jobs, plan, viewer):
        app.include_router(module.router)
    viewer.mount(app)
    app.add_middleware(BodyLimit, limit=settings.max_body_bytes)
    app.add_middleware(ServerTiming)
    if settings.api_key is None:
        _declare_no_auth(app)
    return app


def _declare_no_auth(app: FastAPI) -> None:
    """Without ORACLENET_API_KEY no route asks for a key: the document says so (no bearer scheme, no
    `security` on any operation), as it says the opposite when a key is set."""
    build = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            schema = build()
            for item in schema.get("paths", {}).values():
                for operation in item.values():
                    if isinstance(operation, dict):
                        operation.pop("security", None)
                        operation.get("responses", {}).pop("401", None)
            schema.get("components", {}).pop("securitySchemes", None)
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
