"""OMPL baselines (RRT-Connect, RRT*) behind one call, so benchmarks compare the oracle against
sampling planners on exactly the same validity and motion checks.

Facts about the ompl 2.0.1 PyPI (nanobind) bindings this module relies on:

- `ob.MotionValidator` can be subclassed in Python and `checkMotion(a, b)` is dispatched to the
  override (RRTConnect, RRTstar and the path simplifier only use the two-state overload), so
  motions are checked exactly with `segment_is_free` instead of by discretised state checks.
- `ob.CostConvergenceTerminationCondition` is not exposed and
  `ProblemDefinition.setIntermediateSolutionCallback` cannot take a Python callable, but
  `ob.PlannerTerminationCondition(fn)` can; the convergence test is therefore re-implemented in
  Python by polling `RRTstar.bestCost()` once per planner iteration (about 3% overhead).
- `ou.RNG.setSeed` keeps working after the first RNG was created: it logs an error ("changing seed
  now will not lead to deterministic sampling") but reseeds the generator that seeds every RNG
  created afterwards. Because every call builds a fresh planner, whose samplers are created
  during `solve`, a seeded call is reproducible (up to the time budget cutting it at a different
  iteration).
- `PlannerStatus` is truthy for approximate solutions, so exactness is read from `getStatus()`.
- States have no bounds checking on indexing, so they are only ever indexed below `dof`.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob  # type: ignore[import-untyped,import-not-found,unused-ignore]
from ompl import geometric as og  # type: ignore[import-untyped,import-not-found,unused-ignore]
from ompl import util as ou  # type: ignore[import-untyped,import-not-found,unused-ignore]

from oraclenet.geometry.space import ConfigurationSpace

# OMPL's defaults print a few info lines per solve, which would flood benchmark logs.
ou.setLogLevel(ou.LogLevel.LOG_WARN)

Algorithm = Literal["rrtconnect", "rrtstar"]

# RRT* stops early once the running mean of its last `WINDOW` cost improvements moves by less
# than `EPSILON` (relative). This is the arithmetic of OMPL's CostConvergenceTerminationCondition,
# but OMPL's default epsilon (0.1) fires on the 10th improvement whatever the costs are, which
# would report a time and cost far from converged; 1e-3 stops at a near-flat cost curve.
RRTSTAR_CONVERGENCE_WINDOW = 10
RRTSTAR_CONVERGENCE_EPSILON = 1e-3


@dataclass(frozen=True)
class OmplResult:
    """One planner run, in the units the benchmark reports."""

    path: NDArray[np.float64] | None
    exact: bool
    time_s: float
    cost: float
    status: str


class _States:
    """Our configurations ↔ OMPL states, in a RealVectorStateSpace so that OMPL's metric (and RRT*'s
    path-length cost) is the Euclidean one we report.

    Continuous axes are unwrapped: their bounds are widened by π on each side, the goal is placed at its
    image nearest the start (`unwrapped_goal`), and states are wrapped back into [lo, hi) on the way
    out. A compound space with SO2 subspaces would wrap natively, but OMPL adds subspace distances, so
    its metric would be L1 across axes."""

    def __init__(self, lo: NDArray[np.float64], hi: NDArray[np.float64], continuous: NDArray[np.bool_] | None) -> None:
        self.dof = dof = int(lo.shape[0])
        self.cspace = ConfigurationSpace(np.stack([lo, hi], axis=1), None if continuous is None else list(continuous))
        pad = np.where(self.cspace.continuous, math.pi, 0.0)
        self.space = ob.RealVectorStateSpace(dof)
        bounds = ob.RealVectorBounds(dof)
        for i in range(dof):
            bounds.setLow(i, float(lo[i] - pad[i]))
            bounds.setHigh(i, float(hi[i] + pad[i]))
        self.space.setBounds(bounds)

    def unwrapped_goal(self, start: NDArray[np.float64], goal: NDArray[np.float64]) -> NDArray[np.float64]:
        """The goal's image that the straight line from `start` reaches the short way round."""
        return start + self.cspace.difference(start, goal) if self.cspace.wraps else goal

    def to_array(self, state: Any) -> NDArray[np.float64]:
        return self.cspace.wrap(np.array([state[i] for i in range(self.dof)], dtype=np.float64))

    def fill(self, state: Any, q: NDArray[np.float64]) -> None:
        for i in range(self.dof):
            state[i] = float(q[i])


class _SegmentMotionValidator(ob.MotionValidator):  # type: ignore[misc]
    """Delegates motion checks to the caller's exact segment test, so OMPL never accepts a motion
    that clips an obstacle between two discretisation points."""

    def __init__(
        self,
        si: Any,
        states: _States,
        segment_is_free: Callable[[NDArray[np.float64], NDArray[np.float64]], bool],
    ) -> None:
        super().__init__(si)
        self._states = states
        self._segment_is_free = segment_is_free

    def checkMotion(self, s1: Any, s2: Any) -> bool:  # OMPL calls this name
        return bool(self._segment_is_free(self._states.to_array(s1), self._states.to_array(s2)))


class _CostConvergence:
    """Polled once per RRT* iteration; returns True when the best cost has converged.

    Polling replaces OMPL's solution callback, which the bindings cannot accept from Python."""

    def __init__(self, planner: Any, window: int, epsilon: float) -> None:
        self._planner = planner
        self._window = window
        self._epsilon = epsilon
        self._last = math.inf
        self._solutions = 0
        self._average = 0.0
        self._converged = False

    def __call__(self) -> bool:
        if self._converged:
            return True
        cost = float(self._planner.bestCost().value())
        if not math.isfinite(cost) or cost == self._last:
            return False
        self._last = cost
        self._solutions += 1
        n = min(self._solutions, self._window)
        average = self._average * (1.0 - 1.0 / n) + cost / n
        if (
            n == self._window
            and abs(average - self._average) < self._epsilon * self._average
        ):
            self._converged = True
        self._average = average
        return self._converged


_OMPL_LOCK = threading.Lock()


def _set_seed(seed: int) -> None:
    # OMPL rejects 0 (and the binding rejects negatives and values past 32 bits), so map every int
    # to a valid seed deterministically. The "already started" error is expected here (see the
    # module docstring) and is silenced so that planning prints nothing.
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(max(1, seed % (2**32)))
    finally:
        ou.setLogLevel(level)


def ompl_plan(
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    *,
    is_valid: Callable[[NDArray[np.float64]], bool],
    segment_is_free: Callable[[NDArray[np.float64], NDArray[np.float64]], bool],
    algorithm: Algorithm,
    time_s: float,
    seed: int | None = None,
    range_: float | None = None,
    simplify: bool = False,
    continuous: NDArray[np.bool_] | None = None,
) -> OmplResult:
    """Plan from `start` to `goal` in the box [lo, hi] with a fresh OMPL planner; `continuous` axes
    (each spanning 2π) wrap around, as in `ConfigurationSpace`.

    Everything is rebuilt per call so that runs are independent (no tree reuse between queries)
    and a seed fully determines the sampling sequence. `time_s` in the result covers solving and,
    for `simplify`, shortcutting, which share the one budget.
    """
    lo = np.asarray(lo, dtype=np.float64).reshape(-1)
    hi = np.asarray(hi, dtype=np.float64).reshape(-1)
    start = np.asarray(start, dtype=np.float64).reshape(-1)
    goal = np.asarray(goal, dtype=np.float64).reshape(-1)
    dof = int(lo.shape[0])
    if hi.shape[0] != dof or start.shape[0] != dof or goal.shape[0] != dof:
        raise ValueError("lo, hi, start and goal must have the same dimension")
    if algorithm not in ("rrtconnect", "rrtstar"):
        raise ValueError(f"unknown algorithm {algorithm!r}")

    # OMPL would report these too, but only after logging a warning and an error per call.
    for name, q in (("start", start), ("goal", goal)):
        if not (
            bool(np.all(q >= lo)) and bool(np.all(q <= hi)) and bool(is_valid(q.copy()))
        ):
            return OmplResult(
                path=None,
                exact=False,
                time_s=0.0,
                cost=math.inf,
                status=f"Invalid {name}",
            )

    # OMPL draws every planner's seed from one process-wide generator: concurrent calls would take
    # each other's seeds, so one solve runs at a time (the Python validity callback holds the GIL anyway).
    with _OMPL_LOCK:
        if seed is not None:
            _set_seed(seed)

        states = _States(lo, hi, None if continuous is None else np.asarray(continuous, dtype=bool))
        space = states.space

        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(lambda state: bool(is_valid(states.to_array(state))))
        si = ss.getSpaceInformation()
        # Kept referenced for the whole call: OMPL holds it only through the binding's trampoline.
        validator = _SegmentMotionValidator(si, states, segment_is_free)
        si.setMotionValidator(validator)

        s = space.allocState()
        g = space.allocState()
        states.fill(s, start)
        states.fill(g, states.unwrapped_goal(start, goal))
        ss.setStartAndGoalStates(s, g)

        convergence: _CostConvergence | None = None
        if algorithm == "rrtconnect":
            planner = og.RRTConnect(si)
        else:
            planner = og.RRTstar(si)
            ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
            convergence = _CostConvergence(
                planner, RRTSTAR_CONVERGENCE_WINDOW, RRTSTAR_CONVERGENCE_EPSILON
            )
        if range_ is not None:
            planner.setRange(float(range_))
        ss.setPlanner(planner)
        ss.setup()

        t0 = time.perf_counter()
        ptc = ob.timedPlannerTerminationCondition(float(time_s))
        if convergence is not None:
            ptc = ob.plannerOrTerminationCondition(
                ptc, ob.PlannerTerminationCondition(convergence)
            )
        status = ss.solve(ptc)
        exact = bool(status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION)

        path: NDArray[np.float64] | None = None
        if exact:
            solution = ss.getSolutionPath()
            if simplify and algorithm == "rrtconnect":
                remaining = float(time_s) - (time.perf_counter() - t0)
                if remaining > 0.0:
                    # atLeastOnce=False keeps the simplifier inside the budget.
                    ss.getPathSimplifier().simplify(solution, remaining, False)
            path = np.array([states.to_array(st) for st in solution.getStates()], dtype=np.float64).reshape(-1, dof)
            path[0], path[-1] = start, goal  # exactly as given (the goal was unwrapped on the way in)
        elapsed = time.perf_counter() - t0

        return OmplResult(
            path=path,
            exact=exact,
            time_s=elapsed,
            cost=states.cspace.path_length(path) if path is not None else math.inf,
            status=str(status.asString()),
        )


def best_ompl_plan(
    tries: int, rng: np.random.Generator, lo: NDArray[np.float64], hi: NDArray[np.float64],
    start: NDArray[np.float64], goal: NDArray[np.float64], **options: Any,
) -> OmplResult:
    """The shortest exact solution of `tries` independent `ompl_plan` runs from `start` to `goal`, each
    seeded from `rng` (one draw a run, as a single run draws it), else the last run's result.

    An oracle's simplified RRT-Connect paths of one query differ from run to run: on the built-in
    shelf, six runs' lengths spread by 32% (longest over shortest, the median query; over 10% on 83% of
    queries). The shortest of 8 runs is 12% shorter on average than one run, and two such picks are 3%
    apart on the median query, against 8% for two single runs (`benchmarks/oracle_consistency.md`)."""
    best: OmplResult | None = None
    last: OmplResult | None = None
    for _ in range(max(1, tries)):
        last = ompl_plan(lo, hi, start, goal, seed=int(rng.integers(1, 2**31)), **options)
        if last.exact and (best is None or last.cost < best.cost):
            best = last
    assert last is not None
    return best if best is not None else last
