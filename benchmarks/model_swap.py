"""A built-in environment's active model against the version it replaced, so a retrained model ships
only on a measured comparison: each model's first training and aggregation rounds from its own record,
and, on the same non-trivial queries with the fallback off, no-repair success and the planned length
against A* (rewired and shortcut alike; against the straight line where the oracle is not a grid).

    python -m benchmarks.model_swap difficult1 --before 20261216T211728-4ca4c1-871b2c6d

Both versions are read from the model store (`models/`). Writes benchmarks/swap_<env>.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch

from benchmarks.capacity import planned_lengths
from oraclenet import atomic
from oraclenet.builtins import builtin_spec
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine
from oraclenet.imitation import nontrivial_queries
from oraclenet.learning import ModelStore, checkpoint
from oraclenet.planners import OracleNetPlanner, PlanOptions
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent


def rounds_table(label: str, rounds: list[dict[str, Any]]) -> list[str]:
    """Markdown rows of a model's record: its first training, then each aggregation round's figures after."""
    lines = []
    if rounds:
        first = rounds[0]["before"]
        lines.append(f"| {label} | first training | {first['no_repair_success_rate']:.1%} | "
                     f"{first['repaired_step_share']:.1%} | {first['neural_success_rate']:.1%} |")
    for r in rounds:
        a = r["after"]
        kept = "" if r.get("kept", True) else " (not kept)"
        lines.append(f"| {label} | {r['round']}{kept} | {a['no_repair_success_rate']:.1%} | "
                     f"{a['repaired_step_share']:.1%} | {a['neural_success_rate']:.1%} |")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env")
    parser.add_argument("--before", required=True, help="the replaced version in the model store")
    parser.add_argument("--queries", type=int, default=300)
    args = parser.parse_args()
    torch.set_num_threads(1)
    limit_blas_threads()  # as the service's processes
    store = ModelStore("models")
    after = store.active_version(args.env)
    if after is None or after == args.before:
        parser.error(f"{args.env}'s active model must differ from --before")
    environment = load_environment(args.env, "models")
    checker = environment.checker
    pairs = nontrivial_queries(checker, args.queries, np.random.default_rng(11))
    if environment.spec.oracle.kind == "grid":
        astar = environment.planner("astar")
        reference = [astar.plan(s, g, PlanOptions(seed=i)).length for i, (s, g) in enumerate(pairs)]
        against = "A*"
    else:  # no grid to run A* on (the 7-DOF arm): the straight line, a lower bound, for both models alike
        reference = [float(checker.space.distance(s, g)) for s, g in pairs]
        against = "the straight line"
    settings = builtin_spec(args.env).planner
    versions = {"before": args.before, "after": after}
    # Each checkpoint is self-describing: the spec it was trained from and its rounds come with the weights.
    loaded = {label: checkpoint.load(store.path(args.env, v)) for label, v in versions.items()}
    planners = {label: OracleNetPlanner(model.policy(), checker, settings) for label, model in loaded.items()}
    measured = planned_lengths(planners, pairs, reference)
    models = {
        label: {
            "version": versions[label],
            "clearance": (model.spec.get("oracle") or {}).get("clearance"),
            "rounds": list(model.meta.get("aggregation") or []),
            "length_vs_astar": measured[label],
            "length_against": against,
        }
        for label, model in loaded.items()
    }
    result = {"environment": args.env, "queries": len(pairs), "machine": machine(), "models": models,
              "load_average_1min": os.getloadavg()[0],  # the other work on the cores, at the end
              "command": "python -m benchmarks.model_swap " + " ".join(sys.argv[1:])}
    atomic.write_text(OUT / f"swap_{args.env}.json", json.dumps(result, indent=2) + "\n")
    lines = [
        f"# {args.env}: the shipped model against the one it replaced",
        "",
        f"`{result['command']}` on {result['machine']} (load average {result['load_average_1min']:.1f} at the end).",
        "",
        "| model | version | oracle clearance |",
        "|---|---|---|",
        *(f"| {label} | `{m['version']}` | {m['clearance'] if m['clearance'] is not None else 'none (optimal paths)'} |"
          for label, m in models.items()),
        "",
        "Each model's rounds, from its own record: its held-apart non-trivial queries, fallback off (the two",
        "models' records were measured on their own query sets, so compare them loosely):",
        "",
        "| model | round | no-repair success | repaired share | neural success |",
        "|---|---|---|---|---|",
    ]
    for label, m in models.items():
        lines += rounds_table(label, m["rounds"])
    lines += ["", f"On the same {len(pairs)} other non-trivial queries, fallback off, the two models taking turns",
              "query by query (one process, one plan at a time):", "",
              f"| model | no-repair success | planned length vs {against}, mean | worst | plan median / p99 (ms) |",
              "|---|---|---|---|---|"]
    for label, m in models.items():
        f = m["length_vs_astar"]
        lines.append(f"| {label} | {f['no_repair']:.1%} | {f['mean']:.3f} | {f['max']:.3f} | "
                     f"{f['time_ms']['median']:.1f} / {f['time_ms']['p99']:.1f} |")
    atomic.write_text(OUT / f"swap_{args.env}.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
