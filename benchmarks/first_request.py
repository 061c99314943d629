"""An API process's first plans: each robot kind's first `POST /plan` in a fresh process, and the same
request again, with the compiled kernels loaded as the app starts (`ORACLENET_WARM_KERNELS`, the
default) and without.

    python benchmarks/first_request.py --processes 3

Each try is a fresh Python process that builds the app (`service.app.create_app`), starts it (its
lifespan, timed: that is where the kernels load) and sends one non-trivial query per environment, in
the order given, twice each; the two settings take turns. numba loads a cached kernel into a process
the first time it is called there, so without the warm-up the first plan of a robot kind pays for
them inside its deadline. The queries are drawn here, in this process, as building a checker loads
kernels too. Writes benchmarks/first_request.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.builtins import builtin_spec
from oraclenet.evaluation import command_line, machine, write_records
from oraclenet.imitation import nontrivial_queries
from oraclenet.robots import collision_checker

OUT = Path(__file__).resolve().parent
ROOT = OUT.parent

# One fresh process's app: its start-up, then each environment's request twice (ms, and the plan's own
# total from its timings).
_CHILD = """
import json, sys, tempfile, time
from fastapi.testclient import TestClient
from runtime.settings import Settings
from service.app import create_app
warm, queries, timeout_ms = sys.argv[1] == "on", json.loads(sys.argv[2]), int(sys.argv[3])
data = tempfile.mkdtemp()
app = create_app(Settings(redis_url=None, data_dir=data, warm_kernels=warm))
t0 = time.perf_counter()
with TestClient(app) as c:
    startup = time.perf_counter() - t0
    out = []
    for env, start, goal in queries:
        for attempt in range(2):
            body = {"environment": env, "start": start, "goal": goal, "options": {"seed": 0, "timeout_ms": timeout_ms}}
            t = time.perf_counter()
            r = c.post("/plan", json=body)
            wall = time.perf_counter() - t
            answer = r.json()
            out.append({"environment": env, "attempt": attempt, "status": r.status_code, "wall_ms": wall * 1e3,
                        "plan_ms": answer.get("timings", {}).get("total_s", float("nan")) * 1e3})
print(json.dumps({"startup_s": startup, "requests": out}))
"""


def queries(envs: list[str], seed: int) -> list[tuple[str, list[float], list[float]]]:
    out = []
    for env in envs:
        checker = collision_checker(builtin_spec(env))
        (s, g), = nontrivial_queries(checker, 1, np.random.default_rng(seed))
        out.append((env, s.tolist(), g.tolist()))
    return out


def one_process(warm: bool, asked: list[tuple[str, list[float], list[float]]], timeout_ms: int) -> dict[str, Any]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORACLENET_") and k != "REDIS_URL"}
    done = subprocess.run([sys.executable, "-c", _CHILD, "on" if warm else "off", json.dumps(asked), str(timeout_ms)],
                          cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    odd = [r for r in result["requests"] if r["status"] not in (200, 504)]
    if odd:
        raise RuntimeError(f"requests that neither planned nor timed out: {odd}")
    return {"warm": warm, **result}


def _planned_median(plan_ms: list[float]) -> float:
    """The median plan time of the tries that planned (a 504 has no timings: NaN), NaN if none did."""
    planned = [t for t in plan_ms if not math.isnan(t)]
    return float(np.median(planned)) if planned else math.nan


def summary(tries: list[dict[str, Any]], envs: list[str]) -> list[dict[str, Any]]:
    rows = []
    for warm in (False, True):
        mine = [t for t in tries if t["warm"] is warm]
        row: dict[str, Any] = {"warm": warm, "startup_s": float(np.median([t["startup_s"] for t in mine]))}
        for env in envs:
            for attempt in (0, 1):
                hits = [r for t in mine for r in t["requests"] if r["environment"] == env and r["attempt"] == attempt]
                row[f"{env}:{attempt}"] = {
                    "wall_ms": float(np.median([r["wall_ms"] for r in hits])),
                    "plan_ms": _planned_median([r["plan_ms"] for r in hits]),
                    "timed_out": sum(int(r["status"]) == 504 for r in hits),
                    "tries": len(hits),
                }
        rows.append(row)
    return rows


def _ms(cell: dict[str, Any]) -> str:
    plan = "–" if np.isnan(cell["plan_ms"]) else f"{cell['plan_ms']:.1f}"
    return f"{plan} [{cell['wall_ms']:.1f}]"


def markdown(rows: list[dict[str, Any]], envs: list[str], processes: int, timeout_ms: int, command: str) -> str:
    head = " | ".join(f"{e}: first / second" for e in envs)
    lines = [
        "# An API process's first plans",
        "",
        f"`{command}` on {machine()}: {processes} fresh processes per setting, taking turns; medians. Each "
        "process starts the app (its lifespan) and sends each environment's non-trivial query twice "
        f"(`POST /plan`, seed 0, `timeout_ms` {timeout_ms}), in this order: the plan's own time (ms, its "
        "`timings.total_s`, median of the tries that planned; – where none did), the request's wall time in "
        "square brackets (the first of an environment also builds its collision scene and loads its model, "
        "which no deadline covers), and how many tries ended 504 TIMED_OUT.",
        "",
        f"| kernels loaded at start-up | start-up (s) | {head} |",
        "|---|---|" + "---|" * len(envs),
    ]
    for row in rows:
        cells = []
        for env in envs:
            a, b = row[f"{env}:0"], row[f"{env}:1"]
            cells.append(f"{_ms(a)} ({a['timed_out']}/{a['tries']} timed out) / "
                         f"{_ms(b)} ({b['timed_out']}/{b['tries']})")
        lines.append(f"| {'yes' if row['warm'] else 'no'} | {row['startup_s']:.2f} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("envs", nargs="*", default=["simple1", "arm4", "panda_shelf"])
    ap.add_argument("--processes", type=int, default=3)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--timeout-ms", type=int, default=30, help="every request's deadline (the 7-DOF p99 target)")
    ap.add_argument("--out", default=str(OUT / "first_request"))
    args = ap.parse_args()
    asked = queries(args.envs, args.seed)
    tries = [one_process(warm, asked, args.timeout_ms) for _ in range(args.processes) for warm in (False, True)]
    rows = summary(tries, args.envs)
    command = command_line(__file__)
    text = markdown(rows, args.envs, args.processes, args.timeout_ms, command)
    write_records(args.out, command, {"timeout_ms": args.timeout_ms, "queries": asked, "tries": tries, "rows": rows},
                  text)
    print(text)


if __name__ == "__main__":
    main()
