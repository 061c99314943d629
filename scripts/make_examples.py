"""Make `service/examples.json`: the request and response bodies the OpenAPI document shows, taken from
real calls.

    python scripts/make_examples.py     # then: python scripts/export_openapi.py

Plans come from the shipped models, through the app itself (no Redis needed for them). Jobs are real
too: the README's `corridor` environment gets a small pipeline, run to the end by an in-process rq
worker on the Redis at REDIS_URL (default redis://127.0.0.1:6379/0, on a queue of its own), with each
stage's view taken as the job reaches it. Numbers are rounded so the examples stay short.
"""

from __future__ import annotations

import base64
import json
import os
import sys
import tempfile
import threading
import time
import uuid
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "service" / "examples.json"
sys.path.insert(0, str(ROOT))

# The README's bodies: tests/service/test_contract.py checks they are these.
PLAN_2D = {"environment": "difficult3", "start": [5, 5], "goal": [95, 95]}
PLAN_ARM = {"environment": "arm4", "start": [0.3, 1.2, -0.4, 0.2], "goal": [3.5, -0.6, 0.8, -0.3]}
PLAN_ROUTES = {"environment": "simple1", "start": [48, 94], "goal": [15, 67], "options": {"other_routes": True}}
BATCH = {
    "environment": "difficult3", "queries": [{"start": [5, 5], "goal": [95, 95]}, {"start": [5, 95], "goal": [95, 5]}],
}
PLAN_CORRIDOR = {"environment": "corridor", "start": [5, 35], "goal": [5, 5]}
CORRIDOR = {
    "name": "corridor",
    "bounds": [[0, 40], [0, 40]],
    "obstacles": [{"type": "box", "size": [30, 4, 2], "pose": {"xyz": [15, 20, 0]}}],
    "oracle": {"nodes_per_axis": 40, "paths": 2000},
    "training": {"max_minutes": 2},
}
# A 16 × 12 MovingAI map with one wall ('@'), as `POST /environments` takes it.
WALL_MAP = "type octile\nheight 12\nwidth 16\nmap\n" + "".join(
    ("." * 7 + "@@" + "." * 7 if 2 <= r < 10 else "." * 16) + "\n" for r in range(12)
)
FROM_MAP = {
    "name": "walled",
    "occupancy": {"format": "movingai", "data": base64.b64encode(WALL_MAP.encode()).decode()},
    "training": {"max_minutes": 2},
}
PIPELINE = {"kind": "pipeline"}
BENCHMARK = {"kind": "benchmark", "queries": 200}
# The example pipeline itself runs smaller, so that the script takes seconds.
SMALL = {"kind": "pipeline", "paths": 300}


def rounded(value: Any, digits: int = 4) -> Any:
    if isinstance(value, float):
        return round(value, digits)
    if isinstance(value, dict):
        return {k: rounded(v, digits) for k, v in value.items()}
    if isinstance(value, list):
        return [rounded(v, digits) for v in value]
    return value


def ex(summary: str, value: Any) -> dict[str, Any]:
    return {"summary": summary, "value": rounded(value)}


def main() -> int:
    work = Path(tempfile.mkdtemp(prefix="oraclenet-examples-"))
    queue_name = f"oraclenet-examples-{uuid.uuid4().hex[:8]}"
    os.environ.update(
        ORACLENET_DATA_DIR=str(work / "data"), ORACLENET_MODELS_DIR=str(work / "models"),
        ORACLENET_QUEUE_NAME=queue_name, ORACLENET_JOB_RETRIES="0",
        ORACLENET_REDIS_URL=os.environ.get("REDIS_URL", "redis://127.0.0.1:6379/0"),
    )
    import shutil

    for name in ("difficult3", "arm4", "simple1"):
        shutil.copytree(ROOT / "models" / name, work / "models" / name)

    from fastapi.testclient import TestClient
    from rq import SimpleWorker
    from rq.serializers import JSONSerializer

    from runtime.queue import connect, get_queue
    from runtime.settings import Settings, get_settings
    from service.app import create_app

    get_settings.cache_clear()
    settings = Settings(plan_batch_window_ms=0)
    client = TestClient(create_app(settings))
    out: dict[str, dict[str, Any]] = {}

    def call(method: str, path: str, expect: int, **kw: Any) -> Any:
        r = client.request(method, path, **kw)
        assert r.status_code == expect, (path, r.status_code, r.text)
        return r.json() if r.content else None

    out["health"] = ex("up", call("GET", "/health", 200))
    out["ready"] = ex("ready", call("GET", "/ready", 200))
    unready = TestClient(create_app(Settings(redis_url="redis://127.0.0.1:1/0")))
    r = unready.get("/ready")
    assert r.status_code == 503, r.text
    out["not_ready"] = ex("Redis does not answer", r.json())
    plan_options = {"options": {"seed": 0}}
    out["plan_2d_request"] = ex("a point robot on the paper's difficult3 map", PLAN_2D)
    out["plan_2d_response"] = ex("its plan", call("POST", "/plan", 200, json={**PLAN_2D, **plan_options}))
    out["plan_arm_request"] = ex("the planar 4-link arm, in joint space (radians)", PLAN_ARM)
    out["plan_arm_response"] = ex("its plan", call("POST", "/plan", 200, json={**PLAN_ARM, **plan_options}))
    out["plan_routes_request"] = ex("simple1, which takes no other routes unasked, asked for them", PLAN_ROUTES)
    out["plan_routes_response"] = ex("its plan, from the one-way rollout from the goal: shorter", call(
        "POST", "/plan", 200, json={**PLAN_ROUTES, "options": {"other_routes": True, "seed": 0}}))
    out["plan_batch_request"] = ex("two queries on difficult3", BATCH)
    out["plan_batch_response"] = ex("each query's plan, in order", call("POST", "/plan/batch", 200, json=BATCH))
    out["environment_spec_2d"] = ex("a 40 × 40 map with one wall", CORRIDOR)
    out["environment_created"] = ex("the environment as stored", call("POST", "/environments", 201, json=CORRIDOR))
    out["environment_from_map"] = ex("a MovingAI map (base64): its walls become boxes", FROM_MAP)
    call("POST", "/environments", 201, json=FROM_MAP)
    call("DELETE", "/environments/walled", 204)
    detail = call("GET", "/environments/arm4", 200)
    out["environment_detail"] = ex("a built-in environment, with its model versions", detail)
    listed = call("GET", "/environments", 200)
    listed["environments"] = [e for e in listed["environments"] if e["name"] in ("difficult3", "arm4", "corridor")]
    out["environment_list"] = ex("three of the environments", listed)
    out["job_request_pipeline"] = ex("dataset, training and aggregation rounds", PIPELINE)
    out["job_request_benchmark"] = ex("Table I's columns over 200 queries", BENCHMARK)

    connection = connect(settings.redis_url or "")
    queue = get_queue(connection, get_settings())

    # A pipeline: seen queued, its train job deferred, then each job started and finished.
    last = call("POST", "/environments/corridor/jobs", 202, json=SMALL)
    chain = [last]
    while chain[-1]["depends_on"]:
        chain.append(call("GET", f"/jobs/{chain[-1]['depends_on'][0]}", 200))
    train = next(j for j in chain if j["kind"] == "train")
    out["job_deferred"] = ex("a pipeline's answer: its last job, waiting for those it depends on", last)
    out["job_queued"] = ex("queued: the pipeline's first job", chain[-1])
    seen: dict[str, Any] = {}
    done = threading.Event()

    def watch() -> None:  # the train job's view while it runs, about half-way
        while not done.is_set():
            view = client.get(f"/jobs/{train['id']}").json()
            if view["status"] == "started" and view.get("loss") is not None and (
                "started" not in seen or seen["started"]["progress"] < 0.5
            ):
                seen["started"] = view
            time.sleep(0.05)

    watcher = threading.Thread(target=watch)
    watcher.start()
    SimpleWorker([queue], connection=connection, serializer=JSONSerializer).work(burst=True)
    done.set()
    watcher.join()
    if "started" in seen:
        out["job_started"] = ex("training: stage, epoch, loss and ETA", seen["started"])
    out["job_finished"] = ex("finished, with its result", call("GET", f"/jobs/{train['id']}", 200))
    final = call("GET", f"/jobs/{last['id']}", 200)
    assert final["status"] == "finished", final
    out["plan_user_request"] = ex("on a user environment, once its pipeline has trained it", PLAN_CORRIDOR)
    out["plan_user_response"] = ex("its plan", call("POST", "/plan", 200, json={**PLAN_CORRIDOR, **plan_options}))
    waiting = call("POST", "/environments/corridor/jobs", 202, json={"kind": "benchmark", "queries": 20})
    out["job_canceled"] = ex("canceled before it ran", call("POST", f"/jobs/{waiting['id']}/cancel", 200))
    # A benchmark whose model files went missing before it ran fails, with its cause.
    failing = call("POST", "/environments/corridor/jobs", 202, json={"kind": "benchmark", "queries": 20})
    for model in (work / "models" / "corridor").glob("*.pt"):
        model.unlink()
    SimpleWorker([queue], connection=connection, serializer=JSONSerializer).work(burst=True)
    out["job_failed"] = ex("failed, with its cause", call("GET", f"/jobs/{failing['id']}", 200))
    listed_jobs = call("GET", "/jobs", 200, params={"limit": 2})
    out["job_list"] = ex("the newest two jobs", listed_jobs)
    queue.empty()  # type: ignore[no-untyped-call]
    connection.delete(queue.key)
    OUT.write_text(json.dumps(out, indent=1, ensure_ascii=False) + "\n")
    shutil.rmtree(work, ignore_errors=True)
    print(f"wrote {OUT.relative_to(ROOT)}: {', '.join(out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
