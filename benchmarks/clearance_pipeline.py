"""A built-in map's pipeline on oracle paths with a clearance (`oracle.clearance`), against the shipped
model: the first training and every aggregation round on the same held-apart queries (each model's own
record), and the planned length against A* on the same non-trivial queries, fallback off. It compares
two model stores before a clearance ships; `model_swap.py` compares two versions of one store after.

    mkdir -p /tmp/d1c && python - <<'EOF'     # the built-in spec with a clearance of 2
    import yaml; raw = yaml.safe_load(open("oraclenet/envs/difficult1.yaml"))
    raw["oracle"] = {**raw.get("oracle", {}), "clearance": 2.0}
    yaml.safe_dump(raw, open("/tmp/d1c/difficult1.yaml", "w"))
    EOF
    O="--data-dir /tmp/d1c/data --models-dir /tmp/d1c/models"
    oraclenet $O dataset /tmp/d1c/difficult1.yaml && oraclenet $O train /tmp/d1c/difficult1.yaml --threads 1 \
        && oraclenet $O aggregate /tmp/d1c/difficult1.yaml --threads 1
    python -m benchmarks.clearance_pipeline difficult1 /tmp/d1c/models /tmp/d1c/difficult1.yaml

Writes benchmarks/clearance_<env>.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch

from benchmarks.capacity import planned_lengths
from benchmarks.model_swap import rounds_table
from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine
from oraclenet.imitation import nontrivial_queries
from oraclenet.learning import ModelStore, checkpoint
from oraclenet.planners import OracleNetPlanner, PlanOptions
from oraclenet.spec import load_spec

OUT = Path(__file__).resolve().parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env")
    parser.add_argument("models", type=Path, help="the model store the clearance pipeline wrote")
    parser.add_argument("spec", type=Path, help="its spec file")
    parser.add_argument("--queries", type=int, default=300)
    args = parser.parse_args()
    torch.set_num_threads(1)
    shipped_store, ours_store = ModelStore("models"), ModelStore(args.models)
    environment = load_environment(args.env, "models")
    checker = environment.checker
    pairs = nontrivial_queries(checker, args.queries, np.random.default_rng(11))
    astar = environment.planner("astar")
    reference = [astar.plan(s, g, PlanOptions(seed=i)).length for i, (s, g) in enumerate(pairs)]
    spec = load_spec(args.spec)
    loaded = {label: checkpoint.load(store.active_path(args.env))
              for label, store in (("shipped", shipped_store), ("clearance", ours_store))}
    planners = {label: OracleNetPlanner(model.policy(), checker, spec.planner) for label, model in loaded.items()}
    lengths = planned_lengths(planners, pairs, reference)
    result = {
        "environment": args.env, "clearance": spec.oracle.clearance, "queries": len(pairs), "machine": machine(),
        "rounds": {label: list(model.meta.get("aggregation") or []) for label, model in loaded.items()},
        "length_vs_astar": lengths, "command": "python -m benchmarks.clearance_pipeline " + " ".join(sys.argv[1:]),
    }
    atomic.write_text(OUT / f"clearance_{args.env}.json", json.dumps(result, indent=2) + "\n")
    lines = [
        f"# {args.env}: the pipeline on paths with clearance {spec.oracle.clearance:g}, against the shipped model",
        "",
        f"`{result['command']}` on {result['machine']} (the pipeline's commands are in the script's docstring).",
        "Each round's figures are from the model's own record: the same held-apart non-trivial queries, fallback",
        "off, before and after its fine-tune (round 1's *before* is the first training). Not shipped: the",
        "built-in spec and its model are unchanged.",
        "",
        "| model | round | no-repair success | repaired share | neural success |",
        "|---|---|---|---|---|",
    ]
    for label, rounds in result["rounds"].items():
        lines += rounds_table(label, rounds)
    lines += ["", f"Planned length against A* on {len(pairs)} other non-trivial queries (fallback off):", "",
              "| model | mean | worst | no-repair success there |", "|---|---|---|---|"]
    for label, figures in lengths.items():
        lines.append(f"| {label} | {figures['mean']:.3f} | {figures['max']:.3f} | {figures['no_repair']:.1%} |")
    atomic.write_text(OUT / f"clearance_{args.env}.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
