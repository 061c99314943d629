"""A* on the oracle's grid as a planner: entered and left by straight free motions, then rewired."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.grid import GridGraph, entry_node
from oraclenet.oracle.search import astar
from oraclenet.planners.common import PlanOptions, PlanResult, PlanRun, polish_paths, shortcut_paths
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
        deadline = options.timeout_s if options.timeout_s is not None else self.settings.deadline()
        run = PlanRun(self.name, self.checker, start, goal, deadline)
        s, g = run.start, run.goal
        if self.checker.motion_is_free(s, g):
            path: Array | None = np.stack([s, g])
            run.stats.direct = True
        else:
            a, b = self._entry(s), self._entry(g)
            nodes = astar(self.graph, a, b) if a is not None and b is not None else None
            path = None if nodes is None else np.vstack([s, self.graph.coordinates(nodes), g])
        run.clock.lap("search")
        if path is None:
            return run.finish(None, False, "no grid path")
        if run.clock.elapsed() > deadline:  # the compiled search cannot be stopped: a late path is not sent
            run.stats.timed_out = True
            return run.finish(None, False, "timed out")
        shortcuts = self.settings.shortcuts()
        if run.stats.direct or not self._coarse():
            return run.finish(path, options.rewire, shortcuts=shortcuts, seed=options.seed)
        # A coarse grid's path is checked again between rewiring, which checks every motion it makes and
        # so may skip a segment that clips an obstacle, and the shortcuts, which take every segment of
        # the path they cut as checked at the checker's resolution and place cut points on it unchecked.
        if run.rewires(path, options.rewire):
            ((path, _),) = polish_paths(self.checker, [run], [path], None, [options.seed])
        refusal = self._recheck(path)
        run.clock.lap("verify")
        if refusal:
            return run.complete(None, refusal)
        budget = run.shortcut_budget(shortcuts) if options.rewire else None
        if budget is not None and len(path) > 2:
            (path,) = shortcut_paths(self.checker, [path], [budget], [options.seed])
            run.clock.lap("rewire")
        return run.complete(path)

    def _coarse(self) -> bool:
        return self.graph.edge_resolution is not None and self.graph.edge_resolution > self.checker.resolution

    def _recheck(self, path: Array) -> str:
        """A coarse grid (OracleSettings.edge_resolution) checked its edges less finely than the checker:
        what A* returns is checked again at the checker's resolution (its nodes are valid: the grid's
        free nodes, and start and goal)."""
        if all(self.checker.motion_is_free(a, b) for a, b in zip(path[:-1], path[1:])):
            return ""
        return "the grid path clips an obstacle between the grid's edge checks"
