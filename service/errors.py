"""One error hierarchy for the API, mapped to responses in one place (`install`).

Every error body is `{"error": {"code": ..., "message": ..., "field": ...}}`; codes are stable and
machine-readable (the planning ones follow MoveIt's names).
"""

from __future__ import annotations

import logging
from enum import StrEnum
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import compile_path

from oraclenet.errors import OracleNetError

log = logging.getLogger("oraclenet.service")

class ErrorCode(StrEnum):
    """Every `error.code` the API answers with (the OpenAPI document lists them as an enum, and each
    operation the ones it can return under each status)."""

    START_STATE_INVALID = "START_STATE_INVALID"
    GOAL_STATE_INVALID = "GOAL_STATE_INVALID"
    START_STATE_IN_COLLISION = "START_STATE_IN_COLLISION"
    GOAL_STATE_IN_COLLISION = "GOAL_STATE_IN_COLLISION"
    PLANNING_FAILED = "PLANNING_FAILED"
    TIMED_OUT = "TIMED_OUT"
    MODEL_NOT_TRAINED = "MODEL_NOT_TRAINED"
    GRID_NOT_BUILT = "GRID_NOT_BUILT"
    PLANNER_UNAVAILABLE = "PLANNER_UNAVAILABLE"
    UNKNOWN_ENVIRONMENT = "UNKNOWN_ENVIRONMENT"
    UNKNOWN_JOB = "UNKNOWN_JOB"
    ENVIRONMENT_EXISTS = "ENVIRONMENT_EXISTS"
    BUILTIN_ENVIRONMENT = "BUILTIN_ENVIRONMENT"
    INVALID_SPEC = "INVALID_SPEC"
    VALIDATION_ERROR = "VALIDATION_ERROR"
    LIMIT_EXCEEDED = "LIMIT_EXCEEDED"
    JOB_NOT_CANCELLABLE = "JOB_NOT_CANCELLABLE"
    JOB_CONFLICT = "JOB_CONFLICT"
    QUOTA_EXCEEDED = "QUOTA_EXCEEDED"
    UNAUTHORIZED = "UNAUTHORIZED"
    PAYLOAD_TOO_LARGE = "PAYLOAD_TOO_LARGE"
    QUEUE_UNAVAILABLE = "QUEUE_UNAVAILABLE"
    ARTIFACT_INVALID = "ARTIFACT_INVALID"
    NOT_FOUND = "NOT_FOUND"
    METHOD_NOT_ALLOWED = "METHOD_NOT_ALLOWED"
    NOT_ACCEPTABLE = "NOT_ACCEPTABLE"
    INTERNAL_ERROR = "INTERNAL_ERROR"
    HTTP_ERROR = "HTTP_ERROR"


# Each code's status and what it means. HTTP_ERROR is any other status the framework raises itself.
CODES: dict[ErrorCode, tuple[int, str]] = {
    ErrorCode.START_STATE_INVALID: (422, "the start is not a configuration of this c-space (size, bounds, NaN)"),
    ErrorCode.GOAL_STATE_INVALID: (422, "the goal is not a configuration of this c-space (size, bounds, NaN)"),
    ErrorCode.START_STATE_IN_COLLISION: (422, "the start is in collision"),
    ErrorCode.GOAL_STATE_IN_COLLISION: (422, "the goal is in collision"),
    ErrorCode.PLANNING_FAILED: (422, "the planner found no path (e.g. start and goal in different components)"),
    ErrorCode.TIMED_OUT: (504, "no path within the deadline (`timeout_ms`, or the environment's default)"),
    ErrorCode.MODEL_NOT_TRAINED: (409, "the environment has no trained model yet: submit a pipeline"),
    ErrorCode.GRID_NOT_BUILT: (409, "A* needs the environment's grid, which a dataset job builds"),
    ErrorCode.PLANNER_UNAVAILABLE: (422, "the planner does not apply to this environment (A* needs a grid oracle)"),
    ErrorCode.UNKNOWN_ENVIRONMENT: (404, "no environment of that name"),
    ErrorCode.UNKNOWN_JOB: (404, "no job of that id (or it was deleted)"),
    ErrorCode.ENVIRONMENT_EXISTS: (409, "an environment of that name exists already"),
    ErrorCode.BUILTIN_ENVIRONMENT: (403, "built-in environments cannot be replaced or deleted"),
    ErrorCode.INVALID_SPEC: (422, "the spec does not describe a usable environment"),
    ErrorCode.VALIDATION_ERROR: (422, "the request does not match its schema"),
    ErrorCode.LIMIT_EXCEEDED: (422, "a number above this server's caps"),
    ErrorCode.JOB_NOT_CANCELLABLE: (409, "the job has already ended"),
    ErrorCode.JOB_CONFLICT: (409, "the environment already has a dataset, training or pipeline under way"),
    ErrorCode.QUOTA_EXCEEDED: (429, "a quota is full: try again after `Retry-After` seconds"),
    ErrorCode.UNAUTHORIZED: (401, "a missing or wrong bearer token (only when ORACLENET_API_KEY is set)"),
    ErrorCode.PAYLOAD_TOO_LARGE: (413, "the request body is over the server's limit"),
    ErrorCode.QUEUE_UNAVAILABLE: (503, "Redis (the job queue) does not answer"),
    ErrorCode.ARTIFACT_INVALID: (503, "a stored model or dataset cannot be read"),
    ErrorCode.NOT_FOUND: (404, "no such route"),
    ErrorCode.METHOD_NOT_ALLOWED: (405, "the route does not take this method (`Allow` lists those it does)"),
    ErrorCode.NOT_ACCEPTABLE: (406, "the Accept header names no type this route produces"),
    ErrorCode.INTERNAL_ERROR: (500, "a bug: the server log has the traceback"),
}
# What a start and goal can be refused for, wherever a route takes them.
QUERY_CODES = (
    ErrorCode.START_STATE_INVALID, ErrorCode.GOAL_STATE_INVALID, ErrorCode.START_STATE_IN_COLLISION,
    ErrorCode.GOAL_STATE_IN_COLLISION,
)
STATUS_BY_CODE: dict[str, int] = {code.value: status for code, (status, _) in CODES.items()}

_METHODS = {"get", "put", "post", "delete", "options", "head", "patch", "trace"}


class ApiError(OracleNetError):
    def __init__(self, code: str, message: str, field: str | None = None, headers: dict[str, str] | None = None):
        super().__init__(message)
        self.code = code
        self.field = field
        self.headers = headers


def error_body(code: str, message: str, field: str | None = None) -> dict[str, Any]:
    error: dict[str, Any] = {"code": code, "message": message}
    if field is not None:
        error["field"] = field
    return {"error": error}


def error_response(
    code: str, message: str, field: str | None = None, headers: dict[str, str] | None = None
) -> JSONResponse:
    status = STATUS_BY_CODE.get(code, 500)
    return JSONResponse(error_body(code, message, field), status_code=status, headers=headers)


# The tags of request bodies that take one of several shapes (`service.schemas.NewEnvironment`).
BODY_TAGS = frozenset({"spec", "map"})


def _where(loc: Any) -> str:
    """An error's location as the client wrote it: dotted, without `body` and without the tag of the
    body's shape (`POST /environments` takes a spec or a map)."""
    parts = [str(p) for p in loc]
    if parts[:1] == ["body"]:
        parts = parts[1:]
        if parts[:1] and parts[0] in BODY_TAGS:
            parts = parts[1:]
    return ".".join(parts)


def install(app: FastAPI) -> None:
    @app.exception_handler(OracleNetError)
    async def _core(_: Request, exc: OracleNetError) -> JSONResponse:
        from runtime.queue import without_paths

        field = getattr(exc, "field", None)
        # A core error may name a file (a checkpoint that does not load): clients get its last part only.
        return error_response(exc.code, without_paths(exc.message), field, getattr(exc, "headers", None))

    @app.exception_handler(RequestValidationError)
    async def _validation(_: Request, exc: RequestValidationError) -> JSONResponse:
        first = exc.errors()[0] if exc.errors() else {"loc": (), "msg": "invalid request"}
        if first.get("type") == "json_invalid":
            # not JSON at all: its location is a character offset into the body, no field of it
            offset = ".".join(str(p) for p in first.get("loc", ())[1:])
            context = first.get("ctx")
            detail = context.get("error", "invalid JSON") if isinstance(context, dict) else "invalid JSON"
            return error_response("VALIDATION_ERROR", f"the body is not JSON: {detail} at character {offset}", None)
        field = _where(first.get("loc", ())) or None
        parts = [f"{_where(e.get('loc', ())) or 'body'}: {e.get('msg')}" for e in exc.errors()[:5]]
        message = "; ".join(parts)
        return error_response("VALIDATION_ERROR", message, field)

    @app.exception_handler(Exception)
    async def _unexpected(_: Request, exc: Exception) -> JSONResponse:
        import redis

        if isinstance(exc, redis.exceptions.RedisError):  # Redis went away after the readiness check
            log.warning("Redis failed: %s", exc)  # its address stays in the log
            return error_response("QUEUE_UNAVAILABLE", f"Redis failed ({type(exc).__name__})")
        log.exception("unexpected error")
        body = error_body(ErrorCode.INTERNAL_ERROR, f"unexpected {type(exc).__name__}; see the server log")
        return JSONResponse(body, status_code=500)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        if exc.status_code == 400:  # FastAPI's "error parsing the body" (e.g. not UTF-8): as for malformed JSON
            return error_response("VALIDATION_ERROR", f"the request body cannot be parsed: {exc.detail}", "body")
        headers = exc.headers
        if exc.status_code == 405:  # Starlette's Allow names only the first route on the path; list them all
            paths: dict[str, dict[str, Any]] = request.app.openapi()["paths"]
            methods = {
                m.upper() for template, ops in paths.items() if compile_path(template)[0].match(request.url.path)
                for m in ops if m in _METHODS
            }
            headers = {**(headers or {}), "Allow": ", ".join(sorted(methods))}
        code = {404: "NOT_FOUND", 405: "METHOD_NOT_ALLOWED", 406: "NOT_ACCEPTABLE", 413: "PAYLOAD_TOO_LARGE"}.get(
            exc.status_code, ErrorCode.HTTP_ERROR
        )
        return JSONResponse(error_body(code, str(exc.detail)), status_code=exc.status_code, headers=headers)
