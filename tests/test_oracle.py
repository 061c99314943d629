"""The oracle's optimality, checked against a shortest-path search written here from the free mask alone."""

from __future__ import annotations

import heapq
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy.sparse.csgraph import dijkstra

from oraclenet.builtins import builtin_spec
from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.clearance import with_clearance
from oraclenet.oracle.grid import GridGraph, build_grid
from oraclenet.oracle.search import astar, astar_many, node_path_length, sample_node_pairs, shortest_paths
from oraclenet.robots import collision_checker
from oraclenet.spec import parse_spec
from tests.support import tiny_raw

N = 20
Cell = tuple[int, int]
Edges = dict[Cell, list[tuple[Cell, float]]]


def reference_graph(checker: CollisionChecker, n: int) -> Edges:
    """The 8-neighbour grid built from scratch: an edge joins free neighbours whose straight motion is
    free; a diagonal needs both corner cells free too."""
    lo, h = checker.space.lo, checker.space.extent / n

    def centre(i: int, j: int) -> np.ndarray:
        return lo + (np.array([i, j]) + 0.5) * h

    free = np.array([[checker.is_valid(centre(i, j)) for j in range(n)] for i in range(n)])
    edges: Edges = {}
    for i in range(n):
        for j in range(n):
            edges[i, j] = []
            if not free[i, j]:
                continue
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    a, b = i + di, j + dj
                    if (di, dj) == (0, 0) or not (0 <= a < n and 0 <= b < n) or not free[a, b]:
                        continue
                    if di and dj and not (free[a, j] and free[i, b]):
                        continue
                    if checker.segment_is_free(centre(i, j), centre(a, b)):
                        edges[i, j].append(((a, b), math.hypot(di * h[0], dj * h[1])))
    return edges


def reference_distances(edges: Edges, source: Cell) -> dict[Cell, float]:
    """Plain Dijkstra with heapq."""
    dist = {source: 0.0}
    heap = [(0.0, source)]
    while heap:
        d, node = heapq.heappop(heap)
        if d > dist[node]:
            continue
        for nxt, w in edges[node]:
            if d + w < dist.get(nxt, math.inf) - 1e-12:
                dist[nxt] = d + w
                heapq.heappush(heap, (d + w, nxt))
    return dist


@pytest.fixture(scope="module")
def graph(tiny_checker: CollisionChecker) -> GridGraph:
    return build_grid(tiny_checker, N, "full")


def _cell(graph: GridGraph, node: int) -> Cell:
    """The (i, j) grid cell of a flat node index."""
    i, j = np.unravel_index(node, graph.shape)
    return int(i), int(j)


def _assert_contiguous(graph: GridGraph, path: np.ndarray, u: int, v: int) -> None:
    assert path[0] == u and path[-1] == v
    assert graph.free[path].all()
    for a, b in zip(path[:-1], path[1:]):
        assert graph.adjacency[a, b] > 0, f"{a} -> {b} is not an edge"


def test_shortest_paths_and_astar_are_optimal(graph: GridGraph, tiny_checker: CollisionChecker) -> None:
    rng = np.random.default_rng(3)
    pairs = sample_node_pairs(graph, 40, rng)
    # A few sources shared between pairs, as the dataset's many pairs share them.
    pairs[:5, 0] = pairs[0, 0]
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    paths = shortest_paths(graph, pairs)
    assert len(paths) == len(pairs)
    edges = reference_graph(tiny_checker, N)
    # The same graph: same edges, same weights.
    assert sum(len(e) for e in edges.values()) == graph.adjacency.nnz
    for (u, v), path in zip(pairs.tolist(), paths):
        _assert_contiguous(graph, path, u, v)
        dist = reference_distances(edges, _cell(graph, u))
        expected = dist[_cell(graph, v)]
        assert node_path_length(graph, path) == pytest.approx(expected, abs=1e-9)
        star = astar(graph, u, v)
        assert star is not None
        _assert_contiguous(graph, star, u, v)
        assert node_path_length(graph, star) == pytest.approx(expected, abs=1e-9)


def test_shortest_path_around_the_wall(graph: GridGraph) -> None:
    # Cells (8, 2) and (11, 2) sit either side of the wall x in [9, 11], y in [0, 14].
    u, v = (int(np.ravel_multi_index(c, graph.shape)) for c in [(8, 2), (11, 2)])
    path = shortest_paths(graph, np.array([[u, v]]))[0]
    pts = graph.coordinates(path)
    assert pts[:, 1].max() > 14  # it climbs over the wall's end
    assert node_path_length(graph, path) > 2 * 12  # at least up 12 and back down 12


def test_shortest_paths_reports_progress(graph: GridGraph) -> None:
    seen: list[float] = []
    pairs = sample_node_pairs(graph, 20, np.random.default_rng(0))
    shortest_paths(graph, pairs, progress=seen.append, chunk_bytes=12 * graph.size * 4)
    assert len(seen) >= 2 and seen[-1] == 1.0 and seen == sorted(seen)


def test_sample_node_pairs_distinct_free_and_connected(graph: GridGraph) -> None:
    pairs = sample_node_pairs(graph, 500, np.random.default_rng(0))
    assert pairs.shape == (500, 2)
    assert np.all(pairs[:, 0] != pairs[:, 1])
    assert graph.free[pairs].all()
    unordered = {tuple(sorted(p)) for p in pairs.tolist()}
    assert len(unordered) == 500
    # The seed decides the draw.
    again = sample_node_pairs(graph, 500, np.random.default_rng(0))
    assert np.array_equal(pairs, again)


def test_sample_node_pairs_never_joins_separate_components() -> None:
    # A wall across the whole space splits it into two components.
    wall = {"type": "box", "size": [2, 30, 2], "pose": {"xyz": [10, 10, 0]}}
    checker = collision_checker(parse_spec(tiny_raw(obstacles=[wall])))
    graph = build_grid(checker, 10, "full")
    pairs = sample_node_pairs(graph, 200, np.random.default_rng(0))
    x = graph.coordinates(pairs)[..., 0]
    assert np.all((x[:, 0] < 10) == (x[:, 1] < 10))
    assert astar(graph, 0, graph.size - 1) is None  # (1, 1) and (19, 19) lie on opposite sides
    with pytest.raises(ValueError, match="not connected"):
        shortest_paths(graph, np.array([[0, graph.size - 1]]))
    # 4 free columns of 10 on each side: 40 nodes each, 2 * C(40, 2) = 1560 joinable pairs.
    with pytest.raises(ValueError, match="1560"):
        sample_node_pairs(graph, 1561, np.random.default_rng(0))
    assert len(sample_node_pairs(graph, 1560, np.random.default_rng(0))) == 1560


def reference_astar(graph: GridGraph, source: int, target: int) -> list[int] | None:
    """A* as the oracle first ran it, in plain Python over heapq: entries (estimate, cost, node), so
    ties go to the lower cost, then the lower node; the heuristic from numpy over every node."""
    every = graph.coordinates(np.arange(graph.size))
    offsets = graph.difference(every, every[target])
    h = np.abs(offsets).sum(axis=1) if graph.connectivity == "orthogonal" else np.linalg.norm(offsets, axis=1)
    adj, cost, parent, closed = graph.adjacency, {source: 0.0}, {source: source}, set()
    heap = [(float(h[source]), 0.0, source)]
    while heap:
        _, g, node = heapq.heappop(heap)
        if node == target:
            walk = [node]
            while node != source:
                node = parent[node]
                walk.append(node)
            return walk[::-1]
        if node in closed:
            continue
        closed.add(node)
        for e in range(adj.indptr[node], adj.indptr[node + 1]):
            nxt, new = int(adj.indices[e]), g + float(adj.data[e])
            if new < cost.get(nxt, math.inf):
                cost[nxt], parent[nxt] = new, node
                heapq.heappush(heap, (new + float(h[nxt]), new, nxt))
    return None


@pytest.mark.parametrize("connectivity", ["orthogonal", "full"])
def test_astar_many_is_optimal_on_a_wrapping_grid_weighted_by_clearance(connectivity: str) -> None:
    # The aggregation labels an arm's states this way: its grid wraps on the base joint, its L1 or
    # straight-line heuristic must stay admissible under the clearance weights, and each search reuses
    # the arrays the searches before it touched.
    spec = builtin_spec("arm3")
    graph = build_grid(collision_checker(spec), 10, connectivity)
    weighted, _ = with_clearance(graph, 0.6)
    pairs = sample_node_pairs(weighted, 40, np.random.default_rng(5))
    found = astar_many(weighted, [(int(u), int(v)) for u, v in pairs])
    optimum = dijkstra(weighted.adjacency, directed=True, indices=pairs[:, 0])
    for k, ((u, v), path) in enumerate(zip(pairs.tolist(), found)):
        assert path is not None
        _assert_contiguous(weighted, path, u, v)
        cost = sum(weighted.adjacency[a, b] for a, b in zip(path[:-1], path[1:]))
        assert cost == pytest.approx(optimum[k, v], rel=1e-12)
        # Of the many equally short grid paths, the very one the first A* chose: where a grid's edges were
        # checked coarser than the checker, another may clip an obstacle that one did not.
        assert path.tolist() == reference_astar(weighted, u, v)
    assert found[0] is not None and astar(weighted, *pairs[0].tolist()) is not None


def test_astar_many_answers_none_only_for_the_unconnected_pair() -> None:
    wall = {"type": "box", "size": [2, 30, 2], "pose": {"xyz": [10, 10, 0]}}
    graph = build_grid(collision_checker(parse_spec(tiny_raw(obstacles=[wall]))), 10, "full")
    same_side = sample_node_pairs(graph, 2, np.random.default_rng(1)).tolist()
    across = (0, graph.size - 1)
    found = astar_many(graph, [tuple(same_side[0]), across, tuple(same_side[1])])
    assert found[1] is None
    for (u, v), path in zip(same_side, (found[0], found[2])):
        assert path is not None
        _assert_contiguous(graph, path, u, v)
        expected = node_path_length(graph, shortest_paths(graph, np.array([[u, v]]))[0])
        assert node_path_length(graph, path) == pytest.approx(expected, rel=1e-12)
    assert astar_many(graph, []) == []


def test_searches_one_after_another_and_side_by_side_leave_the_grid_as_they_found_it() -> None:
    # A search borrows the grid's cost, parent and closed arrays and hands them back (the A* planner's
    # threads share a grid): a search that touched a whole component and found no way across, or one
    # running beside it, must leave the next one nothing of its own.
    wall = {"type": "box", "size": [2, 30, 2], "pose": {"xyz": [10, 10, 0]}}
    graph = build_grid(collision_checker(parse_spec(tiny_raw(obstacles=[wall]))), 12, "full")
    pairs = [tuple(p) for p in sample_node_pairs(graph, 24, np.random.default_rng(3)).tolist()]
    expected = [reference_astar(graph, u, v) for u, v in pairs]
    for (u, v), path in zip(pairs, expected):
        assert astar(graph, 0, graph.size - 1) is None  # across the wall: every node on one side visited
        found = astar(graph, u, v)
        assert found is not None and found.tolist() == path

    def search(k: int) -> list[list[int] | None]:
        out = []
        for u, v in pairs[k::4]:
            found = astar(graph, u, v)
            out.append(None if found is None else found.tolist())
        return out

    with ThreadPoolExecutor(4) as pool:
        answers = list(pool.map(search, range(4)))
    for k in range(4):
        assert answers[k] == expected[k::4]


def test_sample_node_pairs_needs_two_free_nodes() -> None:
    block = {"type": "box", "size": [40, 40, 2], "pose": {"xyz": [10, 10, 0]}}
    checker = collision_checker(parse_spec(tiny_raw(obstacles=[block])))
    graph = build_grid(checker, 4, "full")
    with pytest.raises(ValueError, match="fewer than two"):
        sample_node_pairs(graph, 1, np.random.default_rng(0))


def test_source_targets_share_a_component_and_are_distinct(graph: GridGraph) -> None:
    from scipy.sparse.csgraph import connected_components

    from oraclenet.oracle.search import sample_source_targets

    pairs = sample_source_targets(graph, 95, 10, np.random.default_rng(0))
    _, labels = connected_components(graph.adjacency, directed=False)
    assert len(pairs) == 95 and len(np.unique(pairs[:, 0])) == 10
    assert np.all(labels[pairs[:, 0]] == labels[pairs[:, 1]]) and np.all(pairs[:, 0] != pairs[:, 1])
    assert len({tuple(p) for p in pairs.tolist()}) == 95
    assert graph.free[pairs].all()
