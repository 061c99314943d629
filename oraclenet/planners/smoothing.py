"""Rewiring and the shortcuts in compiled loops, where the robot's checks are compiled kernels.

**Rewire.** `compiled_rewire` is `oraclenet.geometry.paths.rewire_many`'s exhaustive pass on one path
(from each kept node, the farthest node it reaches directly), each motion checked as it comes, in one
compiled loop of at most `REWIRE_CHECKS` checks a call, between which the deadline is looked at.

**Shortcuts.** `compiled_shortcut` is `oraclenet.geometry.paths.shortcut_many`'s rounds on one path: the
same draws (`oraclenet.geometry.draws`, drawn at once: nothing else draws from them), the same cuts
(`oraclenet.geometry.cuts`), and of each round's free cuts the one that saves the most. It checks a
round's cuts from the largest saving down and stops at the first free one, which is the cut the
batched round takes, so the path is the same and most rounds check one cut, not eight.

**Corner cuts.** `oraclenet.planners.tightening.compiled_tighten` is `oraclenet.geometry.corners.tighten`'s
sweeps on one path, in compiled loops.

**Polish.** `compiled_polish` is the three and `tidy` of one path, one after the other in one compiled
loop (the same path, the same checks): what a plan's path gets, in one call where the steps made a
dozen small ones.

All call the robot's own check kernels (`oraclenet.planners.compiled.robot_kernel_args`), so a rewired
or shortened path is the path the checker's calls would give.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.geometry.capsules import capsule_kernel
from oraclenet.geometry.chains import chain_motion_hit_at
from oraclenet.geometry.corners import CORNER_ROOM
from oraclenet.geometry.cuts import cut_candidates_kernel, piece_checked
from oraclenet.geometry.draws import SeededUniforms, Uniforms
from oraclenet.geometry.paths import ROUND_CUTS, Deadline, Shortcuts, tidy
from oraclenet.geometry.space import path_length_kernel
from oraclenet.planners.compiled import motion_free_kernel
from oraclenet.planners.tightening import (
    built_once,
    path_kernel_args,
    segment_free_kernel,
    tidied_kernel,
    tighten_kernel,
)

__all__ = ["POLISH_CHECKS", "REWIRE_CHECKS", "Polish", "compiled_polish", "compiled_rewire", "compiled_shortcut"]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Rewire = Callable[[Array, Deadline], Array]  # (path, out of time?) -> the path rewired
Shortcut = Callable[[Array, Shortcuts, Uniforms], Array]  # (path, budget, its draws) -> shorter
# (path, out of time?, the shortcuts' budget and draws, None for none) -> rewired, shortened and tidied
Polish = Callable[[Array, Deadline, Shortcuts | None, Uniforms | None], Array]
# Motions a `compiled_rewire` call checks at most before the deadline is looked at again (a few dozen µs).
REWIRE_CHECKS = 64
# A `compiled_polish` call's: rewiring and the shortcuts together take some 40-80 checks of a planar
# arm's path (arm6: 38 and 23), so at 64 two plans in five made a second call for the last few, its
# dispatch and Python (some 8 µs) for nothing. At 128 a call still ends within about a millisecond.
POLISH_CHECKS = 128


def compiled_rewire(checker: CollisionChecker) -> Rewire | None:
    """`rewire_many` of one path over `checker`'s motion check in compiled loops, or None where that
    check is not a compiled kernel (FCL, nothing to hit). Built once a checker."""
    made: Rewire | None = built_once(checker, "rewire", _compiled_rewire)
    return made


def _compiled_rewire(checker: CollisionChecker) -> Rewire | None:
    fixed = path_kernel_args(checker)
    if fixed is None:
        return None

    def rewire(path: Array, out_of_time: Deadline) -> Array:
        n = len(path)
        if n <= 2:
            return path.copy()
        path = np.ascontiguousarray(path, dtype=np.float64)
        kept = np.zeros(n, dtype=np.int64)
        state = np.array([1, n - 1, 0], dtype=np.int64)  # kept nodes, next candidate, checks made
        took = 0.0
        while True:
            if out_of_time(2 * took):  # keep the rest of the path as it was (still valid)
                last = int(kept[state[0] - 1])
                partly: Array = path[np.concatenate([kept[: state[0]], np.arange(last + 1, n)])]
                return partly
            began = time.perf_counter()
            before = int(state[2])
            done = _rewire(path, kept, state, REWIRE_CHECKS, *fixed)
            checker.checks += int(state[2]) - before
            took = time.perf_counter() - began
            if done:
                return path[kept[: state[0]]]

    return rewire


def compiled_shortcut(checker: CollisionChecker) -> Shortcut | None:
    """`shortcut_many` of one path over `checker`'s segment check in compiled loops (the same path, short
    of the time budget), or None where that check is not a compiled kernel (FCL, nothing to hit). The
    result is not tidied (`oraclenet.geometry.paths.tidy`). Built once a checker."""
    made: Shortcut | None = built_once(checker, "shortcut", _compiled_shortcut)
    return made


def _compiled_shortcut(checker: CollisionChecker) -> Shortcut | None:
    fixed = path_kernel_args(checker)
    if fixed is None:
        return None
    # A compiled function's first call in a process loads it from numba's cache (some milliseconds):
    # the draws' here, with the loop built, not in the first plan whose path has a corner to cut.
    SeededUniforms(0).random((1, 1))

    def shortcut(path: Array, budget: Shortcuts, rng: Uniforms) -> Array:
        n, dof = path.shape
        if n < 3 or budget.attempts <= 0:
            return path.copy()
        deadline = time.perf_counter() + budget.time_s
        draws = rng.random((budget.attempts, 4))  # what the rounds would draw, in the order they draw it
        buffer = np.empty((n + budget.attempts, dof))  # a cut adds a point at most
        buffer[:n] = path
        state = np.array([n, 0, 0, 1, 0], dtype=np.int64)  # points, tries, misses, next round's cuts, checks
        took = 0.0
        while True:
            began = time.perf_counter()
            if began + 2 * took > deadline:  # a call that would end past the budget does not start
                break
            before = int(state[4])
            done = _shortcut(buffer, state, draws, budget.patience, REWIRE_CHECKS, *fixed)
            checker.checks += int(state[4]) - before
            took = time.perf_counter() - began
            if done:
                break
        out: Array = buffer[: state[0]].copy()
        return out

    return shortcut


@njit(cache=True, nogil=True)
def _rewire(
    path: Array, kept: NDArray[np.int64], state: NDArray[np.int64], checks: int,
    lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """Go on with the exhaustive pass from `state` (kept nodes so far, the kept node's next candidate,
    checks made), at most `checks` motion checks; whether the path's end was reached."""
    n, dof = path.shape
    delta = np.empty(dof)
    q = np.empty(dof)
    used = 0
    while True:
        k = kept[state[0] - 1]
        if k == n - 1:
            return True
        j = state[1]
        hint = -1.0  # where the last candidate from k was blocked: the next one usually is there too
        while j >= k + 2:  # farthest first; the successor is reached anyway
            if used >= checks:
                state[1] = j
                return False
            used += 1
            state[2] += 1
            if arm:
                at = chain_motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y,
                                         lengths, half_widths, capsule, path[k], path[j], resolution, lo, hi,
                                         continuous, delta, q, hint)
                blocked = at >= 0.0
                if blocked:
                    hint = at
            else:
                blocked = capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, path[k, 0], path[k, 1],
                                         path[j, 0], path[j, 1], radius)
            if not blocked:
                break
            j -= 1
        kept[state[0]] = j if j >= k + 2 else k + 1
        state[0] += 1
        state[1] = n - 1


@njit(cache=True, nogil=True)
def _shortcut(
    path: Array, state: NDArray[np.int64], draws: Array, patience: int, checks: int,
    lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """Go on with the rounds from `state` (points of `path` in use, tries, misses in a row, the next
    round's cuts, segment checks made), until the budget ends (whether it did) or `checks` checks."""
    dof = path.shape[1]
    attempts = len(draws)
    grid = resolution if arm else 0.0  # the planar arms check motions at the resolution; the point sweeps
    a = np.empty((1, dof))
    b = np.empty((1, dof))
    hit = np.empty(1, dtype=np.bool_)
    used = 0
    while True:
        n = state[0]
        if state[1] >= attempts or state[2] >= patience or n < 3:
            return True
        if used >= checks:
            return False
        k = min(state[3], attempts - state[1])
        state[3] = min(2 * state[3], ROUND_CUTS)
        first = state[1]
        state[1] += k
        ii, jj, ps, qs, saving, steps = cut_candidates_kernel(path[:n], draws[first : first + k], lo, continuous, grid)
        m = len(ii)
        checked = np.zeros(m, dtype=np.bool_)
        best = -1
        for _ in range(m):  # the largest saving first (the first of equals): the cut a batched round takes
            c = -1
            for t in range(m):
                if not checked[t] and (c < 0 or saving[t] > saving[c]):
                    c = t
            checked[c] = True
            free = True
            for segment, (p, q) in enumerate(((ps[c], qs[c]), (path[ii[c]], ps[c]), (qs[c], path[jj[c] + 1]))):
                if segment > 0 and piece_checked(p, q, steps[(segment - 1) * m + c], grid, continuous):
                    continue  # a piece of a checked motion, at its own steps (`oraclenet.geometry.cuts`)
                used += 1
                state[4] += 1
                # After the cut itself, every end is known valid (a path's nodes are, and the cut's two
                # were just checked): the other two segments are their motions alone. Snapped to its
                # segments' checked steps (`grid`), the cut's own ends are known valid too.
                if not (segment_free_kernel(p, q, a, b, hit, lo, hi, continuous, vertices, normals, extents, box_lo,
                                            box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule, arm,
                                            resolution)
                        if segment == 0 and grid <= 0.0 else
                        motion_free_kernel(p, q, a, b, hit, lo, hi, continuous, vertices, normals, extents, box_lo,
                                           box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule, arm,
                                           resolution)):
                    free = False
                    break
            if free:
                best = c
                break
        if best < 0:
            state[2] += k
            continue
        i, j = ii[best], jj[best]
        tail = path[j + 1 : n].copy()  # path[: i + 1], p, q, path[j + 1 :]
        path[i + 1] = ps[best]
        path[i + 2] = qs[best]
        path[i + 3 : i + 3 + len(tail)] = tail
        state[0] = i + 3 + len(tail)
        state[2] = 0


def compiled_polish(checker: CollisionChecker) -> Polish | None:
    """`compiled_rewire`, then `compiled_shortcut` and `tidy`, then the corner cuts (`compiled_tighten`), of
    one path in one compiled loop (the same path: the same kept nodes, the same cuts), or None where the
    checker's motion check is not a compiled kernel. A plan's path costs one compiled call, not the dozen
    small calls the steps make one by one (some 0.1 ms of a 2D plan of 0.4). Built once a checker."""
    made: Polish | None = built_once(checker, "polish", _compiled_polish)
    return made


def _compiled_polish(checker: CollisionChecker) -> Polish | None:
    fixed = path_kernel_args(checker)
    if fixed is None:
        return None
    no_draws = np.zeros((0, 4))

    def polish(path: Array, out_of_time: Deadline, budget: Shortcuts | None, rng: Uniforms | None) -> Array:
        n, dof = path.shape
        cut = budget is not None and rng is not None  # None: rewiring alone, as where no time is left
        live = budget is not None and budget.time_s > 0
        attempts = budget.attempts if live and budget is not None and budget.attempts > 0 else 0
        sweeps = budget.sweeps if live and budget is not None and budget.sweeps > 0 else 0
        draws = rng.random((attempts, 4)) if attempts and rng is not None else no_draws
        patience = budget.patience if budget is not None else 0
        path = np.ascontiguousarray(path, dtype=np.float64)
        kept = np.zeros(max(n, 1), dtype=np.int64)
        # the rewired path; then each shortcut adds a point at most, and the corner cuts CORNER_ROOM at most
        buffer = np.empty((n + attempts + (CORNER_ROOM if sweeps else 0), dof))
        settled = np.zeros(len(buffer), dtype=np.bool_)  # the corner cuts' (`tighten_kernel`)
        # phase (0 rewiring, 1 shortcuts, 2 corner cuts, 3 done), kept nodes, next candidate, checks made;
        # the shortcuts' state (`_shortcut`): points, tries, misses in a row, next round's cuts, checks
        # made; and the corner cuts' (`tighten_kernel`), their length at their sweep's start apart
        state = np.array([0, 1, n - 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0], dtype=np.int64)
        began = np.zeros(1)
        took, cut_until = 0.0, math.inf
        while True:
            start = time.perf_counter()
            if out_of_time(2 * took) or (state[0] in (1, 2) and start + 2 * took > cut_until):
                break
            before = int(state[3] + state[8] + state[13])
            _polish(path, kept, buffer, settled, state, began, draws, patience, sweeps, cut, POLISH_CHECKS, *fixed)
            checker.checks += int(state[3] + state[8] + state[13]) - before
            took = time.perf_counter() - start
            if state[0] == 3:
                break
            if state[0] >= 1 and cut_until == math.inf and budget is not None:
                cut_until = start + budget.time_s  # the shortcuts' own budget, from about when they began
        if state[0] == 0:  # out of time while rewiring: the rest of the path as it was (still valid)
            last = int(kept[state[1] - 1])
            partly: Array = path[np.concatenate([kept[: state[1]], np.arange(last + 1, n)])]
            return partly
        out: Array = buffer[: state[9] if state[0] == 2 else state[4]].copy()
        return out if state[0] == 3 else tidy(out, checker.space)  # cut short: tidied still

    return polish


@njit(cache=True, nogil=True)
def _polish(
    path: Array, kept: NDArray[np.int64], buffer: Array, settled: Mask, state: NDArray[np.int64], began: Array,
    draws: Array,
    patience: int, sweeps: int, cut: bool, checks: int, lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> None:
    """Go on with `compiled_polish` from `state`, at most `checks` motion checks this call (the corner
    cuts' last waypoint may pass them)."""
    n, dof = path.shape
    # `_rewire`'s, `_shortcut`'s and `tighten_kernel`'s own states
    rewiring, cutting, cornering = state[1:4], state[4:9], state[9:15]
    if state[0] == 0:
        if n > 2:
            before = rewiring[2]
            if not _rewire(path, kept, rewiring, checks, lo, hi, continuous, vertices, normals, extents, box_lo,
                           box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule, arm, resolution):
                return
            checks -= rewiring[2] - before
            for i in range(rewiring[0]):
                buffer[i] = path[kept[i]]
            cutting[0] = rewiring[0]
        else:
            buffer[:n] = path
            cutting[0] = n
        if not cut:
            state[0] = 3
            return
        state[0] = 1
        if checks <= 0:
            return
    if state[0] == 1:
        before = cutting[4]
        if cutting[0] >= 3 and draws.shape[0] > 0 and not _shortcut(
            buffer, cutting, draws, patience, checks, lo, hi, continuous, vertices, normals, extents, box_lo, box_hi,
            circles, radius, base_x, base_y, lengths, half_widths, capsule, arm, resolution,
        ):
            return
        checks -= cutting[4] - before
        cutting[0] = tidied_kernel(buffer, cutting[0], continuous)
        if sweeps <= 0:
            state[0] = 3
            return
        cornering[0], cornering[5] = cutting[0], cutting[0] + CORNER_ROOM
        began[0] = path_length_kernel(buffer[: cutting[0]], continuous)
        state[0] = 2
        if checks <= 0:
            return
    if state[0] == 2:
        if not tighten_kernel(buffer, settled, cornering, began, sweeps, checks, lo, hi, continuous, vertices, normals,
                              extents, box_lo, box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule,
                              arm, resolution):
            return
        cutting[0] = tidied_kernel(buffer, cornering[0], continuous)
        state[0] = 3
