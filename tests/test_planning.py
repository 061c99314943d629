"""Planning: query validation, and the invariants every planner's answer must keep."""

from __future__ import annotations

import itertools
import json
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from oraclenet.collision.checker import CollisionChecker
from oraclenet.environment import Environment
from oraclenet.errors import ModelNotTrained, QueryError
from oraclenet.learning.checkpoint import Checkpoint
from oraclenet.learning.perceptron import FEW_ROWS
from oraclenet.planners import (
    OmplPlanner,
    OracleNetPlanner,
    PlanOptions,
    PlanResult,
    validate_queries,
    validate_query,
)
from oraclenet.planners.neural import ROUTE_CHUNK
from oraclenet.robots import collision_checker
from oraclenet.spec import PlannerSettings, parse_spec
from tests.support import HARD_GOAL, HARD_OPTIMUM, HARD_START, random_free_points, repair, tiny_raw

FREE = [2.0, 2.0]
IN_WALL = [10.0, 5.0]


def assert_valid_plan(result: PlanResult, checker: CollisionChecker, start: Any, goal: Any) -> None:
    assert result.success
    path = result.path
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) >= 2
    assert np.array_equal(path[0], start) and np.array_equal(path[-1], goal)
    for a, b in zip(path[:-1], path[1:]):
        assert checker.segment_is_free(a, b), f"segment {a} -> {b} is not free"
    assert result.length == pytest.approx(float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))))
    assert result.length >= float(np.linalg.norm(np.subtract(goal, start))) - 1e-9


@pytest.mark.parametrize(
    ("start", "goal", "code"),
    [
        ([1.0, 2.0, 3.0], FREE, "START_STATE_INVALID"),
        ([1.0], FREE, "START_STATE_INVALID"),
        ([-1.0, 2.0], FREE, "START_STATE_INVALID"),
        ([2.0, 25.0], FREE, "START_STATE_INVALID"),
        ([float("nan"), 2.0], FREE, "START_STATE_INVALID"),
        ([float("inf"), 2.0], FREE, "START_STATE_INVALID"),
        (["a", "b"], FREE, "START_STATE_INVALID"),
        ([[1, 2], [3]], FREE, "START_STATE_INVALID"),
        (IN_WALL, FREE, "START_STATE_IN_COLLISION"),
        (FREE, [1.0, 2.0, 3.0], "GOAL_STATE_INVALID"),
        (FREE, [21.0, 2.0], "GOAL_STATE_INVALID"),
        (FREE, [2.0, float("nan")], "GOAL_STATE_INVALID"),
        (FREE, [4.0, 15.0], "GOAL_STATE_IN_COLLISION"),  # the disc's centre
        (FREE, [17.0, 17.0], "GOAL_STATE_IN_COLLISION"),  # inside the L
        (IN_WALL, [17.0, 17.0], "START_STATE_IN_COLLISION"),  # the start is reported first
    ],
)
def test_validate_query_codes(tiny_checker: CollisionChecker, start: Any, goal: Any, code: str) -> None:
    with pytest.raises(QueryError) as info:
        validate_query(tiny_checker, start, goal)
    assert info.value.code == code
    assert ("start" if code.startswith("START") else "goal") in info.value.message


def test_validate_query_returns_arrays(tiny_checker: CollisionChecker) -> None:
    s, g = validate_query(tiny_checker, [1, 2], (3.5, 4))
    assert s.dtype == np.float64 and np.array_equal(s, [1, 2]) and np.array_equal(g, [3.5, 4])
    validate_query(tiny_checker, [0, 0], [20, 20])  # the bounds' corners are allowed


def test_validate_queries_answers_each_as_alone(tiny_checker: CollisionChecker) -> None:
    # A batch validates its ends in one check: each query must still get the answer it gets alone, a
    # start's fault before its goal's, and one bad query must not change its neighbours' answers.
    queries: list[tuple[Any, Any]] = [
        (FREE, [17.0, 17.0]), ([1.0, 2.0], (3.5, 4)), (IN_WALL, [1.0, 2.0, 3.0]), (FREE, [21.0, 2.0]),
        (["a", "b"], IN_WALL), ([float("nan"), 2.0], FREE), (IN_WALL, [17.0, 17.0]), ([0, 0], [20, 20]),
    ]
    together = validate_queries(tiny_checker, queries)
    for (start, goal), answer in zip(queries, together, strict=True):
        try:
            alone: Any = validate_query(tiny_checker, start, goal)
        except QueryError as e:
            assert isinstance(answer, QueryError) and (answer.code, str(answer)) == (e.code, str(e))
        else:
            assert not isinstance(answer, QueryError)
            assert all(np.array_equal(a, b) for a, b in zip(answer, alone, strict=True))
    codes = [a.code if isinstance(a, QueryError) else "ok" for a in together]
    assert codes == ["GOAL_STATE_IN_COLLISION", "ok", "START_STATE_IN_COLLISION", "GOAL_STATE_INVALID",
                     "START_STATE_INVALID", "START_STATE_INVALID", "START_STATE_IN_COLLISION", "ok"]


@pytest.mark.parametrize("planner", ["oraclenet", "astar", "rrtconnect"])
def test_every_planner_validates_queries(tiny_env: Environment, planner: str) -> None:
    with pytest.raises(QueryError) as info:
        tiny_env.planner(planner).plan(IN_WALL, FREE)
    assert info.value.code == "START_STATE_IN_COLLISION"
    with pytest.raises(QueryError) as info:
        tiny_env.planner(planner).plan(FREE, [1.0, 2.0, 3.0])
    assert info.value.code == "GOAL_STATE_INVALID"


def test_oraclenet_invariants_on_many_random_queries(tiny_env: Environment) -> None:
    checker = tiny_env.checker
    planner = tiny_env.planner("oraclenet")
    rng = np.random.default_rng(11)
    starts, goals = random_free_points(checker, 60, rng), random_free_points(checker, 60, rng)
    neural_nontrivial = 0
    for i, (s, g) in enumerate(zip(starts, goals)):
        result = planner.plan(s, g, PlanOptions(seed=i))
        assert_valid_plan(result, checker, s, g)
        assert result.planner in ("oraclenet", "rrtconnect")
        assert result.stats.fallback == (result.planner == "rrtconnect")
        assert result.stats.neural_success != result.stats.fallback
        assert result.stats.collision_checks > 0
        # Rewiring and shortcuts only ever shorten what the rollout (or the fallback) found.
        raw = planner.plan(s, g, PlanOptions(seed=i, rewire=False))
        assert raw.stats.waypoints_before_rewire == len(raw.path) == result.stats.waypoints_before_rewire
        assert result.length <= raw.length + 1e-9
        assert result.timings["total_s"] >= 0
        # A query one straight motion solves needs no network: count only the others.
        neural_nontrivial += result.stats.neural_success and not checker.motion_is_free(s, g)
    assert neural_nontrivial > 0  # a network that outputs nothing leaves every such query to the fallback


def test_oraclenet_unidirectional_and_without_rewire_keep_invariants(tiny_env: Environment) -> None:
    checker = tiny_env.checker
    planner = tiny_env.planner("oraclenet")
    rng = np.random.default_rng(12)
    for i, (s, g) in enumerate(zip(random_free_points(checker, 12, rng), random_free_points(checker, 12, rng))):
        for options in (PlanOptions(bidirectional=False, seed=i), PlanOptions(rewire=False, seed=i)):
            result = planner.plan(s, g, options)
            assert_valid_plan(result, checker, s, g)
            if not options.rewire:
                assert len(result.path) == result.stats.waypoints_before_rewire


def test_oraclenet_same_seed_same_path(tiny_env: Environment) -> None:
    planner = tiny_env.planner("oraclenet")
    a = planner.plan(HARD_START, HARD_GOAL, PlanOptions(seed=5))
    b = planner.plan(HARD_START, HARD_GOAL, PlanOptions(seed=5))
    assert a.planner == b.planner and np.array_equal(a.path, b.path)


class _LoadedClock:
    """A `time` module whose every reading is 50 ms after the last: to the shortcuts' loops, a machine
    so loaded that each of their steps takes that long."""

    def __init__(self) -> None:
        self.now = 0.0

    def perf_counter(self) -> float:
        self.now += 0.05
        return self.now


def test_a_seeded_plan_is_the_same_on_a_loaded_machine(monkeypatch: pytest.MonkeyPatch) -> None:
    # A client that passes a seed expects the same path back whatever else the host is doing; a clock
    # of the shortcuts' own (the old 20 ms default) cut them short under load and changed the path.
    from oraclenet.cli import load_environment
    from oraclenet.geometry import paths
    from oraclenet.imitation import nontrivial_queries
    from oraclenet.planners import smoothing

    env = load_environment("arm4", str(Path(__file__).resolve().parents[1] / "models"))
    assert env.model is not None
    queries = list(nontrivial_queries(env.checker, 10, np.random.default_rng(4)))
    as_shipped = env.planner("oraclenet")
    clocked = OracleNetPlanner(env.model.policy(), env.checker,
                               env.spec.planner.model_copy(update={"shortcut_time_s": 0.02}))
    quiet = [[p.plan(s, g, PlanOptions(seed=i)).path for i, (s, g) in enumerate(queries)]
             for p in (as_shipped, clocked)]
    monkeypatch.setattr(smoothing, "time", _LoadedClock())
    monkeypatch.setattr(paths, "time", _LoadedClock())
    loaded = [[p.plan(s, g, PlanOptions(seed=i)).path for i, (s, g) in enumerate(queries)]
              for p in (as_shipped, clocked)]
    assert all(np.array_equal(a, b) for a, b in zip(quiet[0], loaded[0]))
    # the load is real to the shortcuts: with a clock of their own it changes a path
    assert not all(np.array_equal(a, b) for a, b in zip(quiet[1], loaded[1]))


def test_a_free_straight_line_is_planned_directly(tiny_env: Environment) -> None:
    result = tiny_env.planner("oraclenet").plan([2.0, 2.0], [7.0, 9.0])
    assert_valid_plan(result, tiny_env.checker, [2.0, 2.0], [7.0, 9.0])
    assert len(result.path) == 2 and result.stats.steps == 0 and result.stats.proposals == 0
    assert result.planner == "oraclenet" and result.stats.neural_success
    assert result.stats.direct  # counted apart: the network never stepped
    astar = tiny_env.planner("astar").plan([2.0, 2.0], [7.0, 9.0])
    assert astar.stats.direct and len(astar.path) == 2


def test_a_blocked_query_is_not_direct_and_counts_every_proposal(tiny_env: Environment) -> None:
    result = tiny_env.planner("oraclenet").plan(HARD_START, HARD_GOAL, PlanOptions(seed=3, fallback=False))
    assert not result.stats.direct and result.stats.steps > 0
    # Two branches, each proposing once a step, except on the step the branches met.
    assert result.stats.steps * 2 - 1 <= result.stats.proposals <= result.stats.steps * 2
    assert 0 <= result.stats.repairs <= result.stats.proposals


def test_failed_rollout_falls_back_to_rrtconnect(tiny_env: Environment) -> None:
    result = tiny_env.planner("oraclenet").plan(HARD_START, HARD_GOAL, PlanOptions(max_steps=1, seed=0))
    assert_valid_plan(result, tiny_env.checker, HARD_START, HARD_GOAL)
    assert result.planner == "rrtconnect" and result.stats.fallback and not result.stats.neural_success
    assert "fallback" in result.message
    assert result.length >= HARD_OPTIMUM - 1e-9


def test_without_fallback_a_hard_query_can_fail_with_an_empty_path(tiny_env: Environment) -> None:
    options = PlanOptions(fallback=False, max_steps=1, seed=0)
    result = tiny_env.planner("oraclenet").plan(HARD_START, HARD_GOAL, options)
    assert result.success is False
    assert result.path.shape == (0, 2) and result.length == 0.0
    assert result.planner == "oraclenet" and not result.stats.fallback
    assert result.stats.steps == 1
    assert result.message
    d = result.to_dict()
    assert d["path"] == [] and d["success"] is False
    json.dumps(d)


def test_spec_fallback_none_disables_the_fallback(tiny_model: Checkpoint, tiny_checker: CollisionChecker) -> None:
    planner = OracleNetPlanner(tiny_model.policy(), tiny_checker, PlannerSettings(max_steps=1, fallback="none"))
    result = planner.plan(HARD_START, HARD_GOAL, PlanOptions(seed=0))
    assert not result.success and not result.stats.fallback and len(result.path) == 0


def test_a_spent_time_budget_stops_without_fallback(tiny_env: Environment) -> None:
    result = tiny_env.planner("oraclenet").plan(HARD_START, HARD_GOAL, PlanOptions(timeout_s=1e-9))
    assert not result.success and result.stats.timed_out and not result.stats.fallback
    assert result.message == "timed out"


def test_a_rollout_that_fails_with_time_left_and_no_fallback_did_not_time_out(tiny_env: Environment) -> None:
    # "Too little time left for the fallback" called such a plan timed out even where no fallback was
    # to run: a client told "timed out" would retry with a longer deadline for nothing.
    options = PlanOptions(fallback=False, max_steps=1, seed=0, timeout_s=0.015)
    result = tiny_env.planner("oraclenet").plan(HARD_START, HARD_GOAL, options)
    assert not result.success and not result.stats.timed_out
    assert result.message == "the neural rollout did not connect"


def test_a_bound_of_no_steps_is_a_bound_and_seeds_are_one_a_query(tiny_env: Environment) -> None:
    # max_steps=0 fell back to the environment's bound (`0 or default`); a short list of seeds failed
    # deep inside with an IndexError.
    planner = tiny_env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    result = planner.plan(HARD_START, HARD_GOAL, PlanOptions(max_steps=0, fallback=False, seed=0))
    assert not result.success and result.stats.steps == 0 and result.stats.proposals == 0
    with pytest.raises(ValueError, match="2 seeds for 3 queries"):
        planner.plan_many([(HARD_START, HARD_GOAL)] * 3, PlanOptions(), seeds=[1, 2])


def test_astar_past_its_deadline_sends_no_late_path(tiny_env: Environment) -> None:
    # A* ignored the deadline: a client that asked for 2 ms got a path after 30 (arm3), as a success.
    result = tiny_env.planner("astar").plan(HARD_START, HARD_GOAL, PlanOptions(timeout_s=1e-9))
    assert not result.success and result.stats.timed_out and result.message == "timed out"
    assert tiny_env.planner("astar").plan(HARD_START, HARD_GOAL, PlanOptions(timeout_s=5.0)).success


def test_repair_step_moves_epsilon_by_a_free_motion(tiny_checker: CollisionChecker) -> None:
    rng = np.random.default_rng(0)
    for point in ([2.0, 2.0], [8.5, 5.0], [0.2, 19.8], [12.5, 14.0]):
        last = np.array(point)
        for _ in range(5):
            q = repair(tiny_checker, last, 0.7, 40, rng)
            assert q is not None
            assert np.linalg.norm(q - last) == pytest.approx(0.7)
            assert tiny_checker.is_valid(q) and tiny_checker.segment_is_free(last, q)


def test_repair_draws_are_each_generators_normals_in_order_however_they_are_taken() -> None:
    # A compiled advance reads a query's repair steps ahead and Python's repairs take them one by one:
    # both must see the same steps, the normals of the query's own generator, in order, or a plan
    # would depend on which of them repaired it.
    from oraclenet.planners.rollout import REPAIR_CHUNK, RepairDraws, seeded_generators

    draws = RepairDraws(seeded_generators([3, 4, 5]), 3, 0.5)
    taken = []
    for i in range(3 * REPAIR_CHUNK):
        taken.append(draws.take(0, 1 + i % 2))
        if i % 7 == 0:
            draws.read_ahead(np.array([0, 1]))  # query 1 never drew: no read-ahead for it
    got = np.concatenate(taken)
    normals = np.random.default_rng(3).normal(size=(len(got) + REPAIR_CHUNK, 3))[: len(got)]
    assert np.allclose(got, 0.5 * normals / np.linalg.norm(normals, axis=1, keepdims=True), rtol=0, atol=1e-15)
    assert draws.drawn.tolist() == [True, False, False]
    draws.read_ahead(np.array([2]), every=True)
    assert draws.last[2] - draws.first[2] == REPAIR_CHUNK and draws.drawn[2]


def test_repair_step_boxed_in_returns_none() -> None:
    # A closed square cage with walls 0.2 thick around [9.5, 10.5]^2.
    walls = [
        {"type": "box", "size": [1.4, 0.2, 2], "pose": {"xyz": [10, 10.6, 0]}},
        {"type": "box", "size": [1.4, 0.2, 2], "pose": {"xyz": [10, 9.4, 0]}},
        {"type": "box", "size": [0.2, 1.4, 2], "pose": {"xyz": [10.6, 10, 0]}},
        {"type": "box", "size": [0.2, 1.4, 2], "pose": {"xyz": [9.4, 10, 0]}},
    ]
    checker = collision_checker(parse_spec(tiny_raw(obstacles=walls)))
    last = np.array([10.0, 10.0])
    assert checker.is_valid(last)
    assert (
        repair(checker, last, 2.0, 50, np.random.default_rng(0))
        is None
    )  # every way out hits a wall
    inside = repair(checker, last, 0.3, 50, np.random.default_rng(0))
    assert inside is not None and np.linalg.norm(inside - last) == pytest.approx(0.3)


def test_astar_plans_near_the_optimum(tiny_env: Environment) -> None:
    checker = tiny_env.checker
    result = tiny_env.planner("astar").plan(HARD_START, HARD_GOAL)
    assert_valid_plan(result, checker, HARD_START, HARD_GOAL)
    assert result.planner == "astar"
    assert HARD_OPTIMUM - 1e-9 <= result.length <= 1.15 * HARD_OPTIMUM
    rng = np.random.default_rng(13)
    for s, g in zip(random_free_points(checker, 8, rng), random_free_points(checker, 8, rng)):
        assert_valid_plan(tiny_env.planner("astar").plan(s, g), checker, s, g)


@pytest.mark.parametrize("name", ["rrtconnect", "rrtstar"])
def test_ompl_planners_keep_invariants(tiny_env: Environment, name: str) -> None:
    checker = tiny_env.checker
    planner = tiny_env.planner(name)
    assert planner.name == name
    queries = [(HARD_START, HARD_GOAL), (np.array([1.0, 19.0]), np.array([19.0, 1.0]))]
    for i, (s, g) in enumerate(queries):
        result = planner.plan(s, g, PlanOptions(seed=i))
        assert_valid_plan(result, checker, s, g)
        assert result.planner == name
    hard = planner.plan(HARD_START, HARD_GOAL, PlanOptions(seed=0))
    assert hard.length >= HARD_OPTIMUM - 1e-9


def test_to_dict_is_json_with_the_documented_keys(tiny_env: Environment) -> None:
    for name in ("oraclenet", "astar", "rrtconnect"):
        result = tiny_env.planner(name).plan(HARD_START, HARD_GOAL, PlanOptions(seed=0))
        d = json.loads(json.dumps(result.to_dict()))
        assert {"path", "success", "length", "planner", "stats", "timings"} <= set(d)
        assert d["path"] == result.path.tolist() and d["success"] is True
        assert d["planner"] == result.planner and d["length"] == pytest.approx(result.length)
        assert {"steps", "repairs", "collision_checks", "fallback", "neural_success"} <= set(d["stats"])
        assert "total_s" in d["timings"]


def test_environment_planners(tiny_spec: Any, tiny_env: Environment) -> None:
    untrained = Environment(tiny_spec)
    with pytest.raises(ModelNotTrained):
        untrained.planner("oraclenet")
    with pytest.raises(ValueError, match="unknown planner"):
        tiny_env.planner("dijkstra")
    assert tiny_env.planner("astar") is tiny_env.planner("astar")
    assert tiny_env.grid.shape == (20, 20)
    with pytest.raises(ValueError):
        OmplPlanner(tiny_env.checker, "prm", 1.0)


def test_plan_many_answers_each_query_as_plan_does_alone() -> None:
    # Each query draws its repairs from its own seeded generator, so planning it in a batch or alone gives
    # the same plan. The shipped difficult3 model seldom repairs, so the batch mixes queries it repairs
    # on (found by planning alone) with ones it does not.
    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries

    env = load_environment("difficult3", str(Path(__file__).resolve().parents[1] / "models"))
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    # Without rewiring, whose shortcuts stop at a time budget that a loaded machine can cut short.
    options = PlanOptions(fallback=False, rewire=False, timeout_s=120.0)  # a deadline a loaded machine stays within
    drawn = nontrivial_queries(env.checker, 300, np.random.default_rng(2))
    # The first proposal the network lands in an obstacle does not depend on the seed: so neither does
    # whether a query repairs at all.
    repairs = (q for q in drawn if planner.plan(*q, replace(options, seed=0)).stats.repairs)
    repairing = list(itertools.islice(repairs, 8))
    queries: list[tuple[Any, Any]] = [q for pair in zip(repairing, drawn[:16:2]) for q in pair] + drawn[1:16:2]
    queries.insert(5, (np.array([1.0]), queries[0][1]))
    assert 2 * len(queries) <= FEW_ROWS
    answers = planner.plan_many(queries, options, seeds=list(range(len(queries))))
    assert isinstance(answers[5], QueryError) and answers[5].code == "START_STATE_INVALID"
    repaired = 0
    for i, ((s, g), answer) in enumerate(zip(queries, answers)):
        if i == 5:
            continue
        alone = planner.plan(s, g, replace(options, seed=i))
        assert isinstance(answer, PlanResult)
        assert (answer.stats.steps, answer.stats.repairs, answer.success) == (
            alone.stats.steps, alone.stats.repairs, alone.success)
        # The batch's rows (up to FEW_ROWS) take the compiled pass, as a query's two rows do alone, and
        # its rows do not depend on each other: the very same steps, to the bit.
        assert np.array_equal(answer.path, alone.path)
        repaired += answer.stats.repairs > 0
    assert repaired >= 3  # the batch's repairs were exercised


def test_the_deadline_ends_a_plan_whose_fallback_cannot_succeed(tiny_env: Environment) -> None:
    # A goal sealed in a cage: the rollout never connects and RRT-Connect would spend its whole budget.
    walls = [
        {"type": "box", "size": [1.4, 0.2, 2], "pose": {"xyz": [10, 10.6, 0]}},
        {"type": "box", "size": [1.4, 0.2, 2], "pose": {"xyz": [10, 9.4, 0]}},
        {"type": "box", "size": [0.2, 1.4, 2], "pose": {"xyz": [10.6, 10, 0]}},
        {"type": "box", "size": [0.2, 1.4, 2], "pose": {"xyz": [9.4, 10, 0]}},
    ]
    spec = parse_spec(tiny_raw(obstacles=walls, planner={"max_steps": 10, "fallback_time_s": 30.0}))
    assert tiny_env.model is not None
    planner = Environment(spec, tiny_env.model).planner("oraclenet")
    started = time.perf_counter()
    result = planner.plan([2.0, 2.0], [10.0, 10.0], PlanOptions(timeout_s=0.2, seed=0))
    elapsed = time.perf_counter() - started
    assert not result.success and result.stats.fallback
    # Generous against a loaded machine: without the deadline this would run for 30 s.
    assert elapsed < 3.0
    assert spec.planner.deadline() == 31.0  # the default: the fallback's budget and a second


def test_plan_many_shortens_each_path_as_plan_does_alone() -> None:
    # A batch checks every query's shortcuts in one call a round; each query still draws its cuts from
    # its own seeded generator, so its path is the one it gets alone, rewired and shortened.
    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries

    env = load_environment("difficult3", str(Path(__file__).resolve().parents[1] / "models"))
    model = env.model
    assert model is not None
    planner = OracleNetPlanner(model.policy(), env.checker, env.spec.planner)
    queries: list[tuple[Any, Any]] = list(nontrivial_queries(env.checker, 16, np.random.default_rng(4)))
    options = PlanOptions(fallback=False, timeout_s=120.0)
    answers = planner.plan_many(queries, options, seeds=list(range(len(queries))))
    shortened = 0
    for i, ((s, g), answer) in enumerate(zip(queries, answers)):
        alone = planner.plan(s, g, replace(options, seed=i))
        assert isinstance(answer, PlanResult) and answer.success == alone.success
        assert answer.path.shape == alone.path.shape and np.allclose(answer.path, alone.path)
        bare = planner.plan(s, g, replace(options, seed=i, rewire=False))
        shortened += answer.length < bare.length - 1e-9
    assert shortened >= len(queries) // 2  # rewiring and shortcuts did shorten the batch's paths


@pytest.mark.parametrize("name", ["difficult3", "arm3"])
def test_a_query_asking_for_other_routes_gets_the_same_plan_in_a_batch(name: str) -> None:
    # The service batches concurrent requests: the one-way rollouts' step bound was the batch's
    # largest, so a request's path changed with whoever else asked at the same moment (3 of 24). Each
    # route keeps its own bound, and its own repair cap (arm3's); difficult3's 60 queries take more
    # routes than one call rolls out (`ROUTE_CHUNK`). 60 queries' 120 branches stay within the rows the
    # network steps as it would each alone (`FEW_ROWS`).
    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries

    env = load_environment(name, str(Path(__file__).resolve().parents[1] / "models"))
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    queries: list[tuple[Any, Any]] = list(nontrivial_queries(env.checker, 60, np.random.default_rng(4)))
    assert 2 * len(queries) <= FEW_ROWS
    options = PlanOptions(other_routes=True, fallback=False, timeout_s=120.0)
    answers = planner.plan_many(queries, options, seeds=list(range(len(queries))))
    routes = tried = 0
    for i, ((s, g), answer) in enumerate(zip(queries, answers)):
        alone = planner.plan(s, g, replace(options, seed=i))
        assert isinstance(answer, PlanResult) and np.array_equal(answer.path, alone.path)
        assert (answer.stats.steps, answer.stats.route) == (alone.stats.steps, alone.stats.route)
        routes += answer.stats.route in ("from_start", "from_goal")
        tried += answer.stats.rollouts == 3
    assert routes >= 5  # the one-way routes did run, and won
    assert name != "difficult3" or tried > ROUTE_CHUNK


@pytest.mark.parametrize("name", ["difficult3", "arm4"])
def test_checking_joins_with_the_steps_changes_no_rollout(name: str) -> None:
    # Where checks are cheap, a step checks each query's two proposals and their join in one call, and
    # only re-checks the join where a proposal was repaired: every rollout, repairs and no-repair
    # failures included, must come out as when the join is checked apart.
    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries
    from oraclenet.planners.rollout import RolloutSettings, rollout_many

    env = load_environment(name, str(Path(__file__).resolve().parents[1] / "models"))
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner) and env.checker.cheap_batches
    checker, queries = env.checker, nontrivial_queries(env.checker, 40, np.random.default_rng(4))
    starts, goals = np.stack([s for s, _ in queries]), np.stack([g for _, g in queries])
    outcomes = []
    for joins, repairs in ((False, True), (True, True), (False, False), (True, False)):
        settings = RolloutSettings(max_steps=150, epsilon=planner.epsilon, repair_tries=50, repair=repairs,
                                   joins_with_steps=joins)
        rollouts = rollout_many(
            starts, goals, step=planner.policy.stepper(2 * len(queries)), are_valid=checker.are_valid,
            motions_are_free=checker.motions_are_free, wrap=checker.space.wrap, settings=settings,
            rngs=[np.random.default_rng(i) for i in range(len(queries))], steps_free=checker.steps_are_free,
        )
        outcomes.append([(r.steps, r.repairs, None if r.path is None else r.path.round(9).tolist()) for r in rollouts])
    assert outcomes[0] == outcomes[1] and outcomes[2] == outcomes[3]
    assert sum(r > 0 for _, r, _ in outcomes[0]) >= 3  # repairs were exercised
    assert any(p is None for _, _, p in outcomes[2]) and any(p is not None for _, _, p in outcomes[2])


@pytest.mark.parametrize("name", ["difficult3", "panda_shelf"])
def test_every_collision_check_of_a_plan_or_a_batch_is_counted_in_some_plans_stats(name: str) -> None:
    # Benchmarks sum stats.collision_checks: a batch's shared checks (validation, rollout, batched
    # rewiring and shortcuts, the other routes) were divided with the remainder dropped, and the
    # validation left out, so the counts fell short of the checks made. difficult3 polishes in compiled
    # kernels; panda_shelf's FCL checks take the batched Python polish.
    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries

    env = load_environment(name, str(Path(__file__).resolve().parents[1] / "models"))
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    checker = env.checker
    queries: list[tuple[Any, Any]] = list(nontrivial_queries(checker, 5, np.random.default_rng(7)))
    options = PlanOptions(fallback=False, other_routes=True, timeout_s=120.0, seed=3)
    before = checker.checks
    alone = planner.plan(*queries[0], options)
    assert alone.stats.collision_checks == checker.checks - before > 0
    queries.insert(2, (queries[0][0], np.full(checker.space.dof, 1e6)))  # refused: no stats of its own
    before = checker.checks
    answers = planner.plan_many(queries, options)
    assert isinstance(answers[2], QueryError)
    counted = sum(a.stats.collision_checks for a in answers if isinstance(a, PlanResult))
    assert counted == checker.checks - before


def test_a_continuous_joints_angle_out_of_its_bounds_is_the_same_angle_within_them() -> None:
    # arm3's base turns freely: -0.1 rad is 2π - 0.1, and a client's -0.1 was refused as out of bounds.
    from oraclenet.cli import load_environment

    env = load_environment("arm3", str(Path(__file__).resolve().parents[1] / "models"))
    space = env.checker.space
    start, goal = random_free_points(env.checker, 2, np.random.default_rng(3))
    turned = start - np.array([2 * np.pi, 0.0, 0.0])
    (checked,) = validate_queries(env.checker, [(turned, goal + np.array([4 * np.pi, 0.0, 0.0]))])
    assert not isinstance(checked, QueryError)
    assert np.allclose(checked[0], start) and np.allclose(checked[1], goal) and space.contains(checked[0])
    result = env.planner("oraclenet").plan(turned, goal, PlanOptions(seed=0))
    assert result.success and np.allclose(result.path[0], start)
    bent = start + np.array([0.0, 2 * np.pi, 0.0])  # the elbow is no continuous joint: still refused
    with pytest.raises(QueryError) as refused:
        validate_query(env.checker, bent, goal)
    assert refused.value.code == "START_STATE_INVALID" and "axis 1" in str(refused.value)
