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
    limiter = request.app.state.plan_limiter
    if limiter is None:
        limiter = request.app.state.plan_limiter = anyio.CapacityLimiter(request.app.state.settings.plan_threads)
    return await anyio.to_thread.run_sync(functools.partial(fn, *args), limiter=limiter)


def get_redis(request: Request) -> Any:
    """The Redis connection; 503 QUEUE_UNAVAILABLE when it does not answer."""
    import redis

    connection = request.app.state.redis
    if connection is None:
        raise ApiError("QUEUE_UNAVAILABLE", "no Redis is configured (set REDIS_URL, or start with `oraclenet up`)")
    try:
        connection.ping()
    except (redis.exceptions.RedisError, OSError) as e:
        raise ApiError("QUEUE_UNAVAILABLE", f"Redis does not answer: {e}") from e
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
Authorised = Depends(require_api_key)
