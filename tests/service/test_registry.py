"""The planner registry under concurrency: each thread plans with its own collision objects."""

from __future__ import annotations

import gc
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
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

ROOT = Path(__file__).resolve().parents[2]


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


def test_what_a_planners_first_plan_loads_is_kept_from_the_garbage_collector(make_settings: Any) -> None:
    # Full collections walking a server's long-lived objects stalled every request for up to 179 ms
    # under load; a planner's first plan in an environment loads what its next plans reuse, and that is
    # frozen (`gc.freeze`) once, not on every plan.
    spec = builtin_spec("simple1")
    registry = PlannerRegistry(Catalog(make_settings(models_dir=ROOT / "models")))  # the shipped models, read only
    env = Environment(spec)
    start, goal = (q.tolist() for q in random_queries(env, 1, np.random.default_rng(2))[0])
    frozen = gc.get_freeze_count()
    run_plan(registry, spec, start, goal, "oraclenet", PlanOptionsIn())
    after_first = gc.get_freeze_count()
    run_plan(registry, spec, goal, start, "oraclenet", PlanOptionsIn())
    assert after_first > frozen
    assert gc.get_freeze_count() == after_first
    run_plan(registry, spec, start, goal, "rrtconnect", PlanOptionsIn())  # another planner: its own first plan
    assert gc.get_freeze_count() > after_first


def test_a_spec_that_differs_only_in_a_hash_neutral_setting_gets_its_own_environment(make_settings: Any) -> None:
    # The old 0.02 s shortcut clock and none hash alike (a saved spec keeps its hash), but plan apart:
    # a spec replaced by the other must not go on planning with the first one's settings.
    spec = builtin_spec("simple1")
    clocked = spec.model_copy(update={"planner": spec.planner.model_copy(update={"shortcut_time_s": 0.02})})
    assert clocked.spec_hash() == spec.spec_hash() and spec.planner.shortcut_time_s is None
    registry = PlannerRegistry(Catalog(make_settings(models_dir=ROOT / "models")))
    plain = registry.environment(spec)
    again = registry.environment(clocked)
    assert again is not plain and again.spec.planner.shortcut_time_s == 0.02
    assert registry.environment(spec) is plain
