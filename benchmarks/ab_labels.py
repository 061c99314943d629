"""The grid oracle's aggregation labels, two checkouts side by side: each labels the same states (the
shipped model's mistakes on the same queries, `collect_visits`) in its own process, the two taking
turns, so that a busy spell hits both. What it measures is `label_paths` on an arm's grid, where each
state gets its own A* search (`oraclenet.oracle.labelling`), shortening and resampling included.

    git worktree add /tmp/before b87494c
    python benchmarks/ab_labels.py /tmp/before . arm3 arm4 arm6 --states 200 --data-dir /tmp/data --turns 2

The grids are read from, or built into, `--data-dir` (`oraclenet dataset ENV` builds them too). Writes
benchmarks/ab_labels.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

OUT = Path(__file__).resolve().parent


def measure(env: str, states: int, data_dir: str, models_dir: str, seed: int) -> dict[str, Any]:
    """The seconds `label_paths` takes on `states` of the shipped model's mistakes, and what it labelled."""
    import numpy as np

    from oraclenet.builtins import builtin_spec
    from oraclenet.imitation.collect import collect_visits, nontrivial_queries
    from oraclenet.learning import ModelStore, checkpoint
    from oraclenet.oracle.grid import cached_grid, grid_path
    from oraclenet.oracle.labelling import label_paths
    from oraclenet.robots import collision_checker

    spec = builtin_spec(env)
    checker = collision_checker(spec)
    model = checkpoint.load(ModelStore(models_dir).active_path(env), spec)
    graph = cached_grid(spec, grid_path(data_dir, env), checker)
    rng = np.random.default_rng(seed)
    queries = nontrivial_queries(checker, 60, rng)
    visits = collect_visits(model.policy(), checker, spec.planner, queries,
                            stall_fraction=spec.aggregation.stall_fraction, rng=rng)
    chosen = [v for v in visits.visits if v.mistake][:states]
    label_paths(spec, checker, [(v.state, v.target) for v in chosen[:2]], graph=graph)  # compiled kernels loaded
    began = time.perf_counter()
    labels = label_paths(spec, checker, [(v.state, v.target) for v in chosen], graph=graph)
    seconds = time.perf_counter() - began
    lengths = [checker.space.path_length(p) for p in labels if p is not None]
    return {"states": len(chosen), "labelled": len(lengths), "seconds": seconds,
            "ms_per_state": seconds / max(1, len(chosen)) * 1e3,
            "mean_label_length": float(np.mean(lengths)) if lengths else None}


def _run(tree: Path, env: str, states: int, data_dir: str, models_dir: str, seed: int) -> dict[str, Any]:
    environ = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1"}
    out = subprocess.run(
        [sys.executable, __file__, "--measure", env, "--states", str(states), "--data-dir", data_dir,
         "--models-dir", models_dir, "--seed", str(seed)],
        cwd=tree, env=environ, check=True, capture_output=True, text=True,
    ).stdout
    row: dict[str, Any] = json.loads(out.strip().splitlines()[-1])
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs="*", type=Path)
    parser.add_argument("--envs", nargs="+", default=["arm3", "arm4", "arm6"])
    parser.add_argument("--states", type=int, default=200)
    parser.add_argument("--data-dir", default="data")
    parser.add_argument("--turns", type=int, default=2)
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--models-dir", help="whose models make the mistakes both label (default: the first checkout's)"
                        )
    parser.add_argument("--measure", help=argparse.SUPPRESS)  # one checkout's run, in its own process
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(measure(args.measure, args.states, args.data_dir, args.models_dir, args.seed)))
        return 0
    from oraclenet import atomic
    from oraclenet.evaluation import machine

    before, after = args.trees
    models = str(Path(args.models_dir or before / "models").resolve())  # the same model's mistakes for both
    rows = []
    for turn in range(args.turns):
        for label, tree in (("before", before), ("after", after)):
            for env in args.envs:
                r = _run(tree.resolve(), env, args.states, str(Path(args.data_dir).resolve()), models, args.seed)
                rows.append({"turn": turn, "tree": label, "environment": env, **r})
                print(json.dumps(rows[-1]), flush=True)
    command = "python benchmarks/ab_labels.py " + " ".join(sys.argv[1:])
    record = {"command": command, "machine": machine(), "rows": rows}
    atomic.write_text(OUT / "ab_labels.json", json.dumps(record, indent=2) + "\n")
    atomic.write_text(OUT / "ab_labels.md", markdown(record))
    return 0


def markdown(record: dict[str, Any]) -> str:
    rows = record["rows"]
    lines = [
        "# Aggregation labels on an arm's grid, two checkouts side by side", "",
        f"`{record['command']}` on {record['machine']}: each checkout labels the same states (the mistakes "
        "of the first checkout's shipped model on the same 60 queries) with `label_paths`, in its own process, "
        "the two taking turns. "
        "A call's fixed cost (the grid's clearance weights, a few seconds on an arm's grid) is in its time: "
        "a round labels its states in one call.", "",
        "| env | turn | checkout | states | labelled | ms a state | mean label length |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        length = "–" if r["mean_label_length"] is None else f"{r['mean_label_length']:.3f}"
        lines.append(f"| {r['environment']} | {r['turn']} | {r['tree']} | {r['states']} | {r['labelled']} "
                     f"| {r['ms_per_state']:.1f} | {length} |")
    lines += ["", "Medians over the turns, and their ratio (before / after):", ""]
    for env in dict.fromkeys(r["environment"] for r in rows):
        mid = {t: statistics.median(r["ms_per_state"] for r in rows if r["environment"] == env and r["tree"] == t)
               for t in ("before", "after")}
        lines.append(f"- {env}: {mid['before']:.1f} → {mid['after']:.1f} ms a state, "
                     f"{mid['before'] / mid['after']:.1f}× faster")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
