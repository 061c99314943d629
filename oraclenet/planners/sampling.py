"""OMPL's sampling planners behind the planner interface: RRT* and RRT-Connect."""

from __future__ import annotations

from numpy.typing import ArrayLike

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.ompl import ompl_plan
from oraclenet.planners.common import PlanOptions, PlanResult, PlanRun

__all__ = ["OmplPlanner"]


class OmplPlanner:
    """OMPL's RRT* (path-length objective, time budget, stops early once the cost converges) or
    RRT-Connect (first exact solution)."""

    def __init__(self, checker: CollisionChecker, algorithm: str, time_s: float) -> None:
        if algorithm not in ("rrtstar", "rrtconnect"):
            raise ValueError(f"unknown OMPL planner {algorithm!r}")
        self.name = algorithm
        self.checker = checker
        self.time_s = time_s

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        run = PlanRun(self.name, self.checker, start, goal)
        budget = self.time_s if options.timeout_s is None else min(self.time_s, options.timeout_s)
        space = self.checker.space
        result = ompl_plan(
            space.lo, space.hi, run.start, run.goal,
            is_valid=self.checker.is_valid, segment_is_free=self.checker.segment_is_free,
            algorithm=self.name, time_s=budget, seed=options.seed, continuous=space.continuous,  # type: ignore[arg-type]
        )
        run.clock.lap("search")
        if not result.exact or result.path is None:
            run.stats.timed_out = True  # a sampling planner cannot tell "no path" from "not found in time"
            return run.finish(None, False, result.status)
        return run.finish(result.path, False)  # RRT* as OMPL returns it, as the paper compares
