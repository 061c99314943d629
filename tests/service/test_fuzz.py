"""Malformed requests over every route (benchmarks/fuzz.py's generator, in-process): never a 5xx, never
a hang."""

from __future__ import annotations

import shutil
import time
from typing import Any

from fastapi.testclient import TestClient

from benchmarks.fuzz import Request, run
from service.app import create_app
from tests.service.support import ROOT


def test_malformed_requests_get_4xx_never_5xx(make_settings: Any, redis_url: str, queue_name: str) -> None:
    settings = make_settings(redis_url=redis_url, queue_name=queue_name + "-fuzz")
    shutil.copytree(ROOT / "models" / "simple1", settings.models_dir / "simple1")
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:

        def send(r: Request) -> tuple[int, float]:
            t0 = time.perf_counter()
            answer = c.request(r.method, r.path, params=r.params, content=r.content, headers=r.headers)
            return answer.status_code, time.perf_counter() - t0

        result = run(send, 400, seed=1)
    assert result["failures"] == [], result["failures"][:5]
    assert sum(v for k, v in result["statuses"].items() if k.startswith("4")) > 200  # it did reach the checks
    from tests.service.support import clean_queue

    clean_queue(redis_url, queue_name + "-fuzz")
