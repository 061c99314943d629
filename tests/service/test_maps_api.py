"""`POST /environments` with an occupancy map: a MovingAI grid or a ROS image in base64 becomes a
point-robot environment whose walls are boxes; a bad file is a 422 that says why."""

from __future__ import annotations

import base64
import io
from pathlib import Path

import numpy as np
from fastapi.testclient import TestClient
from PIL import Image

from tests.service.support import error

WALL = "type octile\nheight 12\nwidth 16\nmap\n" + "".join(
    ("." * 7 + "@@" + "." * 7 if 2 <= r < 10 else "." * 16) + "\n" for r in range(12)
)


def _b64(data: bytes) -> str:
    return base64.b64encode(data).decode()


def test_a_movingai_map_becomes_an_environment_with_its_walls_as_boxes(client: TestClient) -> None:
    body = {"name": "walled", "occupancy": {"format": "movingai", "data": _b64(WALL.encode())},
            "oracle": {"paths": 500}}
    r = client.post("/environments", json=body)
    assert r.status_code == 201, r.text
    spec = r.json()["spec"]
    assert spec["bounds"] == [[0.0, 16.0], [0.0, 12.0]]
    assert spec["obstacles"] == [{"type": "box", "size": [2.0, 8.0, 2.0], "pose": {"xyz": [8.0, 6.0, 0.0],
                                                                                   "rpy": [0.0, 0.0, 0.0]}}]
    assert spec["oracle"]["paths"] == 500 and spec["oracle"]["nodes_per_axis"] == 32  # the body's over the defaults
    # Planning on it waits for its grid, which a job builds (never the request):
    plan = client.post("/plan", json={"environment": "walled", "start": [2, 6], "goal": [14, 6], "planner": "astar"})
    assert plan.status_code == 409 and error(plan)["code"] == "GRID_NOT_BUILT"


def test_a_ros_map_uses_the_yamls_resolution_and_origin(client: TestClient) -> None:
    image = np.full((10, 20), 254, dtype=np.uint8)
    image[:, 10] = 0  # a wall down the middle
    out = io.BytesIO()
    Image.fromarray(image, mode="L").save(out, format="PNG")
    body = {"name": "rosmap", "occupancy": {"format": "ros", "data": _b64(out.getvalue()), "resolution": 0.1,
                                            "origin": [-1.0, -0.5, 0.0]}}
    r = client.post("/environments", json=body)
    assert r.status_code == 201, r.text
    spec = r.json()["spec"]
    assert spec["bounds"] == [[-1.0, 1.0], [-0.5, 0.5]]
    assert len(spec["obstacles"]) == 1 and spec["obstacles"][0]["size"][:2] == [0.1, 1.0]


def test_bad_occupancy_data_is_a_422_naming_the_problem(client: TestClient) -> None:
    for data, says in [("%%%", "not base64"), (_b64(b"type octile\nheight 2\n"), "no `map` line"),
                       (_b64(b"type octile\nheight 1\nwidth 2\nmap\n@@\n"), "every cell")]:
        r = client.post("/environments", json={"name": "bad", "occupancy": {"format": "movingai", "data": data}})
        assert r.status_code == 422 and error(r)["code"] == "INVALID_SPEC", r.text
        assert says in error(r)["message"]
    r = client.post("/environments", json={"name": "bad", "occupancy": {"format": "ros", "data": _b64(b"nope")}})
    assert r.status_code == 422 and error(r)["code"] == "INVALID_SPEC" and "cannot be read" in error(r)["message"]
    assert client.get("/environments/bad").status_code == 404  # nothing stored


def test_an_uploaded_map_trains_through_the_pipeline_and_plans(tmp_path: Path) -> None:
    # The same route, the same rq pipeline (grid, shards, merge, train) as any spec, on a live service.
    from tests.workers.test_workers_supervision import _call, _job, _until, _up

    with _up(tmp_path, workers=1) as (base, _):
        body = {"name": "walled", "occupancy": {"format": "movingai", "data": _b64(WALL.encode())},
                "oracle": {"paths": 300}, "training": {"max_minutes": 0.1, "threads": 1}}
        status, created = _call("POST", f"{base}/environments", body)
        assert status == 201, created
        status, job = _call("POST", f"{base}/environments/walled/jobs", {"kind": "pipeline"})
        assert status == 202, job
        _until(lambda: _job(base, job["id"])["status"] in ("finished", "failed"), 240, "the pipeline")
        assert _job(base, job["id"])["status"] == "finished", _job(base, job["id"])
        status, plan = _call("POST", f"{base}/plan", {"environment": "walled", "start": [2, 6], "goal": [14, 6]})
        assert status == 200 and plan["success"] and plan["planner"] == "oraclenet", plan
        assert not plan["stats"]["direct"]  # the wall is in the way: the network planned around it
