"""Other routes: the bidirectional rollout alone against plans asked for other routes
(`PlanOptions.other_routes`: the one-way rollouts from start and from goal where the polished path is over
`PlannerSettings.other_routes_above` times the straight distance), side by side on the same queries, the
same checker and the same seeds, against rewired A* (Table I and II's reference).

    python benchmarks/routes.py arm3 arm4 arm6 difficult1 --queries 1000 --above 1.1 1.2 --repairs none 4

`--repairs` caps a route's repairs (`PlannerSettings.other_routes_repairs`; `none`: no cap).

The queries are Table I / II's (`random_queries`, seed 0; `--seed` draws others), less those one straight
motion solves. The settings take turns on each query, so they see the same machine load. Writes
benchmarks/routes.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import command_line, machine, measure_alone, write_records
from oraclenet.evaluation.runner import random_queries
from oraclenet.planners import OracleNetPlanner, PlanOptions, PlanResult

OUT = Path(__file__).resolve().parent
WORST = 1.10  # issue 9: no single path over 1.10 × rewired A*'s


def _row(label: str, plans: list[PlanResult], astar: list[PlanResult]) -> dict[str, Any]:
    both = [(a, b) for a, b in zip(plans, astar) if a.success and b.success and b.length > 0]
    ratios = np.array([a.length / b.length for a, b in both])
    t_ms = np.array([p.timings["total_s"] * 1e3 for p in plans])
    proposals = sum(p.stats.proposals for p in plans)
    return {
        "setting": label, "queries": len(plans),
        "length_ratio_astar": {"mean": float(ratios.mean()), "max": float(ratios.max()),
                               "over_1_10": int((ratios > WORST).sum()), "n": len(ratios)},
        "time_ms": {"median": float(np.median(t_ms)), "p99": float(np.percentile(t_ms, 99)), "max": float(t_ms.max())},
        "other_routes_share": float(np.mean([p.stats.rollouts > 1 for p in plans])),
        "routes": {r: int(sum(p.stats.route == r for p in plans))
                   for r in ("bidirectional", "from_start", "from_goal")},
        "neural_success_rate": float(np.mean([p.stats.neural_success for p in plans])),
        "repaired_step_share": sum(p.stats.repairs for p in plans) / max(1, proposals),
    }


def measure(
    name: str, queries: int, aboves: list[float], repairs: list[int | None], seed: int = 0
) -> dict[str, Any]:
    env = load_environment(name, "models")
    _ = env.grid  # A*'s precomputed map, built before any timing
    pairs = random_queries(env, queries, np.random.default_rng(seed))
    base = env.planner("oraclenet")
    assert isinstance(base, OracleNetPlanner)
    # each setting's planner settings over the environment's own; the first plans without other routes
    settings: dict[str, dict[str, Any] | None] = {"bidirectional alone": None}
    for a in aboves:
        for k in repairs:
            label = f"other routes above {a:g}" + ("" if k is None else f", at most {k} repairs")
            settings[label] = {"other_routes_above": a, "other_routes_repairs": k}
    planners = {label: OracleNetPlanner(base.policy, env.checker, env.spec.planner.model_copy(update=update or {}))
                for label, update in settings.items()}
    options = {label: PlanOptions(other_routes=update is not None) for label, update in settings.items()}
    astar = env.planner("astar")
    for i, (s, g) in enumerate(pairs[:20]):  # warm-up: the compiled kernels' first calls
        for label, p in planners.items():
            p.plan(s, g, replace(options[label], seed=i))
    plans: dict[str, list[PlanResult]] = {label: [] for label in planners}
    references: list[PlanResult] = []
    for i, (s, g) in enumerate(pairs):
        first = planners["bidirectional alone"].plan(s, g, replace(options["bidirectional alone"], seed=i))
        if first.stats.direct:
            continue
        plans["bidirectional alone"].append(first)
        for label, p in planners.items():
            if label != "bidirectional alone":
                plans[label].append(p.plan(s, g, replace(options[label], seed=i)))
        references.append(astar.plan(s, g))
    return {"environment": name, "robot": env.spec.robot.kind, "queries": queries, "seed": seed,
            "nontrivial": len(references),
            "rows": [_row(label, plans[label], references) for label in planners]}


def markdown(results: list[dict[str, Any]], command: str) -> str:
    lines = [
        "# Other routes: one-way rollouts where the bidirectional path is long",
        "",
        f"`{command}` on {machine()}: Table I / II's queries less the direct ones, every setting on every",
        "query in turn (same seeds, same checker), lengths against rewired A*'s on the same query. Issue 9's",
        "targets: mean ≤ 1.00 and no path over 1.10 × A*'s. A plan's time includes its other routes, and",
        "its repaired share counts their proposals and repairs.",
        "",
        "| env | setting | length / A* mean | max | paths > 1.10× | median / p99 / max (ms) | other routes tried "
        "| kept: both ways / from start / from goal | repaired share |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for res in results:
        for r in res["rows"]:
            lr, t, k = r["length_ratio_astar"], r["time_ms"], r["routes"]
            lines.append(
                f"| {res['environment']} | {r['setting']} | {lr['mean']:.4f} | {lr['max']:.3f} "
                f"| {lr['over_1_10']} of {lr['n']} "
                f"| {t['median']:.2f} / {t['p99']:.2f} / {t['max']:.2f} | {r['other_routes_share']:.1%} "
                f"| {k['bidirectional']} / {k['from_start']} / {k['from_goal']} | {r['repaired_step_share']:.2%} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--above", type=float, nargs="+", default=[1.1])
    parser.add_argument("--repairs", nargs="+", default=["none"],
                        help="caps on a route's repairs (other_routes_repairs), 'none' for no cap")
    parser.add_argument("--seed", type=int, default=0,
                        help="the queries' stream: 0 is Table I / II's; another draws queries no setting was chosen on")
    parser.add_argument("--out", default=str(OUT / "routes"))
    args = parser.parse_args()
    measure_alone()
    results = []
    for name in args.envs:
        caps = [None if k == "none" else int(k) for k in args.repairs]
        if any(k is not None and k < 0 for k in caps):
            parser.error("--repairs: a cap is 0 or more, or 'none'")
        results.append(measure(name, args.queries, args.above, caps, args.seed))
        print(json.dumps(results[-1]), file=sys.stderr)
    command = command_line(__file__)
    write_records(args.out, command, {"results": results}, markdown(results, command))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
