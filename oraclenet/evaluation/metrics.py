"""The benchmark's figures, computed from plan results: summaries of times, path-length ratios, the speed-up
over A*, rates, and which of the issues' targets a table row misses. Pure functions: the tests feed them
hand-made results."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from oraclenet.planners import PlanResult

__all__ = ["length_ratio", "rate", "speedup", "summary", "targets_missed", "times"]

Records = Sequence[PlanResult | None]


def summary(values: list[float]) -> dict[str, float] | None:
    if not values:
        return None
    v = np.asarray(values)
    return {
        "mean": float(v.mean()),
        "std": float(v.std()),
        "median": float(np.median(v)),
        "p99": float(np.percentile(v, 99)),
        "min": float(v.min()),
        "max": float(v.max()),
    }


def times(records: Records) -> dict[str, float] | None:
    """`summary` of the total plan time of the successful plans."""
    return summary([r.timings["total_s"] for r in records if r is not None and r.success])


def length_ratio(ours: Records, theirs: Records) -> dict[str, float] | None:
    """Mean and std of our length over theirs, query by query, where both succeeded with a non-zero length."""
    rs = [
        a.length / b.length
        for a, b in zip(ours, theirs)
        if a is not None and b is not None and a.success and b.success and b.length > 0
    ]
    if not rs:
        return None
    return {"mean": float(np.mean(rs)), "std": float(np.std(rs)), "n": len(rs)}


def speedup(ours: Records, theirs: Records) -> dict[str, float] | None:
    """How much faster we are than them on the same queries (both successful): the ratio of their mean
    times (the paper's comparison), and the median of per-query ratios (near 1 where both find the
    straight line at once)."""
    both = [
        (a.timings["total_s"], b.timings["total_s"])
        for a, b in zip(ours, theirs)
        if a is not None and b is not None and a.success and b.success and a.timings["total_s"] > 0
    ]
    if not both:
        return None
    t_ours, t_theirs = np.array(both).T
    return {
        "of_means": float(t_theirs.mean() / t_ours.mean()),
        "median": float(np.median(t_theirs / t_ours)),
        "n": len(both),
    }


def rate(records: Records, counts: Callable[[PlanResult], bool], of: int) -> float:
    """The share of `of` queries whose result `counts` (a missing result counts as not)."""
    return sum(1 for r in records if r is not None and counts(r)) / of


def targets_missed(r: dict[str, Any]) -> list[str]:
    """The issues' targets this row misses. Point robots (Table I): neural success ≥ 97%, median ≤ 20 ms.
    Arms (Table II): neural ≥ 95%, median ≤ 50 ms (6-link) or ≤ 100 ms (7-DOF), ≥ 20 × faster than A*
    (4-link). Both: success 100%, /A* ≤ 1.00, /RRT* ≤ 0.90, p99 ≤ 3 × median."""
    t, lr = r["time_s"], r["length_ratio"]
    on = t["oraclenet"] or {}
    arm = r.get("robot", "point") != "point"
    misses = []
    if r["success_rate"] < 1.0:
        misses.append("success < 100%")
    neural = 0.95 if arm else 0.97
    if r["neural_success_rate"] < neural:
        misses.append(f"neural < {neural:.0%}")
    if lr["astar"] and lr["astar"]["mean"] > 1.0:
        misses.append("/A* > 1.00")
    if lr["rrtstar"] and lr["rrtstar"]["mean"] > 0.90:
        misses.append("/RRT* > 0.90")
    limit = {"point": 0.020, "urdf": 0.100}.get(r.get("robot", "point"), 0.050 if r.get("dof") == 6 else None)
    if on and limit is not None and on["median"] > limit:
        misses.append(f"median > {limit * 1e3:.0f} ms")
    if on and on["p99"] > 3 * on["median"]:
        misses.append(f"p99 = {on['p99'] / on['median']:.1f} × median")
    speedup = r.get("astar_speedup")
    if r.get("dof") == 4 and arm and speedup is not None and speedup.get("of_means", 0.0) < 20:
        misses.append(f"only {speedup.get('of_means', 0.0):.1f} × faster than A* (mean times)")
    return misses
