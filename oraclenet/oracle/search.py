"""The oracle: optimal paths on the c-space grid.

`astar` answers one query, as the paper's oracle does. `shortest_paths` answers many at once with
Dijkstra from every distinct source (scipy.sparse.csgraph, in C): on the same graph with the same
edge weights it returns paths exactly as short, far faster.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable

import numpy as np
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
    """A* with the straight-line heuristic (admissible and consistent: edges weigh their length), or on
    an orthogonal grid the L1 distance (as admissible there, since every edge moves along one axis, and
    far tighter in many dimensions).

    The heuristic of every node is computed at once in numpy (tens of ms on a million nodes), so the
    search loop is plain Python over lists: a few µs an expansion."""
    indptr, indices, weights = graph.adjacency.indptr, graph.adjacency.indices, graph.adjacency.data
    offsets = graph.difference(graph.node_coordinates, graph.node_coordinates[target])
    h = np.abs(offsets).sum(axis=1) if graph.connectivity == "orthogonal" else np.linalg.norm(offsets, axis=1)
    g = {source: 0.0}
    parent = {source: source}
    heap = [(float(h[source]), 0.0, source)]
    closed: set[int] = set()
    while heap:
        _, cost, node = heapq.heappop(heap)
        if node == target:
            walk = [node]
            while node != source:
                node = parent[node]
                walk.append(node)
            return np.asarray(walk[::-1], dtype=np.int64)
        if node in closed:
            continue
        closed.add(node)
        lo, hi = int(indptr[node]), int(indptr[node + 1])
        for nxt, w, hn in zip(indices[lo:hi].tolist(), weights[lo:hi].tolist(), h[indices[lo:hi]].tolist()):
            new = cost + w
            if new < g.get(nxt, math.inf):
                g[nxt] = new
                parent[nxt] = node
                heapq.heappush(heap, (new + hn, new, nxt))
    return None


def node_path_length(graph: GridGraph, path: IntArray) -> float:
    pts = graph.coordinates(path)
    return float(np.sum(np.linalg.norm(graph.difference(pts[:-1], pts[1:]), axis=1)))
