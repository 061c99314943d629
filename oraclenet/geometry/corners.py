"""Corner cuts: a path pulled taut waypoint by waypoint, after its rewiring and partial shortcuts.

Random partial shortcuts (`oraclenet.geometry.paths.shortcut`) shorten a path fast at first, but a
path that wraps an obstacle's corners converges slowly: most draws join points far apart, whose motion
is blocked. On difficult3, OracleNet's and A*'s paths as planned (40 tries) were still some 1.5% longer
than after 3,000 tries, and OracleNet's, with fewer waypoints near the corners, more so
(benchmarks/corner_cuts.md). A sweep of corner cuts visits each waypoint b between its neighbours a and
c: where a → c is free, b goes; else the cut p → q, p on b → a and q on b → c at the same fraction t of
each from b, is moved out by halving (`HALVINGS` times) to the largest t found free, and replaces b
where it saves length. Repeated sweeps slide the path onto the corners it wraps, in some tens of checks
a waypoint where the random tries took thousands; a sweep passes over a waypoint that it, and its
neighbours, were left as they were since its last visit (the same corner gives the same verdict).

Where motions are checked at a resolution (`grid`), p and q snap to their segments' checked steps, so
that the pieces a → p and q → c are known free (`oraclenet.geometry.cuts.piece_checked`); with an exact
sweep any piece of a free motion is. The points' placement and every length are compiled kernels that
the compiled loop of `oraclenet.planners.smoothing` calls too, so both give the same path bit for bit.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.geometry.cuts import distance_kernel, inside_kernel, piece_free
from oraclenet.geometry.paths import Shortcuts, tidy
from oraclenet.geometry.space import ConfigurationSpace, path_length_kernel

__all__ = ["CORNER_ROOM", "HALVINGS", "SAVES", "SETTLED", "corner_cut", "tighten"]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]

# Halvings of a cut's fraction: a cut lands within 1/64 of its segments of the largest free one.
HALVINGS = 6
# A cut is taken where it saves more than this share of the path's length at its sweep's start ...
SAVES = 1e-6
# ... and a sweep that saved no more than this share is the last: the path has settled.
SETTLED = 1e-4
# Points the cuts add to a path at most: each adds one, and cuts by the corner they settle on would
# otherwise go on halving its last bit of slack.
CORNER_ROOM = 64


@njit(cache=True, nogil=True)
def corner_cut(
    a: Array, b: Array, c: Array, t: float, grid: float, lo: Array, continuous: Mask, p: Array, q: Array,
) -> tuple[int, int]:
    """The cut of corner b (between a and c) at fraction t from b into p (on a → b) and q (on b → c);
    with `grid`, each at its segment's checked step nearest b at or beyond t, and the steps of the
    pieces a → p and q → c that the cut leaves (−1, −1 without `grid`)."""
    if grid <= 0.0:
        inside_kernel(b, a, t, lo, continuous, p)
        inside_kernel(b, c, t, lo, continuous, q)
        return -1, -1
    n = max(1, math.ceil(distance_kernel(a, b, continuous) / grid))
    back = min(n, int(t * n))  # steps from b
    if back == 0:
        p[:] = b
    else:
        inside_kernel(a, b, (n - back) / n, lo, continuous, p)
    m = max(1, math.ceil(distance_kernel(b, c, continuous) / grid))
    ahead = min(m, int(t * m))
    if ahead == 0:
        q[:] = b
    else:
        inside_kernel(b, c, ahead / m, lo, continuous, q)
    return n - back, m - ahead


def tighten(
    path: Array, segment_is_free: Callable[[Array, Array], bool], space: ConfigurationSpace, budget: Shortcuts,
    grid: float | None = None,
) -> Array:
    """Up to `budget.sweeps` sweeps of corner cuts of `path` (tidied), within `budget.time_s` of their
    own; a sweep that leaves the path as it was, or saves no more than `SETTLED` of its length, is the
    last. `segment_is_free` checks both ends too; `grid` is where it checks motions (the checker's
    `motion_grid`; None: every piece is checked). A valid path stays valid, and only gets shorter."""
    if len(path) < 3 or budget.sweeps <= 0:
        return path.copy()
    deadline = time.perf_counter() + budget.time_s
    continuous = np.asarray(space.continuous, dtype=np.bool_)
    lo, snap = space.lo, grid or 0.0
    points = np.empty((len(path) + CORNER_ROOM, space.dof))
    n = len(path)
    points[:n] = path
    capacity = len(points)
    settled = np.zeros(capacity, dtype=np.bool_)  # visited, and its neighbours have not moved since
    p, q = np.empty(space.dof), np.empty(space.dof)
    took = 0.0
    for _ in range(budget.sweeps):
        began_length = path_length_kernel(points[:n], continuous)
        changed, k = False, 1
        while k < n - 1:
            if settled[k]:  # the same corner gives the same verdict
                k += 1
                continue
            began = time.perf_counter()
            if began + took > deadline:
                return tidy(points[:n], space)
            a, b, c = points[k - 1].copy(), points[k].copy(), points[k + 1].copy()
            if segment_is_free(a, c):
                points[k : n - 1] = points[k + 1 : n]
                settled[k : n - 1] = settled[k + 1 : n]
                settled[k - 1] = settled[k] = False
                n, changed = n - 1, True
            elif n < capacity and _cut(a, b, c, segment_is_free, snap, grid, lo, continuous, p, q,
                                       SAVES * began_length):
                points[k + 2 : n + 1] = points[k + 1 : n].copy()
                settled[k + 2 : n + 1] = settled[k + 1 : n].copy()
                points[k], points[k + 1] = p, q
                settled[k - 1] = settled[k] = settled[k + 1] = settled[k + 2] = False
                n, k, changed = n + 1, k + 2, True
            else:
                settled[k] = True
                k += 1
            took = time.perf_counter() - began
        if not changed or began_length - path_length_kernel(points[:n], continuous) <= SETTLED * began_length:
            break
    return tidy(points[:n], space)


def _cut(
    a: Array, b: Array, c: Array, segment_is_free: Callable[[Array, Array], bool], snap: float, grid: float | None,
    lo: Array, continuous: Mask, p: Array, q: Array, saves: float,
) -> bool:
    """Whether corner b takes a cut (then in p, q): the largest free fraction the halvings find, where
    it saves more than `saves`."""
    low, high = 0.0, 1.0
    for _ in range(HALVINGS):
        t = 0.5 * (low + high)
        first, last = corner_cut(a, b, c, t, snap, lo, continuous, p, q)
        if segment_is_free(p, q) and piece_free(segment_is_free, a, p, first, grid, continuous) \
                and piece_free(segment_is_free, q, c, last, grid, continuous):
            low = t
        else:
            high = t
    if low <= 0.0:
        return False
    corner_cut(a, b, c, low, snap, lo, continuous, p, q)
    saving = (distance_kernel(a, b, continuous) + distance_kernel(b, c, continuous) - distance_kernel(a, p, continuous)
              - distance_kernel(p, q, continuous) - distance_kernel(q, c, continuous))
    return bool(saving > saves)
