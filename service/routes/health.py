from __future__ import annotations

import logging
import time

from fastapi import APIRouter, Request, Response

from oraclenet import __version__
from service.examples import json_content
from service.schemas import Check, HealthOut, ReadyOut

router = APIRouter(tags=["health"])
log = logging.getLogger("oraclenet.service")


@router.head("/health", include_in_schema=False)
@router.get(
    "/health",
    response_model=HealthOut,
    responses={200: {"content": json_content("health")}},
    operation_id="health",
    summary="The process is up (HEAD too)",
)
def health(request: Request) -> HealthOut:
    """Liveness: answers while the process serves, whatever Redis or the model store do."""
    return HealthOut(status="ok", version=__version__, uptime_s=time.monotonic() - request.app.state.started)


@router.head("/ready", include_in_schema=False)
@router.get(
    "/ready",
    response_model=ReadyOut,
    responses={
        200: {"content": json_content("ready")},
        503: {
            "model": ReadyOut, "description": "not ready: the body says which check failed",
            "content": json_content("not_ready"),
        },
    },
    operation_id="ready",
    summary="Redis answers and the model store is readable (503 otherwise, for load balancers)",
)
def ready(request: Request, response: Response) -> ReadyOut:
    """Readiness: each check with a short cause; the details (addresses, folders) stay in the log."""
    import redis

    connection = request.app.state.redis
    if connection is None:
        redis_check = Check(ok=False, detail="no Redis configured (REDIS_URL unset)")
    else:
        try:
            connection.ping()
            redis_check = Check(ok=True, detail="PING answered")
        except (redis.exceptions.RedisError, OSError) as e:
            log.warning("/ready: Redis does not answer: %s", e)  # the details (a socket path) stay in the log
            redis_check = Check(ok=False, detail=f"Redis does not answer ({type(e).__name__})")
    root = request.app.state.settings.models_dir
    try:
        count = sum(1 for p in root.iterdir() if p.is_dir()) if root.exists() else 0
        store = Check(ok=True, detail=f"{count} environment folder(s)")
    except OSError as e:
        log.warning("/ready: the model store %s is unreadable: %s", root, e)
        store = Check(ok=False, detail=f"the model store is unreadable ({e.strerror})")
    out = ReadyOut(ready=redis_check.ok and store.ok, redis=redis_check, model_store=store)
    if not out.ready:
        response.status_code = 503
    return out
