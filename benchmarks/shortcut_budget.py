"""Why OracleNet's 2D paths stay a little longer than A*'s (issue 9's "length ≤ 1.00 of rewired A*"): both
planners' paths as the product returns them (rewired, then shortcut within the default budget), then
both shortcut again alike with larger budgets, on the same non-trivial queries. If the gap were the
budget's, more attempts would close it.

    python -m benchmarks.shortcut_budget difficult3 difficult4 --queries 80

Writes benchmarks/shortcut_budget.{md,json}.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import machine, write_records
from oraclenet.geometry.paths import Shortcuts
from oraclenet.imitation import nontrivial_queries
from oraclenet.planners import PlanOptions
from oraclenet.planners.common import shortcut_paths

OUT = Path(__file__).resolve().parent
BUDGETS = ((40, 10), (100, 30), (300, 100))  # (attempts, patience) of the extra shortcuts


def measure(name: str, queries: int) -> dict[str, Any]:
    env = load_environment(name, "models")
    checker = env.checker
    pairs = nontrivial_queries(checker, queries, np.random.default_rng(5))
    ours, astar = env.planner("oraclenet"), env.planner("astar")
    planned = [(ours.plan(s, g, PlanOptions(seed=i)), astar.plan(s, g, PlanOptions(seed=i)))
               for i, (s, g) in enumerate(pairs)]
    both = [(o, a) for o, a in planned if o.success and a.success]
    ratios = np.array([o.length / a.length for o, a in both])
    row: dict[str, Any] = {"environment": name, "queries": len(both), "default": _summary(ratios), "again": []}
    for attempts, patience in BUDGETS:
        budget = Shortcuts(attempts=attempts, patience=patience, time_s=1.0)
        began = time.perf_counter()
        cut_ours = shortcut_paths(checker, [o.path for o, _ in both], [budget] * len(both), [7] * len(both))
        took = (time.perf_counter() - began) / len(both)
        cut_astar = shortcut_paths(checker, [a.path for _, a in both], [budget] * len(both), [7] * len(both))
        again = np.array([checker.space.path_length(o) / checker.space.path_length(a)
                          for o, a in zip(cut_ours, cut_astar)])
        row["again"].append({"attempts": attempts, "patience": patience, **_summary(again), "ms_a_path": took * 1e3})
    return row


def _summary(ratios: np.ndarray) -> dict[str, float]:
    return {"mean": float(ratios.mean()), "max": float(ratios.max()), "longer_share": float(np.mean(ratios > 1.001))}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=80)
    args = parser.parse_args()
    rows = [measure(name, args.queries) for name in args.envs]
    command = "python -m benchmarks.shortcut_budget " + " ".join(args.envs) + f" --queries {args.queries}"
    lines = [
        "# OracleNet's length against A*'s, and the shortcut budget",
        "",
        f"`{command}` on {machine()}. OracleNet's and A*'s paths on the same non-trivial queries, as planned "
        "(rewired and shortcut within the default budget: 40 attempts, patience 10), then both shortcut "
        "again with the budget of each row. Cells: mean / max of OracleNet's length over A*'s, and the share "
        "of paths more than 0.1% longer.",
        "",
        "| env | queries | as planned | " + " | ".join(f"+ {a} attempts, patience {p}" for a, p in BUDGETS) + " |",
        "|---|---|---|" + "---|" * len(BUDGETS),
    ]
    for r in rows:
        cells = [f"{r['default']['mean']:.4f} / {r['default']['max']:.3f}, {r['default']['longer_share']:.0%}"]
        cells += [f"{a['mean']:.4f} / {a['max']:.3f}, {a['longer_share']:.0%} ({a['ms_a_path']:.2f} ms a path)"
                  for a in r["again"]]
        lines.append(f"| {r['environment']} | {r['queries']} | " + " | ".join(cells) + " |")
    write_records(OUT / "shortcut_budget", command, {"rows": rows}, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
