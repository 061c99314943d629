"""Operations on waypoint paths: rewiring (shortcuts) and fixed-step resampling."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from oraclenet.geometry.space import ConfigurationSpace

Array = NDArray[np.float64]
SegmentCheck = Callable[[Array, Array], bool]


def rewire(path: Array, segment_is_free: SegmentCheck, bisect: bool = False) -> Array:
    """Drop every node a straight free segment can skip: from each kept node, jump to the farthest
    node it reaches directly.

    `bisect` finds that node by binary search, which assumes visibility along the path is monotone
    (true for near-optimal paths, where it makes shortening thousands of oracle paths cheap). The
    default first does that, then tries every candidate from the far end inwards on what is left, so
    no node a straight free segment could skip survives, at a fraction of the checks of the exhaustive
    pass alone. Consecutive nodes of a valid path are joined by free segments, so either way the result
    is valid whenever the input was.
    """
    if not bisect:
        return _greedy(_greedy(path, segment_is_free, True), segment_is_free, False)
    return _greedy(path, segment_is_free, True)


def _greedy(path: Array, segment_is_free: SegmentCheck, bisect: bool) -> Array:
    n = len(path)
    if n <= 2:
        return path.copy()
    kept = [0]
    i = 0
    while i < n - 1:
        if bisect:
            j = i + 1
            if segment_is_free(path[i], path[n - 1]):
                j = n - 1
            else:
                lo, hi = i + 1, n - 2  # lo: known reachable; hi: highest candidate left
                while lo < hi:
                    mid = (lo + hi + 1) // 2
                    if segment_is_free(path[i], path[mid]):
                        lo = mid
                    else:
                        hi = mid - 1
                j = lo
        else:
            j = i + 1
            for candidate in range(n - 1, i + 1, -1):
                if segment_is_free(path[i], path[candidate]):
                    j = candidate
                    break
        kept.append(j)
        i = j
    return path[kept]


def resample(path: Array, step: float, space: ConfigurationSpace) -> Array:
    """The same polyline in steps of at most `step`: each segment cut into equal pieces, its vertices
    kept. Steps of (nearly) equal length, which the network learns far better than a grid's mix of 1
    and √2 moves; and every point stays on the path, so a free path stays free (points placed by arc
    length alone would cut its corners)."""
    if len(path) < 2:
        return path.copy()
    delta = space.difference(path[:-1], path[1:])
    moving = np.linalg.norm(delta, axis=1) > 0  # a repeated vertex adds no point
    if not moving.any():
        return path[[0, -1]].copy()
    path = np.vstack([path[:-1][moving], path[-1:]])
    delta = delta[moving]
    pieces = np.maximum(1, np.ceil(np.linalg.norm(delta, axis=1) / step - 1e-9)).astype(np.int64)
    k = np.repeat(np.arange(len(delta)), pieces)
    t = (np.arange(int(pieces.sum())) - np.repeat(np.cumsum(pieces) - pieces, pieces)) / np.repeat(pieces, pieces)
    out: Array = np.vstack([space.wrap(path[k] + t[:, None] * delta[k]), path[-1:]])
    return out
