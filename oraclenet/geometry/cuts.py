"""The candidate cuts of a partial shortcut round, compiled: where each cut joins, and what it saves.

A round of `oraclenet.geometry.paths.shortcut_many` draws a few cuts of a path, each joining a point
inside one segment to a point inside a later one, and keeps the cuts that are shorter than what they
replace. In numpy that arithmetic was some twenty small calls a round, which cost more than checking
the cuts' motions; here it is one.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["cut_candidates", "cut_candidates_kernel", "distance_kernel"]

Array = NDArray[np.float64]
Index = NDArray[np.int64]


def cut_candidates(
    path: Array, draws: Array, lo: Array, continuous: NDArray[np.bool_]
) -> tuple[Index, Index, Array, Array, Array, Array, Array]:
    """For each row (u0, u1, u2, u3) of `draws` (uniform in [0, 1)), the cut from segment i (at fraction
    u2 along it) to a different segment j > i (at u3), i and j drawn from u0 and u1; of those that
    save length, (i, j, p, q, saving, froms, tos), where froms[t] → tos[t] are their three motions
    each (rows t, m + t, 2m + t of cut t: p → q, path[i] → p, q → path[j + 1]). Differences and wraps
    go the shortest way round on `continuous` axes (spanning 2π from `lo`). `path` has 3 points or more."""
    path = np.ascontiguousarray(path, dtype=np.float64)
    i, j, p, q, saving = _candidates(path, np.ascontiguousarray(draws), lo, continuous)
    froms, tos = _motions(path, i, j, p, q)
    return i, j, p, q, saving, froms, tos


@njit(cache=True, nogil=True)
def _difference(a: Array, b: Array, continuous: NDArray[np.bool_]) -> Array:
    d = b - a
    for k in range(len(d)):
        if continuous[k]:
            d[k] = d[k] - 2.0 * np.pi * np.ceil((d[k] - np.pi) / (2.0 * np.pi))
    return d


@njit(cache=True, nogil=True)
def _distance(a: Array, b: Array, continuous: NDArray[np.bool_]) -> float:
    """`ConfigurationSpace.distance(a, b)`, the same bits as `_difference`'s, summed in order, without
    an array a call."""
    total = 0.0
    for k in range(len(a)):
        d = b[k] - a[k]
        if continuous[k]:
            d = d - 2.0 * np.pi * np.ceil((d - np.pi) / (2.0 * np.pi))
        total += d * d
    return float(np.sqrt(total))


@njit(cache=True, nogil=True)
def _inside(a: Array, b: Array, t: float, lo: Array, continuous: NDArray[np.bool_]) -> Array:
    out = a + t * _difference(a, b, continuous)
    for k in range(len(out)):
        if continuous[k]:
            out[k] = lo[k] + (out[k] - lo[k]) % (2.0 * np.pi)
    return out


@njit(cache=True, nogil=True)
def _candidates(
    path: Array, draws: Array, lo: Array, continuous: NDArray[np.bool_]
) -> tuple[Index, Index, Array, Array, Array]:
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
    m = 0
    for c in range(k):
        first = min(int(draws[c, 0] * (n - 1)), n - 2)
        other = min(int(draws[c, 1] * (n - 2)), n - 3)
        if other >= first:
            other += 1
        i, j = min(first, other), max(first, other)
        p = _inside(path[i], path[i + 1], draws[c, 2], lo, continuous)
        q = _inside(path[j], path[j + 1], draws[c, 3], lo, continuous)
        # what the cut replaces: p -> path[i + 1] ... path[j] -> q, measured along the path
        before = (along[j] - along[i + 1]) + _distance(p, path[i + 1], continuous) + _distance(path[j], q, continuous)
        s = before - _distance(p, q, continuous)
        if s > 1e-9:
            ii[m], jj[m], ps[m], qs[m], saving[m] = i, j, p, q, s
            m += 1
    return ii[:m].copy(), jj[:m].copy(), ps[:m].copy(), qs[:m].copy(), saving[:m].copy()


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
# each cut's motions itself: (i, j, p, q, saving).
cut_candidates_kernel = _candidates
# `ConfigurationSpace.distance` of two configurations, for other compiled code.
distance_kernel = _distance
