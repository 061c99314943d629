"""A* on the oracle's grid as a planner: entered and left by straight free motions, then rewired."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.grid import GridGraph, entry_node
from oraclenet.oracle.search import astar
from oraclenet.planners.common import PlanOptions, PlanResult, PlanRun
from oraclenet.spec import PlannerSettings

__all__ = ["AStarPlanner"]

Array = NDArray[np.float64]


class AStarPlanner:
    """A* on the oracle's grid, entered and left by straight free segments, then rewired (as the paper
    does, for a fair comparison)."""

    name = "astar"

    def __init__(
        self, graph: GridGraph, checker: CollisionChecker, neighbours: int = 8, settings: PlannerSettings | None = None
    ) -> None:
        self.graph = graph
        self.checker = checker
        self.neighbours = neighbours
        self.settings = settings or PlannerSettings()

    def _entry(self, q: Array) -> int | None:
        return entry_node(self.graph, q, self.checker.motion_is_free, self.neighbours)

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        run = PlanRun(self.name, self.checker, start, goal)
        s, g = run.start, run.goal
        if self.checker.motion_is_free(s, g):
            path: Array | None = np.stack([s, g])
            run.stats.direct = True
        else:
            a, b = self._entry(s), self._entry(g)
            nodes = astar(self.graph, a, b) if a is not None and b is not None else None
            path = None if nodes is None else np.vstack([s, self.graph.coordinates(nodes), g])
        run.clock.lap("search")
        coarse = self.graph.edge_resolution is not None and self.graph.edge_resolution > self.checker.resolution
        return run.finish(
            path, options.rewire, "" if path is not None else "no grid path", self._recheck if coarse else None,
            shortcuts=self.settings.shortcuts(), seed=options.seed,
        )

    def _recheck(self, path: Array) -> str:
        """A coarse grid (OracleSettings.edge_resolution) checked its edges less finely than the checker:
        what A* returns is checked again at the checker's resolution."""
        if all(self.checker.motion_is_free(a, b) for a, b in zip(path[:-1], path[1:])):
            return ""
        return "the grid path clips an obstacle between the grid's edge checks"
