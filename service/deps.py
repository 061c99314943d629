"""Dependencies the routes declare with `Annotated`: settings, catalog, planners, queue, auth.

The ones that only read the app's state are `async def`: FastAPI runs a plain `def` dependency in a
worker thread, a hop per dependency (and a wait for the GIL behind the planning threads) for what is an
attribute read. Only what blocks (a Redis ping) stays `def`."""

from __future__ import annotations

import functools
import secrets
from collections.abc import Callable
from typing import Annotated, Any, Literal, TypeVar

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


async def get_settings(request: Request) -> Settings:
    settings: Settings = request.app.state.settings
    return settings


async def get_catalog(request: Request) -> Catalog:
    catalog: Catalog = request.app.state.catalog
    return catalog


async def get_registry(request: Request) -> PlannerRegistry:
    registry: PlannerRegistry = request.app.state.registry
    return registry


Lane = Literal["oraclenet", "other"]


def lane_of(planner: str) -> Lane:
    """The planning lane a planner's requests run in (`plan_limiter`)."""
    return "oraclenet" if planner == "oraclenet" else "other"


async def in_planning_thread(request: Request, fn: Callable[..., T], *args: Any, lane: Lane = "other") -> T:
    """Run CPU-bound planning off the event loop, in `lane`'s threads: OracleNet's (`plan_threads`) or
    the other planners' and drawings' (`other_plan_threads`). Each thread keeps its own collision
    objects, so the bounds also bound their memory."""
    return await anyio.to_thread.run_sync(functools.partial(fn, *args), limiter=plan_limiter(request.app.state, lane))


def plan_limiter(state: Any, lane: Lane = "oraclenet") -> anyio.CapacityLimiter:
    """The app's bound on `lane`'s planning threads, made on first use inside the event loop.

    OracleNet has a lane of its own, one thread by default: its plans are a few milliseconds of Python,
    so more threads only take turns at the GIL (measured: 2 or 4 threads gave 18-60% fewer plans/s at
    32 clients than one, `benchmarks/service_load.md`), while with one, requests that arrive while it
    is busy are micro-batched. A* and the sampling planners take up to seconds a request: their own lane keeps
    them from holding OracleNet's queue."""
    limiters: dict[str, anyio.CapacityLimiter] = state.plan_limiters
    if lane not in limiters:
        settings: Settings = state.settings
        threads = settings.plan_threads if lane == "oraclenet" else settings.other_plan_threads
        limiters[lane] = anyio.CapacityLimiter(threads)
    return limiters[lane]


async def get_batcher(request: Request) -> MicroBatcher | None:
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


async def require_api_key(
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
