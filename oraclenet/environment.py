"""A loaded environment: its spec, collision checker, oracle grid (built on first use) and planners."""

from __future__ import annotations

from oraclenet.errors import ModelNotTrained
from oraclenet.learning import Checkpoint
from oraclenet.oracle import GridGraph, make_grid
from oraclenet.planners import AStarPlanner, OmplPlanner, OracleNetPlanner, Planner
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec

__all__ = ["Environment"]


class Environment:
    """Not thread-safe (FCL objects move on every check): use one per thread."""

    def __init__(
        self, spec: EnvironmentSpec, model: Checkpoint | None = None, grid: GridGraph | None = None
    ) -> None:
        """`grid` may be shared between threads: planners only read it."""
        self.spec = spec
        self.checker = collision_checker(spec)
        self.model = model
        self._grid = grid
        self._planners: dict[str, Planner] = {}

    @property
    def grid(self) -> GridGraph:
        if self._grid is None:
            self._grid = make_grid(self.spec, self.checker)
        return self._grid

    @property
    def has_grid(self) -> bool:
        return self._grid is not None

    def use_grid(self, grid: GridGraph) -> None:
        """Adopt a grid built elsewhere (e.g. shared between threads) for the A* planner."""
        self._grid = grid
        self._planners.pop("astar", None)

    def planner(self, name: str) -> Planner:
        if name not in self._planners:
            self._planners[name] = self._make(name)
        return self._planners[name]

    def _make(self, name: str) -> Planner:
        settings = self.spec.planner
        if name == "oraclenet":
            if self.model is None:
                raise ModelNotTrained(f"environment {self.spec.name!r} has no trained model")
            return OracleNetPlanner(self.model.policy(), self.checker, settings)
        if name == "astar":
            return AStarPlanner(self.grid, self.checker, settings=settings)
        if name == "rrtstar":
            return OmplPlanner(self.checker, "rrtstar", settings.rrtstar_time_s, settings)
        if name == "rrtconnect":
            return OmplPlanner(self.checker, "rrtconnect", settings.fallback_time_s, settings)
        raise ValueError(f"unknown planner {name!r}")
