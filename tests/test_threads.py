"""The BLAS pool of a planning process (`oraclenet.threads`): capped where asked, left alone at 0."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from oraclenet.threads import BLAS_THREADS, limit_blas_threads
from tests.support import blas_threads


@pytest.fixture
def two_threads() -> Iterator[None]:
    # As a fresh process on 2 cores starts; the test's own cap is undone after it.
    with threadpool_limits(limits=2, user_api="blas"):
        yield


def test_a_planning_process_gets_one_blas_thread(two_threads: None) -> None:
    # A planning process beside others must not hand each small product to threads waiting for a core.
    assert blas_threads() == {2}
    limit_blas_threads()
    assert BLAS_THREADS == 1 and blas_threads() == {1}
    a = np.random.default_rng(0).normal(size=(64, 256))
    assert np.allclose(a @ np.eye(256), a)  # products still run


def test_zero_leaves_the_pool_alone(two_threads: None) -> None:
    limit_blas_threads(0)
    assert blas_threads() == {2}
    limit_blas_threads(2)
    assert blas_threads() == {2}
