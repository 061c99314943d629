"""Does adding workers make a sharded dataset faster? The same dataset pipeline (shards, then merge) of
one environment, run by 1 and then by 2 rq worker processes against a private queue on a real Redis.

    python benchmarks/shard_scaling.py [ENV] [--paths N] [--redis-url URL]

Prints and writes benchmarks/shard_scaling.{json,md}. Run it on an otherwise idle machine: on 2
cores, 2 workers can at best halve the wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import uuid
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from oraclenet import atomic  # noqa: E402
from oraclenet.builtins import builtin_spec  # noqa: E402
from oraclenet.evaluation.runner import machine  # noqa: E402
from runtime import queue as wq  # noqa: E402
from runtime.settings import Settings  # noqa: E402


def run(env: str, paths: int, workers: int, redis_url: str) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        settings = Settings(
            queue_name=f"oraclenet-shards-{uuid.uuid4().hex[:8]}", data_dir=Path(tmp) / "data",
            models_dir=Path(tmp) / "models", job_retries=0,
        )
        child_env = {
            **os.environ,
            "ORACLENET_DATA_DIR": str(settings.data_dir), "ORACLENET_MODELS_DIR": str(settings.models_dir),
            "ORACLENET_WORKER_TORCH_THREADS": "1", "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT),
        }
        connection = wq.connect(redis_url)
        queue = wq.get_queue(connection, settings)
        jobs = wq.enqueue(queue, settings, "dataset", env, {"paths": paths}, builtin_spec(env).oracle)
        started = time.perf_counter()
        procs = [
            subprocess.Popen(
                [sys.executable, "-m", "workers", "--url", redis_url, "--queue", settings.queue_name, "--burst",
                 "--log-level", "WARNING"], env=child_env, cwd=ROOT,
            )
            for _ in range(workers)
        ]
        try:
            while True:
                views = [wq.job_view(j) for j in jobs]
                if all(v["status"] in ("finished", "failed", "canceled", "stopped") for v in views):
                    break
                time.sleep(0.2)
            wall = time.perf_counter() - started
        finally:
            for p in procs:
                p.wait(timeout=60)
        for job in jobs:
            job.delete()
        assert all(v["status"] == "finished" for v in views), views
        shard_work = sum(v["result"]["elapsed_s"] for v in views if v["kind"] == "dataset_shard")
        return {"workers": workers, "wall_s": wall, "shard_work_s": shard_work, "jobs": len(jobs)}


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("env", nargs="?", default="panda_shelf")
    parser.add_argument("--paths", type=int, default=400)
    parser.add_argument("--redis-url", default=os.environ.get("REDIS_URL", "redis://127.0.0.1:6379/14"))
    args = parser.parse_args()
    shards = builtin_spec(args.env).oracle.shards
    rows = [run(args.env, args.paths, n, args.redis_url) for n in (1, 2)]
    speedup = rows[0]["wall_s"] / rows[1]["wall_s"]
    result = {"environment": args.env, "paths": args.paths, "shards": shards, "runs": rows,
              "speedup_2_workers": speedup, "machine": machine(), "date": time.strftime("%Y-%m-%d")}
    lines = [
        "# Sharded dataset: 1 worker against 2\n\n"
        f"`python benchmarks/shard_scaling.py {args.env} --paths {args.paths}` "
        f"on {machine()}: the dataset jobs of `{args.env}` ({shards} shards and a merge, {args.paths} paths), "
        "from enqueue to the merge finished.\n",
        "| workers | wall (s) | shard work (s, summed) |", "|---|---|---|",
        *[f"| {r['workers']} | {r['wall_s']:.1f} | {r['shard_work_s']:.1f} |" for r in rows],
        f"\n2 workers: {speedup:.2f} × faster.\n",
    ]
    out = ROOT / "benchmarks"
    atomic.write_text(out / "shard_scaling.json", json.dumps(result, indent=2) + "\n")
    atomic.write_text(out / "shard_scaling.md", "\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
