"""The OracleNet rollout (the paper's Algorithm 1, bidirectional) as functions over injected pieces.

Two branches grow from start and goal, each aiming at the other's head. A proposal that lands in
collision, or that no free motion reaches, is *repaired*: a random step of ε from the branch's last
valid waypoint. The rollout stops when one free straight motion joins the two heads.

`rollout_many` rolls out many queries in lockstep: each step is one network call for every branch of
every query, one validity batch for all their proposals, one batch of motion checks, and one batch of
repair candidates for all the proposals that failed. `rollout` is the same for one query. Where the
robot's checks are compiled kernels, an `Advance` (`oraclenet.planners.compiled`) runs whole steps of a
few queries, repairs and joins included, in one call, deciding them as these calls would.

Nothing here knows a network, a robot or a scene: it is handed a policy step, batched validity and
motion checks and the c-space's wrap, so any thread can run it over its own pieces.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from oraclenet.geometry.paths import Deadline, never
from oraclenet.learning.network import PolicyStep
from oraclenet.planners.repair import (
    REPAIR_CHUNK,
    MotionsCheck,
    RepairDraws,
    StepsCheck,
    ValidityBatch,
    Wrap,
    repair_steps,
    seeded_generators,
)

__all__ = [
    "ADVANCE_STEPS", "REPAIR_CHUNK", "Advance", "AdvanceRun", "MotionsCheck", "Observer", "RepairDraws", "Rollout",
    "RolloutSettings", "StepsCheck", "ValidityBatch", "Wrap", "repair_steps", "rollout", "rollout_many",
    "seeded_generators",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Index = NDArray[np.intp]
# Steps an `advance` call may run: its time (10-40 µs a step, about 2 ms at most on the planar arms) is
# what a deadline is checked between. Each call costs some 50 µs of Python around it, so fewer, longer
# calls plan faster, the same plans (`benchmarks/advance_steps.md`: 64 against 16, difficult3's median
# plan 9-15% down, simple1's and arm4's 2-7%, arm6's 1-5%; batches as they were).
ADVANCE_STEPS = 64
# Told of every proposal: (query, branch, its head, its target, the proposal, whether it was taken as it was).
Observer = Callable[[int, int, Array, Array, Array, bool], None]


@dataclass(frozen=True)
class RolloutSettings:
    max_steps: int
    epsilon: float  # the repair step
    repair_tries: int
    bidirectional: bool = True
    repair: bool = True
    # Repair candidates drawn and checked together per failed proposal: more than one only pays where
    # a batch check costs about one check (numpy), else the first free candidate ends the search sooner.
    repair_batch: int = 1
    # Check each query's join of its two proposals (start branch's to goal branch's; one way, of its
    # proposal to its goal) in the same call as the proposals: where both are taken, that is the join
    # check of the new heads, with one call a step fewer. Only worth it where a check costs little
    # beside a call (compiled checks): where a proposal fails, its join was checked for nothing.
    joins_with_steps: bool = False
    # A query refused more proposals than this gives up, unconnected (None: never), unless it joins on
    # that very step; its refusals count as repairs. For extras (a plan's other routes): one that wanders
    # from repair to repair seldom ends the shortest, and its repairs are waypoints in obstacles all the same.
    max_repairs: int | None = None


@dataclass(frozen=True)
class Rollout:
    """`path` joins start and goal (None: it did not). `direct`: one free straight motion joined them and
    the network never stepped. `proposals` counts branch proposals, `repairs` those replaced by a repair."""

    path: Array | None
    steps: int = 0
    proposals: int = 0
    repairs: int = 0
    direct: bool = False
    timed_out: bool = False


@dataclass(frozen=True)
class AdvanceRun:
    """What an `Advance` call ran: `steps` whole steps (each the network's proposals, every refused one
    repaired, and the joins), with the heads after each (`moves`, (steps, rows, dof)), which rows moved
    at each (`moved`: taken, or a repair found) and which were refused (`repaired`), and which queries' two
    branches joined at the last (`joined`, (rows // 2,)). It stops at a join, after `most` steps, or
    before a step it cannot run as the rollout would: a refused proposal with repair off, or with too
    few repair steps drawn (`short`: which queries need more; then the caller may draw and call again).
    Its checks are counted on the checker as the rollout's own calls would count them."""

    steps: int
    moves: Array
    moved: Mask
    repaired: Mask
    joined: Mask
    short: Mask

    def searching(self) -> AdvanceRun:
        """A one-way call's run with only its searching rows (each pair's first: the second is its goal)."""
        return AdvanceRun(self.steps, self.moves[:, 0::2], self.moved[:, 0::2], self.repaired[:, 0::2], self.joined,
                          self.short)


# (heads of the searching branches, a query's start branch then its goal branch; each pair's query;
# at most this many steps; the queries' repair draws; repair tries per refused proposal, 0 for no
# repair; one way: each pair's second row is its query's goal, which stays; join first: each pair's
# join checked before any step, and where one joins, no step run) -> what it ran, or None where it
# does not apply (`oraclenet.planners.compiled`).
Advance = Callable[[Array, Index, int, RepairDraws, int, bool, bool], AdvanceRun | None]


def rollout_many(
    starts: Array,
    goals: Array,
    *,
    step: PolicyStep,
    are_valid: ValidityBatch,
    motions_are_free: MotionsCheck,
    wrap: Wrap,
    settings: RolloutSettings,
    rngs: Sequence[np.random.Generator],
    out_of_time: Deadline = never,
    observe: Observer | None = None,
    steps_free: StepsCheck | None = None,
    advance: Advance | None = None,
    bounds: Sequence[int] | None = None,
) -> list[Rollout]:
    """Roll `step` out for every query (start i, goal i, both valid) until its branches meet, within
    `settings.max_steps`, or query i within `bounds[i]` (at least 1), each as if rolled out alone with it.

    `step` must be fresh for this call, with one row per branch: 2 per query (start branch, then goal
    branch), or 1 without `bidirectional`. Query i repairs with `rngs[i]` (`RepairDraws`), so its
    result does not depend on which other queries share its batch. `observe`, if given, sees every
    proposal (data aggregation collects the learner's mistakes with it). `steps_free` checks the
    proposals, where one call does (default: `are_valid`, then `motions_are_free` of the valid ones).
    `advance`, where given, runs whole steps, repairs and joins included, in one compiled call,
    deciding them as `step`, the checks and `repair_steps` would (`oraclenet.planners.compiled`;
    with joins checked in the steps)."""
    if steps_free is None:
        steps_free = _steps_check(are_valid, motions_are_free)
    pair_joins = settings.joins_with_steps and settings.bidirectional
    q, dof = starts.shape
    results: list[Rollout | None] = [None] * q
    # it checks joins with the steps; one way, it is handed each branch's goal beside it
    ahead = advance if settings.joins_with_steps and observe is None else None
    # The direct motions (start to goal) are checked first; by the advance's first call where there is
    # one (`join_first`), which saves a plan a call through the checker's Python (some 8 µs on arm6).
    unchecked = ahead is not None
    remaining = q
    branches = 2 if settings.bidirectional else 1
    heads = np.empty((q, branches, dof))  # (q, branches, dof)
    heads[:, 0] = starts
    if branches == 2:
        heads[:, 1] = goals
    # each branch's waypoints, in runs of rows ((k, dof) arrays), from its root
    trees: list[list[list[Array]]] = [[[starts[i : i + 1]], [goals[i : i + 1]]][:branches] for i in range(q)]
    proposals = np.zeros(q, dtype=np.int64)
    repairs = np.zeros(q, dtype=np.int64)
    active = np.ones(q, dtype=bool)
    draws = RepairDraws(rngs, dof, settings.epsilon)

    searching: list[_Rows] = []  # the rows of the branches still searching, while `active` stays as it is

    def finish(i: int, path: Array | None, steps: int, timed_out: bool = False) -> None:
        nonlocal remaining
        results[i] = Rollout(path, steps, int(proposals[i]), int(repairs[i]), timed_out=timed_out)
        active[i] = False
        remaining -= 1
        searching.clear()

    def joined_directly(queries: Index) -> None:
        nonlocal remaining
        for i in queries.tolist():
            results[i] = Rollout(np.stack([starts[i], goals[i]]), direct=True)
            active[i] = False
            remaining -= 1
        searching.clear()

    if not unchecked:
        joined_directly(np.flatnonzero(motions_are_free(starts, goals)))
    flat_heads = heads.reshape(-1, dof)  # a view: row query * branches + branch
    one_way = branches == 1
    tries = settings.repair_tries if settings.repair else 0
    took = 0.0  # the last step's time: a step that would end past the deadline does not start
    n = 0  # steps run
    bound = None if bounds is None else np.clip(bounds, 1, settings.max_steps)  # None: max_steps for all
    while n < settings.max_steps and remaining:
        began = time.perf_counter()
        if out_of_time(took):
            for i in np.flatnonzero(active).tolist():
                finish(i, None, n, timed_out=True)
            break
        if not searching:
            searching.append(_Rows.of(active, branches))
        rows = searching[0]
        from_heads = flat_heads[rows.flat]
        run = None
        if ahead is not None:
            most = min(ADVANCE_STEPS, (settings.max_steps if bound is None else int(bound[rows.pair_query].min())) - n)
            if settings.max_repairs is not None:
                # none may pass the cap before the call's last step, after which the cap ends it as the
                # numpy steps would (a step repairs at most a refusal a branch)
                most = max(1, min(most, int(settings.max_repairs - repairs[rows.pair_query].max()) // branches + 1))
            paired = from_heads
            if one_way:
                paired = np.empty((2 * len(from_heads), dof))
                paired[0::2], paired[1::2] = from_heads, goals[rows.query]
            draws.read_ahead(rows.pair_query)
            run = ahead(paired, rows.pair_query, most, draws, tries, one_way, unchecked)
            if unchecked:
                unchecked = False
                if run is None:  # the advance does not take these rows: the direct motions apart
                    joined_directly(rows.pair_query[motions_are_free(starts[rows.pair_query], goals[rows.pair_query])])
                    continue
                if not run.steps and run.joined.any():
                    joined_directly(rows.pair_query[run.joined])
                    continue
            if run is not None and run.short.any():
                # a query's first repair: its generator draws now, and the advance runs the step after
                # all, now if it ran none, else on the next call (which would otherwise stop short again)
                draws.read_ahead(rows.pair_query[run.short], every=True)
                if not run.steps:
                    run = ahead(paired, rows.pair_query, most, draws, tries, one_way, False)
            if run is not None and one_way:
                run = run.searching()
        if run is not None and run.steps:
            every = bool(run.moved.all())  # the usual run: every branch moved at every step
            for r, (query, branch) in enumerate(rows.pairs):
                trees[query][branch].append(run.moves[:, r] if every else run.moves[run.moved[:, r], r])
            flat_heads[rows.flat] = run.moves[-1]
            proposals += run.steps * rows.per_query
            if run.repaired.any():
                np.add.at(repairs, rows.query, run.repaired.sum(axis=0))
            n += run.steps
            meeting = rows.pair_query[run.joined]
        else:
            meeting = _step(
                rows, from_heads, flat_heads, heads, goals, trees, proposals, repairs, active, draws, n, finish,
                step=step, motions_are_free=motions_are_free, wrap=wrap, settings=settings,
                out_of_time=out_of_time, observe=observe, steps_free=steps_free, pair_joins=pair_joins,
            )
            n += 1
        for i in meeting.tolist():
            tail = [part[::-1] for part in trees[i][1][::-1]] if branches == 2 else [goals[i : i + 1]]
            finish(i, np.concatenate(trees[i][0] + tail), n)
        if settings.max_repairs is not None:
            for i in np.flatnonzero(active & (repairs > settings.max_repairs)).tolist():
                finish(i, None, n)
        if bound is not None:
            for i in np.flatnonzero(active & (bound <= n)).tolist():
                finish(i, None, n)
        took = time.perf_counter() - began
    if remaining:
        for i in np.flatnonzero(active).tolist():
            finish(i, None, settings.max_steps)
    return [r for r in results if r is not None]


def _step(
    rows: _Rows, from_heads: Array, flat_heads: Array, heads: Array, goals: Array, trees: list[list[list[Array]]],
    proposals: NDArray[np.int64], repairs: NDArray[np.int64], active: Mask, draws: RepairDraws, n: int,
    finish: Callable[[int, Array | None, int], None], *, step: PolicyStep, motions_are_free: MotionsCheck,
    wrap: Wrap, settings: RolloutSettings, out_of_time: Deadline,
    observe: Observer | None, steps_free: StepsCheck, pair_joins: bool,
) -> Index:
    """Step `n` of `rollout_many` in numpy calls: one network call for the searching branches, their
    checks, the repairs of the refused (or, without repair, the end of their queries); the queries
    whose two branches then join."""
    qi, bi = rows.query, rows.branch
    branches = heads.shape[1]
    # each branch aims at the other's head (row ^ 1: the same query's other branch), or the goal
    aims = flat_heads[rows.other] if branches == 2 else goals[qi]
    candidates = wrap(step(from_heads, aims, rows.flat))  # only branches still searching
    if pair_joins:  # rows come in pairs, a query's start branch then its goal branch
        both = steps_free(np.concatenate([from_heads, candidates[0::2]]),
                          np.concatenate([candidates, candidates[1::2]]))
        taken, joined = both[: len(candidates)], both[len(candidates) :]
        pairs_taken = taken[0::2] & taken[1::2]
        joined &= pairs_taken  # a pair's join counts only where both proposals were taken
    else:
        taken = steps_free(from_heads, candidates)
    proposals += rows.per_query
    if observe is not None:
        for r in range(len(qi)):
            observe(int(qi[r]), int(bi[r]), from_heads[r].copy(), aims[r].copy(), candidates[r].copy(), bool(taken[r]))
    every = bool(taken.all())
    if every:  # the usual step: every branch takes its proposal
        flat_heads[rows.flat] = candidates
        for r, (query, branch) in enumerate(rows.pairs):
            trees[query][branch].append(candidates[r : r + 1])
    else:  # some were not: without repair their queries fail, with it each is replaced by a repair step
        moved = taken.copy()
        failed = np.flatnonzero(~taken)
        if not settings.repair:
            for i in np.unique(qi[failed]).tolist():
                finish(i, None, n + 1)
            moved &= active[qi]
        else:
            np.add.at(repairs, qi[failed], 1)
            repaired, found = repair_steps(
                from_heads[failed], draws, qi[failed].tolist(), steps_free=steps_free, wrap=wrap,
                tries=settings.repair_tries,
                batch=settings.repair_batch, out_of_time=out_of_time,
            )
            candidates[failed] = repaired
            moved[failed] = found  # a branch with no way out waits a step; the other may still reach it
        went = np.flatnonzero(moved)
        flat_heads[rows.flat[went]] = candidates[went]
        for r, i, b in zip(went.tolist(), qi[went].tolist(), bi[went].tolist()):
            trees[i][b].append(candidates[r : r + 1])
    if not active.any():
        return np.zeros(0, dtype=np.intp)
    if pair_joins:
        # the joins already checked (both proposals taken), and those of the other pairs checked now
        meeting: Index = rows.pair_query[joined]
        if not every:
            redo = rows.pair_query[~pairs_taken]
            redo = redo[active[redo]]
            if redo.size:
                meeting = np.concatenate([meeting, redo[motions_are_free(heads[redo, 0], heads[redo, 1])]])
            meeting = meeting[active[meeting]]
        return meeting
    live = np.flatnonzero(active)
    others = heads[live, 1] if branches == 2 else goals[live]
    return live[motions_are_free(heads[live, 0], others)]


def _steps_check(are_valid: ValidityBatch, motions_are_free: MotionsCheck) -> StepsCheck:
    def steps_free(a: Array, b: Array) -> Mask:
        ok = are_valid(b)
        if ok.any():
            ok[ok] = motions_are_free(a[ok], b[ok])
        return ok

    return steps_free


class _Rows:
    """The (query, branch) rows of the branches still searching, in order, and what each step needs of them."""

    def __init__(self, active: Mask, branches: int) -> None:
        live = np.flatnonzero(active)
        self.query: NDArray[np.intp] = live.repeat(branches)
        self.branch: NDArray[np.intp] = np.zeros(len(self.query), dtype=np.intp)
        if branches == 2:
            self.branch[1::2] = 1  # a query's start branch, then its goal branch
        self.flat: NDArray[np.intp] = self.query * branches + self.branch
        self.other: NDArray[np.intp] = self.flat ^ 1  # the same query's other branch (with two)
        self.per_query: NDArray[np.int64] = np.zeros(len(active), dtype=np.int64)
        self.per_query[live] = branches
        self.pairs: list[tuple[int, int]] = list(zip(self.query.tolist(), self.branch.tolist()))
        self.pair_query: NDArray[np.intp] = live  # each query once, in order

    @staticmethod
    def of(active: Mask, branches: int) -> _Rows:
        """`_Rows(active, branches)`; while every query still searches (a plan's first step, and most
        of a single query's), the same rows each time, which nothing writes: building them is a dozen
        numpy calls."""
        if active.all():
            return _all_rows(len(active), branches)
        return _Rows(active, branches)


@lru_cache(maxsize=64)
def _all_rows(queries: int, branches: int) -> _Rows:
    # Not marked read-only, though shared: numba types a read-only array apart, so the compiled advance
    # would compile again, inside the first plan, for the rows it is handed.
    return _Rows(np.ones(queries, dtype=bool), branches)


def rollout(
    start: Array,
    goal: Array,
    *,
    step: PolicyStep,
    are_valid: ValidityBatch,
    motions_are_free: MotionsCheck,
    wrap: Wrap,
    settings: RolloutSettings,
    rng: np.random.Generator,
    out_of_time: Deadline = never,
    observe: Observer | None = None,
    steps_free: StepsCheck | None = None,
) -> Rollout:
    """`rollout_many` of the one query start → goal."""
    return rollout_many(
        start[None, :], goal[None, :], step=step, are_valid=are_valid, motions_are_free=motions_are_free,
        wrap=wrap, settings=settings, rngs=[rng], out_of_time=out_of_time, observe=observe, steps_free=steps_free,
    )[0]
