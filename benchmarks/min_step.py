"""The 7-DOF arm's rollouts with the network's short steps lengthened (`PlannerSettings.min_step_fraction`)
against as the network gives them, side by side on the same queries.

    python benchmarks/min_step.py panda_shelf --queries 1000 --seeds 0 7 --fractions 0 0.3 0.4

Each query is planned with every fraction in turn (so a busy spell of the shared host hits them alike),
then once more with repair and fallback off (no-repair success). Queries are Table II's random valid
pairs (`random_queries`, seed 0 is Table II's own) that no straight motion joins. Writes
benchmarks/min_step.{json,md}.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import machine, random_queries, write_records
from oraclenet.planners import OracleNetPlanner, PlanOptions
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent


def measure(env_name: str, queries: int, seed: int, fractions: list[float]) -> list[dict[str, Any]]:
    env = load_environment(env_name, "models")
    assert env.model is not None
    planners = [
        OracleNetPlanner(env.model.policy(), env.checker, env.spec.planner.model_copy(update={"min_step_fraction": f}))
        for f in fractions
    ]
    pairs = random_queries(env, queries, np.random.default_rng(seed))
    for s, g in pairs[:10]:  # untimed: the kernels' first calls load them
        for p in planners:
            p.plan(s, g)
    runs: list[list[tuple[float, int, int, int, bool, float, bool]]] = [[] for _ in fractions]
    for i, (s, g) in enumerate(pairs):
        for p, run in zip(planners, runs):
            r = p.plan(s, g, PlanOptions(seed=i))
            if r.stats.direct:
                break
            bare = p.plan(s, g, PlanOptions(seed=i, repair=False, fallback=False))
            run.append((r.timings["total_s"], r.stats.steps, r.stats.repairs, r.stats.proposals,
                        r.stats.neural_success, r.length, bare.success))
    rows = []
    for f, run in zip(fractions, runs):
        t = np.array([x[0] for x in run])
        rows.append({
            "environment": env_name, "seed": seed, "min_step_fraction": f, "queries": len(run),
            "neural_success_rate": float(np.mean([x[4] for x in run])),
            "no_repair_success_rate": float(np.mean([x[6] for x in run])),
            "repaired_step_share": sum(x[2] for x in run) / sum(x[3] for x in run),
            "steps_mean": float(np.mean([x[1] for x in run])), "steps_max": int(max(x[1] for x in run)),
            "length_mean": float(np.mean([x[5] for x in run])),
            "time_ms": {"median": float(np.median(t) * 1e3), "p99": float(np.percentile(t, 99) * 1e3),
                        "max": float(t.max() * 1e3)},
        })
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env")
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 7])
    parser.add_argument("--fractions", type=float, nargs="+", default=[0.0, 0.3, 0.4])
    args = parser.parse_args()
    limit_blas_threads()
    rows = [row for seed in args.seeds for row in measure(args.env, args.queries, seed, args.fractions)]
    command = "python benchmarks/min_step.py " + " ".join(sys.argv[1:])
    lines = [
        "# Lengthened short steps: the 7-DOF arm's rollouts, side by side", "",
        f"`{command}` on {machine()}: each query planned with every fraction in turn, in one process, one plan at "
        "a time, default options; then with repair and fallback off. Queries are random valid pairs "
        "(`random_queries`; seed 0 is Table II's) that no straight motion joins. A step the network gives "
        "shorter than the fraction of the step it was trained to take is lengthened to it, along its own "
        "direction and not past the head it aims at (0: as the network gives it).", "",
        "| seed | fraction | queries | median / p99 / max (ms) | max / p99 | steps mean / max | repaired share "
        "| no-repair success | neural success | mean length |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        t = r["time_ms"]
        lines.append(
            f"| {r['seed']} | {r['min_step_fraction']:g} | {r['queries']} | {t['median']:.2f} / {t['p99']:.1f} / "
            f"{t['max']:.1f} | {t['max'] / t['p99']:.2f} | {r['steps_mean']:.1f} / {r['steps_max']} | "
            f"{r['repaired_step_share']:.1%} | {r['no_repair_success_rate']:.1%} | {r['neural_success_rate']:.1%} | "
            f"{r['length_mean']:.4f} |"
        )
    print("\n".join(lines))
    write_records(OUT / "min_step", command, {"rows": rows}, "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
