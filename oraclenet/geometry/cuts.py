"""The candidate cuts of a partial shortcut round, compiled: where each cut joins, and what it saves.

A round of `oraclenet.geometry.paths.shortcut_many` draws a few cuts of a path, each joining a point
inside one segment to a point inside a later one, and keeps the cuts that are shorter than what they
replace. In numpy that arithmetic was some twenty small calls a round, which cost more than checking
the cuts' motions; here it is one.

**The pieces a cut leaves.** A cut from p (inside segment a → b) to q (inside c → d) leaves the pieces
a → p and q → d of two motions already checked. Where motions are checked at a resolution, a motion of
length L at its n = ceil(L / resolution) even steps, a cut's ends snap to those steps (`grid`): p is a's
m-th step of n, and the piece a → p, of length m L / n, is checked at m steps, because m L / n over
the resolution lies in (m − 1, m] for every m ≤ n. Its configurations are then the segment's own, to
within rounding, all found free when the segment was checked, so it needs no check of its own
(`piece_checked`). Where the check is an exact sweep, any piece of a free motion is free.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "cut_candidates", "cut_candidates_kernel", "cut_point", "distance_kernel", "inside_kernel", "piece_checked",
    "piece_free",
]

Array = NDArray[np.float64]
Index = NDArray[np.int64]


def cut_candidates(
    path: Array, draws: Array, lo: Array, continuous: NDArray[np.bool_], grid: float = 0.0
) -> tuple[Index, Index, Array, Array, Array, Array, Array, Index]:
    """For each row (u0, u1, u2, u3) of `draws` (uniform in [0, 1)), the cut from segment i (at fraction
    u2 along it) to a different segment j > i (at u3), i and j drawn from u0 and u1; of those that
    save length, (i, j, p, q, saving, froms, tos, steps), where froms[t] → tos[t] are their three
    motions each (rows t, m + t, 2m + t of cut t: p → q, path[i] → p, q → path[j + 1]). Differences
    and wraps go the shortest way round on `continuous` axes (spanning 2π from `lo`). With `grid` (the
    motion check's resolution), the fractions snap to the segments' checked steps, and steps[t],
    steps[m + t] are the steps of the two pieces (`piece_checked`). `path` has 3 points or more."""
    path = np.ascontiguousarray(path, dtype=np.float64)
    i, j, p, q, saving, steps = _candidates(path, np.ascontiguousarray(draws), lo, continuous, grid)
    froms, tos = _motions(path, i, j, p, q)
    return i, j, p, q, saving, froms, tos, steps


@njit(cache=True, nogil=True)
def _distance(a: Array, b: Array, continuous: NDArray[np.bool_]) -> float:
    """`ConfigurationSpace.distance(a, b)`: the same bits as its difference's (wrapped on continuous
    axes), summed in order, without an array a call."""
    total = 0.0
    for k in range(len(a)):
        d = b[k] - a[k]
        if continuous[k]:
            d = d - 2.0 * np.pi * np.ceil((d - np.pi) / (2.0 * np.pi))
        total += d * d
    return float(np.sqrt(total))


@njit(cache=True, nogil=True)
def _inside(a: Array, b: Array, t: float, lo: Array, continuous: NDArray[np.bool_], out: Array) -> None:
    """The point of a → b at fraction t (wrapped on continuous axes) into `out`: element by element,
    the arithmetic of `a + t * ConfigurationSpace.difference(a, b)` then the wrap, without an array a call."""
    for k in range(len(a)):
        d = b[k] - a[k]
        if continuous[k]:
            d = d - 2.0 * np.pi * np.ceil((d - np.pi) / (2.0 * np.pi))
        v = a[k] + t * d
        if continuous[k]:
            v = lo[k] + (v - lo[k]) % (2.0 * np.pi)
        out[k] = v


@njit(cache=True, nogil=True)
def _steps(a: Array, b: Array, grid: float, continuous: NDArray[np.bool_]) -> int:
    """The steps the motion check takes over a → b at resolution `grid` (as `ConfigurationSpace.interpolate`)."""
    return max(1, math.ceil(_distance(a, b, continuous) / grid))


def cut_point(
    a: Array, b: Array, u: float, grid: float, lo: Array, continuous: NDArray[np.bool_]
) -> tuple[Array, int, int]:
    """The point of a → b at fraction `u`, or with `grid`, at its checked step m of n nearest below
    u (n + 1) (either end included, as given); and the steps before and after it, m and n − m (−1, −1
    without `grid`)."""
    out = np.empty(len(a))
    m, rest = _cut_point(a, b, u, grid, lo, continuous, out)
    return out, m, rest


@njit(cache=True, nogil=True)
def _cut_point(
    a: Array, b: Array, u: float, grid: float, lo: Array, continuous: NDArray[np.bool_], out: Array
) -> tuple[int, int]:
    """`cut_point` into `out`: the steps before and after it."""
    if grid <= 0.0:
        _inside(a, b, u, lo, continuous, out)
        return -1, -1
    n = _steps(a, b, grid, continuous)
    m = min(n, int(u * (n + 1)))
    if m == 0:
        out[:] = a
        return 0, n
    if m == n:
        out[:] = b
        return n, 0
    _inside(a, b, m / n, lo, continuous, out)
    return m, n - m


@njit(cache=True, nogil=True)
def piece_checked(a: Array, b: Array, steps: int, grid: float, continuous: NDArray[np.bool_]) -> bool:
    """Whether the piece a → b a cut leaves, `steps` of its segment's checked steps long (−1: not
    snapped), needs no check: with an exact sweep (`grid` 0) always, else where the motion check
    takes the same steps over it, which rounding can break at a step's very edge."""
    if grid <= 0.0:
        return True
    return steps >= 0 and (steps == 0 or _steps(a, b, grid, continuous) == steps)


def piece_free(
    segment_is_free: Callable[[Array, Array], bool], a: Array, b: Array, steps: int, grid: float | None,
    continuous: NDArray[np.bool_],
) -> bool:
    """Whether the piece a → b a cut leaves (`steps` of its segment's checked steps) is free: known
    where it is `piece_checked` at `grid` (None: never), else by `segment_is_free`."""
    if grid is not None and piece_checked(a, b, steps, grid, continuous):
        return True
    return segment_is_free(a, b)


@njit(cache=True, nogil=True)
def _candidates(
    path: Array, draws: Array, lo: Array, continuous: NDArray[np.bool_], grid: float
) -> tuple[Index, Index, Array, Array, Array, Index]:
    n, dof = path.shape
    along = np.zeros(n)
    for t in range(1, n):
        along[t] = along[t - 1] + _distance(path[t - 1], path[t], continuous)
    k = len(draws)
    ii = np.empty(k, dtype=np.int64)
    jj = np.empty(k, dtype=np.int64)
    ps = np.empty((k, dof))
    qs = np.empty((k, dof))
    saving = np.empty(k)
    steps = np.empty(2 * k, dtype=np.int64)  # rows c, k + c: the pieces path[i] -> p, q -> path[j + 1]
    m = 0
    for c in range(k):
        first = min(int(draws[c, 0] * (n - 1)), n - 2)
        other = min(int(draws[c, 1] * (n - 2)), n - 3)
        if other >= first:
            other += 1
        i, j = min(first, other), max(first, other)
        p, q = ps[m], qs[m]  # written in place: a cut that saves nothing is written over by the next
        first_steps, _ = _cut_point(path[i], path[i + 1], draws[c, 2], grid, lo, continuous, p)
        _, last_steps = _cut_point(path[j], path[j + 1], draws[c, 3], grid, lo, continuous, q)
        # what the cut replaces: p -> path[i + 1] ... path[j] -> q, measured along the path
        before = (along[j] - along[i + 1]) + _distance(p, path[i + 1], continuous) + _distance(path[j], q, continuous)
        s = before - _distance(p, q, continuous)
        if s > 1e-9:
            ii[m], jj[m], saving[m] = i, j, s
            steps[m], steps[k + m] = first_steps, last_steps
            m += 1
    pieces = np.concatenate((steps[:m], steps[k : k + m]))
    return ii[:m], jj[:m], ps[:m], qs[:m], saving[:m], pieces


@njit(cache=True, nogil=True)
def _motions(path: Array, ii: Index, jj: Index, ps: Array, qs: Array) -> tuple[Array, Array]:
    """The three motions of each cut, rows t, m + t, 2m + t: p → q, path[i] → p, q → path[j + 1]."""
    m, dof = ps.shape
    froms = np.empty((3 * m, dof))
    tos = np.empty((3 * m, dof))
    for t in range(m):
        froms[t], tos[t] = ps[t], qs[t]
        froms[m + t], tos[m + t] = path[ii[t]], ps[t]
        froms[2 * m + t], tos[2 * m + t] = qs[t], path[jj[t] + 1]
    return froms, tos


# `cut_candidates` on contiguous float arrays without the cuts' motions, for compiled code that checks
# each cut's motions itself: (i, j, p, q, saving, steps).
cut_candidates_kernel = _candidates
# `ConfigurationSpace.distance` of two configurations, for other compiled code.
distance_kernel = _distance
# The point of a → b at fraction t, wrapped, into `out` (`_inside`), for other compiled code.
inside_kernel = _inside
