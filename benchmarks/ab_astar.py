"""The A* planner (`planner: astar`, Table II's oracle column), two checkouts side by side: each plans the
same random queries on an arm's grid in its own process, the two taking turns, so that a busy spell hits
both. Direct queries (one free straight motion: no search runs) are left out of the figures. The peak
resident memory of each process is reported too: a checkout that keeps arrays between plans pays for
them there.

    git worktree add /tmp/before ee60ab2
    python benchmarks/ab_astar.py /tmp/before . --envs arm4 arm6 --queries 150 --data-dir /tmp/data --turns 2

The grids are read from, or built into, `--data-dir` (`oraclenet dataset ENV` builds them too); both
checkouts plan with the first checkout's models (A* needs none; the environment loads one). Writes
benchmarks/ab_astar.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Any

OUT = Path(__file__).resolve().parent


def measure(env: str, queries: int, data_dir: str, models_dir: str, seed: int) -> dict[str, Any]:
    """The A* planner's plan times (ms) over the non-direct ones of `queries` random queries."""
    import resource

    import numpy as np

    from oraclenet.cli import load_environment
    from oraclenet.evaluation.runner import random_queries
    from oraclenet.oracle.grid import cached_grid, grid_path
    from oraclenet.planners import PlanOptions
    from oraclenet.threads import limit_blas_threads

    limit_blas_threads()
    environment = load_environment(env, models_dir)
    environment.use_grid(cached_grid(environment.spec, grid_path(data_dir, env), environment.checker))
    planner = environment.planner("astar")
    pairs = random_queries(environment, queries, np.random.default_rng(seed))
    for s, g in pairs[:3]:  # compiled kernels loaded from numba's cache
        planner.plan(s, g, PlanOptions(seed=0))
    times, solved = [], 0
    for i, (s, g) in enumerate(pairs):
        r = planner.plan(s, g, PlanOptions(seed=i))
        if not r.stats.direct:
            times.append(r.timings["total_s"] * 1e3)
            solved += r.success
    t = np.array(times)
    return {"queries": len(t), "solved": solved, "median_ms": float(np.median(t)), "mean_ms": float(t.mean()),
            "p99_ms": float(np.percentile(t, 99)),
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def _run(tree: Path, env: str, queries: int, data_dir: str, models_dir: str, seed: int) -> dict[str, Any]:
    environ = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1"}
    out = subprocess.run(
        [sys.executable, __file__, "--measure", env, "--queries", str(queries), "--data-dir", data_dir,
         "--models-dir", models_dir, "--seed", str(seed)],
        cwd=tree, env=environ, check=True, capture_output=True, text=True,
    ).stdout
    row: dict[str, Any] = json.loads(out.strip().splitlines()[-1])
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs="*", type=Path)
    parser.add_argument("--envs", nargs="+", default=["arm4", "arm6"])
    parser.add_argument("--queries", type=int, default=150)
    parser.add_argument("--data-dir", default="data")
    parser.add_argument("--turns", type=int, default=2)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--models-dir", help="the models both load (default: the first checkout's)")
    parser.add_argument("--measure", help=argparse.SUPPRESS)  # one checkout's run, in its own process
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(measure(args.measure, args.queries, args.data_dir, args.models_dir, args.seed)))
        return 0
    from oraclenet import atomic
    from oraclenet.evaluation import machine

    before, after = args.trees
    models = str(Path(args.models_dir or before / "models").resolve())
    rows = []
    for turn in range(args.turns):
        for label, tree in (("before", before), ("after", after)):
            for env in args.envs:
                r = _run(tree.resolve(), env, args.queries, str(Path(args.data_dir).resolve()), models, args.seed)
                rows.append({"turn": turn, "tree": label, "environment": env, **r})
                print(json.dumps(rows[-1]), flush=True)
    command = "python benchmarks/ab_astar.py " + " ".join(sys.argv[1:])
    record = {"command": command, "machine": machine(), "rows": rows}
    atomic.write_text(OUT / "ab_astar.json", json.dumps(record, indent=2) + "\n")
    atomic.write_text(OUT / "ab_astar.md", markdown(record))
    return 0


def markdown(record: dict[str, Any]) -> str:
    rows = record["rows"]
    lines = [
        "# The A* planner on an arm's grid, two checkouts side by side", "",
        f"`{record['command']}` on {record['machine']}: each checkout plans the same random queries with "
        "the `astar` planner (entered and left by free straight motions, rewired and shortcut as every "
        "planner's path), in its own process, the two taking turns; direct queries left out.", "",
        "| env | turn | checkout | queries | solved | median (ms) | mean (ms) | p99 (ms) | peak RSS (MB) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['environment']} | {r['turn']} | {r['tree']} | {r['queries']} | {r['solved']} "
                     f"| {r['median_ms']:.1f} | {r['mean_ms']:.1f} | {r['p99_ms']:.1f} | {r['peak_rss_mb']:.0f} |")
    lines += ["", "Medians over the turns, and their ratio (before / after):", ""]
    for env in dict.fromkeys(r["environment"] for r in rows):
        mid = {(t, k): statistics.median(r[k] for r in rows if r["environment"] == env and r["tree"] == t)
               for t in ("before", "after") for k in ("median_ms", "mean_ms")}
        lines.append(f"- {env}: median {mid['before', 'median_ms']:.1f} → {mid['after', 'median_ms']:.1f} ms "
                     f"({mid['before', 'median_ms'] / mid['after', 'median_ms']:.1f}×), mean "
                     f"{mid['before', 'mean_ms']:.1f} → {mid['after', 'mean_ms']:.1f} ms "
                     f"({mid['before', 'mean_ms'] / mid['after', 'mean_ms']:.1f}×)")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
