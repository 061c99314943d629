"""Oracle paths that keep their distance from obstacles (`OracleSettings.clearance`).

Optimal paths graze obstacles, and once shortened they run tangent to them, so a network that imitates
them lands a small error inside an obstacle as often as not: that step is then repaired. With a
clearance, the grid's edges cost more the nearer they pass an obstacle (up to `1 + PENALTY` times
their length at contact, back to their length at `clearance` and beyond), and shortening keeps a
shortcut only where every point of it is at least as clear as the clearer of its two ends allows
(capped at `clearance`), so it cuts corners in open space but never pulls a path back against an
obstacle. The c-space distance is measured on the grid (a Euclidean distance transform of its
occupancy, the bounds counting as obstacles on axes that do not wrap). The planners and A* keep the
true lengths: only the oracle's choice among paths changes."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy import ndimage

from oraclenet.oracle.grid import GridGraph

__all__ = ["PENALTY", "ClearanceMap", "clearance_map", "oracle_graph", "with_clearance"]

PENALTY = 2.0  # an edge at contact costs (1 + PENALTY) times its length

Array = NDArray[np.float64]


class ClearanceMap:
    """Each grid node's c-space distance to the nearest occupied node (or bound)."""

    def __init__(self, graph: GridGraph, distance: Array, clearance: float) -> None:
        self.graph = graph
        self.distance = distance
        self.clearance = clearance

    def at(self, q: Array) -> Array:
        """The distance at the nodes nearest to the configurations `q` (..., dof)."""
        g = self.graph
        cell = np.floor((np.asarray(q) - g.lo) / g.spacing).astype(np.int64)
        shape = np.asarray(g.shape)
        wraps = g.continuous if g.continuous is not None else np.zeros(len(shape), dtype=bool)
        cell = np.where(wraps, np.mod(cell, shape), np.clip(cell, 0, shape - 1))
        index = np.ravel_multi_index(tuple(np.moveaxis(cell, -1, 0)), g.shape)
        return np.asarray(self.distance[index], dtype=np.float64)

    def segment_is_clear(self, a: Array, b: Array) -> bool:
        """Every point of the straight motion a -> b (at half the grid's spacing) is at least as far from
        obstacles as min(clearance, the clearer end's distance)."""
        g = self.graph
        d = g.difference(a, b)
        steps = max(1, int(np.ceil(float(np.max(np.abs(d) / g.spacing)) * 2)))
        t = np.linspace(0.0, 1.0, steps + 1)[:, None]
        points = np.asarray(a) + t * d
        ends = self.at(np.stack([np.asarray(a), np.asarray(b)]))
        need = min(self.clearance, float(ends.max()))
        return bool(self.at(points).min() >= need - 1e-9)


def clearance_map(graph: GridGraph, clearance: float) -> ClearanceMap:
    free = graph.free.reshape(graph.shape)
    wraps = graph.continuous if graph.continuous is not None else np.zeros(len(graph.shape), dtype=bool)
    padded = free
    inner = []
    for axis, (n, w) in enumerate(zip(graph.shape, wraps)):
        # A node of obstacle beyond each bound; a wrapping axis goes on round by half its period, which
        # makes distances across the seam exact up to that.
        k = n // 2 if w else 1
        width = [(0, 0)] * free.ndim
        width[axis] = (k, k)
        padded = np.pad(padded, width, mode="wrap") if w else np.pad(padded, width, constant_values=False)
        inner.append(slice(k, k + n))
    distance = ndimage.distance_transform_edt(padded, sampling=graph.spacing)
    return ClearanceMap(graph, np.asarray(distance[tuple(inner)], dtype=np.float64).reshape(-1), clearance)


def with_clearance(graph: GridGraph, clearance: float) -> tuple[GridGraph, ClearanceMap]:
    """A copy of `graph` whose edge weights grow near obstacles (the original is left as it is: A* and the
    planners keep true lengths), and its clearance map."""
    cmap = clearance_map(graph, clearance)
    coo = graph.adjacency.tocoo()
    near = np.minimum(cmap.distance[coo.row], cmap.distance[coo.col])
    factor = 1.0 + PENALTY * np.clip(1.0 - near / clearance, 0.0, 1.0)
    weighted = sp.coo_matrix((coo.data * factor, (coo.row, coo.col)), shape=coo.shape).tocsr()
    return replace(graph, adjacency=weighted), cmap


def oracle_graph(
    graph: GridGraph, clearance: float | None
) -> tuple[GridGraph, Callable[[Array, Array], bool] | None]:
    """The grid the oracle searches and the check its shortcuts must also pass: `graph` and None without a
    clearance (the dataset and the aggregation labels both take theirs from here)."""
    if clearance is None:
        return graph, None
    weighted, cmap = with_clearance(graph, clearance)
    return weighted, cmap.segment_is_clear
