"""Offline cost end to end: from submitting a built-in environment's pipeline to `oraclenet up` (2
workers, embedded Redis, an empty models folder) to its ACTIVE model, as an operator would see it:
dataset shards and merge, the first training, and each aggregation round (collect shards, fine-tune).

    python -m benchmarks.pipeline_cost difficult1 arm3

One environment at a time, nothing else on the queue. Targets (issue 9): ≤ 30 min for a 2D map,
≤ 90 min for an arm, on 2 cores with 2 workers. Writes benchmarks/pipeline_cost.{json,md}, keeping the
rows of environments not rerun.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path
from typing import Any

import httpx

from benchmarks.chaos import Service
from oraclenet import atomic
from oraclenet.evaluation import machine

OUT = Path(__file__).resolve().parent
TARGET_MIN = {"point": 30.0, "planar_arm": 90.0, "urdf": 90.0}


def _seconds(a: str | None, b: str | None) -> float | None:
    if not a or not b:
        return None
    return (datetime.fromisoformat(b) - datetime.fromisoformat(a)).total_seconds()


def measure(name: str, port: int, poll_s: float = 5.0) -> dict[str, Any]:
    """Run `name`'s pipeline through a fresh `oraclenet up`; the wall time to ACTIVE and each job's."""
    work = Path(tempfile.mkdtemp(prefix="oraclenet-cost-"))
    models = work / "models"
    models.mkdir()
    service = Service(work / "data", models, port)
    service.start()
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=30) as http:
            deadline = time.monotonic() + 120
            while True:
                try:
                    if http.get("/health").status_code == 200:
                        break
                except httpx.HTTPError:
                    pass
                if time.monotonic() > deadline:
                    raise RuntimeError("the service did not start")
                time.sleep(0.5)
            robot = http.get(f"/environments/{name}").json()["spec"]["robot"]["kind"]
            submitted = time.monotonic()
            r = http.post(f"/environments/{name}/jobs", json={"kind": "pipeline"})
            r.raise_for_status()
            last = r.json()["id"]  # the pipeline's final job; the others are its environment's in the list
            while True:
                view = http.get(f"/jobs/{last}").json()
                if view["status"] in ("finished", "failed", "canceled", "stopped"):
                    break
                time.sleep(poll_s)
            wall_s = time.monotonic() - submitted
            jobs = [j for j in http.get("/jobs", params={"limit": 100}).json()["jobs"] if j["env"] == name][::-1]
    finally:
        service.stop()
    active = (models / name / "ACTIVE").is_file()
    shutil.rmtree(work, ignore_errors=True)
    stages: dict[str, float] = {}
    for job in jobs:
        took = _seconds(job.get("started_at"), job.get("ended_at")) or 0.0
        stages[job["kind"]] = stages.get(job["kind"], 0.0) + took
    first = min((j["enqueued_at"] for j in jobs if j.get("enqueued_at")), default=None)
    target = TARGET_MIN.get(robot, 90.0)
    return {
        "environment": name, "robot": robot, "machine": machine(), "wall_min": wall_s / 60, "target_min": target,
        "within_target": bool(active and view["status"] == "finished" and wall_s / 60 <= target),
        "status": view["status"], "active": active, "jobs": len(jobs),
        "job_minutes_by_kind": {k: v / 60 for k, v in stages.items()},
        "timeline": [{"kind": j["kind"], "status": j["status"], "error": j.get("error"),
                      "start_s": _seconds(first, j.get("started_at")), "end_s": _seconds(first, j.get("ended_at"))}
                     for j in jobs],
    }


def markdown(rows: dict[str, dict[str, Any]]) -> str:
    machines = sorted({r["machine"] for r in rows.values()})
    lines = [
        "# Offline cost: pipeline submitted to ACTIVE model",
        "",
        f"`python -m benchmarks.pipeline_cost ENV...` on {' / '.join(machines)} (each row's machine below): "
        "`oraclenet up --workers 2` (embedded Redis, an",
        "empty models folder), one built-in environment's `pipeline` job (its spec as shipped: dataset shards",
        "and merge, the first training, then its aggregation rounds), nothing else queued. Job minutes are each",
        "kind's summed run time (shards run side by side, so they add up to more than their wall time).",
        "Targets: ≤ 30 min for a 2D map, ≤ 90 min for an arm.",
        "",
        "| env | robot | submit → ACTIVE (min) | target (min) | jobs | job minutes by kind | machine |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        wall = f"{r['wall_min']:.1f}" if r["within_target"] else f"**{r['wall_min']:.1f}** (missed)"
        kinds = ", ".join(f"{k} {v:.1f}" for k, v in r["job_minutes_by_kind"].items())
        jobs = f"{r['jobs']} ({r['status']})"
        lines.append(f"| {name} | {r['robot']} | {wall} | {r['target_min']:g} | {jobs} | {kinds} | {r['machine']} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--port", type=int, default=8765)
    args = parser.parse_args()
    path = OUT / "pipeline_cost.json"
    rows: dict[str, dict[str, Any]] = json.loads(path.read_text())["rows"] if path.exists() else {}
    for name in args.envs:
        rows[name] = measure(name, args.port)
        atomic.write_text(path, json.dumps({"rows": rows}, indent=2) + "\n")
        atomic.write_text(OUT / "pipeline_cost.md", markdown(rows))
        print(json.dumps(rows[name], indent=2), flush=True)
    return 0 if all(r["within_target"] for r in rows.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
