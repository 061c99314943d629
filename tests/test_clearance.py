"""Oracle paths with a clearance: they keep their distance from obstacles where the map leaves room,
stay valid, and leave the grid the planners search (true lengths) as it was."""

from __future__ import annotations

import numpy as np
import pytest

from oraclenet.errors import SpecError
from oraclenet.oracle.clearance import clearance_map, with_clearance
from oraclenet.oracle.dataset import generate_shard
from oraclenet.oracle.grid import make_grid
from oraclenet.oracle.labelling import label_paths
from oraclenet.progress import ignore
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec
from tests.support import random_free_points, tiny_raw


def _spec(clearance: float | None, paths: int = 120) -> EnvironmentSpec:
    return parse_spec(tiny_raw(oracle={**tiny_raw()["oracle"], "paths": paths, "clearance": clearance}))


def test_distances_are_measured_to_obstacles_and_bounds() -> None:
    spec = parse_spec(tiny_raw())
    graph = make_grid(spec, collision_checker(spec), ignore)
    cmap = clearance_map(graph, 2.0)
    # Nodes sit at cell centres 0.5, 1.5, ...: the wall fills x in [9, 11] up to y = 14.
    assert cmap.at(np.array([8.5, 5.5])) == pytest.approx(1.0)  # next to the wall
    assert cmap.at(np.array([0.5, 5.5])) == pytest.approx(1.0)  # next to the lower x bound
    assert cmap.at(np.array([5.5, 5.5])) == pytest.approx(4.0)  # the same row: the wall is nearer
    assert cmap.at(np.array([2.5, 5.5])) == pytest.approx(3.0)  # and here the bound is
    assert not cmap.segment_is_clear(np.array([5.5, 5.5]), np.array([8.5, 5.5]))  # ends against the wall
    assert cmap.segment_is_clear(np.array([5.5, 5.5]), np.array([5.5, 8.5]))


def test_paths_keep_their_distance_and_stay_valid() -> None:
    plain, clear = _spec(None), _spec(2.0)
    checker = collision_checker(plain)
    graph = make_grid(plain, checker, ignore)
    weights = graph.adjacency.copy()
    cmap = clearance_map(graph, 2.0)

    def near_share(spec: EnvironmentSpec) -> float:
        data = generate_shard(spec, 0, checker, graph)
        for p, raw in zip(data.paths, data.raw_paths):
            assert checker.path_is_free(p) and np.allclose(p[[0, -1]], raw[[0, -1]])
        inner = np.concatenate([p[2:-2] for p in data.paths if len(p) > 4])
        return float(np.mean(cmap.at(inner) < 1.5))

    optimal, kept_away = near_share(plain), near_share(clear)
    assert optimal > 0.1  # optimal paths hug the wall's corners and the bounds
    assert kept_away < optimal / 2  # a cramped map: where there is room
    assert (graph.adjacency != weights).nnz == 0  # the planners' grid keeps its true lengths


def test_near_edges_cost_more_and_far_ones_do_not() -> None:
    spec = parse_spec(tiny_raw())
    graph = make_grid(spec, collision_checker(spec), ignore)
    weighted, cmap = with_clearance(graph, 2.0)
    a, b = graph.adjacency.tocoo(), weighted.adjacency.tocoo()
    assert np.array_equal(a.row, b.row) and np.array_equal(a.col, b.col)
    far = np.minimum(cmap.distance[a.row], cmap.distance[a.col]) >= 2.0
    assert np.allclose(b.data[far], a.data[far]) and np.all(b.data[~far] > a.data[~far])


def test_clearance_needs_the_grid_oracle_and_its_default_keeps_the_hash() -> None:
    with pytest.raises(SpecError, match="clearance needs the grid oracle"):
        parse_spec(tiny_raw(oracle={"kind": "ompl", "paths": 10, "clearance": 1.0}))
    assert parse_spec(tiny_raw()).spec_hash() == _spec(None, 300).spec_hash()
    assert _spec(2.0, 300).dataset_hash() != _spec(None, 300).dataset_hash()


def test_aggregation_labels_keep_their_distance_as_the_dataset_does() -> None:
    plain, clear = _spec(None), _spec(2.0)
    checker = collision_checker(plain)
    graph = make_grid(plain, checker, ignore)
    cmap = clearance_map(graph, 2.0)
    rng = np.random.default_rng(3)
    points = random_free_points(checker, 80, rng)
    pairs = [(points[i], points[i + 40]) for i in range(40)]

    def near_share(spec: EnvironmentSpec) -> float:
        labels = [p for p in label_paths(spec, checker, pairs, graph=graph) if p is not None and len(p) > 4]
        assert all(checker.path_is_free(p) for p in labels)
        return float(np.mean(cmap.at(np.concatenate([p[2:-2] for p in labels])) < 1.5))

    assert near_share(clear) < near_share(plain) / 2
