"""The worker's entry (`python -m workers`): what it sets up in its process before it takes a job."""

from __future__ import annotations

import pytest
import torch

import runtime.worker as worker
from runtime.settings import get_settings


class _Stop(Exception):
    """Raised where the worker would connect to Redis: everything before it has run."""


@pytest.mark.parametrize("threads", [1, 3])
def test_the_worker_caps_blas_as_its_settings_say(monkeypatch: pytest.MonkeyPatch, threads: int) -> None:
    # Its benchmark jobs plan beside the API's processes: numpy's BLAS must be capped as the settings
    # say before any job runs, or each small product waits on threads that wait for a core.
    capped: list[int] = []
    monkeypatch.setattr(worker, "limit_blas_threads", capped.append)
    monkeypatch.setattr(torch, "set_num_threads", lambda n: None)  # the test process keeps its own

    def stop(*args: object, **kwargs: object) -> None:
        raise _Stop

    monkeypatch.setattr(worker, "connect", stop)
    monkeypatch.setenv("ORACLENET_BLAS_THREADS", str(threads))
    get_settings.cache_clear()
    try:
        with pytest.raises(_Stop):
            worker.main(["--url", "redis://127.0.0.1:9", "--name", "entry-test"])
    finally:
        get_settings.cache_clear()
    assert capped == [threads]
