"""One error hierarchy for the API, mapped to responses in one place (`install`).

Every error body is `{"error": {"code": ..., "message": ..., "field": ...}}`; codes are stable and
machine-readable (the planning ones follow MoveIt's names).
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import compile_path

from oraclenet.errors import OracleNetError

log = logging.getLogger("oraclenet.service")

STATUS_BY_CODE: dict[str, int] = {
    "START_STATE_INVALID": 422,
    "GOAL_STATE_INVALID": 422,
    "START_STATE_IN_COLLISION": 422,
    "GOAL_STATE_IN_COLLISION": 422,
    "PLANNING_FAILED": 422,
    "TIMED_OUT": 504,
    "MODEL_NOT_TRAINED": 409,
    "GRID_NOT_BUILT": 409,
    "UNKNOWN_ENVIRONMENT": 404,
    "UNKNOWN_JOB": 404,
    "ENVIRONMENT_EXISTS": 409,
    "BUILTIN_ENVIRONMENT": 403,
    "INVALID_SPEC": 422,
    "VALIDATION_ERROR": 422,
    "LIMIT_EXCEEDED": 422,
    "JOB_NOT_CANCELLABLE": 409,
    "JOB_CONFLICT": 409,
    "QUOTA_EXCEEDED": 429,
    "UNAUTHORIZED": 401,
    "PAYLOAD_TOO_LARGE": 413,
    "QUEUE_UNAVAILABLE": 503,
    "ARTIFACT_INVALID": 503,
    "NOT_FOUND": 404,
    "METHOD_NOT_ALLOWED": 405,
    "NOT_ACCEPTABLE": 406,
}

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


def install(app: FastAPI) -> None:
    @app.exception_handler(OracleNetError)
    async def _core(_: Request, exc: OracleNetError) -> JSONResponse:
        field = getattr(exc, "field", None)
        return error_response(exc.code, exc.message, field, getattr(exc, "headers", None))

    @app.exception_handler(RequestValidationError)
    async def _validation(_: Request, exc: RequestValidationError) -> JSONResponse:
        first = exc.errors()[0] if exc.errors() else {"loc": (), "msg": "invalid request"}
        loc = [str(p) for p in first.get("loc", ()) if p not in ("body",)]
        field = ".".join(loc) or None
        parts = []
        for e in exc.errors()[:5]:
            where = ".".join(str(p) for p in e.get("loc", ()) if p != "body") or "body"
            parts.append(f"{where}: {e.get('msg')}")
        message = "; ".join(parts)
        return error_response("VALIDATION_ERROR", message, field)

    @app.exception_handler(Exception)
    async def _unexpected(_: Request, exc: Exception) -> JSONResponse:
        import redis

        if isinstance(exc, redis.exceptions.RedisError):  # Redis went away after the readiness check
            log.warning("Redis failed: %s", exc)  # its address stays in the log
            return error_response("QUEUE_UNAVAILABLE", f"Redis failed ({type(exc).__name__})")
        log.exception("unexpected error")
        body = error_body("INTERNAL_ERROR", f"unexpected {type(exc).__name__}; see the server log")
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
            exc.status_code, "HTTP_ERROR"
        )
        return JSONResponse(error_body(code, str(exc.detail)), status_code=exc.status_code, headers=headers)
