"""The benchmark's figures, computed from plan results: summaries of times, path-length ratios, the speed-up
over A*, rates, and which of the issues' targets a table row misses. Pure functions: the tests feed them
hand-made results."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from oraclenet.planners import PlanResult

__all__ = [
    "length_ratio", "nontrivial", "nontrivial_targets_missed", "rate", "speedup", "summary", "targets_missed", "times",
]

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
    return {"mean": float(np.mean(rs)), "std": float(np.std(rs)), "max": float(np.max(rs)), "n": len(rs)}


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


def nontrivial(ours: Records, no_repair: Records, tries: Sequence[Sequence[float]] = ()) -> dict[str, Any]:
    """The figures over the queries that need the network: those where no single free straight motion
    joined start and goal (`stats.direct`). `ours` is the product's run (repair and fallback on),
    `no_repair` the same queries with both off. `repaired_step_share` is repairs over all proposals.

    `tries`: each such query's plan times over several passes, in order. The first is `ours`'s, which
    followed the previous query's baseline plans (`time_s_interleaved`); the second, a pass of the
    planner's own over the queries, gives `time_s`; each query's fastest over all of them is the planner's
    time apart from the host's busy spells (`time_s_fastest`). With fewer than two, `time_s` is `ours`'s
    (`time_s_pass`: "first", else "own")."""
    keep = [i for i, r in enumerate(ours) if r is not None and not r.stats.direct]
    mine = [ours[i] for i in keep]
    bare = [no_repair[i] for i in keep]
    n = len(keep)
    if n == 0:
        return {"queries": 0}
    proposals = sum(r.stats.proposals for r in mine if r is not None)
    repairs = sum(r.stats.repairs for r in mine if r is not None)
    spent = np.array([r.timings["total_s"] for r in mine if r is not None])
    passes = min((len(t) for t in tries), default=0)
    return {
        "queries": n,
        "success_rate": rate(mine, lambda r: r.success, n),
        "neural_success_rate": rate(mine, lambda r: r.stats.neural_success, n),
        "no_repair_success_rate": rate(bare, lambda r: r.success, n),
        "fallback_rate": rate(mine, lambda r: r.stats.fallback, n),
        "repaired_step_share": repairs / proposals if proposals else 0.0,
        "time_s": _tail(np.array([t[1] for t in tries])) if passes >= 2 else _tail(spent),
        "time_s_pass": "own" if passes >= 2 else "first",
        **({
            "time_s_interleaved": _tail(spent),
            "time_s_fastest": {"tries": passes, **_tail(np.array([min(t) for t in tries]))},
        } if passes >= 2 else {}),
    }


def _tail(spent: np.ndarray) -> dict[str, float]:
    return {"median": float(np.median(spent)), "p99": float(np.percentile(spent, 99)), "max": float(spent.max())}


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


def nontrivial_targets_missed(r: dict[str, Any]) -> list[str]:
    """The imitation and fixed-time issues' targets over the queries that need the network: repaired share
    ≤ 3%, no-repair success ≥ 90% (2D) or ≥ 80% (arms), neural success ≥ 99.5%, success 100%, p99 ≤ 5 ms
    (2D), ≤ 20 ms (planar arms), ≤ 30 ms (7-DOF), max ≤ 2 × p99; and no path over 1.10 × rewired A*'s."""
    nt = r.get("nontrivial") or {}
    if not nt.get("queries"):
        return []
    robot = r.get("robot", "point")
    misses = []
    if nt["success_rate"] < 1.0:
        misses.append(f"success {nt['success_rate']:.1%} < 100%")
    if nt["neural_success_rate"] < 0.995:
        misses.append(f"neural {nt['neural_success_rate']:.1%} < 99.5%")
    floor = 0.90 if robot == "point" else 0.80
    if nt["no_repair_success_rate"] < floor:
        misses.append(f"no repair {nt['no_repair_success_rate']:.1%} < {floor:.0%}")
    if nt["repaired_step_share"] > 0.03:
        misses.append(f"repaired {nt['repaired_step_share']:.1%} > 3%")
    p99_limit = {"point": 0.005, "urdf": 0.030}.get(robot, 0.020)
    t = nt["time_s"]
    if t["p99"] > p99_limit:
        misses.append(f"p99 {t['p99'] * 1e3:.1f} ms > {p99_limit * 1e3:.0f} ms")
    if t["max"] > 2 * t["p99"]:
        fastest = nt.get("time_s_fastest")
        apart = f" (each query's fastest of {fastest['tries']}: {fastest['max'] / fastest['p99']:.1f} ×)" if fastest \
            else ""
        misses.append(f"max {t['max'] / t['p99']:.1f} × p99{apart}")
    astar = (r.get("length_ratio") or {}).get("astar") or {}
    if astar.get("max", 0.0) > 1.10:
        misses.append(f"a path {astar['max']:.2f} × A*'s")
    return misses
