"""`fixed_time`'s figures of two checkouts side by side, on the same machine at the same time: each
checkout's run in its own process, the two taking turns, so that a busy or slow spell hits both. Both
are timed by this checkout's `fixed_time.measure` (each over its own planners and models), so that a
change to how it times (c247599: each planner's own passes, not interleaved query by query) does not
pass for a change of the planners.

    git worktree add /tmp/before c4ada2b
    python benchmarks/ab_fixed_time.py /tmp/before . simple1 arm4 --queries 60 --turns 2

Writes benchmarks/ab_fixed_time.{json,md}, or benchmarks/NAME.{json,md} with `--name NAME` (one file
pair per change measured).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from oraclenet.evaluation import machine, write_records

OUT = Path(__file__).resolve().parent
# Each checkout's kernels loaded first, as `fixed_time`'s main does (a first use's load is not a plan's time).
_ONE = ("import importlib.util, json, sys; from oraclenet.kernels import compile_kernels; "
        "spec = importlib.util.spec_from_file_location('fixed_time', sys.argv[3]); "
        "f = importlib.util.module_from_spec(spec); spec.loader.exec_module(f); compile_kernels(); "
        "print(json.dumps(f.measure(sys.argv[1], int(sys.argv[2]), None)))")
MEASURE = OUT / "fixed_time.py"


def _run(tree: Path, env: str, queries: int) -> dict[str, Any]:
    environ = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", _ONE, env, str(queries), str(MEASURE)], cwd=tree, env=environ,
                         check=True, capture_output=True, text=True).stdout
    row: dict[str, Any] = json.loads(out.strip().splitlines()[-1])
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=60)
    parser.add_argument("--turns", type=int, default=2)
    parser.add_argument("--name", default="ab_fixed_time", help="the output files' stem, in benchmarks/")
    args = parser.parse_args()
    rows = []
    for turn in range(args.turns):
        for label, tree in (("before", args.before), ("after", args.after)):
            for env in args.envs:
                r = _run(tree.resolve(), env, args.queries)
                rows.append({"turn": turn, "tree": label, "environment": env,
                             "oraclenet_median_ms": r["oraclenet_ms"]["median"],
                             "oraclenet_p99_ms": r["oraclenet_ms"]["p99"],
                             "rrtconnect_median_ms": r["rrtconnect_ms"]["median"],
                             "speed_ratio": r["speed_ratio_medians"], "batch_plans_per_s": r["batch"]["plans_per_s"]})
                print(json.dumps(rows[-1]), flush=True)
    command = "python benchmarks/ab_fixed_time.py " + " ".join(sys.argv[1:])
    lines = ["# fixed_time, two checkouts side by side", "",
             f"`{command}` on {machine()}: each checkout's `fixed_time.measure` in its own process, the two taking "
             "turns, both timed by this checkout's `fixed_time.measure`; RRT-Connect (with the checkout's own "
             "rewiring) runs beside OracleNet in each.", "",
             "| turn | checkout | env | OracleNet median / p99 (ms) | RRT-Connect median (ms) | speed ratio "
             "| batch plans/s |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['turn']} | {r['tree']} | {r['environment']} | {r['oraclenet_median_ms']:.2f} / "
                     f"{r['oraclenet_p99_ms']:.1f} | {r['rrtconnect_median_ms']:.1f} | {r['speed_ratio']:.2f}× | "
                     f"{r['batch_plans_per_s']:.0f} |")
    write_records(OUT / args.name, command, {"rows": rows}, "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
