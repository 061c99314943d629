"""Planners behind one interface: OracleNet (the paper's Algorithm 1, bidirectional), A* on the oracle's
grid, and OMPL's RRT* and RRT-Connect. Each takes a validated query and returns a `PlanResult`.

A planner holds a `CollisionChecker`, whose FCL objects are moved for every check: use one planner
per thread.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision import CollisionChecker
from oraclenet.errors import QueryError
from oraclenet.grid import GridGraph
from oraclenet.network import NumpyPolicy
from oraclenet.ompl_planners import ompl_plan
from oraclenet.oracle import astar
from oraclenet.paths import rewire
from oraclenet.spec import PlannerSettings

Array = NDArray[np.float64]
PLANNERS = ("oraclenet", "astar", "rrtstar", "rrtconnect")


@dataclass(frozen=True)
class PlanOptions:
    bidirectional: bool = True
    repair: bool = True
    rewire: bool = True
    fallback: bool = True
    max_steps: int | None = None  # None: the environment's setting
    seed: int | None = None
    timeout_s: float | None = None  # a soft budget for the whole plan, checked between steps


@dataclass
class PlanStats:
    steps: int = 0  # network steps (each advances every branch once)
    repairs: int = 0
    collision_checks: int = 0
    waypoints_before_rewire: int = 0
    neural_success: bool = False  # the network's rollout (with repair) joined start and goal
    fallback: bool = False  # the path came from the fallback planner
    timed_out: bool = False


@dataclass
class PlanResult:
    path: Array
    success: bool
    length: float
    planner: str
    stats: PlanStats = field(default_factory=PlanStats)
    timings: dict[str, float] = field(default_factory=dict)
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "path": self.path.tolist(),
            "success": self.success,
            "length": self.length,
            "planner": self.planner,
            "stats": asdict(self.stats),
            "timings": self.timings,
            "message": self.message,
        }


class Planner(Protocol):
    name: str

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult: ...


def validate_query(checker: CollisionChecker, start: ArrayLike, goal: ArrayLike) -> tuple[Array, Array]:
    """Return start and goal as arrays, or raise `QueryError` naming which one is wrong and how."""
    out = []
    space = checker.space
    for which, q in (("start", start), ("goal", goal)):
        kind = which.upper()
        try:
            arr = np.asarray(q, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise QueryError(f"{kind}_STATE_INVALID", f"{which} is not a list of numbers") from e
        if arr.shape != (space.dof,):
            raise QueryError(
                f"{kind}_STATE_INVALID", f"{which} has {arr.size} values; this c-space has {space.dof}"
            )
        if not np.all(np.isfinite(arr)):
            raise QueryError(f"{kind}_STATE_INVALID", f"{which} has a value that is not finite")
        if not space.contains(arr):
            axis = int(np.flatnonzero((arr < space.lo) | (arr > space.hi))[0])
            bounds = [[float(a), float(b)] for a, b in zip(space.lo, space.hi)]
            raise QueryError(
                f"{kind}_STATE_INVALID",
                f"{which} {arr.tolist()} is outside the bounds {bounds}: axis {axis} (a joint, for an arm) is "
                f"{float(arr[axis])}, beyond its limits [{float(space.lo[axis])}, {float(space.hi[axis])}]",
            )
        if not checker.is_valid(arr):
            raise QueryError(f"{kind}_STATE_IN_COLLISION", f"{which} {arr.tolist()} is in collision")
        out.append(arr)
    return out[0], out[1]


class _Clock:
    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self.last = self.t0
        self.timings: dict[str, float] = {}

    def lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.timings[f"{stage}_s"] = self.timings.get(f"{stage}_s", 0.0) + now - self.last
        self.last = now

    def total(self) -> dict[str, float]:
        self.timings["total_s"] = time.perf_counter() - self.t0
        return self.timings

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


class _Run:
    """One plan's bookkeeping: validates the query, times the stages, counts collision checks, and
    builds the result the same way for every planner."""

    def __init__(self, planner: str, checker: CollisionChecker, start: ArrayLike, goal: ArrayLike) -> None:
        self.clock = _Clock()
        self.checker = checker
        self.checks0 = checker.checks
        self.start, self.goal = validate_query(checker, start, goal)
        self.clock.lap("validate")
        self.planner = planner
        self.stats = PlanStats()

    def finish(
        self, path: Array | None, rewired: bool, message: str = "", verify: Callable[[Array], str] | None = None
    ) -> PlanResult:
        """The result of `path` (None: no path), rewired if asked; `verify` may still refuse the final
        path by returning why (its time counts in the plan's)."""
        stats, checker = self.stats, self.checker
        if path is None:
            stats.collision_checks = checker.checks - self.checks0
            empty = np.zeros((0, checker.space.dof))
            return PlanResult(empty, False, 0.0, self.planner, stats, self.clock.total(), message)
        stats.waypoints_before_rewire = len(path)
        if rewired:
            path = rewire(path, checker.motion_is_free)
            self.clock.lap("rewire")
        refusal = verify(path) if verify is not None else ""
        if refusal:
            self.clock.lap("verify")
            return self.finish(None, False, refusal)
        stats.collision_checks = checker.checks - self.checks0
        return PlanResult(path, True, checker.space.path_length(path), self.planner, stats, self.clock.total(), message)


def repair_step(
    checker: CollisionChecker, last: Array, epsilon: float, tries: int, rng: np.random.Generator
) -> Array | None:
    """A random configuration at distance `epsilon` from the valid `last`, reached by a free motion."""
    for _ in range(tries):
        direction = rng.normal(size=last.shape)
        candidate = checker.space.wrap(last + epsilon * direction / np.linalg.norm(direction))
        if checker.is_valid(candidate) and checker.motion_is_free(last, candidate):
            return candidate
    return None


class OracleNetPlanner:
    """Roll the step network out from both ends at once, each branch aiming at the other's head."""

    name = "oraclenet"

    def __init__(self, policy: NumpyPolicy, checker: CollisionChecker, settings: PlannerSettings | None = None) -> None:
        self.policy = policy
        self.checker = checker
        self.settings = settings = settings or PlannerSettings()
        self.epsilon = settings.repair_epsilon or policy.norm.step

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        run = _Run(self.name, self.checker, start, goal)
        s, g, stats, clock = run.start, run.goal, run.stats, run.clock
        path = self._rollout(s, g, options, stats, clock)
        clock.lap("rollout")
        message = ""
        if path is None and options.fallback and self.settings.fallback != "none" and not stats.timed_out:
            result = ompl_plan(
                self.checker.space.lo, self.checker.space.hi, self.checker.is_valid,
                self.checker.segment_is_free, s, g, "rrtconnect", self._budget(options, clock),
                seed=options.seed, continuous=self.checker.space.continuous,
            )
            clock.lap("fallback")
            stats.fallback = True
            run.planner = "rrtconnect"
            path = result.path if result.exact else None
            message = "the neural rollout did not connect; RRT-Connect fallback " + (
                "succeeded" if path is not None else "failed"
            )
        elif path is None:
            message = "timed out" if stats.timed_out else "the neural rollout did not connect"
        return run.finish(path, options.rewire, message)

    def _budget(self, options: PlanOptions, clock: _Clock) -> float:
        budget = self.settings.fallback_time_s
        if options.timeout_s is not None:
            budget = min(budget, max(1e-3, options.timeout_s - clock.elapsed()))
        return budget

    def _rollout(
        self, s: Array, g: Array, options: PlanOptions, stats: PlanStats, clock: _Clock
    ) -> Array | None:
        checker = self.checker
        if checker.motion_is_free(s, g):
            stats.neural_success = True
            return np.stack([s, g])
        rng = np.random.default_rng(options.seed)
        max_steps = options.max_steps or self.settings.max_steps
        branches = 2 if options.bidirectional else 1
        heads = np.stack([s, g])[:branches].copy()
        trees: list[list[Array]] = [[s], [g]][:branches]
        self.policy.reset(branches)
        for step in range(max_steps):
            if options.timeout_s is not None and clock.elapsed() > options.timeout_s:
                stats.timed_out = True
                return None
            targets = heads[::-1] if branches == 2 else g[None, :]
            proposals = checker.space.wrap(self.policy.step(heads, targets))
            stats.steps = step + 1
            for k in range(branches):
                candidate = proposals[k]
                if not (checker.is_valid(candidate) and checker.motion_is_free(heads[k], candidate)):
                    if not options.repair:
                        return None
                    repaired = repair_step(checker, heads[k], self.epsilon, self.settings.repair_tries, rng)
                    stats.repairs += 1
                    if repaired is None:
                        continue  # this branch waits a step; the other may still reach it
                    candidate = repaired
                heads[k] = candidate
                trees[k].append(candidate.copy())
            other = heads[1] if branches == 2 else g
            if checker.motion_is_free(heads[0], other):
                stats.neural_success = True
                tail = trees[1][::-1] if branches == 2 else [g]
                return np.stack(trees[0] + tail)
        return None


class AStarPlanner:
    """A* on the oracle's grid, entered and left by straight free segments, then rewired (as the paper
    does, for a fair comparison)."""

    name = "astar"

    def __init__(self, graph: GridGraph, checker: CollisionChecker, neighbours: int = 8) -> None:
        self.graph = graph
        self.checker = checker
        self.neighbours = neighbours

    def _entry(self, q: Array) -> int | None:
        for node in self.graph.nearest_nodes(q, self.neighbours):
            if self.checker.motion_is_free(q, self.graph.coordinates(node)):
                return int(node)
        return None

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        run = _Run(self.name, self.checker, start, goal)
        s, g = run.start, run.goal
        if self.checker.motion_is_free(s, g):
            path: Array | None = np.stack([s, g])
        else:
            a, b = self._entry(s), self._entry(g)
            nodes = astar(self.graph, a, b) if a is not None and b is not None else None
            path = None if nodes is None else np.vstack([s, self.graph.coordinates(nodes), g])
        run.clock.lap("search")
        coarse = self.graph.edge_resolution is not None and self.graph.edge_resolution > self.checker.resolution
        return run.finish(
            path, options.rewire, "" if path is not None else "no grid path", self._recheck if coarse else None
        )

    def _recheck(self, path: Array) -> str:
        """A coarse grid (OracleSettings.edge_resolution) checked its edges less finely than the checker:
        what A* returns is checked again at the checker's resolution."""
        if all(self.checker.motion_is_free(a, b) for a, b in zip(path[:-1], path[1:])):
            return ""
        return "the grid path clips an obstacle between the grid's edge checks"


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
        run = _Run(self.name, self.checker, start, goal)
        budget = self.time_s if options.timeout_s is None else min(self.time_s, options.timeout_s)
        result = ompl_plan(
            self.checker.space.lo, self.checker.space.hi, self.checker.is_valid, self.checker.segment_is_free,
            run.start, run.goal, self.name, budget, seed=options.seed,  # type: ignore[arg-type]
            continuous=self.checker.space.continuous,
        )
        run.clock.lap("search")
        if not result.exact or result.path is None:
            run.stats.timed_out = True  # a sampling planner cannot tell "no path" from "not found in time"
            return run.finish(None, False, result.status)
        return run.finish(result.path, False)  # RRT* as OMPL returns it, as the paper compares
