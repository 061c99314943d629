"""The compiled path loops' shared pieces (their arguments, built once a checker, a segment's check,
`tidy`), and `oraclenet.geometry.corners.tighten`'s sweeps of corner cuts over the robot's own check
kernels (`compiled_tighten`), which `oraclenet.planners.smoothing`'s polish runs after the shortcuts.

`tighten_kernel` takes the very steps `tighten` takes (the same points from `corner_cut`, the same
lengths from `distance_kernel`, summed in the same order), so a compiled polish gives the path the
Python one gives; it stops between waypoints after a number of checks, so that its caller can look at
the deadline, and goes on from its state.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.geometry.capsules import capsule_kernel
from oraclenet.geometry.corners import CORNER_ROOM, HALVINGS, SAVES, SETTLED, corner_cut, tighten
from oraclenet.geometry.cuts import distance_kernel, piece_checked
from oraclenet.geometry.paths import Shortcuts
from oraclenet.geometry.space import path_length_kernel
from oraclenet.planners.compiled import motion_free_kernel, robot_kernel_args, valid_kernel

__all__ = [
    "CORNER_CHECKS", "Tighten", "built_once", "compiled_tighten", "corners", "path_kernel_args",
    "segment_free_kernel", "tidied_kernel", "tighten_kernel",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Tighten = Callable[[Array, Shortcuts], Array]  # (path, budget: its sweeps and clock) -> its corners cut
# Checks a `compiled_tighten` call makes before the clock is looked at again (it ends a waypoint first):
# as a polish call's, some hundreds of µs on a planar arm.
CORNER_CHECKS = 128


def built_once(checker: CollisionChecker, name: str, build: Callable[[CollisionChecker], Any]) -> Any:
    """`build(checker)`, made the first time a checker asks for `name` and kept in its memo."""
    if name not in checker.memo:
        checker.memo[name] = build(checker)
    return checker.memo[name]


def path_kernel_args(checker: CollisionChecker) -> tuple[Any, ...] | None:
    """What the compiled path loops take after their own arguments (the bounds, then the robot's check
    arguments), or None where the checker's motion check is not a compiled kernel."""
    robot_args = robot_kernel_args(checker)
    if robot_args is None or not (checker.sweeps or checker.compiled_motions):
        return None
    space = checker.space
    return (space.lo, space.hi, np.asarray(space.continuous, dtype=np.bool_), *robot_args)


def compiled_tighten(checker: CollisionChecker) -> Tighten | None:
    """`oraclenet.geometry.corners.tighten` of one path over `checker`'s checks in compiled loops (the same
    path, short of the time budget), or None where those checks are not compiled kernels. Tidied."""
    made: Tighten | None = built_once(checker, "tighten", _compiled_tighten)
    return made


def _compiled_tighten(checker: CollisionChecker) -> Tighten | None:
    fixed = path_kernel_args(checker)
    if fixed is None:
        return None
    continuous = fixed[2]

    def cut_corners(path: Array, budget: Shortcuts) -> Array:
        n, dof = path.shape
        if n < 3 or budget.sweeps <= 0:
            return path.copy()
        deadline = time.perf_counter() + budget.time_s
        buffer = np.empty((n + CORNER_ROOM, dof))
        buffer[:n] = path
        settled = np.zeros(len(buffer), dtype=np.bool_)
        state = np.array([n, 0, 1, 0, 0, n + CORNER_ROOM], dtype=np.int64)
        began = np.array([path_length_kernel(buffer[:n], continuous)])
        took = 0.0
        while True:
            start = time.perf_counter()
            if start + 2 * took > deadline:
                break
            before = int(state[4])
            done = tighten_kernel(buffer, settled, state, began, budget.sweeps, CORNER_CHECKS, *fixed)
            checker.checks += int(state[4]) - before
            took = time.perf_counter() - start
            if done:
                break
        out: Array = buffer[: tidied_kernel(buffer, int(state[0]), continuous)].copy()
        return out

    return cut_corners


@njit(cache=True, nogil=True)
def segment_free_kernel(
    p: Array, q: Array, a: Array, b: Array, hit: Mask, lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """`CollisionChecker.segment_is_free(p, q)`: both ends within bounds and free, and the motion."""
    for d in range(len(p)):
        if not (lo[d] <= p[d] <= hi[d] and lo[d] <= q[d] <= hi[d]):
            return False
    if not arm:  # one capsule holds both end discs
        return not capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, p[0], p[1], q[0], q[1], radius)
    for end in (p, q):
        if not valid_kernel(end, lo, hi, vertices, normals, extents, box_lo, box_hi, circles, radius, base_x, base_y,
                            lengths, half_widths, capsule, arm):
            return False
    return motion_free_kernel(p, q, a, b, hit, lo, hi, continuous, vertices, normals, extents, box_lo, box_hi,
                              circles, radius, base_x, base_y, lengths, half_widths, capsule, arm, resolution)


@njit(cache=True, nogil=True)
def tidied_kernel(path: Array, n: int, continuous: Mask) -> int:
    """`oraclenet.geometry.paths.tidy` of `path[:n]` in place: its new length."""
    if n < 2:
        return n
    m = 1  # points kept, path[0] first
    for i in range(1, n - 1):
        if distance_kernel(path[m - 1], path[i], continuous) > 1e-12:
            path[m] = path[i]
            m += 1
    if m > 1 and distance_kernel(path[m - 1], path[n - 1], continuous) <= 1e-12:
        m -= 1
    path[m] = path[n - 1]
    return m + 1


@njit(cache=True, nogil=True)
def tighten_kernel(
    path: Array, settled: Mask, state: NDArray[np.int64], began: Array, sweeps: int, checks: int,
    lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """Go on with `tighten`'s sweeps of `path` from `state` (points in use, sweeps done, next waypoint,
    whether this sweep changed the path, checks made, the most points), `settled` (the waypoints a
    sweep passes over, all False at first, moved with the points) and `began[0]` (the path's length
    when this sweep began), until they end (whether they did) or a waypoint ends past `checks` checks.
    Not tidied."""
    dof = path.shape[1]
    grid = resolution if arm else 0.0  # the planar arms check motions at the resolution; the point sweeps
    a, b, c, p, q = np.empty(dof), np.empty(dof), np.empty(dof), np.empty(dof), np.empty(dof)
    sa, sb = np.empty((1, dof)), np.empty((1, dof))
    hit = np.empty(1, dtype=np.bool_)
    args = (lo, hi, continuous, vertices, normals, extents, box_lo, box_hi, circles, radius, base_x, base_y, lengths,
            half_widths, capsule, arm, resolution)
    used = 0
    while True:
        n, k = state[0], state[2]
        if state[1] >= sweeps or n < 3:
            return True
        if k >= n - 1:  # the sweep's end: the last one if it changed nothing or saved too little
            length = path_length_kernel(path[:n], continuous)
            if state[3] == 0 or began[0] - length <= SETTLED * began[0]:
                return True
            state[1] += 1
            state[2], state[3] = 1, 0
            began[0] = length
            continue
        if settled[k]:  # the same corner gives the same verdict
            state[2] = k + 1
            continue
        if used >= checks:
            return False
        a[:] = path[k - 1]
        b[:] = path[k]
        c[:] = path[k + 1]
        used += 1
        state[4] += 1
        if motion_free_kernel(a, c, sa, sb, hit, *args):  # both ends are nodes of the path: valid
            path[k : n - 1] = path[k + 1 : n].copy()
            settled[k : n - 1] = settled[k + 1 : n].copy()
            settled[k - 1] = settled[k] = False
            state[0], state[3] = n - 1, 1
            continue
        if n < state[5]:
            low, high = 0.0, 1.0
            for _ in range(HALVINGS):
                t = 0.5 * (low + high)
                first, last = corner_cut(a, b, c, t, grid, lo, continuous, p, q)
                used += 1
                state[4] += 1
                # Snapped to its segments' checked steps, the cut's ends are configurations already found
                # free: its motion alone is checked, as a shortcut's is (`oraclenet.planners.smoothing`).
                free = (segment_free_kernel(p, q, sa, sb, hit, *args) if grid <= 0.0
                        else motion_free_kernel(p, q, sa, sb, hit, *args))
                for piece in range(2):
                    if free and not (piece_checked(a, p, first, grid, continuous) if piece == 0
                                     else piece_checked(q, c, last, grid, continuous)):
                        used += 1
                        state[4] += 1
                        free = (motion_free_kernel(a, p, sa, sb, hit, *args) if piece == 0
                                else motion_free_kernel(q, c, sa, sb, hit, *args))
                if free:
                    low = t
                else:
                    high = t
            if low > 0.0:
                corner_cut(a, b, c, low, grid, lo, continuous, p, q)
                saving = (distance_kernel(a, b, continuous) + distance_kernel(b, c, continuous)
                          - distance_kernel(a, p, continuous) - distance_kernel(p, q, continuous)
                          - distance_kernel(q, c, continuous))
                if saving > SAVES * began[0]:
                    path[k + 2 : n + 1] = path[k + 1 : n].copy()
                    settled[k + 2 : n + 1] = settled[k + 1 : n].copy()
                    path[k] = p
                    path[k + 1] = q
                    settled[k - 1] = settled[k] = settled[k + 1] = settled[k + 2] = False
                    state[0], state[2], state[3] = n + 1, k + 2, 1
                    continue
        settled[k] = True
        state[2] = k + 1


def corners(checker: CollisionChecker, path: Array, budget: Shortcuts) -> Array:
    """`path` with its corners cut (`oraclenet.geometry.corners.tighten`, the budget's sweeps, within
    its clock), in compiled loops where the robot's checks are compiled kernels (the same path)."""
    compiled = compiled_tighten(checker)
    if compiled is not None:
        return compiled(path, budget)
    return tighten(path, checker.segment_is_free, checker.space, budget, checker.motion_grid)
