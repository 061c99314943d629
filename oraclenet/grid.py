"""The c-space grid the oracle searches: nodes at cell centres, edges between free neighbours."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision import CollisionChecker


def neighbour_offsets(dof: int, connectivity: str) -> NDArray[np.int64]:
    """Half of the neighbour offsets (the other half are their negatives): each undirected edge once."""
    if connectivity == "orthogonal":
        offsets = np.eye(dof, dtype=np.int64)
    else:
        every = np.array(list(itertools.product((-1, 0, 1), repeat=dof)), dtype=np.int64)
        nonzero = every[np.any(every != 0, axis=1)]
        first = nonzero[np.arange(len(nonzero)), np.argmax(nonzero != 0, axis=1)]
        offsets = nonzero[first > 0]  # lexicographically positive
    return offsets


@dataclass
class GridGraph:
    """Nodes of a `shape` grid over the bounds; `free` per node; `adjacency` weighted by c-space length."""

    lo: NDArray[np.float64]
    spacing: NDArray[np.float64]
    shape: tuple[int, ...]
    free: NDArray[np.bool_]
    adjacency: sp.csr_matrix

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def coordinates(self, nodes: ArrayLike) -> NDArray[np.float64]:
        idx = np.stack(np.unravel_index(np.asarray(nodes), self.shape), axis=-1)
        return self.lo + (idx + 0.5) * self.spacing

    def nearest_nodes(self, q: ArrayLike, k: int) -> NDArray[np.int64]:
        """Up to `k` free nodes nearest to `q`, nearest first, searched in the cells around it."""
        q = np.asarray(q, dtype=np.float64)
        centre = np.floor((q - self.lo) / self.spacing).astype(np.int64)
        dof = len(self.shape)
        for radius in (1, 2, 4, 8):
            ranges = [np.arange(max(0, c - radius), min(n, c + radius + 1)) for c, n in zip(centre, self.shape)]
            cells = np.stack(np.meshgrid(*ranges, indexing="ij"), axis=-1).reshape(-1, dof)
            nodes = np.ravel_multi_index(tuple(cells.T), self.shape)
            nodes = nodes[self.free[nodes]]
            if len(nodes) >= k or radius == 8:
                d = np.linalg.norm(self.coordinates(nodes) - q, axis=1)
                return np.asarray(nodes[np.argsort(d)[:k]], dtype=np.int64)
        return np.empty(0, dtype=np.int64)


def build_grid(checker: CollisionChecker, nodes_per_axis: int, connectivity: str) -> GridGraph:
    """Occupancy of every node, then every edge between free neighbours whose straight motion is free.

    A diagonal edge also needs the nodes at the corners it passes to be free, so no path cuts a corner
    of an obstacle between grid nodes.
    """
    space = checker.space
    shape = (nodes_per_axis,) * space.dof
    spacing = space.extent / nodes_per_axis
    graph = GridGraph(space.lo.copy(), spacing, shape, np.zeros(0, bool), sp.csr_matrix((0, 0)))
    size = graph.size
    free = checker.are_valid(graph.coordinates(np.arange(size)))
    graph.free = free
    free_grid = free.reshape(shape)
    rows, cols, weights = [], [], []
    index = np.arange(size).reshape(shape)
    for offset in neighbour_offsets(space.dof, connectivity):
        src = tuple(slice(max(0, -o), n - max(0, o)) for o, n in zip(offset, shape))
        dst = tuple(slice(max(0, o), n - max(0, -o)) for o, n in zip(offset, shape))
        ok = free_grid[src] & free_grid[dst]
        moving = np.flatnonzero(offset)
        for k in range(1, len(moving)):  # corners of the sub-cube the diagonal crosses
            for axes in itertools.combinations(moving, k):
                partial = np.zeros_like(offset)
                partial[list(axes)] = offset[list(axes)]
                mid = tuple(slice(max(0, -o) + p, n - max(0, o) + p) for o, p, n in zip(offset, partial, shape))
                ok &= free_grid[mid]
        u = index[src][ok]
        v = index[dst][ok]
        keep = checker.segments_are_free(graph.coordinates(u), graph.coordinates(v))
        rows.append(u[keep])
        cols.append(v[keep])
        weights.append(np.full(int(keep.sum()), float(np.linalg.norm(offset * spacing))))
    r, c, w = (np.concatenate(x) if x else np.zeros(0) for x in (rows, cols, weights))
    adjacency = sp.coo_matrix((np.r_[w, w], (np.r_[r, c], np.r_[c, r])), shape=(size, size)).tocsr()
    graph.adjacency = adjacency
    return graph
