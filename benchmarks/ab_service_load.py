"""`service_load`'s figures of two checkouts side by side, on the same machine at the same time: each
checkout's service (its own code, its committed models) under the same load, the two taking turns, so
that a busy or slow spell of this shared machine hits both.

    git worktree add /tmp/before c4ada2b
    python benchmarks/ab_service_load.py /tmp/before . --envs simple1 --clients 32 --turns 2

Writes benchmarks/ab_service_load.{json,md}, or benchmarks/NAME.{json,md} with `--name NAME`.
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
_ONE = ("import json, sys; import benchmarks.service_load as s; a = json.loads(sys.argv[1]); "
        "print(json.dumps(s.run(a['envs'], a['clients'], a['seconds'], [1], a['clients'], a['processes'])))")


def _run(tree: Path, settings: dict[str, Any]) -> list[dict[str, Any]]:
    environ = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", _ONE, json.dumps(settings)], cwd=tree, env=environ, check=True,
                         capture_output=True, text=True).stdout
    rows: list[dict[str, Any]] = json.loads(out.strip().splitlines()[-1])
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--envs", nargs="+", default=["simple1"])
    parser.add_argument("--clients", type=int, nargs="+", default=[32])
    parser.add_argument("--api-processes", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--turns", type=int, default=2)
    parser.add_argument("--name", default="ab_service_load", help="the output files' stem, in benchmarks/")
    args = parser.parse_args()
    settings = {"envs": args.envs, "clients": args.clients, "seconds": args.seconds, "processes": args.api_processes}
    rows = []
    for turn in range(args.turns):
        for label, tree in (("before", args.before), ("after", args.after)):
            for r in _run(tree.resolve(), settings):
                rows.append({"turn": turn, "tree": label, **r})
                print(json.dumps(rows[-1]), flush=True)
    command = "python benchmarks/ab_service_load.py " + " ".join(sys.argv[1:])
    lines = ["# service_load, two checkouts side by side", "",
             f"`{command}` on {machine()}: each checkout's `service_load.run` in its own process (its own API "
             "server, one planning thread), the two taking turns.", "",
             "| turn | checkout | env | endpoint | API processes | clients | plans/s | p50 (ms) | p99 (ms) | errors |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        errors = sum(r["errors"].values())
        lines.append(f"| {r['turn']} | {r['tree']} | {r['environment']} | {r['mode']} | {r['api_processes']} "
                     f"| {r['clients']} | {r['plans_per_s']:.0f} | {r['p50_ms']:.1f} | {r['p99_ms']:.1f} | {errors} |")
    write_records(OUT / args.name, command, {"rows": rows}, "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
