"""The arms' paths over 1.10 × rewired A*'s: slack or another route? Each such OracleNet path and A*'s
path of the same query are shortcut again alike with far larger budgets than a plan's (the same
`shortcut`, the same checker, the same seeds), and their ratio is taken again.

    python benchmarks/worst_paths.py arm3 arm4 arm6 --queries 1000 --attempts 200 3000

A path still over 1.10 × after both are pulled that hard is another route, not slack: the network
chose it, and only another rollout (`options.other_routes`) or a better network can change it. The
base joint's net turn along each path tells a route that goes round the other way from one that keeps
the base's turn and takes the arm through another posture. The queries are Table II's (`random_queries`,
seed 0), less those one straight motion solves, planned as the product plans them (default options).
Writes benchmarks/worst_paths.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet.cli import load_environment
from oraclenet.evaluation import command_line, machine, measure_alone, write_records
from oraclenet.evaluation.runner import random_queries
from oraclenet.geometry.paths import Shortcuts, shortcut
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.planners import PlanOptions

OUT = Path(__file__).resolve().parent
WORST = 1.10  # issue 9: no single path over 1.10 × rewired A*'s


def base_turn(path: NDArray[np.float64], space: ConfigurationSpace) -> float:
    """The base joint's net turn along `path` (radians, signed; its seam unwrapped)."""
    return float(np.sum(space.difference(path[:-1], path[1:])[:, 0]))


def measure(name: str, queries: int, attempts: list[int]) -> dict[str, Any]:
    env = load_environment(name, "models")
    _ = env.grid  # A*'s map, built before planning
    checker, space = env.checker, env.checker.space
    oraclenet, astar = env.planner("oraclenet"), env.planner("astar")
    nontrivial, rows = 0, []
    for i, (s, g) in enumerate(random_queries(env, queries, np.random.default_rng(0))):
        plan = oraclenet.plan(s, g, PlanOptions(seed=i))
        if plan.stats.direct:
            continue
        nontrivial += 1
        ref = astar.plan(s, g)
        if not (plan.success and ref.success) or plan.length <= WORST * ref.length:
            continue
        row: dict[str, Any] = {
            "query": i, "ratio": plan.length / ref.length, "straight": float(space.distance(s, g)),
            "steps": plan.stats.steps, "repairs": plan.stats.repairs,
            "base_turn": {"oraclenet": base_turn(plan.path, space), "astar": base_turn(ref.path, space)},
            "shortcut": {},
        }
        for n in attempts:
            budget = Shortcuts(attempts=n, patience=max(10, n // 8), time_s=30.0)
            ours = shortcut(plan.path, checker.segment_is_free, space, budget, np.random.default_rng(i))
            theirs = shortcut(ref.path, checker.segment_is_free, space, budget, np.random.default_rng(i))
            row["shortcut"][str(n)] = space.path_length(ours) / space.path_length(theirs)
        rows.append(row)
        print(json.dumps(row), file=sys.stderr, flush=True)
    most = str(max(attempts))
    route = [r for r in rows if r["shortcut"][most] > WORST]
    other_way = [r for r in route if np.sign(r["base_turn"]["oraclenet"]) != np.sign(r["base_turn"]["astar"])]
    return {
        "environment": name, "queries": queries, "nontrivial": nontrivial, "over": len(rows),
        "slack": {str(n): sum(r["shortcut"][str(n)] <= WORST for r in rows) for n in attempts},
        "route": len(route), "route_base_other_way": len(other_way), "paths": rows,
    }


def markdown(results: list[dict[str, Any]], command: str, attempts: list[int]) -> str:
    cuts = " / ".join(str(n) for n in attempts)
    lines = [
        "# The arms' worst paths: slack or another route",
        "",
        f"`{command}` on {machine()}. Table II's non-trivial queries, planned as the product plans them;",
        "each path over 1.10 × rewired A*'s, and A*'s path of the same query, shortcut again alike",
        f"(`oraclenet.geometry.paths.shortcut`, {cuts} attempts; a plan's own budget is 40), then compared",
        "again. *Slack*: the ratio falls to 1.10 or under, so a larger shortcut budget would have found it.",
        "*Route*: it stays over, so the path goes another way than A*'s (base joint turning the other way,",
        "or the same turn through another posture of the arm), which only another rollout",
        "(`options.other_routes`) or a better network changes.",
        "",
        f"| env | non-trivial queries | paths > 1.10× | slack at {cuts} attempts | route | of which the base turns the "
        "other way | worst: as planned → shortcut hard |",
        "|---|---|---|---|---|---|---|",
    ]
    for res in results:
        worst = max(res["paths"], key=lambda r: r["ratio"], default=None)
        shown = (f"{worst['ratio']:.3f} → {worst['shortcut'][str(max(attempts))]:.3f}" if worst else "–")
        slack = " / ".join(str(res["slack"][str(n)]) for n in attempts)
        lines.append(f"| {res['environment']} | {res['nontrivial']} | {res['over']} | {slack} | {res['route']} "
                     f"| {res['route_base_other_way']} | {shown} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--attempts", type=int, nargs="+", default=[200, 3000])
    parser.add_argument("--out", default=str(OUT / "worst_paths"))
    args = parser.parse_args()
    measure_alone()
    results = [measure(name, args.queries, sorted(args.attempts)) for name in args.envs]
    command = command_line(__file__)
    write_records(args.out, command, {"results": results}, markdown(results, command, sorted(args.attempts)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
