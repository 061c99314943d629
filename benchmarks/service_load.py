"""Planning throughput of the service under load: 1, 8, 32 and 64 concurrent clients, on `POST /plan`
(with micro-batching on, and off) and on `POST /plan/batch`, for `simple1`, `difficult3` and `arm4`.

    python benchmarks/service_load.py --seconds 6 --plan-threads 1 2 4 --api-processes 1 2

For each setting a fresh API process (uvicorn, the committed models, no Redis: planning needs none)
listens on a free loopback port. The clients are asyncio tasks in this process, each on its own
keep-alive connection, sending its next request when the last is answered. They speak HTTP/1.1 over
bare asyncio streams (as wrk does) rather than through httpx, whose client costs about as much CPU per
request as the service's own HTTP layer: on 2 shared cores the load generator would otherwise measure
itself. Queries are random valid pairs (direct ones included: what a client asks). Client and server
still share the machine's 2 cores, so these are the service's figures with its load generator beside
it. `--plan-threads` runs the micro-batched `plan` mode once per planning-thread count
(`ORACLENET_PLAN_THREADS`); the other modes use the first. `--api-processes` runs `plan` and `batch`
again with that many uvicorn workers. Writes benchmarks/service_load.{json,md}.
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

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.evaluation import machine, random_queries, write_records
from runtime.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
BATCH = 64  # queries per `POST /plan/batch`
TARGETS = {("simple1", "plan"): 1000, ("difficult3", "plan"): 300, ("simple1", "batch"): 5000}  # plans/s, 32 clients


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _serve(port: int, batching: bool, threads: int, processes: int) -> subprocess.Popen[bytes]:
    env = {k: v for k, v in os.environ.items() if k != "REDIS_URL"}
    env.update({"ORACLENET_MODELS_DIR": str(ROOT / "models"), "ORACLENET_DATA_DIR": str(ROOT / "data" / "bench"),
                "ORACLENET_PLAN_BATCH_WINDOW_MS": "2" if batching else "0", "OMP_NUM_THREADS": "1",
                "ORACLENET_PLAN_THREADS": str(threads)})
    cmd = [sys.executable, "-m", "uvicorn", "service.app:create_app", "--factory", "--port", str(port),
           "--log-level", "warning", "--no-access-log", "--workers", str(processes)]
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


class _Connection:
    """One keep-alive HTTP/1.1 connection: a request out, its status and JSON body back."""

    def __init__(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter, host: str) -> None:
        self.reader, self.writer, self.host = reader, writer, host

    @classmethod
    async def open(cls, host: str, port: int) -> _Connection:
        reader, writer = await asyncio.open_connection(host, port)
        return cls(reader, writer, f"{host}:{port}")

    async def post(self, path: str, body: bytes) -> tuple[int, Any]:
        self.writer.write(f"POST {path} HTTP/1.1\r\nHost: {self.host}\r\nContent-Type: application/json\r\n"
                          f"Content-Length: {len(body)}\r\n\r\n".encode() + body)
        head = await self.reader.readuntil(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        status = int(lines[0].split()[1])
        length = next(int(line.split(":", 1)[1]) for line in lines[1:] if line.lower().startswith("content-length:"))
        return status, json.loads(await self.reader.readexactly(length))

    def close(self) -> None:
        self.writer.close()


async def _load(port: int, env: str, queries: list[Any], clients: int, seconds: float, batch: bool) -> dict[str, Any]:
    latencies: list[float] = []
    errors: dict[str, int] = {}
    plans = 0
    singles = [json.dumps({"environment": env, "start": s, "goal": g}).encode() for s, g in queries]
    batches = [json.dumps({"environment": env, "queries": [
        {"start": s, "goal": g} for s, g in (queries[(i + j) % len(queries)] for j in range(BATCH))]}).encode()
        for i in range(0, len(queries), BATCH)]
    connections = [await _Connection.open("127.0.0.1", port) for _ in range(clients)]
    for body in singles[:10]:  # warm-up: the model, each thread's checker
        await connections[0].post("/plan", body)
    stop = time.perf_counter() + seconds

    async def client(k: int, http: _Connection) -> None:
        nonlocal plans
        i = k * 7919
        while time.perf_counter() < stop:
            t0 = time.perf_counter()
            try:
                if batch:
                    status, answer = await http.post("/plan/batch", batches[i % len(batches)])
                    if status == 200:
                        for item in answer["results"]:
                            if not item["ok"]:
                                errors[item["error"]["code"]] = errors.get(item["error"]["code"], 0) + 1
                        plans += sum(item["ok"] for item in answer["results"])
                else:
                    status, answer = await http.post("/plan", singles[i % len(singles)])
                    plans += status == 200
                i += 1
            except (OSError, asyncio.IncompleteReadError, ValueError) as e:
                errors[type(e).__name__] = errors.get(type(e).__name__, 0) + 1
                return  # the connection is in an unknown state
            if status != 200:
                code = answer.get("error", {}).get("code", str(status))
                errors[code] = errors.get(code, 0) + 1
            latencies.append((time.perf_counter() - t0) * 1e3)

    started = time.perf_counter()
    try:
        await asyncio.gather(*(client(k, c) for k, c in enumerate(connections)))
    finally:
        for c in connections:
            c.close()
    wall = time.perf_counter() - started
    lat = np.array(latencies) if latencies else np.zeros(1)
    return {"plans_per_s": plans / wall, "requests": len(latencies), "errors": errors,
            "p50_ms": float(np.median(lat)), "p99_ms": float(np.percentile(lat, 99))}


def run(
    envs: list[str], clients: list[int], seconds: float, threads: list[int], batch_clients: list[int],
    processes: list[int],
) -> list[dict[str, Any]]:
    rows = []
    more = [p for p in processes if p != 1]
    settings = [("plan", t, 1) for t in threads] + [("plan", threads[0], p) for p in more]
    settings += [("plan-unbatched", threads[0], 1), ("batch", threads[0], 1)] + [("batch", threads[0], p) for p in more]
    for mode, n_threads, n_processes in settings:
        port = _port()
        server = _serve(port, batching=mode != "plan-unbatched", threads=n_threads, processes=n_processes)
        try:
            asyncio.run(_wait(f"http://127.0.0.1:{port}"))
            for env in envs:
                pairs = random_queries(Environment(builtin_spec(env)), 400, np.random.default_rng(5))
                queries = [(s.tolist(), g.tolist()) for s, g in pairs]
                for n in batch_clients if mode == "batch" else clients:
                    figures = asyncio.run(_load(port, env, queries, n, seconds, batch=mode == "batch"))
                    rows.append({"mode": mode, "plan_threads": n_threads, "api_processes": n_processes,
                                 "environment": env, "clients": n, **figures})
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
        "on simple1 (batch). `planning threads` is the API's OracleNet lane (`ORACLENET_PLAN_THREADS`), `API",
        "processes` uvicorn's workers (`ORACLENET_API_PROCESSES`, about 470 MB each); the clients speak HTTP/1.1",
        "on bare asyncio streams, each on its own keep-alive connection.",
        "",
        "| env | mode | API processes | planning threads | clients | plans/s | p50 (ms) | p99 (ms) | errors | target |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        target = TARGETS.get((r["environment"], "batch" if r["mode"] == "batch" else "plan"))
        verdict = ""
        if target is not None and r["clients"] == 32 and r["mode"] != "plan-unbatched":
            met = r["plans_per_s"] >= target
            verdict = f"≥ {target}: " + ("met" if met else f"**missed** ({r['plans_per_s']:.0f})")
        errors = ", ".join(f"{k} {v}" for k, v in r["errors"].items()) or "0"
        lines.append(f"| {r['environment']} | {r['mode']} | {r.get('api_processes', 1)} | {r['plan_threads']} | "
                     f"{r['clients']} | {r['plans_per_s']:.0f} | {r['p50_ms']:.1f} | {r['p99_ms']:.1f} | {errors} | "
                     f"{verdict} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--envs", nargs="+", default=["simple1", "difficult3", "arm4"])
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 8, 32, 64])
    parser.add_argument("--seconds", type=float, default=8.0)
    parser.add_argument("--plan-threads", type=int, nargs="+", default=[Settings().plan_threads],
                        help="planning threads of the API (the `plan` mode once per value; the others use the first)")
    parser.add_argument("--batch-clients", type=int, nargs="+", default=[1, 8, 32],
                        help="clients of the batch mode (each request is 64 plans: arm4's take seconds)")
    parser.add_argument("--api-processes", type=int, nargs="+", default=[1],
                        help="uvicorn worker processes: the `plan` and `batch` modes again for each value other than 1")
    args = parser.parse_args()
    command = "python benchmarks/service_load.py " + " ".join(sys.argv[1:])
    rows = run(args.envs, args.clients, args.seconds, args.plan_threads, args.batch_clients, args.api_processes)
    out = Path(__file__).resolve().parent
    write_records(out / "service_load", command, {"rows": rows}, markdown(rows, command))
    return 0


if __name__ == "__main__":
    sys.exit(main())
