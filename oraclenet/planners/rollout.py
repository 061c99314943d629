"""The OracleNet rollout (the paper's Algorithm 1, bidirectional) as functions over injected pieces.

Two branches grow from start and goal, each aiming at the other's head. A proposal that lands in
collision, or that no free motion reaches, is *repaired*: a random step of ε from the branch's last
valid waypoint. The rollout stops when one free straight motion joins the two heads.

`rollout_many` rolls out many queries in lockstep: each step is one network call for every branch of
every query, one validity batch for all their proposals, one batch of motion checks, and one batch of
repair candidates for all the proposals that failed. `rollout` is the same for one query.

Nothing here knows a network, a robot or a scene: it is handed a policy step, batched validity and
motion checks and the c-space's wrap, so any thread can run it over its own pieces.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from oraclenet.geometry.paths import Deadline, never
from oraclenet.learning.network import PolicyStep

__all__ = [
    "Advance", "MotionsCheck", "Observer", "Rollout", "RolloutSettings", "StepsCheck", "ValidityBatch", "Wrap",
    "repair_steps", "rollout", "rollout_many",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
# Steps an `advance` call may run: its time (a few dozen µs a step) is what a deadline is checked between.
ADVANCE_STEPS = 16
ValidityBatch = Callable[[Array], Mask]  # (n, dof) -> (n,)
MotionsCheck = Callable[[Array, Array], Mask]  # rows a[i] -> b[i], ends already known valid
StepsCheck = Callable[[Array, Array], Mask]  # rows a[i] -> b[i]: b[i] valid and the motion free, a[i] known valid
Wrap = Callable[[Array], Array]  # onto the c-space's continuous axes
# (heads of the searching branches, a query's start branch then its goal branch; at most this many
# steps) -> every step's proposals (s, rows, dof) until one refuses a proposal or joins a query's two,
# and of that last step, which proposals were taken and which queries' two join; None where it does
# not apply (`oraclenet.planners.compiled`).
Advance = Callable[[Array, int], tuple[Array, Mask, Mask] | None]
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
    # Check each query's join of its two proposals (start branch's to goal branch's) in the same call as
    # the proposals: where both are taken, that is the join check of the new heads, with one call a
    # step fewer. Only worth it where a check costs little beside a call (compiled checks): where a
    # proposal fails, its join was checked for nothing.
    joins_with_steps: bool = False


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


def repair_steps(
    lasts: Array,
    rngs: Sequence[np.random.Generator],
    *,
    are_valid: ValidityBatch,
    motions_are_free: MotionsCheck,
    wrap: Wrap,
    epsilon: float,
    tries: int,
    batch: int = 1,
    out_of_time: Callable[[], bool] = lambda: False,
) -> tuple[Array, Mask]:
    """For each valid row of `lasts`, a random configuration at distance `epsilon` from it that a free
    motion reaches, drawn from that row's own generator; (configurations, found) where `found[i]` is
    False when `tries` candidates all failed, or time ran out (that row of the result is then `lasts[i]`)."""
    n, dof = lasts.shape
    out = lasts.copy()
    found = np.zeros(n, dtype=bool)
    pending = np.arange(n)
    tried = 0
    while pending.size and tried < tries and not (tried and out_of_time()):
        k = min(max(1, batch), tries - tried)
        directions = np.stack([rngs[i].normal(size=(k, dof)) for i in pending.tolist()])  # (p, k, dof)
        steps = epsilon * directions / np.linalg.norm(directions, axis=-1, keepdims=True)
        candidates = wrap((lasts[pending, None, :] + steps).reshape(-1, dof))
        ok = are_valid(candidates)
        if ok.any():
            sources = np.repeat(lasts[pending], k, axis=0)
            ok[ok] = motions_are_free(sources[ok], candidates[ok])
        ok = ok.reshape(-1, k)
        hit = ok.any(axis=1)
        first = ok.argmax(axis=1)
        out[pending[hit]] = candidates.reshape(-1, k, dof)[hit, first[hit]]
        found[pending[hit]] = True
        pending = pending[~hit]
        tried += k
    return out, found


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
) -> list[Rollout]:
    """Roll `step` out for every query (start i, goal i, both valid) until its branches meet.

    `step` must be fresh for this call, with one row per branch: 2 per query (start branch, then goal
    branch), or 1 without `bidirectional`. Query i repairs with `rngs[i]`, so its result does not
    depend on which other queries share its batch. `observe`, if given, sees every proposal (data
    aggregation collects the learner's mistakes with it). `steps_free` checks the proposals, where
    one call does (default: `are_valid`, then `motions_are_free` of the valid ones). `advance`, where
    given, runs the steps that take every proposal and join nothing in one compiled call, deciding them
    as `step` and `steps_free` would (`oraclenet.planners.compiled`; with joins checked in the steps)."""
    if steps_free is None:
        steps_free = _steps_check(are_valid, motions_are_free)
    pair_joins = settings.joins_with_steps and settings.bidirectional
    q = starts.shape[0]
    results: list[Rollout | None] = [None] * q
    direct = motions_are_free(starts, goals)
    for i in np.flatnonzero(direct):
        results[i] = Rollout(np.stack([starts[i], goals[i]]), direct=True)
    branches = 2 if settings.bidirectional else 1
    heads = np.stack([starts, goals], axis=1)[:, :branches].copy()  # (q, branches, dof)
    trees: list[list[list[Array]]] = [[[starts[i]], [goals[i]]][:branches] for i in range(q)]
    proposals = np.zeros(q, dtype=np.int64)
    repairs = np.zeros(q, dtype=np.int64)
    active = ~direct

    searching: list[_Rows] = []  # the rows of the branches still searching, while `active` stays as it is
    remaining = int(active.sum())

    def finish(i: int, path: Array | None, steps: int, timed_out: bool = False) -> None:
        nonlocal remaining
        results[i] = Rollout(path, steps, int(proposals[i]), int(repairs[i]), timed_out=timed_out)
        active[i] = False
        remaining -= 1
        searching.clear()

    flat_heads = heads.reshape(-1, heads.shape[-1])  # a view: row query * branches + branch
    ahead = advance if pair_joins and observe is None else None  # it checks joins with the steps
    took = 0.0  # the last step's time: a step that would end past the deadline does not start
    n = -1
    while n + 1 < settings.max_steps:
        n += 1
        if not remaining:
            break
        began = time.perf_counter()
        if out_of_time(took):
            for i in np.flatnonzero(active):
                finish(int(i), None, n, timed_out=True)
            break
        if not searching:
            searching.append(_Rows(active, branches))
        rows = searching[0]
        qi, bi = rows.query, rows.branch
        from_heads = flat_heads[rows.flat]
        ran = None if ahead is None else ahead(from_heads, min(ADVANCE_STEPS, settings.max_steps - n))
        if ran is not None:
            # the steps before the last it ran took every proposal and joined nothing; the last, the
            # one that stopped it, goes on below as any step does
            moves, taken, joined = ran
            for t in range(len(moves) - 1):
                for r, (query, branch) in enumerate(rows.pairs):
                    trees[query][branch].append(moves[t, r])
            proposals += len(moves) * rows.per_query
            n += len(moves) - 1
            if len(moves) > 1:
                from_heads = moves[-2]
                flat_heads[rows.flat] = from_heads
            candidates = moves[-1].copy()
            pairs_taken = taken[0::2] & taken[1::2]
        else:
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
                observe(int(qi[r]), int(bi[r]), from_heads[r].copy(), aims[r].copy(), candidates[r].copy(),
                        bool(taken[r]))
        every = bool(taken.all())
        if every:  # the usual step: every branch takes its proposal
            flat_heads[rows.flat] = candidates
            for r, (query, branch) in enumerate(rows.pairs):
                trees[query][branch].append(candidates[r])
        else:  # some were not: without repair their queries fail, with it each is replaced by a repair step
            moved = taken.copy()
            failed = np.flatnonzero(~taken)
            if not settings.repair:
                for i in np.unique(qi[failed]):
                    finish(int(i), None, n + 1)
                moved &= active[qi]
            else:
                np.add.at(repairs, qi[failed], 1)
                repaired, found = repair_steps(
                    from_heads[failed], [rngs[i] for i in qi[failed]], are_valid=are_valid,
                    motions_are_free=motions_are_free, wrap=wrap, epsilon=settings.epsilon,
                    tries=settings.repair_tries, batch=settings.repair_batch, out_of_time=out_of_time,
                )
                candidates[failed] = repaired
                moved[failed] = found  # a branch with no way out waits a step; the other may still reach it
            went = np.flatnonzero(moved)
            flat_heads[rows.flat[went]] = candidates[went]
            for r, i, b in zip(went.tolist(), qi[went].tolist(), bi[went].tolist()):
                trees[i][b].append(candidates[r])
        if not remaining:
            break
        if pair_joins:
            # the joins already checked (both proposals taken), and those of the other pairs checked now
            meeting = rows.pair_query[joined]
            if not every:
                redo = rows.pair_query[~pairs_taken]
                redo = redo[active[redo]]
                if redo.size:
                    meeting = np.concatenate([meeting, redo[motions_are_free(heads[redo, 0], heads[redo, 1])]])
                meeting = meeting[active[meeting]]
        else:
            live = np.flatnonzero(active)
            others = heads[live, 1] if branches == 2 else goals[live]
            meeting = live[motions_are_free(heads[live, 0], others)]
        for i in meeting.tolist():
            tail = trees[i][1][::-1] if branches == 2 else [goals[i]]
            finish(i, np.stack(trees[i][0] + tail), n + 1)
        took = time.perf_counter() - began
    for i in np.flatnonzero(active):
        finish(int(i), None, settings.max_steps)
    return [r for r in results if r is not None]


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
        rows = np.argwhere(np.repeat(active[:, None], branches, axis=1))
        self.query: NDArray[np.intp] = rows[:, 0]
        self.branch: NDArray[np.intp] = rows[:, 1]
        self.flat: NDArray[np.intp] = self.query * branches + self.branch
        self.other: NDArray[np.intp] = self.flat ^ 1  # the same query's other branch (with two)
        self.per_query: NDArray[np.int64] = np.bincount(self.query, minlength=len(active)).astype(np.int64)
        self.pairs: list[tuple[int, int]] = list(zip(self.query.tolist(), self.branch.tolist()))
        self.pair_query: NDArray[np.intp] = self.query[0::branches]  # each query once, in order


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
