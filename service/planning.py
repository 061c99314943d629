"""Plan one request with the core's planners (runs in a worker thread, never on the event loop)."""

from __future__ import annotations

from oraclenet.errors import ModelNotTrained
from oraclenet.planners import PlanOptions, PlanResult, validate_query
from oraclenet.spec import EnvironmentSpec
from service.errors import ApiError
from service.registry import PlannerRegistry
from service.schemas import PlanOptionsIn


def run_plan(
    registry: PlannerRegistry,
    spec: EnvironmentSpec,
    start: list[float],
    goal: list[float],
    planner: str,
    options: PlanOptionsIn,
) -> PlanResult:
    env = registry.environment(spec, need_grid=planner == "astar")
    if planner == "oraclenet" and env.model is None:
        validate_query(env.checker, start, goal)  # a bad query is reported as such, trained or not
        raise ModelNotTrained(
            f"environment {spec.name!r} has no trained model yet: submit a `pipeline` job, or use planner `astar`"
        )
    core_options = PlanOptions(
        bidirectional=options.bidirectional, repair=options.repair, rewire=options.rewire,
        fallback=options.fallback, max_steps=options.max_steps, seed=options.seed,
        timeout_s=None if options.timeout_ms is None else options.timeout_ms / 1000,
    )
    result = env.planner(planner).plan(start, goal, core_options)
    if not result.success:
        # TIMED_OUT only when the client's budget was what ended the search; sampling planners that
        # exhaust their own budget simply found no path.
        if options.timeout_ms is not None and result.timings.get("total_s", 0.0) * 1e3 >= 0.95 * options.timeout_ms:
            raise ApiError("TIMED_OUT", f"no path within {options.timeout_ms} ms ({result.message})")
        raise ApiError("PLANNING_FAILED", f"{result.planner} found no path: {result.message or 'no solution'}")
    return result
