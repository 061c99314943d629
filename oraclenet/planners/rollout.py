"""The OracleNet rollout (the paper's Algorithm 1, bidirectional) as a function over injected pieces.

Two branches grow from start and goal, each aiming at the other's head. A proposal that lands in
collision, or that no free motion reaches, is *repaired*: a random step of ε from the branch's last
valid waypoint. The rollout stops when one free straight motion joins the two heads.

Nothing here knows a network, a robot or a scene: it is handed a policy step, a validity check, a
motion check and the c-space's wrap, so any thread can run it over its own pieces.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from oraclenet.learning.network import PolicyStep

__all__ = ["MotionCheck", "Observer", "Rollout", "RolloutSettings", "ValidityCheck", "Wrap", "repair_step", "rollout"]

Array = NDArray[np.float64]
ValidityCheck = Callable[[Array], bool]
MotionCheck = Callable[[Array, Array], bool]  # for ends already known valid
Wrap = Callable[[Array], Array]  # onto the c-space's continuous axes
# Told of every proposal: (branch, its head, its target, the proposal, whether it was taken as it was).
Observer = Callable[[int, Array, Array, Array, bool], None]


@dataclass(frozen=True)
class RolloutSettings:
    max_steps: int
    epsilon: float  # the repair step
    repair_tries: int
    bidirectional: bool = True
    repair: bool = True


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


def repair_step(
    last: Array,
    *,
    is_valid: ValidityCheck,
    motion_is_free: MotionCheck,
    wrap: Wrap,
    epsilon: float,
    tries: int,
    rng: np.random.Generator,
) -> Array | None:
    """A random configuration at distance `epsilon` from the valid `last`, reached by a free motion."""
    for _ in range(tries):
        direction = rng.normal(size=last.shape)
        candidate = wrap(last + epsilon * direction / np.linalg.norm(direction))
        if is_valid(candidate) and motion_is_free(last, candidate):
            return candidate
    return None


def rollout(
    start: Array,
    goal: Array,
    *,
    step: PolicyStep,
    is_valid: ValidityCheck,
    motion_is_free: MotionCheck,
    wrap: Wrap,
    settings: RolloutSettings,
    rng: np.random.Generator,
    out_of_time: Callable[[], bool] = lambda: False,
    observe: Observer | None = None,
) -> Rollout:
    """Roll `step` out from `start` and `goal` (both valid) until the branches meet.

    `step` must be fresh for this rollout, with one row per branch (2, or 1 without `bidirectional`).
    `observe`, if given, sees every proposal (data aggregation collects the learner's mistakes with it)."""
    if motion_is_free(start, goal):
        return Rollout(np.stack([start, goal]), direct=True)
    branches = 2 if settings.bidirectional else 1
    heads = np.stack([start, goal])[:branches].copy()
    trees: list[list[Array]] = [[start], [goal]][:branches]
    proposals = repairs = 0
    for n in range(settings.max_steps):
        if out_of_time():
            return Rollout(None, n, proposals, repairs, timed_out=True)
        targets = (heads[::-1] if branches == 2 else goal[None, :]).copy()
        proposed = wrap(step(heads, targets))
        for k in range(branches):
            candidate = proposed[k]
            proposals += 1
            taken = is_valid(candidate) and motion_is_free(heads[k], candidate)
            if observe is not None:
                observe(k, heads[k].copy(), targets[k].copy(), candidate.copy(), taken)
            if not taken:
                if not settings.repair:
                    return Rollout(None, n + 1, proposals, repairs)
                repaired = repair_step(
                    heads[k], is_valid=is_valid, motion_is_free=motion_is_free, wrap=wrap,
                    epsilon=settings.epsilon, tries=settings.repair_tries, rng=rng,
                )
                repairs += 1
                if repaired is None:
                    continue  # this branch waits a step; the other may still reach it
                candidate = repaired
            heads[k] = candidate
            trees[k].append(candidate.copy())
        other = heads[1] if branches == 2 else goal
        if motion_is_free(heads[0], other):
            tail = trees[1][::-1] if branches == 2 else [goal]
            return Rollout(np.stack(trees[0] + tail), n + 1, proposals, repairs)
    return Rollout(None, settings.max_steps, proposals, repairs)
