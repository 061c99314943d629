"""The oracle as a teacher: the optimal (grid) or simplified (OMPL) path from any state to any target,
shortened and resampled exactly as the dataset's paths are, so a state the learner reached and got wrong
becomes one more training path (data aggregation, `oraclenet.imitation`).

Grid oracle: each target's Dijkstra tree gives the optimal continuation from every free node, so one search
labels every state aimed at that target; on grids too large for one search per target (an arm's millions
of nodes) each pair gets an A* search instead. A state enters the grid at its nearest node a free motion
reaches, and the path leaves it the same way to the target.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.sparse.csgraph import dijkstra

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.clearance import oracle_graph
from oraclenet.oracle.dataset import postprocess_paths
from oraclenet.oracle.grid import GridGraph, entry_node
from oraclenet.oracle.ompl import ompl_plan
from oraclenet.oracle.search import astar
from oraclenet.progress import ProgressFn, ignore
from oraclenet.spec import EnvironmentSpec

__all__ = ["DIJKSTRA_MAX_NODES", "label_paths"]

Array = NDArray[np.float64]
Pairs = Sequence[tuple[Array, Array]]  # (state, target)
# Up to this many grid nodes, one Dijkstra search per distinct target (about 1 ms on 10⁴ nodes); beyond, A*.
DIJKSTRA_MAX_NODES = 250_000


def label_paths(
    spec: EnvironmentSpec,
    checker: CollisionChecker,
    pairs: Pairs,
    *,
    graph: GridGraph | None = None,
    rng: np.random.Generator | None = None,
    progress: ProgressFn = ignore,
) -> list[Array | None]:
    """The oracle's path from each valid state to its valid target (None where the oracle finds none), as
    a training path: shortened and resampled as `spec.oracle` asks."""
    if not pairs:
        return []
    clear = None
    if spec.oracle.kind == "grid":
        if graph is None:
            raise ValueError("a grid oracle labels with its grid: pass `graph`")
        graph, clear = oracle_graph(graph, spec.oracle.clearance)  # as the dataset's paths, so the labels
        raw = _grid_labels(graph, checker, pairs)
    else:
        raw = _ompl_labels(spec, checker, pairs, rng or np.random.default_rng(0))
    edges = spec.oracle.edge_resolution
    coarse = spec.oracle.kind == "grid" and edges is not None and edges > checker.resolution
    found = [(i, p) for i, p in enumerate(raw) if p is not None]
    done = postprocess_paths(spec, checker, [p for _, p in found], progress, checker.path_is_free if coarse else None,
                             clear)
    out: list[Array | None] = [None] * len(pairs)
    for (i, _), p in zip(found, done):
        out[i] = p
    return out


def _grid_labels(graph: GridGraph, checker: CollisionChecker, pairs: Pairs) -> list[Array | None]:
    out: list[Array | None] = [None] * len(pairs)
    todo: list[tuple[int, int, int]] = []  # (pair, entry node of the state, entry node of the target)
    for i, (s, t) in enumerate(pairs):
        a, b = entry_node(graph, s, checker.motion_is_free), entry_node(graph, t, checker.motion_is_free)
        if a is not None and b is not None:
            todo.append((i, a, b))

    def found(i: int, nodes: NDArray[np.int64] | None) -> None:
        if nodes is not None:
            s, t = pairs[i]
            out[i] = np.vstack([s, graph.coordinates(nodes), t])

    if graph.size > DIJKSTRA_MAX_NODES:
        for i, a, b in todo:
            found(i, astar(graph, a, b))
        return out
    by_target: dict[int, list[tuple[int, int]]] = {}
    for i, a, b in todo:
        by_target.setdefault(b, []).append((i, a))
    targets = sorted(by_target)
    chunk = max(1, (64 << 20) // (8 * graph.size))  # predecessor rows kept to about 64 MB
    for first in range(0, len(targets), chunk):
        block = targets[first : first + chunk]
        _, predecessors = dijkstra(graph.adjacency, directed=True, indices=block, return_predecessors=True)
        for row, target in enumerate(block):
            for i, a in by_target[target]:
                found(i, _walk(predecessors[row], a, target))
    return out


def _walk(predecessors: NDArray[np.int32], node: int, target: int) -> NDArray[np.int64] | None:
    """The node path from `node` to the root `target` of a Dijkstra tree, or None if not connected."""
    walk = [node]
    while node != target:
        node = int(predecessors[node])
        if node < 0:
            return None
        walk.append(node)
    return np.asarray(walk, dtype=np.int64)


def _ompl_labels(
    spec: EnvironmentSpec, checker: CollisionChecker, pairs: Pairs, rng: np.random.Generator
) -> list[Array | None]:
    space, settings = checker.space, spec.oracle
    out: list[Array | None] = []
    for s, t in pairs:
        result = ompl_plan(
            space.lo, space.hi, s, t,
            is_valid=checker.is_valid, segment_is_free=checker.segment_is_free, algorithm=settings.ompl_planner,
            time_s=settings.ompl_time_s, seed=int(rng.integers(1, 2**31)), simplify=True, continuous=space.continuous,
        )
        out.append(result.path if result.exact else None)
    return out
