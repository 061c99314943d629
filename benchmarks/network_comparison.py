"""Side-by-side comparison of trained networks (e.g. the paper's LSTM and the memoryless MLP) on one
environment: the same random queries, the same planner settings, one run.

    python benchmarks/network_comparison.py simple1 lstm=path/to/lstm.pt mlp=path/to/mlp.pt --queries 300

Checkpoints are made with `oraclenet train ENV --network lstm --layers 3 --units 128 --models-dir DIR`
(and likewise for the MLP). Writes benchmarks/network_comparison.{json,md}.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from oraclenet.builtins import resolve_spec
from oraclenet.environment import Environment
from oraclenet.evaluation.runner import machine, random_queries
from oraclenet.learning import checkpoint
from oraclenet.planners import PlanOptions


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("env")
    parser.add_argument("models", nargs="+", help="label=checkpoint.pt")
    parser.add_argument("--queries", type=int, default=300)
    parser.add_argument("--out", default="benchmarks")
    args = parser.parse_args()

    spec = resolve_spec(args.env)
    base = Environment(spec)
    pairs = random_queries(base, args.queries, np.random.default_rng(1))
    astar = base.planner("astar")
    astar_len = [astar.plan(s, g).length for s, g in pairs]
    rows = []
    for item in args.models:
        label, path = item.split("=", 1)
        model = checkpoint.load(path, spec)
        env = Environment(spec, model)
        planner = env.planner("oraclenet")
        res = [planner.plan(s, g, PlanOptions(seed=i, fallback=False, other_routes=False))
               for i, (s, g) in enumerate(pairs)]
        bare = [planner.plan(s, g, PlanOptions(seed=i, fallback=False, repair=False, other_routes=False))
                for i, (s, g) in enumerate(pairs)]
        times = np.array([r.timings["total_s"] for r in res])
        ratios = [r.length / a for r, a in zip(res, astar_len) if r.success and a > 0]
        rows.append({
            "label": label,
            "network": {**model.network.model_dump(mode="json"), "dof": model.dof},
            "parameters": model.metrics.get("parameters"),
            "train_time_s": model.metrics.get("train_time_s"),
            "epochs_run": model.metrics.get("epochs_run"),
            "best_val_loss": model.metrics.get("best_val_loss"),
            "neural_success_rate": float(np.mean([r.success for r in res])),
            "no_repair_success_rate": float(np.mean([r.success for r in bare])),
            "repairs_mean": float(np.mean([r.stats.repairs for r in res])),
            "length_ratio_astar_mean": float(np.mean(ratios)),
            "time_median_s": float(np.median(times)),
            "time_p99_s": float(np.percentile(times, 99)),
        })
        print(rows[-1])
    out = Path(args.out)
    (out / "network_comparison.json").write_text(
        json.dumps({"environment": spec.name, "queries": args.queries, "machine": machine(), "rows": rows}, indent=2)
        + "\n"
    )
    lines = [
        f"# Network comparison on {spec.name} ({args.queries} random queries, no fallback)\n",
        f"Machine: {machine()}. Same queries, planner settings and dataset for every row.\n",
        "| network | params | train (s) | epochs | best val loss | neural success | no-repair success "
        "| repairs / plan | OracleNet / A* | median (ms) | p99 (ms) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        n = r["network"]
        lines.append(
            f"| {r['label']} ({n['kind']} {n['layers']}×{n['units']}) | {r['parameters']} | {r['train_time_s']:.0f} "
            f"| {r['epochs_run']} | {r['best_val_loss']:.5f} | {r['neural_success_rate']:.1%} "
            f"| {r['no_repair_success_rate']:.1%} | {r['repairs_mean']:.2f} | {r['length_ratio_astar_mean']:.3f} "
            f"| {r['time_median_s'] * 1e3:.2f} | {r['time_p99_s'] * 1e3:.2f} |"
        )
    (out / "network_comparison.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
