"""What every planner shares: its options, its typed result, the validation of a query, and the
bookkeeping of one plan (stage timings, collision checks, rewiring, the result).

A planner holds a `CollisionChecker`, whose FCL objects are moved for every check: use one checker
(and so one planner) per thread. The planning logic itself lives in functions over injected checks
(`oraclenet.planners.rollout`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.errors import QueryError
from oraclenet.geometry.draws import SeededUniforms
from oraclenet.geometry.paths import Deadline, Shortcuts, never, rewire, rewire_many, shortcut, shortcut_many, tidy
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.planners.smoothing import compiled_polish, compiled_rewire, compiled_shortcut
from oraclenet.planners.tightening import corners

Array = NDArray[np.float64]
PLANNERS = ("oraclenet", "astar", "rrtstar", "rrtconnect")

__all__ = [
    "PLANNERS", "Clock", "PlanOptions", "PlanResult", "PlanRun", "PlanStats", "Planner", "even_shares",
    "polish_paths", "rewire_paths", "shortcut_paths", "validate_queries", "validate_query",
]


@dataclass(frozen=True)
class PlanOptions:
    bidirectional: bool = True
    repair: bool = True
    rewire: bool = True
    fallback: bool = True
    max_steps: int | None = None  # None: the environment's setting
    seed: int | None = None
    timeout_s: float | None = None  # the plan's deadline, fallback and rewiring included
    # Where the path is long for its ends, also roll the network out one way from each end, and return
    # the shortest (OracleNet: `PlannerSettings.other_routes_above`): shorter paths, at more time.
    # None: the environment's setting (`PlannerSettings.other_routes`).
    other_routes: bool | None = None


@dataclass
class PlanStats:
    steps: int = 0  # network steps (each advances every branch once)
    proposals: int = 0  # branch proposals the network made (about steps × branches)
    repairs: int = 0  # proposals replaced by a repair step
    collision_checks: int = 0
    waypoints_before_rewire: int = 0
    neural_success: bool = False  # the network's rollout (with repair) joined start and goal
    fallback: bool = False  # the path came from the fallback planner
    timed_out: bool = False
    # One free straight motion joined start and goal: the network never stepped. Counted apart from
    # what the network did in every benchmark.
    direct: bool = False
    # The network's rollouts this plan ran: 1, or 3 where it also tried the one-way routes
    # (`PlanOptions.other_routes`; the steps, proposals and repairs above add up all of theirs), and
    # which one's path it returns: "bidirectional", or one way "from_start" or "from_goal" (None: none).
    rollouts: int = 0
    route: str | None = None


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
    (checked,) = validate_queries(checker, [(start, goal)])
    if isinstance(checked, QueryError):
        raise checked
    return checked


def validate_queries(
    checker: CollisionChecker, queries: Sequence[tuple[ArrayLike, ArrayLike]]
) -> list[tuple[Array, Array] | QueryError]:
    """`validate_query` of every query, each answered with its arrays or its `QueryError` (a start's
    fault before its goal's, as alone), with one validity check for all their ends (a batch of plans
    pays the check's fixed cost once, not twice a query)."""
    fast = _well_formed(checker, queries)
    if fast is not None:
        return fast
    ends: list[Array | QueryError] = []
    for start, goal in queries:
        ends += [_shaped(checker.space, "start", start), _shaped(checker.space, "goal", goal)]
    shaped = [(i, e) for i, e in enumerate(ends) if isinstance(e, np.ndarray)]
    if shaped:
        valid = checker.are_valid(np.array([arr for _, arr in shaped]))
        for (i, arr), ok in zip(shaped, valid.tolist()):
            if not ok:
                which = "start" if i % 2 == 0 else "goal"
                ends[i] = QueryError(f"{which.upper()}_STATE_IN_COLLISION", f"{which} {arr.tolist()} is in collision")
    out: list[tuple[Array, Array] | QueryError] = []
    for s, g in zip(ends[0::2], ends[1::2]):
        if isinstance(s, QueryError):
            out.append(s)
        elif isinstance(g, QueryError):
            out.append(g)
        else:
            out.append((s, g))
    return out


def _well_formed(
    checker: CollisionChecker, queries: Sequence[tuple[ArrayLike, ArrayLike]]
) -> list[tuple[Array, Array] | QueryError] | None:
    """The queries' arrays where every end has the c-space's size and is valid (within bounds, finite and
    free: `are_valid` decides all three), from one conversion an end and one validity batch; None where
    any is not, for `validate_queries` to say which and why. It spares the usual query the Python of
    asking each end's faults in turn: a planar arm's validation took 8 µs, against 10 (most of it is
    the validity check itself)."""
    shape = (checker.space.dof,)
    try:
        ends = [np.asarray(q, dtype=np.float64) for start, goal in queries for q in (start, goal)]
    except (TypeError, ValueError):
        return None
    if not ends or any(e.shape != shape for e in ends) or not checker.are_valid(np.array(ends)).all():
        return None
    return list(zip(ends[0::2], ends[1::2]))


def _shaped(space: ConfigurationSpace, which: str, q: ArrayLike) -> Array | QueryError:
    """`q` as an array of the c-space's size within its bounds (a continuous axis wrapped into them), or
    the `QueryError` saying why not."""
    kind = which.upper()
    try:
        arr = np.asarray(q, dtype=np.float64)
    except (TypeError, ValueError):
        return QueryError(f"{kind}_STATE_INVALID", f"{which} is not a list of numbers")
    if arr.shape == (space.dof,) and space.holds(arr):
        return arr  # the usual query, decided in a few µs; the checks below say what is wrong
    if arr.shape != (space.dof,):
        return QueryError(f"{kind}_STATE_INVALID", f"{which} has {arr.size} values; this c-space has {space.dof}")
    if not np.all(np.isfinite(arr)):
        return QueryError(f"{kind}_STATE_INVALID", f"{which} has a value that is not finite")
    if not space.contains(arr):
        if space.wraps and space.contains(wrapped := space.wrap(arr)):
            return wrapped  # the same angle modulo 2π: the path starts at its twin within the bounds
        axis = int(np.flatnonzero((arr < space.lo) | (arr > space.hi))[0])
        bounds = [[float(a), float(b)] for a, b in zip(space.lo, space.hi)]
        return QueryError(
            f"{kind}_STATE_INVALID",
            f"{which} {arr.tolist()} is outside the bounds {bounds}: axis {axis} (a joint, for an arm) is "
            f"{float(arr[axis])}, beyond its limits [{float(space.lo[axis])}, {float(space.hi[axis])}]",
        )
    return arr


class Clock:
    def __init__(self, t0: float | None = None) -> None:
        """`t0`: when it started (a `time.perf_counter()` reading; default: now)."""
        self.t0 = time.perf_counter() if t0 is None else t0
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

    def past(self, timeout_s: float | None) -> Deadline:
        """A check of whether `timeout_s` has passed since the clock started, or would have within a
        margin (never, for None)."""
        if timeout_s is None:
            return never
        t_end = self.t0 + timeout_s

        def past(margin_s: float = 0.0) -> bool:
            return time.perf_counter() + margin_s > t_end

        return past


class PlanRun:
    """One plan's bookkeeping: validates the query, times the stages, counts collision checks, and
    builds the result the same way for every planner."""

    def __init__(
        self, planner: str, checker: CollisionChecker, start: ArrayLike, goal: ArrayLike,
        timeout_s: float | None = None, checked: bool = False, started: float | None = None,
    ) -> None:
        """`checked`: start and goal are `validate_queries`' arrays already (a batch validates at once),
        which began at `started` (a `time.perf_counter()` reading): the plan's time and its deadline
        run from then, its validation included, as where the run validates them itself."""
        self.clock = Clock(started)
        self.timeout_s = timeout_s
        self.checker = checker
        self.checks0 = checker.checks
        if checked:
            self.start, self.goal = np.asarray(start, dtype=np.float64), np.asarray(goal, dtype=np.float64)
        else:
            self.start, self.goal = validate_query(checker, start, goal)
        self.clock.lap("validate")
        self.planner = planner
        self.stats = PlanStats()

    def finish(
        self,
        path: Array | None,
        rewired: bool,
        message: str = "",
        verify: Callable[[Array], str] | None = None,
        shortcuts: Shortcuts | None = None,
        seed: int | None = None,
    ) -> PlanResult:
        """The result of `path` (None: no path), rewired if asked (then shortened inside its segments
        within `shortcuts`, seeded by `seed`); `verify` may still refuse the final path by returning why
        (its time counts in the plan's). `rewire`, `shortcut` and `complete`, one after the other."""
        if path is None:
            return self.complete(None, message)
        if self.rewires(path, rewired):
            ((path, _),) = polish_paths(self.checker, [self], [path], shortcuts, [seed])
        return self.complete(path, message, verify)

    def rewires(self, path: Array, rewired: bool) -> bool:
        """Whether `path` is to be rewired: if asked, and where a deadline leaves time for it."""
        self.stats.waypoints_before_rewire = len(path)
        if rewired and self.timeout_s is not None:
            # Rewiring first checks the motion from start to goal, which nothing interrupts: where the
            # time left would not cover it, the path goes back as it is (valid, longer) and on time.
            rewired = self.timeout_s - self.clock.elapsed() > self.checker.motion_cost_s(path[0], path[-1])
        return rewired

    def rewired(self, shortcuts: Shortcuts | None) -> Shortcuts | None:
        """The rewiring's time noted; the budget of the shortcuts after it, within what is left."""
        self.clock.lap("rewire")
        return self.shortcut_budget(shortcuts)

    def shortcut_budget(self, shortcuts: Shortcuts | None) -> Shortcuts | None:
        """`shortcuts` within what is left of the deadline (None: none, or no time left)."""
        if shortcuts is not None and self.timeout_s is not None:
            # within what is left of the deadline (shortcuts only polish a path already found)
            left = self.timeout_s - self.clock.elapsed()
            if left < shortcuts.time_s:  # a dataclass's `replace` costs some 4 µs: only where it changes
                shortcuts = replace(shortcuts, time_s=left) if left > 0 else None
        return shortcuts

    def complete(
        self, path: Array | None, message: str = "", verify: Callable[[Array], str] | None = None
    ) -> PlanResult:
        """The result of the final `path` (None: no path), unless `verify` refuses it."""
        stats, checker = self.stats, self.checker
        if path is not None and verify is not None:
            refusal = verify(path)
            if refusal:
                self.clock.lap("verify")
                path, message = None, refusal
        stats.collision_checks = checker.checks - self.checks0
        if path is None:
            empty = np.zeros((0, checker.space.dof))
            return PlanResult(empty, False, 0.0, self.planner, stats, self.clock.total(), message)
        return PlanResult(path, True, checker.space.path_length(path), self.planner, stats, self.clock.total(), message)


def even_shares(total: int, parts: int) -> list[int]:
    """`total` collision checks of a batched call shared out among `parts` queries as evenly as whole
    numbers go (the first ones one more), so that the queries' counts add up to every check made."""
    if parts <= 0:
        return []
    whole, left = divmod(total, parts)
    return [whole + (i < left) for i in range(parts)]


def rewire_paths(checker: CollisionChecker, paths: list[Array], deadlines: list[Deadline]) -> list[Array]:
    """Each path rewired within its deadline: every path's candidates of a round in one batched check
    where the checker batches cheaply; bisection then the exhaustive pass, one motion at a time, where
    it does not (FCL: a batch costs what its motions do alone). Where the robot's motion check is a
    compiled kernel, each path is rewired in compiled loops instead (`compiled_rewire`, the same paths:
    on difficult3 a path's rewiring took 0.07 ms against 1.1)."""
    compiled = compiled_rewire(checker)
    if compiled is not None:
        return [compiled(p, d) for p, d in zip(paths, deadlines)]
    if checker.cheap_batches:
        # An exact sweep costs the same at any length, so a round may check more candidates (measured on
        # difficult3: 32 a round took 0.66 of the time 8 took; on the arms, checked at the resolution, 8 is best).
        return rewire_many(paths, checker.motions_are_free, deadlines, most=32 if checker.sweeps else 8)
    return [rewire(p, checker.motion_is_free, out_of_time=d) for p, d in zip(paths, deadlines)]


def polish_paths(
    checker: CollisionChecker, runs: list[PlanRun], paths: list[Array], shortcuts: Shortcuts | None,
    seeds: list[int | None],
) -> list[tuple[Array, int]]:
    """Each run's path rewired within its deadline, then shortened inside its segments by `shortcuts`
    and its corners cut (their sweeps) within what is left of it (`PlanRun.shortcut_budget`; None: none
    of either), drawn from its seed; with the collision checks each path took (a batch's shared out
    evenly). Where the robot's checks are compiled kernels, a path's steps run in one compiled call
    (`compiled_polish`, the same paths); elsewhere `rewire_paths`, then `shortcut_paths` of those with
    time left, each path of a round in one batched check where the checker batches cheaply."""
    polish = compiled_polish(checker)
    if polish is not None:
        out: list[tuple[Array, int]] = []
        for run, path, seed in zip(runs, paths, seeds):
            before = checker.checks
            budget = run.shortcut_budget(shortcuts)
            path = polish(path, run.clock.past(run.timeout_s), budget, None if budget is None else SeededUniforms(seed))
            run.clock.lap("rewire")
            out.append((path, checker.checks - before))
        return out
    before = checker.checks
    rewired = rewire_paths(checker, paths, [run.clock.past(run.timeout_s) for run in runs])
    shares = even_shares(checker.checks - before, len(paths))
    budgets = [run.rewired(shortcuts) for run in runs]
    cut = [i for i, budget in enumerate(budgets) if budget is not None]
    before = checker.checks
    shortened = shortcut_paths(checker, [rewired[i] for i in cut], [b for b in budgets if b is not None],
                               [seeds[i] for i in cut])
    out = list(zip(rewired, shares))
    for i, path, cut_share in zip(cut, shortened, even_shares(checker.checks - before, len(cut))):
        out[i] = (path, shares[i] + cut_share)
        runs[i].clock.lap("rewire")
    return out


def shortcut_paths(
    checker: CollisionChecker, paths: list[Array], budgets: list[Shortcuts], seeds: list[int | None]
) -> list[Array]:
    """Each path's partial shortcuts within its budget, drawn from its seed (`seeds[i]`; None: a random
    one), then its corner cuts (`corners`) within what is left of the budget's clock: every path's cuts
    of a round in one batched check where the checker batches cheaply; one motion at a time where it
    does not (FCL: nothing to gain). Where the robot's checks are compiled kernels, each path's rounds
    run in compiled loops instead (`compiled_shortcut`, the same paths short of the time budget). Both
    draw `SeededUniforms`, so a seed cuts a path the same way in either."""
    began = time.perf_counter()
    compiled = compiled_shortcut(checker)
    if compiled is not None:
        cut = [tidy(compiled(p, b, SeededUniforms(s)), checker.space) for p, b, s in zip(paths, budgets, seeds)]
    elif checker.cheap_batches:
        cut = shortcut_many(paths, checker.segments_are_free, checker.space, budgets,
                            [SeededUniforms(s) for s in seeds], checker.motion_grid)
    else:
        cut = [shortcut(p, checker.segment_is_free, checker.space, b, np.random.default_rng(s), checker.motion_grid)
               for p, b, s in zip(paths, budgets, seeds)]
    # a dataclass's `replace` costs some 4 µs: only for a path whose corners are cut
    return [corners(checker, p, replace(b, time_s=max(0.0, b.time_s - (time.perf_counter() - began))))
            if b.sweeps > 0 else p for p, b in zip(cut, budgets)]
