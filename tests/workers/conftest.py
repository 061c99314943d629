"""Real Redis (tests/redis_support.py), one queue per session, and one real worker process for the
whole session, with its data and model folders in a temporary directory."""

from __future__ import annotations

import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import redis
from rq.job import Job

from oraclenet.errors import UnknownEnvironment
from runtime import queue as wq
from runtime.catalog import Catalog
from runtime.settings import Settings
from tests.redis_support import redis_url_for_tests, worker_process
from tests.workers.helpers import Submit, tiny_raw, wait_for, write_env


@pytest.fixture(scope="session")
def redis_url() -> str:
    return redis_url_for_tests()


@pytest.fixture(scope="session")
def connection(redis_url: str) -> redis.Redis:
    return wq.connect(redis_url)


@pytest.fixture(scope="session")
def folders(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("service")
    return {"data": root / "data", "models": root / "models"}


@pytest.fixture(scope="session")
def settings(folders: dict[str, Path]) -> Settings:
    return Settings(
        queue_name=f"oraclenet-test-{uuid.uuid4().hex[:10]}",
        data_dir=folders["data"],
        models_dir=folders["models"],
        job_retries=0,
        result_ttl_s=600,
        failure_ttl_s=600,
        job_timeout_s=300,
    )


@pytest.fixture(scope="session")
def worker_env(settings: Settings) -> dict[str, str]:
    return {
        "ORACLENET_DATA_DIR": str(settings.data_dir),
        "ORACLENET_MODELS_DIR": str(settings.models_dir),
        "ORACLENET_JOB_RETRIES": "0",
        "ORACLENET_WORKER_TORCH_THREADS": "1",
        "OMP_NUM_THREADS": "1",
    }


@pytest.fixture(scope="session")
def worker(redis_url: str, settings: Settings, worker_env: dict[str, str]) -> Iterator[Any]:
    with worker_process(redis_url, settings.queue_name, worker_env) as proc:
        yield proc


@pytest.fixture(scope="session")
def rq_queue(connection: redis.Redis, settings: Settings) -> Iterator[Any]:
    q = wq.get_queue(connection, settings)
    yield q
    # Remove every key this session made: the jobs (with their results) and the queue's own keys.
    for job in wq.list_jobs(q, limit=10_000)[0]:
        job.delete()
    for key in connection.scan_iter(match=f"*{settings.queue_name}*"):
        connection.delete(key)
    connection.srem("rq:queues", q.key)  # worker keys expire by themselves a minute after they stop


@pytest.fixture(scope="session")
def submit(rq_queue: Any, settings: Settings, worker: Any) -> Submit:
    def run(kind: str, env: str, params: dict[str, Any] | None = None) -> list[Job]:
        try:  # the API passes the spec's oracle and aggregation settings; an unknown environment has none
            spec = Catalog(settings).get(env)
            oracle, aggregation = spec.oracle, spec.aggregation
        except UnknownEnvironment:
            oracle, aggregation = None, None
        return wq.enqueue(rq_queue, settings, kind, env, params or {}, oracle, aggregation)

    return run


@pytest.fixture(scope="session")
def tiny_pipeline(settings: Settings, submit: Submit) -> dict[str, Any]:
    """The tiny environment, its dataset in two shards, through a pipeline (grid, shards, merge, then
    train), with the train job's views as it ran."""
    write_env(settings, tiny_raw(oracle={"shards": 2}))
    grid_job, *shard_jobs, merge_job, train_job = submit("pipeline", "tiny", {})
    seen: list[dict[str, Any]] = []
    wait_for(merge_job)
    train_view = wait_for(train_job, seen=seen)
    return {
        "grid": wq.job_view(grid_job),
        "shards": [wq.job_view(j) for j in shard_jobs],
        "dataset": wq.job_view(merge_job),
        "train": train_view,
        "seen": seen,
        "jobs": (grid_job, *shard_jobs, merge_job, train_job),
    }
