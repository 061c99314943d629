"""The service's targets, measured against a real server on this machine:

- `POST /plan` on a built-in 2D environment: server-side time (the `Server-Timing` header) and
  sustained throughput from 8 concurrent clients, with the error count;
- how soon an idle worker starts a submitted job (rq's `started_at − enqueued_at`).

    python benchmarks/service_benchmark.py --seconds 20 --clients 8

Starts `oraclenet up` (embedded Redis, one worker, the API) on a free loopback port with the committed
models, and stops it at the end. Writes benchmarks/service.json and benchmarks/service.md.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import httpx
import numpy as np

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.evaluation.runner import machine, random_queries

ROOT = Path(__file__).resolve().parent.parent


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_ready(base: str, deadline_s: float = 90) -> None:
    end = time.monotonic() + deadline_s
    while time.monotonic() < end:
        try:
            if httpx.get(f"{base}/ready", timeout=1).json().get("ready"):
                return
        except (httpx.HTTPError, ValueError):
            pass
        time.sleep(0.3)
    raise RuntimeError("the service did not become ready")


def load(base: str, env: str, clients: int, seconds: float) -> dict[str, Any]:
    queries = random_queries(Environment(builtin_spec(env)), 500, np.random.default_rng(3))
    lock = threading.Lock()
    server_ms: list[float] = []
    client_ms: list[float] = []
    plan_ms: list[float] = []
    errors: list[str] = []
    stop = time.monotonic() + seconds

    def client(k: int) -> None:
        with httpx.Client(base_url=base, timeout=10) as http:
            i = k
            while time.monotonic() < stop:
                s, g = queries[i % len(queries)]
                i += clients
                t0 = time.perf_counter()
                try:
                    r = http.post("/plan", json={"environment": env, "start": s.tolist(), "goal": g.tolist()})
                except httpx.HTTPError as e:
                    with lock:
                        errors.append(repr(e))
                    continue
                dt = (time.perf_counter() - t0) * 1e3
                with lock:
                    if r.status_code != 200:
                        errors.append(f"{r.status_code}: {r.text[:200]}")
                    else:
                        client_ms.append(dt)
                        server_ms.append(float(r.headers["server-timing"].split("dur=")[1]))
                        plan_ms.append(r.json()["timings"]["total_s"] * 1e3)

    # warm-up: loads the model and builds each thread's collision objects
    with httpx.Client(base_url=base, timeout=30) as http:
        for s, g in queries[:20]:
            http.post("/plan", json={"environment": env, "start": s.tolist(), "goal": g.tolist()})
    threads = [threading.Thread(target=client, args=(k,)) for k in range(clients)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    return {
        "environment": env,
        "clients": clients,
        "seconds": wall,
        "requests": len(client_ms),
        "errors": len(errors),
        "error_samples": errors[:3],
        "throughput_rps": len(client_ms) / wall,
        "server_ms": {"median": float(np.median(server_ms)), "p99": float(np.percentile(server_ms, 99))},
        "client_ms": {"median": float(np.median(client_ms)), "p99": float(np.percentile(client_ms, 99))},
        "plan_ms": {"median": float(np.median(plan_ms)), "p99": float(np.percentile(plan_ms, 99))},
    }


def job_start_latency(base: str, trials: int) -> dict[str, Any]:
    """Submit a small benchmark job to the idle worker and read when it started."""
    delays = []
    with httpx.Client(base_url=base, timeout=10) as http:
        for _ in range(trials):
            r = http.post("/environments/simple1/jobs", json={"kind": "benchmark", "queries": 1})
            r.raise_for_status()
            job_id = r.json()["id"]
            end = time.monotonic() + 60
            while time.monotonic() < end:
                job = http.get(f"/jobs/{job_id}").json()
                if job["status"] in ("finished", "failed"):
                    break
                time.sleep(0.1)
            from datetime import datetime

            enq = datetime.fromisoformat(job["enqueued_at"])
            started = datetime.fromisoformat(job["started_at"])
            delays.append((started - enq).total_seconds())
    return {"trials": trials, "start_delay_s": {"median": float(np.median(delays)), "max": float(np.max(delays))}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="simple1")
    parser.add_argument("--clients", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=20)
    parser.add_argument("--job-trials", type=int, default=5)
    args = parser.parse_args()

    port = free_port()
    base = f"http://127.0.0.1:{port}"
    data = tempfile.mkdtemp(prefix="oraclenet-bench-")
    env = {k: v for k, v in os.environ.items() if k != "REDIS_URL"}
    env.update({"ORACLENET_DATA_DIR": data, "ORACLENET_MODELS_DIR": str(ROOT / "models")})
    cmd = [sys.executable, "-m", "oraclenet.cli", "up", "--port", str(port), "--workers", "1"]
    proc = subprocess.Popen(cmd, env=env, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_ready(base)
        single = load(base, args.env, 1, args.seconds / 2)  # latency with nothing queued
        plan = load(base, args.env, args.clients, args.seconds)
        jobs = job_start_latency(base, args.job_trials)
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
    result = {"machine": machine(), "date": time.strftime("%Y-%m-%d"), "single": single, "plan": plan, "jobs": jobs}
    print(json.dumps(result, indent=2))
    out = ROOT / "benchmarks"
    (out / "service.json").write_text(json.dumps(result, indent=2) + "\n")
    p = plan

    def ok(good: bool) -> str:
        return "met" if good else "**missed**"

    (out / "service.md").write_text(
        f"# Service benchmark\n\nMeasured with `python benchmarks/service_benchmark.py` on {result['machine']}, "
        f"{result['date']}: `oraclenet up` (embedded Redis, 1 worker, uvicorn), {p['clients']} concurrent "
        f"clients on loopback for {p['seconds']:.0f} s, random valid queries on `{p['environment']}`.\n\n"
        "| figure | measured | target | |\n|---|---|---|---|\n"
        f"| `POST /plan` server-side median, 1 client | {single['server_ms']['median']:.2f} ms "
        f"(p99 {single['server_ms']['p99']:.2f} ms; planning itself {single['plan_ms']['median']:.2f} ms) "
        f"| ≤ 10 ms | {ok(single['server_ms']['median'] <= 10)} |\n"
        f"| `POST /plan` server-side median, {p['clients']} clients (includes waiting for a planning thread) "
        f"| {p['server_ms']['median']:.2f} ms (p99 {p['server_ms']['p99']:.2f} ms) | | |\n"
        f"| throughput, {p['clients']} clients | {p['throughput_rps']:.0f} requests/s "
        f"| ≥ 100 | {ok(p['throughput_rps'] >= 100)} |\n"
        f"| errors | {p['errors']} of {p['requests'] + p['errors']} | 0 | {ok(p['errors'] == 0)} |\n"
        f"| client-side median / p99 | {p['client_ms']['median']:.2f} / {p['client_ms']['p99']:.2f} ms | | |\n"
        f"| job start on an idle worker (median, max of {jobs['trials']}) | "
        f"{jobs['start_delay_s']['median']:.3f} s, {jobs['start_delay_s']['max']:.3f} s | ≤ 1 s "
        f"| {ok(jobs['start_delay_s']['max'] <= 1)} |\n"
    )


if __name__ == "__main__":
    main()
