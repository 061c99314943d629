"""Rewiring (shortcuts) and fixed-step resampling of waypoint paths."""

from __future__ import annotations

import numpy as np
import pytest

from oraclenet.collision.checker import CollisionChecker
from oraclenet.geometry.cuts import cut_candidates, piece_checked
from oraclenet.geometry.paths import Shortcuts, never, resample, rewire, rewire_many, shortcut, shortcut_many
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.oracle.grid import build_grid
from oraclenet.oracle.search import sample_node_pairs, shortest_paths
from oraclenet.robots import collision_checker
from oraclenet.spec import parse_spec
from tests.support import HARD_GOAL, HARD_OPTIMUM, HARD_START, tiny_raw

SPACE = ConfigurationSpace([[0, 20], [0, 20]])


@pytest.fixture(scope="module")
def empty_checker() -> CollisionChecker:
    return collision_checker(parse_spec(tiny_raw(obstacles=[])))


@pytest.mark.parametrize("bisect", [False, True])
def test_rewire_zigzag_in_free_space_gives_two_nodes(empty_checker: CollisionChecker, bisect: bool) -> None:
    zigzag = np.array([[1.0 + i, 1.0 + 3.0 * (i % 2)] for i in range(12)])
    out = rewire(zigzag, empty_checker.segment_is_free, bisect=bisect)
    assert out.shape == (2, 2)
    assert np.array_equal(out[0], zigzag[0]) and np.array_equal(out[-1], zigzag[-1])
    assert zigzag.shape == (12, 2)  # the input is left alone


@pytest.mark.parametrize("bisect", [False, True])
def test_rewire_keeps_paths_valid_and_never_lengthens(tiny_checker: CollisionChecker, bisect: bool) -> None:
    graph = build_grid(tiny_checker, 20, "full")
    pairs = sample_node_pairs(graph, 60, np.random.default_rng(4))
    for nodes in shortest_paths(graph, pairs):
        path = graph.coordinates(nodes)
        out = rewire(path, tiny_checker.motion_is_free, bisect=bisect)
        assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])
        assert len(out) <= len(path)
        assert tiny_checker.path_is_free(out)
        assert SPACE.path_length(out) <= SPACE.path_length(path) + 1e-9
        # every kept waypoint is one of the input's, in order
        idx = [int(np.flatnonzero(np.all(path == p, axis=1))[0]) for p in out]
        assert idx == sorted(idx)


def test_batched_rewire_finds_the_farthest_node_and_stops_at_the_deadline(empty_checker: CollisionChecker) -> None:
    zigzag = np.array([[1.0 + 0.5 * i, 1.0 + 3.0 * (i % 2)] for i in range(30)])
    calls: list[int] = []

    def motions_free(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        calls.append(len(a))
        return empty_checker.motions_are_free(a, b)

    # In free space the far end is in the first batch of candidates: one check of a few motions.
    out = rewire(zigzag, empty_checker.segment_is_free, motions_free=motions_free)
    assert out.shape == (2, 2) and len(calls) == 1 and calls[0] < len(zigzag) - 2
    # Nothing free: past the deadline after the first batch, the rest of the path is kept as it was,
    # rather than checking every later node first (tens of milliseconds on an arm).
    calls.clear()

    def none_free(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        calls.append(len(a))
        return np.zeros(len(a), dtype=bool)

    def past(margin_s: float = 0.0) -> bool:
        return bool(calls)

    out = rewire(zigzag, empty_checker.segment_is_free, motions_free=none_free, out_of_time=past)
    assert np.array_equal(out, zigzag) and len(calls) == 1


def test_paths_rewired_together_get_what_each_gets_alone_in_fewer_checks(tiny_checker: CollisionChecker) -> None:
    # A batch of plans rewires its paths at once: one call a round for every path's candidates, not one
    # a path, and no path's result may depend on the others.
    graph = build_grid(tiny_checker, 20, "full")
    pairs = sample_node_pairs(graph, 30, np.random.default_rng(6))
    paths = [graph.coordinates(nodes) for nodes in shortest_paths(graph, pairs)]
    paths += [paths[0][:2], paths[1][:1]]  # too short to rewire: copies
    calls: list[int] = []

    def counted(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        calls.append(len(a))
        return tiny_checker.motions_are_free(a, b)

    alone = [rewire(p, tiny_checker.motion_is_free, motions_free=counted) for p in paths]
    calls_alone = len(calls)
    calls.clear()
    together = rewire_many(paths, counted, [never] * len(paths))
    assert all(np.array_equal(a, t) for a, t in zip(alone, together))
    assert sum(calls) > len(paths) and len(calls) < calls_alone / 5
    assert any(len(t) < len(p) for t, p in zip(together, paths))


def test_rewire_around_the_wall_is_near_the_continuous_optimum(tiny_checker: CollisionChecker) -> None:
    # A grid path hugging the wall: up the left side, over, down the right side.
    up = [[8.0, y] for y in np.arange(2.0, 15.0, 1.0)]
    down = [[12.0, y] for y in np.arange(14.5, 1.5, -1.0)]
    path = np.array([*up, [8.5, 14.5], [11.5, 14.5], *down])
    path[0], path[-1] = HARD_START, HARD_GOAL
    assert tiny_checker.path_is_free(path)
    for bisect in (False, True):
        out = rewire(path, tiny_checker.motion_is_free, bisect=bisect)
        assert tiny_checker.path_is_free(out)
        assert len(out) == 4
        assert HARD_OPTIMUM <= SPACE.path_length(out) < SPACE.path_length(path)


def test_rewire_leaves_no_skippable_node_even_where_visibility_is_not_monotone() -> None:
    # Visibility given by a table: neighbours always see each other; 0 sees 3 but not 2 or 4.
    path = np.array([[float(i), 0.0] for i in range(7)])
    visible = {(0, 3), (1, 4), (4, 6), (1, 3)}

    def check(a: np.ndarray, b: np.ndarray) -> bool:
        i, j = sorted((int(a[0]), int(b[0])))
        return j - i == 1 or (i, j) in visible

    # Binary search from 0 tries 6 (no), 3 (yes), 4 (no): it keeps 3, though 1 would reach 4 as well.
    assert rewire(path, check, bisect=True)[:, 0].tolist() == [0, 3, 4, 6]
    out = [int(v) for v in rewire(path, check)[:, 0]]
    assert out[0] == 0 and out[-1] == 6
    # irreducible: no kept node can be skipped by a free segment between its neighbours
    assert all(not check(path[a], path[c]) for a, c in zip(out[:-2], out[2:]))


def test_rewire_short_paths_are_copies(empty_checker: CollisionChecker) -> None:
    for path in (np.array([[1.0, 1.0]]), np.array([[1.0, 1.0], [3.0, 3.0]])):
        out = rewire(path, empty_checker.segment_is_free)
        assert np.array_equal(out, path) and out is not path


def test_resample_cuts_each_segment_into_equal_pieces_and_keeps_the_vertices() -> None:
    path = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    out = resample(path, 3.0, SPACE)
    expected: list[list[float]] = [[0, 0], [2.5, 0], [5, 0], [7.5, 0], [10, 0], [10, 2.5], [10, 5], [10, 7.5], [10, 10]]
    assert np.allclose(out, expected)
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])


def test_resample_never_cuts_a_corner(tiny_checker: CollisionChecker) -> None:
    # Round the wall's top (x 9..11, y ≤ 14) closely: points by arc length alone would cut across it.
    path = np.array([[8.0, 2.0], [8.99, 14.01], [11.01, 14.01], [12.0, 2.0]])
    assert tiny_checker.path_is_free(path)
    for step in (0.7, 1.3, 2.9):
        assert tiny_checker.path_is_free(resample(path, step, SPACE))


def test_resample_random_paths_stay_on_the_path_in_short_steps() -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        path = rng.uniform(0, 20, size=(int(rng.integers(2, 8)), 2))
        step = float(rng.uniform(0.3, 2.0))
        out = resample(path, step, SPACE)
        steps = np.linalg.norm(np.diff(out, axis=0), axis=1)
        assert np.all(steps <= step + 1e-9) and np.all(steps > 0)
        assert SPACE.path_length(out) == pytest.approx(SPACE.path_length(path))  # on the path: no shortcut
        for vertex in path:
            assert np.min(np.linalg.norm(out - vertex, axis=1)) < 1e-9
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
        assert len(out) == int(np.sum(np.ceil(seg / step - 1e-9))) + 1


def test_resample_short_and_degenerate_paths() -> None:
    assert np.array_equal(resample(np.array([[1.0, 1.0]]), 1.0, SPACE), [[1.0, 1.0]])
    short = np.array([[1.0, 1.0], [1.5, 1.0], [1.5, 1.2]])
    assert np.array_equal(resample(short, 5.0, SPACE), short)
    assert np.array_equal(resample(np.array([[2.0, 2.0], [2.0, 2.0]]), 1.0, SPACE), [[2.0, 2.0], [2.0, 2.0]])
    exact = resample(np.array([[0.0, 0.0], [4.0, 0.0]]), 1.0, SPACE)  # length a multiple of the step
    assert np.allclose(exact[:, 0], [0, 1, 2, 3, 4])
    repeated = resample(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 0.0], [4.0, 0.0]]), 1.0, SPACE)
    assert np.allclose(repeated[:, 0], [0, 1, 2, 3, 4]) and np.isfinite(repeated).all()


def test_shortcuts_cut_the_corner_a_waypoint_sits_on(tiny_checker: CollisionChecker) -> None:
    # Up the wall's left side, across its top, down the right: rewiring keeps the two corner waypoints
    # (no straight motion joins the ends), but points inside the segments can be joined below them.
    path = np.array([[8.0, 2.0], [8.0, 15.0], [12.0, 15.0], [12.0, 2.0]])
    assert tiny_checker.path_is_free(path)
    rewired = rewire(path, tiny_checker.motion_is_free)
    assert len(rewired) == 4
    space = tiny_checker.space
    out = shortcut(
        rewired,
        tiny_checker.segment_is_free,
        space,
        Shortcuts(attempts=200, patience=200, time_s=1.0),
        np.random.default_rng(0),
    )
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])
    assert tiny_checker.path_is_free(out)
    assert space.path_length(out) < space.path_length(rewired) - 1.0
    assert space.path_length(out) >= HARD_OPTIMUM - 1e-9  # never through the wall


def test_shortcuts_keep_to_their_budget(tiny_checker: CollisionChecker) -> None:
    path = np.array([[8.0, 2.0], [8.0, 15.0], [12.0, 15.0], [12.0, 2.0]])
    space, free = tiny_checker.space, tiny_checker.segment_is_free
    assert np.array_equal(shortcut(path, free, space, Shortcuts(attempts=0), np.random.default_rng(0)), path)
    calls = 0

    def counted(a: np.ndarray, b: np.ndarray) -> bool:
        nonlocal calls
        calls += 1
        return free(a, b)

    shortcut(path, counted, space, Shortcuts(attempts=7, patience=100, time_s=1.0), np.random.default_rng(0))
    assert calls <= 3 * 7  # three motions checked for each try at most
    # The same seed cuts the same way: plans stay reproducible.
    budget = Shortcuts(time_s=10.0)  # the attempts bound it, not the clock
    a = shortcut(path, free, space, budget, np.random.default_rng(4))
    b = shortcut(path, free, space, budget, np.random.default_rng(4))
    assert np.array_equal(a, b)


def test_cut_candidates_lie_on_the_path_and_save_what_they_claim_across_a_wrapping_axis() -> None:
    # An arm's joint wraps at ±π: a segment from 3.0 to -3.0 is 0.28 rad the short way, and a cut's point
    # inside it must lie on that short arc, within the bounds, or a shortcut would sweep the long way.
    space = ConfigurationSpace([[-np.pi, np.pi], [0.0, 10.0]], continuous=[True, False])
    path = np.array([[2.0, 0.0], [3.0, 5.0], [-3.0, 5.0], [-2.0, 9.0], [-2.5, 10.0]])
    draws = np.random.default_rng(3).random((200, 4))
    i, j, p, q, saving, froms, tos, steps = cut_candidates(path, draws, space.lo, space.continuous)
    assert 20 < len(i) <= 200 and np.all(i < j)
    assert np.all(space.contains(p)) and np.all(space.contains(q))
    seg = space.distance(path[:-1], path[1:])
    assert np.allclose(space.distance(path[i], p) + space.distance(p, path[i + 1]), seg[i])  # on the short arc
    assert np.allclose(space.distance(path[j], q) + space.distance(q, path[j + 1]), seg[j])
    along = np.concatenate([[0.0], np.cumsum(seg)])
    replaced = along[j] - along[i + 1] + space.distance(p, path[i + 1]) + space.distance(path[j], q)
    assert np.allclose(saving, replaced - space.distance(p, q)) and np.all(saving > 0)
    m = len(i)
    assert np.array_equal(froms, np.concatenate([p, path[i], q]))
    assert np.array_equal(tos, np.concatenate([q, p, path[j + 1]]))
    # In free space, the batched shortcuts take such cuts and end near the straight motion's length.
    out = shortcut_many([path], lambda a, b: np.ones(len(a), dtype=bool), space, [Shortcuts(attempts=200)],
                        [np.random.default_rng(0)])[0]
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1]) and m > 0
    assert space.path_length(out) < 1.02 * float(space.distance(path[0], path[-1]))


def test_snapped_cuts_leave_pieces_checked_at_their_segments_own_steps() -> None:
    # A cut's pieces go unchecked where the motion check sees nothing in them it has not seen already:
    # every configuration the check takes along a piece must be one it took along the whole segment
    # (to within rounding), on a wrapping axis too, or a shortcut could keep an unchecked motion.
    space = ConfigurationSpace([[-np.pi, np.pi], [0.0, 10.0], [-1.0, 1.0]], continuous=[True, False, False])
    rng = np.random.default_rng(8)
    path = np.column_stack([rng.uniform(-np.pi, np.pi, 12), rng.uniform(0, 10, 12), rng.uniform(-1, 1, 12)])
    path[3, 0], path[4, 0] = 3.0, -3.0  # across the wrap
    for grid in (0.05, 0.3, 1.0):
        i, j, p, q, saving, froms, tos, steps = cut_candidates(path, rng.random((300, 4)), space.lo,
                                                               space.continuous, grid)
        m = len(i)
        assert m > 50
        for t in range(m):
            for (a, b), (x, y), n in (((path[i[t]], path[i[t] + 1]), (path[i[t]], p[t]), steps[t]),
                                      ((path[j[t]], path[j[t] + 1]), (q[t], path[j[t] + 1]), steps[m + t])):
                whole, piece = space.interpolate(a, b, grid), space.interpolate(x, y, grid)
                assert piece_checked(x, y, n, grid, space.continuous)
                if n:
                    assert len(piece) == n + 1
                gaps = space.distance(piece[:, None, :], whole[None, :, :]).min(axis=1)
                assert gaps.max() < 1e-9
    # Not snapped, a piece is known free only where the check is an exact sweep.
    i, j, p, q, saving, froms, tos, steps = cut_candidates(path, rng.random((50, 4)), space.lo, space.continuous)
    assert np.all(steps == -1)
    assert piece_checked(path[0], p[0], -1, 0.0, space.continuous)
    assert not piece_checked(path[0], p[0], -1, 0.05, space.continuous)


def test_seeded_draws_are_the_same_numbers_however_they_are_asked_for() -> None:
    # The compiled shortcut rounds draw a plan's numbers at once and the batched ones a round at a time:
    # a seed must give both the same numbers, or the two would cut a path differently; and a plan is
    # reproducible only if a seed always gives them.
    from oraclenet.geometry.draws import SeededUniforms

    at_once = SeededUniforms(11).random((40, 4))
    rounds = SeededUniforms(11)
    assert np.array_equal(np.concatenate([rounds.random((k, 4)) for k in (1, 2, 4, 8, 8, 8, 9)]), at_once)
    assert not np.array_equal(SeededUniforms(12).random((40, 4)), at_once)
    assert not np.array_equal(SeededUniforms(None).random((40, 4)), SeededUniforms(None).random((40, 4)))
    many = SeededUniforms(3).random((50_000, 4))
    assert many.min() >= 0.0 and many.max() < 1.0
    assert abs(many.mean() - 0.5) < 0.005 and abs(many.var() - 1 / 12) < 0.002
    assert abs(np.corrcoef(many[:-1, 0], many[1:, 0])[0, 1]) < 0.02  # no pattern from one draw to the next


# A path up over the tiny map's wall and back down, far wider than it needs to go: its taut form hugs
# the wall's two top corners (HARD_OPTIMUM).
WIDE_OVER_THE_WALL = np.array([HARD_START, [7.0, 18.0], [13.0, 18.0], HARD_GOAL])


def test_corner_cuts_pull_a_wide_path_taut_over_the_corners_it_wraps(tiny_checker: CollisionChecker) -> None:
    # The sweeps must bring the path down onto the wall's corners, where 40 random shortcuts leave it
    # well above them; it stays free, its ends stay put, and a sweep budget of none changes nothing.
    from oraclenet.geometry.corners import tighten

    space, free = tiny_checker.space, tiny_checker.segment_is_free
    assert tiny_checker.path_is_free(WIDE_OVER_THE_WALL)
    taut = tighten(WIDE_OVER_THE_WALL, free, space, Shortcuts(sweeps=8), tiny_checker.motion_grid)
    assert tiny_checker.path_is_free(taut)
    assert np.array_equal(taut[[0, -1]], WIDE_OVER_THE_WALL[[0, -1]])
    assert HARD_OPTIMUM - 1e-9 <= space.path_length(taut) <= 1.01 * HARD_OPTIMUM
    cut = [space.path_length(shortcut(WIDE_OVER_THE_WALL, free, space, Shortcuts(), np.random.default_rng(seed),
                                      tiny_checker.motion_grid)) for seed in range(5)]
    assert min(cut) > 1.03 * HARD_OPTIMUM
    assert np.array_equal(tighten(WIDE_OVER_THE_WALL, free, space, Shortcuts(sweeps=0)), WIDE_OVER_THE_WALL)
    one = tighten(WIDE_OVER_THE_WALL, free, space, Shortcuts(sweeps=1), tiny_checker.motion_grid)
    assert space.path_length(taut) < space.path_length(one) < space.path_length(WIDE_OVER_THE_WALL)


def test_corner_cuts_drop_waypoints_a_free_motion_skips_and_stop_on_their_clock(
    empty_checker: CollisionChecker,
) -> None:
    # In free space every corner goes; and a clock already spent leaves the path as it came.
    from oraclenet.geometry.corners import tighten

    space = empty_checker.space
    zigzag = np.array([[1.0 + i, 1.0 + 3.0 * (i % 2)] for i in range(12)])
    out = tighten(zigzag, empty_checker.segment_is_free, space, Shortcuts(sweeps=2))
    assert np.array_equal(out, zigzag[[0, -1]])
    spent = tighten(zigzag, empty_checker.segment_is_free, space, Shortcuts(sweeps=8, time_s=0.0))
    assert np.array_equal(spent, zigzag)
