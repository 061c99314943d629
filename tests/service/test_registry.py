"""The planner registry under concurrency: each thread plans with its own collision objects."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import pytest

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.evaluation.runner import random_queries
from oraclenet.robots import collision_checker
from runtime.catalog import Catalog
from service.planning import run_plan
from service.registry import PlannerRegistry
from service.schemas import PlanOptionsIn
from tests.service.support import build_grids


def test_concurrent_plans_are_all_valid_and_use_one_checker_per_thread(make_settings: Any) -> None:
    spec = builtin_spec("difficult3")
    settings = make_settings()
    build_grids(settings, "difficult3")
    registry = PlannerRegistry(Catalog(settings))
    queries = random_queries(Environment(spec), 40, np.random.default_rng(11))
    checkers: dict[int, int] = {}
    lock = threading.Lock()

    def plan(query: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
        env = registry.environment(spec, need_grid=True)
        with lock:
            checkers[threading.get_ident()] = id(env.checker)
        result = run_plan(registry, spec, query[0].tolist(), query[1].tolist(), "astar", PlanOptionsIn())
        return result.path

    with ThreadPoolExecutor(max_workers=8) as pool:
        paths = list(pool.map(plan, queries))

    judge = collision_checker(spec)  # an independent checker, used by this thread only
    for (start, goal), path in zip(queries, paths):
        assert np.allclose(path[0], start) and np.allclose(path[-1], goal)
        assert judge.path_is_free(path)
    assert len(set(checkers.values())) == len(checkers) > 1  # no checker is shared between threads
    assert registry.grid(spec) is registry.grid(spec)  # the read-only grid is built once and shared


def test_grids_are_read_never_built_and_the_cache_keeps_within_its_bytes(make_settings: Any) -> None:
    from service.errors import ApiError
    from service.registry import grid_bytes

    settings = make_settings()
    registry = PlannerRegistry(Catalog(settings))
    simple1, simple2 = builtin_spec("simple1"), builtin_spec("simple2")
    with pytest.raises(ApiError) as refused:
        registry.grid(simple1)
    assert refused.value.code == "GRID_NOT_BUILT"
    build_grids(settings, "simple1", "simple2")
    one = registry.grid(simple1)
    settings.grid_cache_bytes = int(grid_bytes(one) * 1.5)  # room for one grid, not two
    registry.grid(simple2)
    assert [key.split(":")[0] for key in registry._grids] == ["simple2"]  # the least recently used went
    assert registry.grid(simple1) is not one  # read again: it had been let go
