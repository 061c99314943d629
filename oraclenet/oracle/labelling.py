"""The oracle as a teacher: the optimal (grid) or simplified (OMPL) path from any state to any target,
shortened and resampled exactly as the dataset's paths are, so a state the learner reached and got wrong
becomes one more training path (data aggregation, `oraclenet.imitation`).

Grid oracle: each state gets its own A* search to its own target (a branch's target is the other
branch's head, so states rarely share one), all of them in one compiled call (`astar_many`), which
costs what the searches expand rather than a Dijkstra tree over the whole grid per target (a second or
so on an arm's millions of nodes). A state enters the grid at its nearest node a free motion
reaches, and the path leaves it the same way to the target.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.clearance import oracle_graph
from oraclenet.oracle.dataset import postprocess_paths
from oraclenet.oracle.grid import GridGraph, entry_node
from oraclenet.oracle.search import astar_many
from oraclenet.oracle.sphere_clearance import ClearanceLevels, oracle_path, sphere_clearance
from oraclenet.progress import ProgressFn, ignore
from oraclenet.spec import EnvironmentSpec

__all__ = ["label_paths"]

Array = NDArray[np.float64]
Pairs = Sequence[tuple[Array, Array]]  # (state, target)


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
        keep = sphere_clearance(checker, spec.oracle)  # as the dataset's paths, too
        clear = keep.shortcut_keeps if keep is not None else None
        raw = _ompl_labels(spec, checker, pairs, keep, rng or np.random.default_rng(0))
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

    for (i, _, _), nodes in zip(todo, astar_many(graph, [(a, b) for _, a, b in todo])):
        if nodes is not None:
            s, t = pairs[i]
            out[i] = np.vstack([s, graph.coordinates(nodes), t])
    return out


def _ompl_labels(
    spec: EnvironmentSpec, checker: CollisionChecker, pairs: Pairs, keep: ClearanceLevels | None,
    rng: np.random.Generator,
) -> list[Array | None]:
    out: list[Array | None] = []
    for s, t in pairs:
        result = oracle_path(spec, checker, keep, rng, s, t)
        out.append(result.path if result.exact else None)
    return out
