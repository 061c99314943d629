"""Dependencies the routes declare with `Annotated`: settings, catalog, planners, queue, auth."""

from __future__ import annotations

import functools
import secrets
from collections.abc import Callable
from typing import Annotated, Any, TypeVar

import anyio
import anyio.to_thread
from fastapi import Depends, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer

from runtime.catalog import Catalog
from runtime.settings import Settings
from service.batching import MicroBatcher
from service.errors import ApiError
from service.registry import PlannerRegistry

T = TypeVar("T")
_bearer = HTTPBearer(auto_error=False, description="required when ORACLENET_API_KEY is set")


def get_settings(request: Request) -> Settings:
    settings: Settings = request.app.state.settings
    return settings


def get_catalog(request: Request) -> Catalog:
    catalog: Catalog = request.app.state.catalog
    return catalog


def get_registry(request: Request) -> PlannerRegistry:
    registry: PlannerRegistry = request.app.state.registry
    return registry


async def in_planning_thread(request: Request, fn: Callable[..., T], *args: Any) -> T:
    """Run CPU-bound planning off the event loop, at most `plan_threads` at once (each thread keeps
    its own collision objects, so the bound also bounds their memory)."""
    return await anyio.to_thread.run_sync(functools.partial(fn, *args), limiter=plan_limiter(request.app.state))


def plan_limiter(state: Any) -> anyio.CapacityLimiter:
    """The app's bound on planning threads, made on first use inside the event loop."""
    if state.plan_limiter is None:
        state.plan_limiter = anyio.CapacityLimiter(state.settings.plan_threads)
    limiter: anyio.CapacityLimiter = state.plan_limiter
    return limiter


def get_batcher(request: Request) -> MicroBatcher | None:
    """The micro-batcher of concurrent `POST /plan` requests; None when batching is off."""
    state = request.app.state
    settings: Settings = state.settings
    if settings.plan_batch_window_ms <= 0:
        return None
    if getattr(state, "batcher", None) is None:
        state.batcher = MicroBatcher(state.registry, lambda: plan_limiter(state), settings.plan_batch_window_ms / 1e3,
                                     settings.plan_batch_max)
    batcher: MicroBatcher = state.batcher
    return batcher


def get_redis(request: Request) -> Any:
    """The Redis connection; 503 QUEUE_UNAVAILABLE when it does not answer."""
    import redis

    connection = request.app.state.redis
    if connection is None:
        raise ApiError("QUEUE_UNAVAILABLE", "no Redis is configured (set REDIS_URL, or start with `oraclenet up`)")
    for attempt in (1, 2):
        try:
            connection.ping()
            return connection
        except (redis.exceptions.RedisError, OSError) as e:
            # A restarted Redis leaves the pool's connections dead: the failed one is dropped, and a
            # second ping opens a new one (only the ping is tried twice: a write might have landed).
            if attempt == 2:
                raise ApiError("QUEUE_UNAVAILABLE", f"Redis does not answer ({type(e).__name__})") from e
    return connection


def get_queue(request: Request, connection: Annotated[Any, Depends(get_redis)]) -> Any:
    from runtime.queue import get_queue as make_queue

    return make_queue(connection, request.app.state.settings)


def require_api_key(
    settings: Annotated[Settings, Depends(get_settings)],
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
) -> None:
    """Routes that create, delete or enqueue need the key as a bearer token when one is set."""
    if settings.api_key is None:
        return
    expected = settings.api_key.get_secret_value()
    if credentials is None or not secrets.compare_digest(credentials.credentials.encode(), expected.encode()):
        raise ApiError(
            "UNAUTHORIZED", "this route needs `Authorization: Bearer <ORACLENET_API_KEY>`",
            headers={"WWW-Authenticate": "Bearer"},
        )


SettingsDep = Annotated[Settings, Depends(get_settings)]
CatalogDep = Annotated[Catalog, Depends(get_catalog)]
RegistryDep = Annotated[PlannerRegistry, Depends(get_registry)]
RedisDep = Annotated[Any, Depends(get_redis)]
QueueDep = Annotated[Any, Depends(get_queue)]
BatcherDep = Annotated[MicroBatcher | None, Depends(get_batcher)]
Authorised = Depends(require_api_key)
