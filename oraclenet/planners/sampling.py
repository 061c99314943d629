"""OMPL's sampling planners behind the planner interface: RRT* and RRT-Connect."""

from __future__ import annotations

from numpy.typing import ArrayLike

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.ompl import ompl_plan
from oraclenet.planners.common import PlanOptions, PlanResult, PlanRun
from oraclenet.spec import PlannerSettings

__all__ = ["OmplPlanner"]


class OmplPlanner:
    """OMPL's RRT* (path-length objective, time budget, stops early once the cost converges), returned
    as OMPL gives it, as the paper compares; or RRT-Connect as its users expect it: the first exact
    solution, simplified by OMPL's path simplifier within the same budget, then rewired and shortened
    inside its segments like every other rewiring planner (`PlanRun.finish`)."""

    def __init__(
        self, checker: CollisionChecker, algorithm: str, time_s: float, settings: PlannerSettings | None = None
    ) -> None:
        if algorithm not in ("rrtstar", "rrtconnect"):
            raise ValueError(f"unknown OMPL planner {algorithm!r}")
        self.name = algorithm
        self.checker = checker
        self.time_s = time_s
        self.settings = settings or PlannerSettings()

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        deadline = options.timeout_s if options.timeout_s is not None else max(self.time_s, self.settings.deadline())
        run = PlanRun(self.name, self.checker, start, goal, deadline)
        budget = min(self.time_s, max(1e-4, deadline - run.clock.elapsed()))
        tidy = self.name == "rrtconnect"
        space = self.checker.space
        result = ompl_plan(
            space.lo, space.hi, run.start, run.goal,
            is_valid=self.checker.is_valid, segment_is_free=self.checker.segment_is_free,
            algorithm=self.name, time_s=budget, seed=options.seed, continuous=space.continuous,  # type: ignore[arg-type]
            simplify=tidy and options.rewire,
        )
        run.clock.lap("search")
        if not result.exact or result.path is None:
            # A sampling planner cannot tell "no path" from "not found in time": timed out where the
            # deadline, not its own budget, ended the search.
            run.stats.timed_out = budget < self.time_s
            return run.finish(None, False, result.status)
        if not tidy:
            return run.finish(result.path, False)  # RRT* as OMPL returns it, as the paper compares
        return run.finish(result.path, options.rewire, shortcuts=self.settings.shortcuts(), seed=options.seed)
