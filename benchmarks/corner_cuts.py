"""Corner cuts (`PlannerSettings.tighten_sweeps`, `oraclenet.geometry.corners.tighten`) on and off, for
every planner alike: OracleNet, rewired A* (Table I and II's reference) and RRT-Connect + simplify +
rewire (`fixed_time`'s), side by side on the same queries, the same checker and the same seeds.

    python benchmarks/corner_cuts.py simple1 difficult1 difficult3 arm3 arm4 --queries 1000 --sweeps 0 8

The queries are Table I / II's (`random_queries`, seed 0), less those one straight motion solves; RRT-Connect
plans the first `--rrtconnect-queries` of them. The settings take turns on each query, so they see the
same machine load. Each planner otherwise plans with its environment's settings (other routes as the
environment takes them). Writes benchmarks/corner_cuts.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import command_line, machine, measure_alone, write_records
from oraclenet.evaluation.runner import random_queries
from oraclenet.planners import AStarPlanner, OmplPlanner, OracleNetPlanner, Planner, PlanOptions, PlanResult

OUT = Path(__file__).resolve().parent
WORST = 1.10  # issue 9: no single path over 1.10 × rewired A*'s


def _ms(plans: list[PlanResult]) -> dict[str, float]:
    t = np.array([p.timings["total_s"] * 1e3 for p in plans])
    return {"median": float(np.median(t)), "p99": float(np.percentile(t, 99)), "max": float(t.max())}


def _row(sweeps: int, ours: list[PlanResult], astar: list[PlanResult], rrt: list[PlanResult]) -> dict[str, Any]:
    both = [(a, b) for a, b in zip(ours, astar) if a.success and b.success and b.length > 0]
    ratios = np.array([a.length / b.length for a, b in both])
    rrt_both = [(a, b) for a, b in zip(ours, rrt) if a.success and b.success and b.length > 0]
    ours_ms, rrt_ms = _ms(ours), _ms(rrt)
    return {
        "sweeps": sweeps, "queries": len(ours),
        "length_ratio_astar": {"mean": float(ratios.mean()), "max": float(ratios.max()),
                               "over_1_10": int((ratios > WORST).sum()), "n": len(ratios)},
        "astar_length_mean": float(np.mean([b.length for _, b in both])),
        "oraclenet_length_mean": float(np.mean([a.length for a, _ in both])),
        "oraclenet_ms": ours_ms, "rrtconnect_ms": rrt_ms, "rrtconnect_queries": len(rrt),
        "length_ratio_rrtconnect": float(np.mean([a.length / b.length for a, b in rrt_both])),
        "speed_ratio": rrt_ms["median"] / ours_ms["median"],
    }


def measure(name: str, queries: int, sweeps: list[int], rrt_queries: int) -> dict[str, Any]:
    env = load_environment(name, "models")
    grid = env.grid  # A*'s precomputed map, built before any timing
    base = env.planner("oraclenet")
    assert isinstance(base, OracleNetPlanner) and env.model is not None
    planners: dict[int, tuple[Planner, Planner, Planner]] = {}
    for w in sweeps:
        settings = env.spec.planner.model_copy(update={"tighten_sweeps": w})
        planners[w] = (OracleNetPlanner(base.policy, env.checker, settings),
                       AStarPlanner(grid, env.checker, settings=settings),
                       OmplPlanner(env.checker, "rrtconnect", settings.fallback_time_s, settings))
    pairs = random_queries(env, queries, np.random.default_rng(0))
    for i, (s, g) in enumerate(pairs[:20]):  # warm-up: the compiled kernels' first calls
        for ours, _, _ in planners.values():
            ours.plan(s, g, PlanOptions(seed=i))
    plans: dict[int, tuple[list[PlanResult], list[PlanResult], list[PlanResult]]] = {w: ([], [], []) for w in sweeps}
    nontrivial = 0
    for i, (s, g) in enumerate(pairs):
        for k, w in enumerate(sweeps):
            ours, astar, rrt = planners[w]
            first = ours.plan(s, g, PlanOptions(seed=i))
            if first.stats.direct:
                break
            nontrivial += k == 0
            plans[w][0].append(first)
            plans[w][1].append(astar.plan(s, g, PlanOptions(seed=i)))
            if nontrivial <= rrt_queries:
                plans[w][2].append(rrt.plan(s, g, PlanOptions(seed=i)))
    return {"environment": name, "robot": env.spec.robot.kind, "queries": queries, "nontrivial": nontrivial,
            "environment_sweeps": env.spec.planner.tighten_sweeps,
            "rows": [_row(w, *plans[w]) for w in sweeps]}


def markdown(results: list[dict[str, Any]], command: str) -> str:
    lines = [
        "# Corner cuts: every planner's paths pulled taut, on and off",
        "",
        f"`{command}` on {machine()}: Table I / II's queries less the direct ones, each setting on every",
        "query in turn (same seeds, same checker), for OracleNet, rewired A* and RRT-Connect + simplify +",
        "rewire alike; OracleNet's length against A*'s and RRT-Connect's under the same setting. Sweeps 0: the",
        "shortcuts alone (40 random tries). Issue 9's targets: mean ≤ 1.00 and no path over 1.10 × A*'s;",
        "issue 10's: ≥ 10× faster than RRT-Connect (medians). ★: the environment's own setting.",
        "",
        "| env | sweeps | OracleNet / A*: mean | max | paths > 1.10× | A*'s mean length | OracleNet median / p99 / max "
        "(ms) | RRT-Connect median (ms), queries | speed ratio | OracleNet / RRT-Connect length |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for res in results:
        for r in res["rows"]:
            lr, t, rt = r["length_ratio_astar"], r["oraclenet_ms"], r["rrtconnect_ms"]
            own = " ★" if r["sweeps"] == res["environment_sweeps"] else ""
            lines.append(
                f"| {res['environment']} | {r['sweeps']}{own} | {lr['mean']:.4f} | {lr['max']:.3f} "
                f"| {lr['over_1_10']} of {lr['n']} | {r['astar_length_mean']:.4f} "
                f"| {t['median']:.2f} / {t['p99']:.2f} / {t['max']:.2f} "
                f"| {rt['median']:.2f}, {r['rrtconnect_queries']} "
                f"| {r['speed_ratio']:.1f}× | {r['length_ratio_rrtconnect']:.3f} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--sweeps", type=int, nargs="+", default=[0, 8])
    parser.add_argument("--rrtconnect-queries", type=int, default=200)
    parser.add_argument("--out", default=str(OUT / "corner_cuts"))
    args = parser.parse_args()
    if any(w < 0 for w in args.sweeps):
        parser.error("--sweeps: 0 or more")
    measure_alone()
    results = []
    for name in args.envs:
        results.append(measure(name, args.queries, args.sweeps, args.rrtconnect_queries))
        print(json.dumps(results[-1]), file=sys.stderr)
    command = command_line(__file__)
    write_records(args.out, command, {"results": results}, markdown(results, command))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
