"""Continuous (wrapping) c-space axes: differences, interpolation, the grid's seam, and the network's inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oraclenet.geometry.paths import resample
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.learning.network import Normalisation
from oraclenet.learning.training import _sequences
from oraclenet.oracle.grid import build_grid
from oraclenet.oracle.search import astar, node_path_length, shortest_paths
from oraclenet.robots import collision_checker
from oraclenet.spec import parse_spec
from tests.support import repair
from tests.test_robots import arm_raw

TWO_PI = 2 * math.pi
ARM_BOUNDS = [[0.0, TWO_PI], [-math.pi, math.pi], [-math.pi, math.pi]]


def arm_space() -> ConfigurationSpace:
    return ConfigurationSpace(ARM_BOUNDS, [True, False, False])


def test_difference_is_the_shortest_signed_angle_on_continuous_axes() -> None:
    space = arm_space()
    a, b = np.array([0.1, 0.1, 0.0]), np.array([TWO_PI - 0.1, -0.1, 0.0])
    assert space.difference(a, b) == pytest.approx([-0.2, -0.2, 0.0])
    assert space.difference(b, a) == pytest.approx([0.2, 0.2, 0.0])
    assert float(space.distance(a[:1].tolist() + [0, 0], b[:1].tolist() + [0, 0])) == pytest.approx(0.2)
    # Exactly half a turn is +π, never −π; batched rows work too.
    d = space.difference(np.zeros((2, 3)), np.array([[math.pi, 0, 0], [3 * math.pi / 2, 0, 0]]))
    assert d[:, 0] == pytest.approx([math.pi, -math.pi / 2])
    # Non-continuous axes are plain differences, even across their bounds.
    assert space.difference([0, -3, 0], [0, 3, 0])[1] == pytest.approx(6.0)
    assert space.path_length([[0.1, 0, 0], [TWO_PI - 0.1, 0, 0], [0.1, 0, 0]]) == pytest.approx(0.4)


def test_wrap_maps_continuous_axes_into_the_bounds() -> None:
    space = arm_space()
    assert space.wrap([TWO_PI + 0.3, 0.5, -0.5]) == pytest.approx([0.3, 0.5, -0.5])
    assert space.wrap([-0.3, 4.0, 0.0]) == pytest.approx([TWO_PI - 0.3, 4.0, 0.0])  # other axes untouched
    assert space.wrap([TWO_PI, 0, 0])[0] == pytest.approx(0.0)
    rows = space.wrap(np.array([[7.0, 0, 0], [-7.0, 0, 0]]))
    assert (rows[:, 0] >= 0).all() and (rows[:, 0] < TWO_PI).all()


def test_without_continuous_axes_nothing_changes() -> None:
    plain = ConfigurationSpace([[0, 20], [0, 20]])
    assert not plain.wraps and not plain.continuous.any()
    q = np.array([25.0, -3.0])
    assert plain.wrap(q) is q
    a, b = np.array([1.0, 1.0]), np.array([19.0, 2.0])
    assert np.array_equal(plain.difference(a, b), b - a)
    pts = plain.interpolate(a, b, 0.5)
    np.testing.assert_allclose(pts, a + np.linspace(0, 1, len(pts))[:, None] * (b - a), rtol=0, atol=1e-12)
    assert np.array_equal(pts[0], a) and np.linalg.norm(pts[-1] - b) < 1e-12
    with pytest.raises(ValueError, match="2π"):
        ConfigurationSpace([[0, 20], [0, 20]], [True, False])


def test_interpolation_across_the_seam_stays_in_bounds_with_short_steps() -> None:
    space = arm_space()
    a, b = np.array([0.2, 0.0, 0.0]), np.array([TWO_PI - 0.3, 0.1, 0.0])
    pts = space.interpolate(a, b, 0.05)
    assert pts[0] == pytest.approx(a) and pts[-1] == pytest.approx(b)
    assert space.contains(pts).all()
    steps = space.distance(pts[:-1], pts[1:])
    assert (steps <= 0.05 + 1e-12).all()
    assert float(steps.sum()) == pytest.approx(math.hypot(0.5, 0.1))  # the short way round, not ~5.8
    out = resample(np.stack([a, b]), 0.1, space)
    assert space.contains(out).all() and out[-1] == pytest.approx(b)


def test_checker_from_spec_uses_the_specs_continuous_axes() -> None:
    checker = collision_checker(parse_spec(arm_raw()))
    assert checker.space.continuous.tolist() == [True, False, False]


def _seam_grid(n: int = 8):  # type: ignore[no-untyped-def]
    raw = arm_raw(obstacles=[], collision={"resolution": 0.2})
    checker = collision_checker(parse_spec(raw))
    return checker, build_grid(checker, n, "full")


@pytest.mark.parametrize("connectivity", ["orthogonal", "full"])
def test_the_grid_joins_first_and_last_nodes_on_continuous_axes(connectivity: str) -> None:
    raw = arm_raw(obstacles=[], collision={"resolution": 0.2})
    checker = collision_checker(parse_spec(raw))
    n = 6
    graph = build_grid(checker, n, connectivity)
    adj = graph.adjacency
    first = int(np.ravel_multi_index((0, 2, 3), graph.shape))
    last = int(np.ravel_multi_index((n - 1, 2, 3), graph.shape))
    assert adj[first, last] == pytest.approx(TWO_PI / n)  # its c-space length, by the wrapped difference
    assert adj[last, first] == pytest.approx(TWO_PI / n)
    # No wrap on the other (non-continuous) axes.
    lo1 = int(np.ravel_multi_index((2, 0, 3), graph.shape))
    hi1 = int(np.ravel_multi_index((2, n - 1, 3), graph.shape))
    assert adj[lo1, hi1] == 0
    # Every edge's weight is the wrapped distance between its nodes, and every node (free space) has
    # as many neighbours as its non-continuous axes allow.
    coo = adj.tocoo()
    d = np.linalg.norm(graph.difference(graph.coordinates(coo.row), graph.coordinates(coo.col)), axis=1)
    assert np.allclose(coo.data, d)
    assert np.allclose(d, checker.space.distance(graph.coordinates(coo.row), graph.coordinates(coo.col)))
    degree = np.diff(adj.indptr)
    inner = int(np.ravel_multi_index((0, 2, 2), graph.shape))
    assert degree[inner] == (6 if connectivity == "orthogonal" else 26)
    # A non-wrapping grid over the same space has strictly fewer edges.
    flat = collision_checker(parse_spec(arm_raw(obstacles=[], continuous=None, collision={"resolution": 0.2})))
    assert build_grid(flat, n, connectivity).adjacency.nnz < adj.nnz


def test_oracle_paths_cross_the_seam() -> None:
    _, graph = _seam_grid(8)
    source = int(np.ravel_multi_index((0, 4, 4), graph.shape))
    target = int(np.ravel_multi_index((7, 4, 4), graph.shape))
    [path] = shortest_paths(graph, np.array([[source, target]]))
    assert path.tolist() == [source, target]  # one step across the seam
    assert node_path_length(graph, path) == pytest.approx(TWO_PI / 8)
    far = int(np.ravel_multi_index((6, 4, 4), graph.shape))
    near = int(np.ravel_multi_index((1, 4, 4), graph.shape))
    found = astar(graph, near, far)
    assert found is not None and len(found) == 4  # 1 → 0 → 7 → 6
    assert node_path_length(graph, found) == pytest.approx(3 * TWO_PI / 8)
    assert (
        graph.nearest_nodes([TWO_PI - 0.01, 0.2, 0.2], 1).tolist()
        == graph.nearest_nodes([TWO_PI - 0.02, 0.2, 0.2], 1).tolist()
    )


def test_normalisation_uses_the_wrapped_goal_offset() -> None:
    lo, hi = tuple(b[0] for b in ARM_BOUNDS), tuple(b[1] for b in ARM_BOUNDS)
    norm = Normalisation(lo, hi, 0.1, (True, False, False))
    x, goal = np.array([[0.1, 0.0, 0.0]]), np.array([[TWO_PI - 0.1, 0.0, 0.5]])
    offset = norm.features(x, goal, True)[0, 6:]
    assert offset == pytest.approx(np.array([-0.2, 0.0, 0.5]) / math.pi)
    plain = Normalisation(lo, hi, 0.1)
    assert plain.continuous == (False, False, False)
    assert plain.features(x, goal, True)[0, 6] == pytest.approx((TWO_PI - 0.2) / math.pi)
    # Stored with the checkpoint, and absent from older ones.
    assert Normalisation.from_dict(norm.to_dict()) == norm
    assert Normalisation.from_dict({"lo": list(lo), "hi": list(hi), "step": 0.1}) == plain
    # Training targets are wrapped steps too.
    path = np.array([[TWO_PI - 0.05, 0.0, 0.0], [0.05, 0.0, 0.0]])
    [(_, forward), (_, backward)] = _sequences([path], norm, True)
    assert forward[0] == pytest.approx([1.0, 0.0, 0.0]) and backward[0] == pytest.approx([-1.0, 0.0, 0.0])


def test_repair_steps_are_wrapped_into_the_bounds() -> None:
    checker = collision_checker(parse_spec(arm_raw(obstacles=[])))
    rng = np.random.default_rng(0)
    last = np.array([TWO_PI - 0.01, 0.0, 0.0])
    for _ in range(20):
        q = repair(checker, last, 0.5, 10, rng)
        assert q is not None and checker.space.contains(q)
        assert float(checker.space.distance(last, q)) == pytest.approx(0.5)


def test_distance_is_numpys_norm_bit_for_bit() -> None:
    # Path lengths, tidying and the training targets all read distances: a faster formula must not
    # move a single bit of them, or plans recorded before would no longer replay.
    rng = np.random.default_rng(5)
    for space in (ConfigurationSpace([[0.0, 10.0], [-3.0, 3.0]]),
                  ConfigurationSpace([[0.0, TWO_PI], [-math.pi, math.pi], [0.0, 1.0]], [True, False, False])):
        a, b = space.sample(rng, 300), space.sample(rng, 300)
        assert np.array_equal(space.distance(a, b), np.linalg.norm(space.difference(a, b), axis=-1))
        assert space.distance(a[0], b[0]) == np.linalg.norm(space.difference(a[0], b[0]), axis=-1)
