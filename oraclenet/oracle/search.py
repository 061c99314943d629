"""The oracle: optimal paths on the c-space grid.

`astar` answers one query, as the paper's oracle does, and `astar_many` many queries of distinct
targets (the aggregation's labels), in one compiled loop that reuses its arrays from one search to the
next, and from one call to the next (the grid keeps them: `GridGraph.scratch`). `shortest_paths`
answers many pairs that share sources with Dijkstra from every distinct source (scipy.sparse.csgraph,
in C): one tree then answers all of a source's pairs. On the same graph with the same edge weights all
of them return paths exactly as short.
"""

from __future__ import annotations

import math
import queue
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components, dijkstra

from oraclenet.oracle.grid import GridGraph

IntArray = NDArray[np.int64]


def sample_node_pairs(graph: GridGraph, n: int, rng: np.random.Generator) -> IntArray:
    """`n` distinct unordered pairs of distinct free nodes that a path joins, drawn uniformly.

    Pairs in different connected components are redrawn: no path joins them.
    """
    free_nodes = np.flatnonzero(graph.free)
    if len(free_nodes) < 2:
        raise ValueError("the grid has fewer than two free nodes")
    _, labels = connected_components(graph.adjacency, directed=False)
    sizes = np.bincount(labels[free_nodes])
    reachable_pairs = int(np.sum(sizes * (sizes - 1) // 2))
    if reachable_pairs < n:
        raise ValueError(f"only {reachable_pairs} connected node pairs exist, {n} asked for")
    chosen: set[tuple[int, int]] = set()
    out: list[tuple[int, int]] = []
    while len(out) < n:
        k = 2 * (n - len(out)) + 16
        a = rng.choice(free_nodes, size=k)
        b = rng.choice(free_nodes, size=k)
        for u, v in zip(a.tolist(), b.tolist()):
            if u == v or labels[u] != labels[v]:
                continue
            key = (u, v) if u < v else (v, u)
            if key in chosen:
                continue
            chosen.add(key)
            out.append((u, v))
            if len(out) == n:
                break
    return np.asarray(out, dtype=np.int64)


def sample_source_targets(graph: GridGraph, n: int, per_source: int, rng: np.random.Generator) -> IntArray:
    """`n` pairs drawn as ceil(n / per_source) uniform source nodes with up to `per_source` distinct
    targets each, uniform over the source's connected component: one Dijkstra search then answers
    all of a source's pairs."""
    free_nodes = np.flatnonzero(graph.free)
    _, labels = connected_components(graph.adjacency, directed=True, connection="weak")  # already symmetric
    labels = labels[free_nodes]
    order = np.argsort(labels, kind="stable")
    by_label, starts = free_nodes[order], np.searchsorted(labels[order], np.arange(labels.max() + 2))
    sizes = np.diff(starts)
    usable = free_nodes[sizes[labels] >= 2]
    if len(usable) == 0:
        raise ValueError("no two free nodes of the grid are connected")
    out: list[tuple[int, int]] = []
    while len(out) < n:
        source = int(rng.choice(usable))
        label = int(labels[np.searchsorted(free_nodes, source)])
        members = by_label[starts[label] : starts[label + 1]]
        k = min(per_source, n - len(out), len(members) - 1)
        others = members[members != source]
        out.extend((source, int(t)) for t in others[rng.choice(len(others), size=k, replace=False)])
    return np.asarray(out, dtype=np.int64)


def shortest_paths(
    graph: GridGraph,
    pairs: IntArray,
    progress: Callable[[float], None] | None = None,
    chunk_bytes: int = 256 << 20,
) -> list[IntArray]:
    """The optimal node path for every (source, target) pair, in the order given."""
    order = np.argsort(pairs[:, 0], kind="stable")
    sources, first = np.unique(pairs[order, 0], return_index=True)
    chunk = max(1, chunk_bytes // (12 * graph.size))
    paths: list[IntArray | None] = [None] * len(pairs)
    bounds = np.r_[first, len(order)]
    for start in range(0, len(sources), chunk):
        block = sources[start : start + chunk]
        # The adjacency is symmetric already: directed=False would symmetrise it again on every call
        # (over twice the time of the search itself on a million-node grid).
        _, predecessors = dijkstra(graph.adjacency, directed=True, indices=block, return_predecessors=True)
        for row, s in enumerate(range(start, start + len(block))):
            pred = predecessors[row]
            for p in order[bounds[s] : bounds[s + 1]]:
                node = int(pairs[p, 1])
                walk = [node]
                while node != pairs[p, 0]:
                    node = int(pred[node])
                    if node < 0:
                        raise ValueError(f"pair {p} is not connected")
                    walk.append(node)
                paths[p] = np.asarray(walk[::-1], dtype=np.int64)
        if progress is not None:
            progress(min(1.0, (start + len(block)) / len(sources)))
    return [p for p in paths if p is not None]


def astar(graph: GridGraph, source: int, target: int) -> IntArray | None:
    """The optimal node path from `source` to `target` (None where none joins them): `astar_many` for one."""
    return astar_many(graph, [(source, target)])[0]


def astar_many(graph: GridGraph, pairs: Sequence[tuple[int, int]]) -> list[IntArray | None]:
    """A* for every (source, target) pair, in order: each the optimal node path, or None where the two
    are not connected.

    The heuristic is the straight-line distance (admissible and consistent: edges weigh at least their
    length, as on a grid with clearance), or on an orthogonal grid the L1 distance (as admissible there,
    since every edge moves along one axis, and far tighter in many dimensions), the short way round on
    axes that wrap. Ties are broken as the pure-Python A* it replaced broke them (by cost, then node),
with estimates computed in the same arithmetic, so it returns that A*'s very paths: on a grid ties are
many, and on a grid whose edges were checked coarser than the checker (`edge_resolution`), another of
the equally short paths may clip an obstacle the first did not."""
    if not len(pairs):
        return []
    adjacency = graph.adjacency
    wraps = graph.continuous if graph.continuous is not None else np.zeros(len(graph.shape), dtype=bool)
    ends = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    # The CSR arrays as they are (scipy's int32 indices): a copy of an arm grid's would cost more than
    # its searches.
    arrays = _borrow(graph)
    nodes, starts = _astar_search(
        adjacency.indptr, adjacency.indices, np.asarray(adjacency.data, dtype=np.float64),
        np.asarray(graph.lo, dtype=np.float64), np.asarray(graph.shape, dtype=np.int64),
        np.asarray(graph.spacing, dtype=np.float64), np.asarray(wraps, dtype=np.bool_),
        graph.connectivity == "orthogonal", ends, *arrays,
    )
    graph.scratch.put(arrays)  # as they came: each search resets what it touched (not after an error)
    return [nodes[a:b].copy() if b > a else None for a, b in zip(starts[:-1].tolist(), starts[1:].tolist())]


@njit(cache=True, nogil=True)
def _estimate(node: int, goal: NDArray[np.float64], lo: NDArray[np.float64], shape: NDArray[np.int64],
              spacing: NDArray[np.float64], wraps: NDArray[np.bool_], orthogonal: bool,
              offset: NDArray[np.float64]) -> float:
    """The heuristic from `node` (row-major, as `np.unravel_index`) to the configuration `goal`, in the
    arithmetic of `GridGraph.coordinates` and `GridGraph.difference`, summed axis by axis in order (as
    numpy sums a row), so that ties between equal estimates fall as they would in numpy."""
    rest = node
    for d in range(shape.shape[0] - 1, -1, -1):
        offset[d] = goal[d] - (lo[d] + (rest % shape[d] + 0.5) * spacing[d])
        rest //= shape[d]
        if wraps[d]:
            period = spacing[d] * shape[d]
            offset[d] = offset[d] - period * math.ceil(offset[d] / period - 0.5)
    total = 0.0
    for d in range(shape.shape[0]):
        total += abs(offset[d]) if orthogonal else offset[d] * offset[d]
    return total if orthogonal else math.sqrt(total)


@njit(cache=True, nogil=True)
def _before(f: NDArray[np.float64], g: NDArray[np.float64], node: NDArray[np.int64], i: int, j: int) -> bool:
    """Whether heap entry i comes out before j: the lower estimate, then the lower cost, then the lower node."""
    return bool(f[i] < f[j] or (f[i] == f[j] and (g[i] < g[j] or (g[i] == g[j] and node[i] < node[j]))))


@njit(cache=True, nogil=True)
def _swap(f: NDArray[np.float64], g: NDArray[np.float64], node: NDArray[np.int64], i: int, j: int) -> None:
    f[i], f[j] = f[j], f[i]
    g[i], g[j] = g[j], g[i]
    node[i], node[j] = node[j], node[i]


def _borrow(graph: GridGraph) -> tuple[NDArray[np.float64], IntArray, NDArray[np.bool_]]:
    """A search's cost, parent and closed arrays for `graph`, unvisited: one a previous search handed
    back, else new. A single A* plan on arm4's 2.5 M nodes spent some 15 ms filling new ones."""
    try:
        return graph.scratch.get_nowait()
    except queue.Empty:
        n = graph.adjacency.shape[0]
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64), np.zeros(n, dtype=np.bool_)


@njit(cache=True, nogil=True)
def _astar_search(
    indptr: NDArray[np.integer[Any]], indices: NDArray[np.integer[Any]], weights: NDArray[np.float64],
    lo: NDArray[np.float64], shape: NDArray[np.int64], spacing: NDArray[np.float64], wraps: NDArray[np.bool_],
    orthogonal: bool, pairs: NDArray[np.int64], cost: NDArray[np.float64], parent: NDArray[np.int64],
    closed: NDArray[np.bool_],
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """`astar_many`'s searches: every pair's node path, concatenated (source first), and where each
    begins (an empty one: not connected). `cost`, `parent` and `closed` come unvisited (inf, -1, False)
    and are left so: a search resets only the entries it touched, so it costs what it expands, not the
    grid's size."""
    touched = np.empty(1024, dtype=np.int64)
    heap_f, heap_g = np.empty(1024), np.empty(1024)
    heap_node = np.empty(1024, dtype=np.int64)
    out = np.empty(1024, dtype=np.int64)
    starts = np.zeros(pairs.shape[0] + 1, dtype=np.int64)
    goal, offset = np.empty(shape.shape[0]), np.empty(shape.shape[0])
    used = 0
    for p in range(pairs.shape[0]):
        source, target = pairs[p, 0], pairs[p, 1]
        rest = target
        for d in range(shape.shape[0] - 1, -1, -1):
            goal[d] = lo[d] + (rest % shape[d] + 0.5) * spacing[d]
            rest //= shape[d]
        cost[source] = 0.0
        parent[source] = source
        touched[0] = source
        n_touched = 1
        heap_f[0] = _estimate(source, goal, lo, shape, spacing, wraps, orthogonal, offset)
        heap_g[0], heap_node[0] = 0.0, source
        size = 1
        reached = False
        while size > 0:
            node, g_node = heap_node[0], heap_g[0]
            size -= 1  # pop: the last entry sifts down from the root
            if size > 0:
                heap_f[0], heap_g[0], heap_node[0] = heap_f[size], heap_g[size], heap_node[size]
                i = 0
                while True:
                    left, best = 2 * i + 1, i
                    if left < size and _before(heap_f, heap_g, heap_node, left, best):
                        best = left
                    if left + 1 < size and _before(heap_f, heap_g, heap_node, left + 1, best):
                        best = left + 1
                    if best == i:
                        break
                    _swap(heap_f, heap_g, heap_node, i, best)
                    i = best
            if closed[node] or g_node > cost[node]:
                continue
            if node == target:
                reached = True
                break
            closed[node] = True
            for e in range(indptr[node], indptr[node + 1]):
                nxt = indices[e]
                new = g_node + weights[e]
                if closed[nxt] or new >= cost[nxt]:
                    continue
                if cost[nxt] == np.inf:
                    if n_touched == touched.shape[0]:
                        touched = np.concatenate((touched, np.empty_like(touched)))
                    touched[n_touched] = nxt
                    n_touched += 1
                cost[nxt] = new
                parent[nxt] = node
                if size == heap_f.shape[0]:
                    heap_f = np.concatenate((heap_f, np.empty_like(heap_f)))
                    heap_g = np.concatenate((heap_g, np.empty_like(heap_g)))
                    heap_node = np.concatenate((heap_node, np.empty_like(heap_node)))
                i = size  # push: sift up from the end
                heap_f[i] = new + _estimate(nxt, goal, lo, shape, spacing, wraps, orthogonal, offset)
                heap_g[i], heap_node[i] = new, nxt
                size += 1
                while i > 0:
                    up = (i - 1) // 2
                    if not _before(heap_f, heap_g, heap_node, i, up):
                        break
                    _swap(heap_f, heap_g, heap_node, i, up)
                    i = up
        if reached:
            length = 1
            node = target
            while node != source:
                node = parent[node]
                length += 1
            while used + length > out.shape[0]:
                out = np.concatenate((out, np.empty_like(out)))
            node = target
            for k in range(length - 1, -1, -1):
                out[used + k] = node
                node = parent[node]
            used += length
        starts[p + 1] = used
        for k in range(n_touched):
            node = touched[k]
            cost[node], parent[node], closed[node] = np.inf, -1, False
    return out[:used], starts


def node_path_length(graph: GridGraph, path: IntArray) -> float:
    pts = graph.coordinates(path)
    return float(np.sum(np.linalg.norm(graph.difference(pts[:-1], pts[1:]), axis=1)))
