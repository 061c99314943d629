"""A malformed-request fuzzer over every route of the API: mutated bodies (keys dropped, wrong types,
huge, tiny, non-finite and negative numbers, deep nesting), bytes that are not JSON, wrong content types,
odd path parameters (long, unicode, traversal), wrong methods and stray query parameters.

    python benchmarks/fuzz.py --requests 2000

Starts the API (uvicorn, the committed models, a real Redis at REDIS_URL if one answers, else none) on
a free port, sends the requests one after another, and checks that none gets a 5xx and none takes
over 5 s; then reads the API's resident memory. Writes benchmarks/fuzz.{json,md}. The test suite runs
the same generator in-process on a few hundred requests (tests/service/test_fuzz.py).
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import random
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SLOW_S = 5.0

SPEC: dict[str, Any] = {
    "name": "fuzzed", "bounds": [[0, 20], [0, 20]],
    "obstacles": [{"type": "box", "size": [2, 14, 2], "pose": {"xyz": [10, 7, 0]}}],
    "oracle": {"nodes_per_axis": 20, "paths": 300}, "network": {"layers": 1, "units": 16},
}
BODIES: dict[str, dict[str, Any]] = {
    "/plan": {"environment": "simple1", "start": [5, 5], "goal": [95, 95], "options": {"timeout_ms": 500}},
    "/plan/batch": {"environment": "simple1", "queries": [{"start": [5, 5], "goal": [95, 95]}]},
    "/environments": SPEC,
    "/environments/{name}/jobs": {"kind": "benchmark", "queries": 2},
}
ROUTES: list[tuple[str, str]] = [
    ("GET", "/health"), ("HEAD", "/health"), ("GET", "/ready"), ("GET", "/environments"),
    ("POST", "/environments"), ("GET", "/environments/{name}"), ("DELETE", "/environments/{name}"),
    ("GET", "/environments/{name}/render.png"), ("POST", "/environments/{name}/jobs"), ("GET", "/jobs"),
    ("GET", "/jobs/{id}"), ("POST", "/jobs/{id}/cancel"), ("DELETE", "/jobs/{id}"), ("POST", "/plan"),
    ("POST", "/plan/batch"), ("GET", "/openapi.json"), ("PUT", "/plan"), ("PATCH", "/environments"),
]
ODD_NAMES = ["simple1", "arm4", "panda_shelf", "", "x" * 300, "../../etc/passwd", "%2e%2e%2f", "名前", "a b",
             "UPPER", "-lead", "fuzzed", "0" * 64, "null", "%00"]
ODD_VALUES: list[Any] = [None, True, -1, 0, 1e308, -1e308, 1e-308, 2**63, "NaN", "Infinity", "", "x" * 5000, [],
                         {}, [[[[[[[[[[1]]]]]]]]]], {"a": {"b": {"c": {}}}}, [1.0] * 70, "\ud800", 3.5]


@dataclass
class Request:
    method: str
    path: str
    params: dict[str, str]
    content: bytes | None
    headers: dict[str, str]


def _mutate(value: Any, rng: random.Random, depth: int = 0) -> Any:
    """A copy of `value` with one thing wrong somewhere (or a few, deeper down)."""
    if isinstance(value, dict) and value and rng.random() < 0.8:
        out = copy.deepcopy(value)
        key = rng.choice(list(out))
        roll = rng.random()
        if roll < 0.25:
            del out[key]
        elif roll < 0.35:
            out[f"unknown_{rng.randrange(100)}"] = rng.choice(ODD_VALUES)
        elif roll < 0.7 and depth < 4:
            out[key] = _mutate(out[key], rng, depth + 1)
        else:
            out[key] = rng.choice(ODD_VALUES)
        return out
    if isinstance(value, list) and value and rng.random() < 0.7:
        out_list = copy.deepcopy(value)
        i = rng.randrange(len(out_list))
        roll = rng.random()
        if roll < 0.3:
            out_list.pop(i)
        elif roll < 0.6 and depth < 4:
            out_list[i] = _mutate(out_list[i], rng, depth + 1)
        elif roll < 0.8:
            out_list = out_list * rng.choice([2, 50])
        else:
            out_list[i] = rng.choice(ODD_VALUES)
        return out_list
    return rng.choice(ODD_VALUES)


def requests(n: int, seed: int = 0) -> list[Request]:
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        method, template = rng.choice(ROUTES)
        path = template.replace("{name}", rng.choice(ODD_NAMES)).replace(
            "{id}", rng.choice(["abc", "x" * 200, "00000000-0000-0000-0000-000000000000", "..", "%00"]))
        params: dict[str, str] = {}
        if rng.random() < 0.4:
            params[rng.choice(["start", "goal", "planner", "limit", "before", "junk"])] = str(rng.choice(
                ["5,5", "95,95", "1e308,1", "a,b", "-1", "0", "1" * 400, "astar", "rrtstar", "nan,nan", "", "1,2,3"]))
        headers = {"content-type": "application/json"}
        content: bytes | None = None
        base = BODIES.get(template)
        if method in ("POST", "PUT", "PATCH"):
            roll = rng.random()
            if base is None or roll < 0.15:
                content = bytes(rng.randrange(256) for _ in range(rng.choice([0, 1, 64, 4096])))
            elif roll < 0.25:
                content = b'{"environment": "simple1", "start": [1, 2'  # cut short
            elif roll < 0.3:
                headers["content-type"] = rng.choice(["text/plain", "application/xml", "multipart/form-data"])
                content = json.dumps(base).encode()
            else:
                body = _mutate(base, rng)
                content = json.dumps(body, allow_nan=True).encode(errors="surrogatepass")
        if rng.random() < 0.05:
            headers["accept"] = rng.choice(["image/png", "text/html", "*/*", "application/xml"])
        out.append(Request(method, path, params, content, headers))
    return out


def run(send: Callable[[Request], tuple[int, float]], n: int, seed: int = 0) -> dict[str, Any]:
    """Send `n` fuzzed requests through `send` (returns status and seconds); what came back."""
    statuses: dict[str, int] = {}
    bad: list[dict[str, Any]] = []
    slowest = 0.0
    for r in requests(n, seed):
        status, seconds = send(r)
        statuses[str(status)] = statuses.get(str(status), 0) + 1
        slowest = max(slowest, seconds)
        if status >= 500 or seconds > SLOW_S:
            bad.append({"method": r.method, "path": r.path, "params": r.params, "status": status,
                        "seconds": round(seconds, 3), "body": (r.content or b"")[:300].decode(errors="replace")})
    return {"requests": n, "statuses": statuses, "failures": bad, "slowest_s": slowest}


def main() -> int:
    import httpx
    import psutil

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--requests", type=int, default=2000)
    args = parser.parse_args()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = int(s.getsockname()[1])
    data = tempfile.mkdtemp(prefix="oraclenet-fuzz-")
    env = {**os.environ, "ORACLENET_MODELS_DIR": str(ROOT / "models"), "ORACLENET_DATA_DIR": data}
    env.setdefault("REDIS_URL", "redis://127.0.0.1:6379/14")
    server = subprocess.Popen([sys.executable, "-m", "uvicorn", "service.app:create_app", "--factory", "--port",
                               str(port), "--log-level", "warning"], env=env, cwd=ROOT)
    base = f"http://127.0.0.1:{port}"
    try:
        for _ in range(300):
            try:
                if httpx.get(f"{base}/health").status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.1)
        with httpx.Client(base_url=base, timeout=30) as http:

            def send(r: Request) -> tuple[int, float]:
                t0 = time.perf_counter()
                try:
                    answer = http.request(r.method, r.path, params=r.params, content=r.content, headers=r.headers)
                    return answer.status_code, time.perf_counter() - t0
                except httpx.HTTPError:
                    return 599, time.perf_counter() - t0  # a dropped connection counts as a failure

            result = run(send, args.requests)
        result["api_rss_mb"] = psutil.Process(server.pid).memory_info().rss / 2**20
    finally:
        server.terminate()
        server.wait(30)
    result["command"] = "python benchmarks/fuzz.py " + " ".join(sys.argv[1:])
    out = Path(__file__).resolve().parent
    (out / "fuzz.json").write_text(json.dumps(result, indent=2) + "\n")
    (out / "fuzz.md").write_text(
        "# Malformed requests\n\n"
        f"`{result['command']}`: {result['requests']} requests over every route against a live API.\n\n"
        f"- statuses: {', '.join(f'{k}: {v}' for k, v in sorted(result['statuses'].items()))}\n"
        f"- 5xx or slower than {SLOW_S:g} s: {len(result['failures'])} (target 0)\n"
        f"- slowest answer: {result['slowest_s']:.2f} s\n"
        f"- API resident memory after: {result['api_rss_mb']:.0f} MB (target ≤ 600 MB)\n"
    )
    print(json.dumps({k: v for k, v in result.items() if k != "failures"}, indent=2), result["failures"][:5])
    return 0 if not result["failures"] else 1


if __name__ == "__main__":
    sys.exit(main())
