"""The oracle's c-space grid: nodes at cell centres, edges only between free neighbours, no corner cutting."""

from __future__ import annotations

import numpy as np
import pytest

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.grid import GridGraph, build_grid, neighbour_offsets
from oraclenet.robots import collision_checker
from oraclenet.spec import parse_spec
from tests.support import tiny_raw


def test_neighbour_offsets_cover_each_undirected_neighbour_once() -> None:
    for dof, connectivity, count in [(2, "orthogonal", 2), (2, "full", 4), (3, "full", 13), (3, "orthogonal", 3)]:
        offsets = neighbour_offsets(dof, connectivity)
        assert len(offsets) == count
        both = {tuple(o) for o in offsets} | {tuple(-o) for o in offsets}
        assert len(both) == 2 * count  # no offset is the negative of another
        assert all(np.abs(o).max() == 1 for o in offsets)


def test_grid_nodes_sit_at_cell_centres(tiny_checker: CollisionChecker) -> None:
    graph = build_grid(tiny_checker, 20, "full")
    assert graph.shape == (20, 20) and graph.size == 400
    assert np.allclose(graph.coordinates([0, 1, 20, 399]), [[0.5, 0.5], [0.5, 1.5], [1.5, 0.5], [19.5, 19.5]])
    # occupancy is the checker's verdict at each centre
    assert np.array_equal(graph.free, tiny_checker.are_valid(graph.coordinates(np.arange(400))))


def test_every_edge_joins_free_nodes_by_a_free_motion_and_weighs_its_length(tiny_checker: CollisionChecker) -> None:
    graph = build_grid(tiny_checker, 20, "full")
    adj = graph.adjacency.tocoo()
    assert (graph.adjacency != graph.adjacency.T).nnz == 0  # undirected
    assert adj.nnz > 0
    assert graph.free[adj.row].all() and graph.free[adj.col].all()
    a, b = graph.coordinates(adj.row), graph.coordinates(adj.col)
    assert np.allclose(adj.data, np.linalg.norm(a - b, axis=1))
    di = np.abs(np.array(np.unravel_index(adj.row, graph.shape)) - np.array(np.unravel_index(adj.col, graph.shape)))
    assert di.max() == 1  # neighbours only
    assert all(tiny_checker.segment_is_free(x, y) for x, y in zip(a[::7], b[::7]))


def _corner_spec(**overrides: object) -> CollisionChecker:
    # A small box that covers the node (6.5, 5.5) only; the diagonal (5.5, 5.5) -> (6.5, 6.5) misses it.
    box = {"type": "box", "size": [0.6, 0.6, 2], "pose": {"xyz": [6.5, 5.5, 0]}}
    return collision_checker(parse_spec(tiny_raw(obstacles=[box], **overrides)))


def _node(graph: GridGraph, i: int, j: int) -> int:
    return int(np.ravel_multi_index((i, j), graph.shape))


def test_diagonal_edges_never_cut_an_obstacle_corner() -> None:
    checker = _corner_spec()
    graph = build_grid(checker, 20, "full")
    assert not graph.free[_node(graph, 6, 5)]
    assert checker.segment_is_free([5.5, 5.5], [6.5, 6.5])  # the straight motion itself misses the box
    assert graph.adjacency[_node(graph, 5, 5), _node(graph, 6, 6)] == 0
    assert graph.adjacency[_node(graph, 7, 6), _node(graph, 6, 5)] == 0
    assert graph.adjacency[_node(graph, 5, 5), _node(graph, 5, 6)] > 0  # the orthogonal detour exists
    # In general: a diagonal edge has both corner nodes of its cell free.
    adj = graph.adjacency.tocoo()
    ui = np.array(np.unravel_index(adj.row, graph.shape)).T
    vi = np.array(np.unravel_index(adj.col, graph.shape)).T
    diagonal = np.all(ui != vi, axis=1)
    assert diagonal.any()
    c1 = np.ravel_multi_index((ui[diagonal, 0], vi[diagonal, 1]), graph.shape)
    c2 = np.ravel_multi_index((vi[diagonal, 0], ui[diagonal, 1]), graph.shape)
    assert graph.free[c1].all() and graph.free[c2].all()


def test_orthogonal_connectivity_has_no_diagonals() -> None:
    box = {"type": "box", "size": [0.6, 0.6, 2], "pose": {"xyz": [7, 5, 0]}}  # covers the node (7, 5) only
    checker = collision_checker(parse_spec(tiny_raw(obstacles=[box])))
    graph = build_grid(checker, 10, "orthogonal")
    adj = graph.adjacency.tocoo()
    d = np.abs(np.array(np.unravel_index(adj.row, graph.shape)) - np.array(np.unravel_index(adj.col, graph.shape)))
    assert np.all(d.sum(axis=0) == 1)
    # free 10 x 10 grid but one node: 2 * 10 * 9 edges, less the 4 of the blocked node (7, 5), cell (3, 2)
    assert not graph.free[_node(graph, 3, 2)] and graph.free.sum() == 99
    assert adj.nnz // 2 == 2 * 10 * 9 - 4


def test_nearest_nodes_are_free_and_sorted(tiny_checker: CollisionChecker) -> None:
    graph = build_grid(tiny_checker, 20, "full")
    q = np.array([8.7, 3.2])  # beside the wall
    nodes = graph.nearest_nodes(q, 6)
    assert len(nodes) == 6
    assert graph.free[nodes].all()
    d = np.linalg.norm(graph.coordinates(nodes) - q, axis=1)
    assert np.all(np.diff(d) >= 0)
    free_d = np.linalg.norm(graph.coordinates(np.flatnonzero(graph.free)) - q, axis=1)
    assert d[0] == pytest.approx(free_d.min())
    assert len(graph.nearest_nodes([20.0, 20.0], 3)) == 3  # a corner of the bounds


def test_batched_edge_checks_equal_one_motion_at_a_time() -> None:
    from oraclenet.builtins import builtin_spec
    from oraclenet.oracle.grid import motions_are_free

    checker = collision_checker(builtin_spec("arm3"))
    rng = np.random.default_rng(0)
    a = checker.space.sample(rng, 400)
    b = checker.space.wrap(a + rng.normal(scale=0.3, size=a.shape))
    ok = checker.are_valid(a) & checker.are_valid(b)
    a, b = a[ok], b[ok]
    expected = np.array([checker.motion_is_free(x, y) for x, y in zip(a, b)])
    assert 0 < expected.mean() < 1
    assert np.array_equal(motions_are_free(checker, a, b), expected)
