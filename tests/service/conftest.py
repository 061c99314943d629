"""Fixtures for the HTTP service tests: settings with private data/models folders, the test Redis,
a unique queue name per session (no worker listens on it, so enqueued jobs are never run)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from runtime.settings import Settings
from service.app import create_app
from tests.service.support import QUEUE_NAME, IsolatedSettings, clean_queue, find_redis_url


@pytest.fixture(scope="session")
def redis_url() -> str:
    url = find_redis_url()
    if url is None:
        pytest.skip("no test Redis answers (tests/redis_support.py or redis://127.0.0.1:6379/15)")
    return url


@pytest.fixture(scope="session")
def queue_name(redis_url: str) -> Iterator[str]:
    yield QUEUE_NAME
    clean_queue(redis_url, QUEUE_NAME)


MakeSettings = Callable[..., Settings]


@pytest.fixture
def make_settings(tmp_path: Path) -> MakeSettings:
    """Settings with data and models under this test's tmp dir; keyword arguments override."""

    def make(**overrides: Any) -> Settings:
        values: dict[str, Any] = {"data_dir": tmp_path / "data", "models_dir": tmp_path / "models", "plan_threads": 1}
        values.update(overrides)
        return IsolatedSettings(**values)

    return make


@pytest.fixture
def client(make_settings: MakeSettings) -> Iterator[TestClient]:
    with TestClient(create_app(make_settings())) as c:
        yield c
