"""Helpers for the HTTP service tests (the fixtures are in conftest.py)."""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from runtime.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
OPENAPI_PATH = ROOT / "openapi.yaml"
QUEUE_NAME = f"oraclenet-test-{uuid.uuid4().hex[:12]}"
FALLBACK_REDIS_URL = "redis://127.0.0.1:6379/15"


class IsolatedSettings(Settings):
    """The real Settings, reading only what the test passes (no `.env`, no ORACLENET_* / REDIS_URL)."""

    @classmethod
    def settings_customise_sources(cls, settings_cls: Any, init_settings: Any, *args: Any, **kwargs: Any) -> Any:
        return (init_settings,)


def find_redis_url() -> str | None:
    """tests/redis_support.py's URL when that module exists, else db 15 of a local Redis; None if none answers."""
    try:
        from tests.redis_support import redis_url_for_tests  # written alongside the worker tests
    except ImportError:
        url: str | None = FALLBACK_REDIS_URL
    else:
        try:
            url = redis_url_for_tests()
        except Exception:  # a skip or an error there: fall back to the local one
            url = FALLBACK_REDIS_URL
    if url is None:
        return None
    import redis

    try:
        redis.Redis.from_url(url, socket_connect_timeout=2).ping()
    except (redis.exceptions.RedisError, OSError):
        return None
    return url


def queue_present() -> bool:
    try:
        import runtime.queue  # noqa: F401
    except ImportError:
        return False
    return True


def clean_queue(url: str, name: str) -> None:
    """Delete every job and key of the test queue `name`."""
    import redis

    connection = redis.Redis.from_url(url)
    try:
        from runtime.queue import get_queue, list_jobs

        queue = get_queue(connection, IsolatedSettings(queue_name=name))
        for job in list_jobs(queue, 1_000_000)[0]:
            job.delete(remove_from_queue=True, delete_dependents=True)
    except Exception:  # the keys below are deleted whatever the job API does
        pass
    for key in list(connection.scan_iter(match=f"rq:*{name}*")):
        connection.delete(key)
    connection.srem("rq:queues", f"rq:queue:{name}")
    connection.close()


def error(response: Any) -> dict[str, Any]:
    body = response.json()
    assert set(body) == {"error"}, body
    assert {"code", "message"} <= set(body["error"]), body
    return dict(body["error"])


def settings_of(client: TestClient) -> Settings:
    settings: Settings = client.app.state.settings  # type: ignore[attr-defined]
    return settings


def build_grids(settings: Settings, *names: str) -> None:
    """Save the A* grids of built-in environments in the settings' data folder, as a dataset job would:
    the API reads them, and never builds one inside a request."""
    from oraclenet.builtins import builtin_spec
    from oraclenet.oracle.grid import cached_grid, grid_path

    for name in names:
        cached_grid(builtin_spec(name), grid_path(settings.data_dir, name))
