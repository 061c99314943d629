"""A URDF arm's straight joint-space motions through the compiled sphere stage
(`oraclenet.robots.sphere_stage`), in one call with the FCL tests of what it leaves.

Each motion's configurations are tested at its resolution, the middle first, until one certainly
collides; a configuration the spheres cannot decide has its shapes' world frames and its FCL tests
(`tests_of`) listed as it is found, from the placement its verdict made. Listing them in a second call
(`exact_tests`) placed each such configuration again: a 7-DOF plan made 43 of those calls, at about
24 µs each for 6 or 7 configurations.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.geometry.chains import bisection_order
from oraclenet.geometry.space import TWO_PI, shortest_turn
from oraclenet.robots.sphere_stage import CERTAIN, CLEAR, UNKNOWN, config_verdict, most_tests, tests_of, verdict_buffers

__all__ = ["MotionStage", "motion_stage"]

Array = NDArray[np.float64]
Flags = NDArray[np.bool_]
Index = NDArray[np.intp]
Arm = tuple[Any, ...]  # `SerialArmModel.stage_arrays`
# verdicts; the configurations left undecided (k, dof), their motion, their shapes' world frames
# (k, shapes, 4, 4); and their FCL tests (configuration row, shape, other: `tests_of`)
MotionStage = tuple[NDArray[np.int8], Array, Index, Array, Index, Index, Index]


@njit(cache=True, nogil=True)
def _room(rows: Any, need: int) -> Any:
    """`rows` (of any shape), or a copy with room for `need` rows (twice as many, at least)."""
    if need <= rows.shape[0]:
        return rows
    grown = np.empty((max(need, 2 * rows.shape[0]),) + rows.shape[1:], dtype=rows.dtype)
    grown[: rows.shape[0]] = rows
    return grown


@njit(cache=True, nogil=True)
def motion_stage(
    starts: Array, ends: Array, resolution: float, lo: Array, hi: Array, continuous: Flags, arm: Arm, check: int,
) -> MotionStage:
    """The verdicts of the straight motions starts[i] → ends[i] over the configurations
    `ConfigurationSpace.interpolate` puts along them at `resolution`: `CERTAIN` at the first that
    leaves the bounds or certainly collides, else `UNKNOWN` where some configuration is, else `CLEAR`;
    with those configurations, their motion, shape frames and FCL tests (`MotionStage`; none of a
    motion found `CERTAIN`). `check` says which ends are checked too, and first (each as it is, not
    wrapped, as `CollisionChecker.is_valid` takes it): none (0: both known valid), the end (1: a
    planner's step), or the end and the start (2: a segment); then the rest in breadth-first bisection
    order (`oraclenet.geometry.chains.bisection_order`)."""
    n, dof = starts.shape
    frames, motion, placed, centres, balls, bounds = verdict_buffers(arm, dof)
    shapes = placed.shape[0]
    per = most_tests(arm)
    delta = np.empty((n, dof))
    steps = np.ones(n, dtype=np.int64)
    out = np.zeros(n, dtype=np.int8)
    for m in range(n):
        for e in range(check):  # an end out of bounds (or NaN) blocks its motion before any arithmetic
            for d in range(dof):
                v = ends[m, d] if e == 0 else starts[m, d]
                if not (lo[d] <= v <= hi[d]):
                    out[m] = CERTAIN
        if out[m] == CERTAIN:
            continue
        total = 0.0
        for d in range(dof):
            dd = ends[m, d] - starts[m, d]
            if continuous[d]:
                dd = shortest_turn(dd)
            delta[m, d] = dd
            total += dd * dd
        steps[m] = max(1, math.ceil(math.sqrt(total) / resolution))
    unknown = np.empty((max(1, int(np.sum(steps - 1)) + check * n), dof))
    owner = np.empty(unknown.shape[0], dtype=np.intp)
    held = np.empty((4, shapes, 4, 4))  # grown as configurations are left undecided
    cfg, one, other = np.empty(4 * per, dtype=np.intp), np.empty(4 * per, dtype=np.intp), \
        np.empty(4 * per, dtype=np.intp)
    wlo, whi = np.empty((shapes, 3)), np.empty((shapes, 3))
    found = tests = 0
    q = np.empty(dof)
    for m in range(n):
        if out[m] == CERTAIN:
            continue
        first, first_test = found, tests
        order = bisection_order(steps[m])
        verdict = CLEAR
        for phase in range(2):  # the ends asked for, then the rest, the middle first
            for k in range(check if phase == 0 else len(order)):
                if phase == 0:
                    for d in range(dof):
                        q[d] = ends[m, d] if k == 0 else starts[m, d]
                    status = config_verdict(q, arm, frames, motion, placed, centres, balls, bounds)
                else:
                    i = order[k]
                    t = i / steps[m]
                    inside = True
                    for d in range(dof):
                        v = starts[m, d] + t * delta[m, d]
                        if continuous[d]:
                            v = lo[d] + (v - lo[d]) % TWO_PI
                        inside = inside and lo[d] <= v <= hi[d]
                        q[d] = v
                    status = CERTAIN if not inside else config_verdict(
                        q, arm, frames, motion, placed, centres, balls, bounds)
                if status == CERTAIN:
                    verdict = CERTAIN
                    break
                if status == UNKNOWN:
                    verdict = UNKNOWN
                    unknown[found] = q
                    owner[found] = m
                    held = _room(held, found + 1)
                    held[found] = placed
                    cfg, one, other = _room(cfg, tests + per), _room(one, tests + per), _room(other, tests + per)
                    tests = tests_of(found, placed, arm, centres, wlo, whi, cfg, one, other, tests)
                    found += 1
            if verdict == CERTAIN:
                break
        if verdict == CERTAIN:
            found, tests = first, first_test  # its configurations need no exact check
        out[m] = verdict
    return (out, unknown[:found].copy(), owner[:found].copy(), held[:found].copy(), cfg[:tests].copy(),
            one[:tests].copy(), other[:tests].copy())
