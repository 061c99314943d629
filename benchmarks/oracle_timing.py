"""Oracle dataset generation time per built-in environment, measured one at a time on a quiet machine
(the figures in each model's own record were taken while other trainings shared the cores).

    python benchmarks/oracle_timing.py [ENV ...]

Writes benchmarks/oracle.json and benchmarks/oracle.md, replacing the rows of the environments it
measured and keeping the others. Target (2D, issue 2): 20,000 oracle paths in under 30 s. The arms
have no oracle-time target; their grids are far larger (50³ to 40⁴ nodes).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from oraclenet.builtins import builtin_names, builtin_spec
from oraclenet.evaluation.runner import machine
from oraclenet.oracle.dataset import generate_dataset


def main() -> None:
    names = sys.argv[1:] or builtin_names()
    rows = []
    for name in names:
        t0 = time.perf_counter()
        dataset = generate_dataset(builtin_spec(name))
        total = time.perf_counter() - t0
        t = dataset.meta["timings"]
        rows.append({"environment": name, "paths": dataset.meta["paths"], "total_s": total, **t,
                     "mean_raw_waypoints": dataset.meta["mean_raw_waypoints"]})
        print(rows[-1], flush=True)
    out = Path(__file__).parent
    measured = {r["environment"] for r in rows}
    if (out / "oracle.json").exists():
        kept = [r for r in json.loads((out / "oracle.json").read_text())["rows"] if r["environment"] not in measured]
        rows = kept + rows
    (out / "oracle.json").write_text(json.dumps({"machine": machine(), "rows": rows}, indent=2) + "\n")
    lines = [
        f"# Oracle dataset generation ({machine()}, one environment at a time, single process)\n",
        "Target: 20,000 oracle paths in under 30 s per environment (the paper: about 2 hours).\n",
        "| environment | paths | grid (s) | optimal paths (s) | grid + paths (s) | shorten + resample (s) | total (s) "
        "| mean grid waypoints | target |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        oracle = r["grid_s"] + r["oracle_s"]
        point = builtin_spec(r["environment"]).robot.kind == "point"
        verdict = ("met" if r["total_s"] < 30 else "**missed**") if point else "– (an arm)"
        lines.append(
            f"| {r['environment']} | {r['paths']} | {r['grid_s']:.1f} | {r['oracle_s']:.1f} | {oracle:.1f} "
            f"| {r['postprocess_s']:.1f} | {r['total_s']:.1f} | {r['mean_raw_waypoints']:.0f} | {verdict} |"
        )
    (out / "oracle.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
