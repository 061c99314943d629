"""Planning throughput of the service under load: 1, 8, 32 and 64 concurrent clients, on `POST /plan`
(with micro-batching on, and off) and on `POST /plan/batch`, for `simple1`, `difficult3` and `arm4`.

    python benchmarks/service_load.py --seconds 8

For each setting a fresh API process (uvicorn, the committed models, no Redis: planning needs none)
listens on a free loopback port; the clients are asyncio tasks of one httpx client in this process, each
sending its next request when the last is answered. Queries are random valid pairs (direct ones
included: what a client asks). Client and server share the machine's 2 cores, so these are the
service's figures with its load generator beside it. Writes benchmarks/service_load.{json,md}.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import httpx
import numpy as np

from oraclenet import atomic
from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.evaluation.runner import machine, random_queries

ROOT = Path(__file__).resolve().parent.parent
BATCH = 64  # queries per `POST /plan/batch`
TARGETS = {("simple1", "plan"): 1000, ("difficult3", "plan"): 300, ("simple1", "batch"): 5000}  # plans/s, 32 clients


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _serve(port: int, batching: bool) -> subprocess.Popen[bytes]:
    env = {k: v for k, v in os.environ.items() if k != "REDIS_URL"}
    env.update({"ORACLENET_MODELS_DIR": str(ROOT / "models"), "ORACLENET_DATA_DIR": str(ROOT / "data" / "bench"),
                "ORACLENET_PLAN_BATCH_WINDOW_MS": "2" if batching else "0", "OMP_NUM_THREADS": "1"})
    cmd = [sys.executable, "-m", "uvicorn", "service.app:create_app", "--factory", "--port", str(port),
           "--log-level", "warning", "--no-access-log"]
    return subprocess.Popen(cmd, env=env, cwd=ROOT)


async def _wait(base: str) -> None:
    async with httpx.AsyncClient(base_url=base) as http:
        for _ in range(300):
            try:
                if (await http.get("/health")).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            await asyncio.sleep(0.1)
    raise RuntimeError("the API did not start")


async def _load(base: str, env: str, queries: list[Any], clients: int, seconds: float, batch: bool) -> dict[str, Any]:
    latencies: list[float] = []
    errors: dict[str, int] = {}
    plans = 0
    limits = httpx.Limits(max_connections=clients + 4, max_keepalive_connections=clients + 4)
    async with httpx.AsyncClient(base_url=base, timeout=60, limits=limits) as http:
        for s, g in queries[:10]:  # warm-up: the model, each thread's checker
            await http.post("/plan", json={"environment": env, "start": s, "goal": g})
        stop = time.perf_counter() + seconds

        async def client(k: int) -> None:
            nonlocal plans
            i = k * 7919
            while time.perf_counter() < stop:
                t0 = time.perf_counter()
                try:
                    if batch:
                        chunk = [queries[(i + j) % len(queries)] for j in range(BATCH)]
                        r = await http.post("/plan/batch", json={
                            "environment": env, "queries": [{"start": s, "goal": g} for s, g in chunk]})
                        ok = r.status_code == 200
                        if ok:
                            for item in r.json()["results"]:
                                if not item["ok"]:
                                    errors[item["error"]["code"]] = errors.get(item["error"]["code"], 0) + 1
                            plans += sum(item["ok"] for item in r.json()["results"])
                        i += BATCH
                    else:
                        s, g = queries[i % len(queries)]
                        r = await http.post("/plan", json={"environment": env, "start": s, "goal": g})
                        ok = r.status_code == 200
                        plans += ok
                        i += 1
                except httpx.HTTPError as e:
                    errors[type(e).__name__] = errors.get(type(e).__name__, 0) + 1
                    continue
                if not ok:
                    code = r.json().get("error", {}).get("code", str(r.status_code))
                    errors[code] = errors.get(code, 0) + 1
                latencies.append((time.perf_counter() - t0) * 1e3)

        started = time.perf_counter()
        await asyncio.gather(*(client(k) for k in range(clients)))
        wall = time.perf_counter() - started
    lat = np.array(latencies) if latencies else np.zeros(1)
    return {"plans_per_s": plans / wall, "requests": len(latencies), "errors": errors,
            "p50_ms": float(np.median(lat)), "p99_ms": float(np.percentile(lat, 99))}


def run(envs: list[str], clients: list[int], seconds: float) -> list[dict[str, Any]]:
    rows = []
    for mode in ("plan", "plan-unbatched", "batch"):
        port = _port()
        server = _serve(port, batching=mode != "plan-unbatched")
        base = f"http://127.0.0.1:{port}"
        try:
            asyncio.run(_wait(base))
            for env in envs:
                pairs = random_queries(Environment(builtin_spec(env)), 400, np.random.default_rng(5))
                queries = [(s.tolist(), g.tolist()) for s, g in pairs]
                for n in clients:
                    figures = asyncio.run(_load(base, env, queries, n, seconds, batch=mode == "batch"))
                    rows.append({"mode": mode, "environment": env, "clients": n, **figures})
                    print(json.dumps(rows[-1]), flush=True)
        finally:
            server.terminate()
            server.wait(30)
    return rows


def markdown(rows: list[dict[str, Any]], command: str) -> str:
    lines = [
        "# The service under load",
        "",
        f"`{command}` on {machine()}. Modes: `plan` is `POST /plan` with micro-batching (2 ms window),",
        "`plan-unbatched` the same with batching off (`ORACLENET_PLAN_BATCH_WINDOW_MS=0`), `batch` is",
        f"`POST /plan/batch` with {BATCH} queries a request (latency is per request; throughput counts plans).",
        "Targets at 32 clients: ≥ 1,000 plans/s on simple1 and ≥ 300 on difficult3 (`POST /plan`), ≥ 5,000",
        "on simple1 (batch).",
        "",
        "| env | mode | clients | plans/s | p50 (ms) | p99 (ms) | errors | target |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        target = TARGETS.get((r["environment"], "batch" if r["mode"] == "batch" else "plan"))
        verdict = ""
        if target is not None and r["clients"] == 32 and r["mode"] != "plan-unbatched":
            met = r["plans_per_s"] >= target
            verdict = f"≥ {target}: " + ("met" if met else f"**missed** ({r['plans_per_s']:.0f})")
        errors = ", ".join(f"{k} {v}" for k, v in r["errors"].items()) or "0"
        lines.append(f"| {r['environment']} | {r['mode']} | {r['clients']} | {r['plans_per_s']:.0f} | "
                     f"{r['p50_ms']:.1f} | {r['p99_ms']:.1f} | {errors} | {verdict} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--envs", nargs="+", default=["simple1", "difficult3", "arm4"])
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 8, 32, 64])
    parser.add_argument("--seconds", type=float, default=8.0)
    args = parser.parse_args()
    command = "python benchmarks/service_load.py " + " ".join(sys.argv[1:])
    rows = run(args.envs, args.clients, args.seconds)
    out = Path(__file__).resolve().parent
    atomic.write_text(out / "service_load.json", json.dumps({"command": command, "machine": machine(), "rows": rows},
                                                           indent=2) + "\n")
    atomic.write_text(out / "service_load.md", markdown(rows, command))
    return 0


if __name__ == "__main__":
    sys.exit(main())
