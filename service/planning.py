"""Plan one request with the core's planners (runs in a worker thread, never on the event loop)."""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

from oraclenet.errors import ModelNotTrained, OracleNetError, QueryError
from oraclenet.planners import OracleNetPlanner, PlanOptions, PlanResult, validate_query
from oraclenet.spec import EnvironmentSpec
from service.errors import STATUS_BY_CODE, ApiError
from service.registry import PlannerRegistry
from service.responses import plan_content
from service.schemas import PlanOptionsIn


def run_plan(
    registry: PlannerRegistry,
    spec: EnvironmentSpec,
    start: list[float],
    goal: list[float],
    planner: str,
    options: PlanOptionsIn,
) -> PlanResult:
    _check_planner(spec, planner)
    env = registry.environment(spec)
    untrained = planner == "oraclenet" and env.model is None
    if planner == "astar" or untrained:
        # A bad query is reported as such before a grid is read, or in place of "not trained" (every
        # planner validates its own query too, so the common path checks it once).
        validate_query(env.checker, start, goal)
    if planner == "astar":
        env = registry.environment(spec, need_grid=True)
    if untrained:
        raise _untrained(spec)
    result = env.planner(planner).plan(start, goal, _core_options(options))
    registry.planned(env, planner)
    _refuse_failure(result, spec, options)
    return result


def _check_planner(spec: EnvironmentSpec, planner: str) -> None:
    """Refuse a planner the environment can never serve, whatever jobs run: no job builds an A* grid
    for an environment whose oracle is OMPL (a 7-DOF arm's grid would not fit in memory)."""
    if planner == "astar" and spec.oracle.kind != "grid":
        raise ApiError("PLANNER_UNAVAILABLE", f"A* plans on a grid oracle's grid, and environment {spec.name!r} has an "
                       "OMPL oracle: use planner `oraclenet`, `rrtconnect` or `rrtstar`", "planner")


def _untrained(spec: EnvironmentSpec) -> ModelNotTrained:
    other = "astar" if spec.oracle.kind == "grid" else "rrtconnect"
    return ModelNotTrained(
        f"environment {spec.name!r} has no trained model yet: submit a `pipeline` job, or use planner `{other}`"
    )


def _core_options(options: PlanOptionsIn) -> PlanOptions:
    return PlanOptions(
        bidirectional=options.bidirectional, repair=options.repair, rewire=options.rewire,
        fallback=options.fallback, max_steps=options.max_steps, seed=options.seed,
        timeout_s=None if options.timeout_ms is None else options.timeout_ms / 1000, other_routes=options.other_routes,
    )


def run_plan_many(
    registry: PlannerRegistry,
    spec: EnvironmentSpec,
    queries: list[tuple[list[float], list[float], int | None]],
    options: PlanOptionsIn,
    planner: str = "oraclenet",
) -> list[PlanResult | OracleNetError]:
    """Every query's plan, or the error it would get alone (`run_plan`'s), in order. OracleNet plans them
    all at once (`OracleNetPlanner.plan_many`: one network call per step for all); the other planners
    one after another. (query i: start, goal, and its seed, None for `options.seed`.)"""
    env = registry.environment(spec)
    if planner == "astar" and any(_valid(env, s, g) for s, g, _ in queries):
        env = registry.environment(spec, need_grid=True)
    if planner == "oraclenet" and env.model is None:
        untrained: list[PlanResult | OracleNetError] = []
        for s, g, _ in queries:
            try:
                validate_query(env.checker, s, g)  # a bad query is reported as such, trained or not
                untrained.append(_untrained(spec))
            except QueryError as e:
                untrained.append(e)
        return untrained
    core = _core_options(options)
    seeds = [options.seed if seed is None else seed for _, _, seed in queries]
    chosen = env.planner(planner)
    answers: list[PlanResult | QueryError]
    if isinstance(chosen, OracleNetPlanner):
        answers = chosen.plan_many([(s, g) for s, g, _ in queries], core, seeds=seeds)
    else:
        answers = []
        for (s, g, _), seed in zip(queries, seeds):
            try:
                answers.append(chosen.plan(s, g, replace(core, seed=seed)))
            except QueryError as e:
                answers.append(e)
    registry.planned(env, planner)
    out: list[PlanResult | OracleNetError] = []
    for answer in answers:
        try:
            if isinstance(answer, QueryError):
                raise answer
            _refuse_failure(answer, spec, options)
            out.append(answer)
        except (QueryError, ApiError) as e:
            out.append(e)
    return out


def run_plan_batch(
    registry: PlannerRegistry,
    spec: EnvironmentSpec,
    queries: list[tuple[list[float], list[float], int | None]],
    planner: str,
    options: PlanOptionsIn,
) -> dict[str, Any]:
    """`POST /plan/batch`'s body, for `PlanJSONResponse` (a plan's path and stats as the core gave
    them): each query answered with its plan or its own error; what concerns every query (the
    planner, no trained model) fails the batch itself."""
    started = time.perf_counter()
    _check_planner(spec, planner)
    if planner == "oraclenet" and registry.environment(spec).model is None:
        raise _untrained(spec)
    items: list[dict[str, Any]] = []
    for answer in run_plan_many(registry, spec, queries, options, planner):
        # every `BatchItemOut` field, as the schema would fill it in: the route answers this as built
        if isinstance(answer, PlanResult):
            items.append({"ok": True, "plan": plan_content(answer), "error": None, "status": 200})
        else:
            code = getattr(answer, "code", "PLANNING_FAILED")
            error = {"code": code, "message": str(answer), "field": None}
            items.append({"ok": False, "plan": None, "error": error, "status": STATUS_BY_CODE.get(code, 500)})
    return {"results": items, "succeeded": sum(i["ok"] for i in items), "time_s": time.perf_counter() - started}


def _refuse_failure(result: PlanResult, spec: EnvironmentSpec, options: PlanOptionsIn) -> None:
    if not result.success:
        # TIMED_OUT where the deadline (the client's, or the environment's default) was what ended the
        # plan, as the planner says (`stats.timed_out`); a sampling planner that spent its own, shorter
        # budget found no path. Reading the elapsed time instead gave either code at random for a plan
        # that stopped just short of a deadline of a millisecond or two.
        deadline_ms = options.timeout_ms if options.timeout_ms is not None else spec.planner.deadline() * 1e3
        if result.stats.timed_out:
            raise ApiError("TIMED_OUT", f"no path within {deadline_ms:.0f} ms ({result.message})")
        raise ApiError("PLANNING_FAILED", f"{result.planner} found no path: {result.message or 'no solution'}")


def _valid(env: Any, start: list[float], goal: list[float]) -> bool:
    try:
        validate_query(env.checker, start, goal)
    except QueryError:
        return False
    return True
