"""Behaviour of the OMPL baselines on a 2D box [0,100]^2 with a wall x in [45,55], y in [0,80]."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from oraclenet.oracle.ompl import Algorithm, OmplResult, best_ompl_plan, ompl_plan

LO = np.zeros(2)
HI = np.full(2, 100.0)
START = np.array([10.0, 10.0])
GOAL = np.array([90.0, 10.0])
# Up to the wall's top-left corner, along its top edge, down to the goal.
OPTIMUM = 2 * math.hypot(35.0, 70.0) + 10.0  # ~166.5
STEP = 0.05


def _in_wall(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
    return (x >= 45.0) & (x <= 55.0) & (y <= 80.0)


def is_valid(q: NDArray[np.float64]) -> bool:
    return not bool(_in_wall(q[..., 0], q[..., 1]))


def segment_is_free(a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    n = int(np.ceil(np.linalg.norm(b - a) / STEP)) + 1
    t = np.linspace(0.0, 1.0, n)[:, None]
    pts = a + (b - a) * t
    return not bool(_in_wall(pts[:, 0], pts[:, 1]).any())


def _assert_valid_path(r: OmplResult, start: NDArray[np.float64], goal: NDArray[np.float64]) -> None:
    assert r.exact
    assert r.path is not None
    assert r.path.ndim == 2 and r.path.shape[1] == 2 and r.path.shape[0] >= 2
    np.testing.assert_allclose(r.path[0], start)
    np.testing.assert_allclose(r.path[-1], goal)
    for a, b in zip(r.path[:-1], r.path[1:]):
        assert segment_is_free(a, b)
    length = float(np.linalg.norm(np.diff(r.path, axis=0), axis=1).sum())
    assert r.cost == pytest.approx(length)
    assert r.cost >= OPTIMUM - 1e-6


def _plan(algorithm: Algorithm, time_s: float, **options: Any) -> OmplResult:
    """The one query of this file (START to GOAL past the wall) with `algorithm` in `time_s`."""
    return ompl_plan(
        LO,
        HI,
        START,
        GOAL,
        is_valid=is_valid,
        segment_is_free=segment_is_free,
        algorithm=algorithm,
        time_s=time_s,
        **options,
    )


def test_rrtconnect_finds_exact_collision_free_path() -> None:
    r = _plan("rrtconnect", 1.0, seed=1)
    _assert_valid_path(r, START, GOAL)
    assert r.status == "Exact solution"
    assert r.time_s <= 1.0 + 0.1


def test_rrtstar_finds_near_optimal_path_within_budget() -> None:
    for seed in (1, 2):
        r = _plan("rrtstar", 1.0, seed=seed)
        _assert_valid_path(r, START, GOAL)
        assert r.cost < 1.3 * OPTIMUM
        assert r.time_s <= 1.0 + 0.1


def test_rrtstar_is_no_worse_than_rrtconnect_on_average() -> None:
    seeds = (3, 4, 5)
    star = [_plan("rrtstar", 0.5, seed=s).cost for s in seeds]
    connect = [_plan("rrtconnect", 0.5, seed=s).cost for s in seeds]
    assert np.mean(star) <= np.mean(connect)


def test_simplify_shortens_rrtconnect_path_and_keeps_it_free() -> None:
    raw = _plan("rrtconnect", 1.0, seed=7)
    simp = _plan("rrtconnect", 1.0, seed=7, simplify=True)
    _assert_valid_path(simp, START, GOAL)
    assert simp.cost <= raw.cost + 1e-9
    assert simp.time_s <= 1.0 + 0.1


def test_the_oracle_keeps_the_shortest_of_its_tries_and_one_try_is_one_run() -> None:
    # `oracle.ompl_tries`: RRT-Connect's simplified paths of one query differ from run to run (round the
    # wall's top, grazing it or not); the shortest of several is what a dataset path becomes. One try
    # must be the very run a single call makes (the same seed drawn), so datasets at the default stay
    # as they were.
    options: dict[str, Any] = {"is_valid": is_valid, "segment_is_free": segment_is_free, "algorithm": "rrtconnect",
                               "time_s": 0.2, "simplify": True}
    single = [ompl_plan(LO, HI, START, GOAL, seed=int(np.random.default_rng(k).integers(1, 2**31)), **options)
              for k in range(6)]
    one = best_ompl_plan(1, np.random.default_rng(3), LO, HI, START, GOAL, **options)
    assert one.path is not None and single[3].path is not None and np.array_equal(one.path, single[3].path)
    best = best_ompl_plan(6, np.random.default_rng(7), LO, HI, START, GOAL, **options)
    again = np.random.default_rng(7)  # the seeds the six tries drew, in order
    runs = [ompl_plan(LO, HI, START, GOAL, seed=int(again.integers(1, 2**31)), **options) for _ in range(6)]
    _assert_valid_path(best, START, GOAL)
    assert best.cost == pytest.approx(min(r.cost for r in runs if r.exact))
    assert len({round(r.cost, 6) for r in runs}) > 1  # the runs do differ: there is something to pick


def test_range_limits_edge_length() -> None:
    r = _plan("rrtconnect", 1.0, seed=1, range_=5.0)
    _assert_valid_path(r, START, GOAL)
    assert r.path is not None
    assert np.linalg.norm(np.diff(r.path, axis=0), axis=1).max() <= 5.0 + 1e-9


def test_same_seed_gives_same_rrtconnect_path() -> None:
    a = _plan("rrtconnect", 1.0, seed=11)
    b = _plan("rrtconnect", 1.0, seed=11)
    assert a.path is not None and b.path is not None
    np.testing.assert_array_equal(a.path, b.path)


def _box_around_goal_valid(q: NDArray[np.float64]) -> bool:
    # A closed ring of thickness 4 around (90, 90): the goal is free but cannot be reached.
    d = np.max(np.abs(q - np.array([90.0, 90.0])))
    return bool(is_valid(q)) and not (3.0 <= d <= 7.0)


def _box_around_goal_free(a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    n = int(np.ceil(np.linalg.norm(b - a) / STEP)) + 1
    return all(_box_around_goal_valid(a + (b - a) * t) for t in np.linspace(0.0, 1.0, n))


@pytest.mark.parametrize("algorithm", ["rrtconnect", "rrtstar"])
def test_unreachable_goal_reports_no_exact_path_within_budget(
    algorithm: Algorithm, capfd: pytest.CaptureFixture[str]
) -> None:
    goal = np.array([90.0, 90.0])
    r = ompl_plan(
        LO,
        HI,
        START,
        goal,
        is_valid=_box_around_goal_valid,
        segment_is_free=_box_around_goal_free,
        algorithm=algorithm,
        time_s=0.3,
        seed=1,
    )
    assert not r.exact
    assert r.path is None
    assert math.isinf(r.cost)
    assert r.time_s <= 0.3 + 0.1
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_invalid_start_is_reported_without_planning(
    capfd: pytest.CaptureFixture[str],
) -> None:
    r = ompl_plan(
        LO,
        HI,
        np.array([50.0, 50.0]),
        GOAL,
        is_valid=is_valid,
        segment_is_free=segment_is_free,
        algorithm="rrtconnect",
        time_s=0.3,
    )
    assert not r.exact and r.path is None and r.status == "Invalid start"
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_planning_prints_nothing(capfd: pytest.CaptureFixture[str]) -> None:
    _plan("rrtstar", 0.2, seed=1)
    _plan("rrtconnect", 0.2, seed=1)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_a_continuous_joint_lets_rrtstar_cross_the_seam_with_euclidean_cost() -> None:
    from oraclenet.builtins import builtin_spec
    from oraclenet.environment import Environment
    from oraclenet.planners import PlanOptions

    env = Environment(builtin_spec("arm3"))
    start, goal = np.array([0.2, -0.5, -0.5]), np.array([6.0, -0.5, -0.5])  # 0.483 apart across the seam
    result = env.planner("rrtstar").plan(start, goal, PlanOptions(seed=1))
    assert result.success and result.length == pytest.approx(2 * np.pi - 5.8, abs=1e-6)
    assert env.checker.path_is_free(result.path) and bool(env.checker.space.contains(result.path).all())
