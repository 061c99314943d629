"""The benchmark's figures on hand-made plan results, where the right answer is known."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from oraclenet.evaluation import (
    length_ratio,
    nontrivial,
    nontrivial_targets_missed,
    rate,
    speedup,
    summary,
    targets_missed,
    times,
    write_table,
)
from oraclenet.planners import PlanResult, PlanStats


def _result(length: float, seconds: float, success: bool = True, **stats: Any) -> PlanResult:
    path = np.zeros((2 if success else 0, 2))
    return PlanResult(path, success, length if success else 0.0, "oraclenet", PlanStats(**stats), {"total_s": seconds})


def test_summary_of_known_values() -> None:
    s = summary([1.0, 2.0, 3.0, 4.0])
    assert s == pytest.approx(
        {"mean": 2.5, "std": np.std([1, 2, 3, 4]), "median": 2.5, "p99": 3.97, "min": 1.0, "max": 4.0}
    )
    assert summary([]) is None


def test_times_count_successful_plans_only() -> None:
    records = [_result(1.0, 0.1), _result(1.0, 9.0, success=False), None, _result(1.0, 0.3)]
    t = times(records)
    assert t is not None and t["mean"] == pytest.approx(0.2) and t["max"] == pytest.approx(0.3)


def test_length_ratio_pairs_queries_where_both_succeeded() -> None:
    ours = [_result(9.0, 0.1), _result(10.0, 0.1), _result(5.0, 0.1, success=False), _result(3.0, 0.1)]
    theirs = [_result(10.0, 1.0), _result(10.0, 1.0), _result(5.0, 1.0), None]
    r = length_ratio(ours, theirs)
    assert r == pytest.approx({"mean": 0.95, "std": 0.05, "max": 1.0, "n": 2})
    assert length_ratio([_result(1.0, 0.1)], [_result(0.0, 0.1)]) is None  # a zero length is no yardstick


def test_speedup_is_the_ratio_of_mean_times_and_the_median_of_ratios() -> None:
    ours = [_result(1.0, 1.0), _result(1.0, 1.0), _result(1.0, 2.0)]
    theirs = [_result(1.0, 10.0), _result(1.0, 2.0), _result(1.0, 4.0)]
    s = speedup(ours, theirs)
    assert s is not None
    assert s["of_means"] == pytest.approx(16.0 / 4.0)
    assert s["median"] == pytest.approx(2.0)  # per query: 10, 2, 2
    assert s["n"] == 3
    assert speedup([_result(1.0, 1.0, success=False)], theirs[:1]) is None


def test_rate_counts_missing_results_as_not() -> None:
    records = [_result(1.0, 0.1, fallback=True), _result(1.0, 0.1), None, _result(1.0, 0.1, success=False)]
    assert rate(records, lambda r: r.success, 4) == pytest.approx(0.5)
    assert rate(records, lambda r: r.stats.fallback, 4) == pytest.approx(0.25)


def _row(**over: Any) -> dict[str, Any]:
    row: dict[str, Any] = {
        "robot": "point",
        "dof": 2,
        "success_rate": 1.0,
        "neural_success_rate": 1.0,
        "time_s": {"oraclenet": {"median": 0.002, "p99": 0.004}},
        "length_ratio": {"astar": {"mean": 0.99}, "rrtstar": {"mean": 0.85}},
    }
    row.update(over)
    return row


def test_a_row_that_meets_every_target_misses_none() -> None:
    assert targets_missed(_row()) == []


def test_each_missed_target_is_named() -> None:
    misses = targets_missed(
        _row(
            success_rate=0.99,
            neural_success_rate=0.9,
            length_ratio={"astar": {"mean": 1.02}, "rrtstar": {"mean": 0.95}},
            time_s={"oraclenet": {"median": 0.03, "p99": 0.2}},
        )
    )
    assert misses == [
        "success < 100%",
        "neural < 97%",
        "/A* > 1.00",
        "/RRT* > 0.90",
        "median > 20 ms",
        "p99 = 6.7 × median",
    ]


def test_arm_targets_differ_from_the_maps() -> None:
    arm = _row(robot="planar_arm", dof=4, neural_success_rate=0.96, astar_speedup={"of_means": 12.0})
    assert targets_missed(arm) == ["only 12.0 × faster than A* (mean times)"]
    assert targets_missed(_row(robot="urdf", dof=7, time_s={"oraclenet": {"median": 0.09, "p99": 0.1}})) == []


def test_nontrivial_figures_leave_out_the_direct_queries() -> None:
    direct = _result(1.0, 0.001, direct=True, neural_success=True)
    ours = [
        direct,
        _result(5.0, 0.010, neural_success=True, proposals=10, repairs=1),
        _result(5.0, 0.030, fallback=True, proposals=30, repairs=9),
        _result(5.0, 0.020, neural_success=True, proposals=20, repairs=0),
    ]
    bare = [direct, _result(5.0, 0.01), _result(0.0, 0.01, success=False), _result(0.0, 0.02, success=False)]
    nt = nontrivial(ours, bare)
    assert nt["queries"] == 3
    assert nt["success_rate"] == 1.0 and nt["fallback_rate"] == pytest.approx(1 / 3)
    assert nt["neural_success_rate"] == pytest.approx(2 / 3) and nt["no_repair_success_rate"] == pytest.approx(1 / 3)
    assert nt["repaired_step_share"] == pytest.approx(10 / 60)
    assert nt["time_s"]["median"] == pytest.approx(0.020) and nt["time_s"]["max"] == pytest.approx(0.030)
    assert nontrivial([direct], [direct]) == {"queries": 0}
    assert "time_s_fastest" not in nt


def test_the_tail_is_timed_on_the_planners_own_pass_with_the_first_and_the_fastest_beside_it() -> None:
    # The first pass follows each previous query's baselines (cold caches); the second is the planner's
    # own; a busy spell of the shared host lands on one try of a query, and its fastest try is apart from it.
    ours = [_result(5.0, t, neural_success=True, proposals=10) for t in (0.010, 0.090, 0.020)]
    nt = nontrivial(ours, ours, tries=[[0.010, 0.011, 0.012], [0.090, 0.012, 0.013], [0.020, 0.030, 0.019]])
    assert nt["time_s_pass"] == "own"
    assert nt["time_s"]["median"] == pytest.approx(0.012) and nt["time_s"]["max"] == pytest.approx(0.030)
    assert nt["time_s_interleaved"]["max"] == pytest.approx(0.090)
    assert nt["time_s_fastest"]["tries"] == 3
    assert nt["time_s_fastest"]["median"] == pytest.approx(0.012)
    assert nt["time_s_fastest"]["max"] == pytest.approx(0.019)
    alone = nontrivial(ours, ours, tries=[[0.010], [0.090], [0.020]])
    assert alone["time_s_pass"] == "first" and alone["time_s"]["max"] == pytest.approx(0.090)
    row = _row(direct_rate=0.0, length_ratio={"astar": None, "rrtstar": None}, nontrivial={
        **nt, "success_rate": 1.0, "neural_success_rate": 1.0, "no_repair_success_rate": 1.0,
        "time_s": {"median": 0.002, "p99": 0.004, "max": 0.009},
        "time_s_fastest": {"tries": 3, "median": 0.002, "p99": 0.004, "max": 0.005},
    })
    assert nontrivial_targets_missed(row) == ["max 2.2 × p99 (each query's fastest of 3: 1.2 ×)"]


def test_nontrivial_targets_name_each_miss() -> None:
    row = _row(
        direct_rate=0.5,
        length_ratio={"astar": {"mean": 0.99, "max": 1.31}, "rrtstar": None},
        nontrivial={
            "queries": 10,
            "success_rate": 1.0,
            "neural_success_rate": 0.9,
            "no_repair_success_rate": 0.5,
            "fallback_rate": 0.1,
            "repaired_step_share": 0.12,
            "time_s": {"median": 0.002, "p99": 0.009, "max": 0.030},
        },
    )
    assert nontrivial_targets_missed(row) == [
        "neural 90.0% < 99.5%",
        "no repair 50.0% < 90%",
        "repaired 12.0% > 3%",
        "p99 9.0 ms > 5 ms",
        "max 3.3 × p99",
        "a path 1.31 × A*'s",
    ]


def test_a_table_merged_from_two_machines_says_which_row_ran_where(tmp_path: Path) -> None:
    # Rows are merged in from runs on other days: a header naming only today's machine would claim the
    # older rows' times for it.
    shipped = json.loads((Path(__file__).parents[1] / "benchmarks" / "table1.json").read_text())
    old, new = dict(shipped[0], machine="CPU A, 2 cores"), dict(shipped[1], machine="CPU B, 2 cores")
    write_table(tmp_path, "table1", [old])
    write_table(tmp_path, "table1", [new])
    text = (tmp_path / "table1.md").read_text()
    assert f"CPU A, 2 cores ({old['environment']}); CPU B, 2 cores ({new['environment']})" in text
    write_table(tmp_path, "table1", [dict(old, machine="CPU B, 2 cores")])
    assert "on CPU B, 2 cores. Times" in (tmp_path / "table1.md").read_text()
