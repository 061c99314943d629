"""What a REST client notices of environments and plans: statuses, error codes and fields, headers, bodies, PNGs."""

from __future__ import annotations

import copy
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from fastapi.testclient import TestClient

from oraclenet.builtins import builtin_names, builtin_spec
from oraclenet.learning import checkpoint
from oraclenet.learning.store import ModelStore
from oraclenet.learning.training import TrainingOutcome
from oraclenet.oracle.dataset import dataset_path
from oraclenet.oracle.grid import cached_grid, grid_path
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec
from runtime.settings import Settings
from service.app import create_app
from service.schemas import PlanOut
from tests.service.support import ROOT, error, settings_of
from tests.support import blas_threads, random_free_points

PNG_MAGIC = b"\x89PNG"
# Small enough to build and plan in milliseconds: a 20 x 20 square with one wall.
SMALL: dict[str, Any] = {
    "name": "small",
    "description": "a small user environment",
    "bounds": [[0, 20], [0, 20]],
    "obstacles": [{"type": "box", "size": [2, 14, 2], "pose": {"xyz": [10, 7, 0]}}],
    "oracle": {"nodes_per_axis": 20, "paths": 300},
    "network": {"layers": 1, "units": 16},
    "training": {"epochs": 2},
    "planner": {"max_steps": 60, "fallback_time_s": 0.5, "rrtstar_time_s": 0.1},
}


def small(**overrides: Any) -> dict[str, Any]:
    raw = copy.deepcopy(SMALL)
    raw.update(copy.deepcopy(overrides))
    return raw


@pytest.fixture(scope="module")
def shared_client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    """One app for the read-only planning tests, with the A* grid of simple1 built once (by hand, as a
    dataset job would: requests never build one)."""
    from tests.service.support import IsolatedSettings, build_grids

    root = tmp_path_factory.mktemp("shared")
    settings = IsolatedSettings(data_dir=root / "data", models_dir=root / "models", plan_threads=1)
    build_grids(settings, "simple1")
    with TestClient(create_app(settings)) as c:
        yield c


# --- health ---------------------------------------------------------------------------------------


def test_health(client: TestClient) -> None:
    r = client.get("/health")
    assert r.status_code == 200
    assert r.json()["status"] == "ok" and r.json()["uptime_s"] >= 0


@pytest.mark.parametrize("telemetry", [False, True])
def test_telemetry_only_when_asked(make_settings: Any, monkeypatch: pytest.MonkeyPatch, telemetry: bool) -> None:
    # Off by default because FastAPI's instrumentation looks up the global OTel providers on every
    # request (a measurable share of a plan request's CPU); with ORACLENET_TELEMETRY it must still work.
    from opentelemetry import trace

    lookups = []
    real = trace.get_tracer_provider

    def counted() -> Any:
        lookups.append(1)
        return real()

    monkeypatch.setattr(trace, "get_tracer_provider", counted)
    with TestClient(create_app(make_settings(telemetry=telemetry))) as c:
        lookups.clear()
        assert c.get("/health").status_code == 200
    assert bool(lookups) is telemetry


def test_the_api_caps_its_blas_pool(make_settings: Any) -> None:
    # The API's processes plan side by side on the same cores: each keeps numpy's BLAS to what its
    # settings say (one by default), whatever OpenBLAS would start.
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=2, user_api="blas"):
        create_app(make_settings(blas_threads=1))
        assert blas_threads() == {1}
        create_app(make_settings(blas_threads=2))
        assert blas_threads() == {2}


def test_ready_with_redis(make_settings: Any, redis_url: str) -> None:
    with TestClient(create_app(make_settings(redis_url=redis_url))) as c:
        r = c.get("/ready")
    assert r.status_code == 200
    assert r.json()["ready"] is True and r.json()["redis"]["ok"] is True and r.json()["model_store"]["ok"] is True


def test_ready_without_redis(client: TestClient) -> None:
    r = client.get("/ready")
    assert r.status_code == 503  # a load balancer sees "not ready" without reading the body
    assert r.json()["ready"] is False and r.json()["redis"]["ok"] is False


# --- environments ----------------------------------------------------------------------------------


def test_list_has_the_builtins_untrained(client: TestClient) -> None:
    r = client.get("/environments")
    assert r.status_code == 200
    envs = {e["name"]: e for e in r.json()["environments"]}
    assert sorted(envs) == builtin_names()
    for e in envs.values():
        assert e["builtin"] is True and e["trained"] is False and e["active_version"] is None
    points = [e for e in envs.values() if e["robot"] == "point"]
    assert len(points) == 8 and all(e["dof"] == 2 for e in points)  # the paper's 2D maps


def test_create_get_list_and_conflicts(client: TestClient) -> None:
    r = client.post("/environments", json=SMALL)
    assert r.status_code == 201, r.text
    assert r.headers["location"] == "/environments/small"
    created = r.json()
    assert created["name"] == "small" and created["builtin"] is False and created["trained"] is False
    assert created["models"] == []

    listed = {e["name"]: e for e in client.get("/environments").json()["environments"]}
    assert listed["small"]["builtin"] is False and listed["small"]["trained"] is False

    r = client.get(r.headers["location"])
    assert r.status_code == 200
    body = r.json()
    spec = EnvironmentSpec.model_validate(SMALL)
    assert body["spec"] == spec.model_dump(mode="json")
    assert body["spec_hash"] == spec.spec_hash() and body["world_hash"] == spec.world_hash()

    again = client.post("/environments", json=SMALL)
    assert again.status_code == 409 and error(again)["code"] == "ENVIRONMENT_EXISTS"
    builtin = client.post("/environments", json=small(name="simple1"))
    assert builtin.status_code == 409 and error(builtin)["code"] == "ENVIRONMENT_EXISTS"


@pytest.mark.parametrize(
    ("raw", "code", "field"),
    [
        (small(bounds=[[10, 0], [0, 20]]), "VALIDATION_ERROR", "bounds"),
        (small(obstacles=[{"type": "torus", "radius": 1}]), "VALIDATION_ERROR", "obstacles.0"),
        (small(obstacles=[{"type": "mesh", "file": "/etc/passwd"}]), "INVALID_SPEC", "obstacles.0.file"),
        (small(name="../x"), "VALIDATION_ERROR", "name"),
        (small(name="Upper"), "VALIDATION_ERROR", "name"),
    ],
    ids=["bounds-lo-over-hi", "unknown-obstacle-type", "mesh-file-path", "name-traversal", "name-uppercase"],
)
def test_invalid_specs_name_the_field(client: TestClient, raw: dict[str, Any], code: str, field: str) -> None:
    r = client.post("/environments", json=raw)
    assert r.status_code == 422, r.text
    e = error(r)
    assert e["code"] == code and e["field"] is not None and e["field"].startswith(field), e
    assert not (settings_of(client).user_envs_dir / "x.json").exists()
    assert "small" not in {x["name"] for x in client.get("/environments").json()["environments"]}


def test_spec_over_the_caps(make_settings: Any) -> None:
    with TestClient(create_app(make_settings(max_paths=100))) as c:
        r = c.post("/environments", json=small(oracle={"paths": 101}))
        assert r.status_code == 422 and error(r)["code"] == "LIMIT_EXCEEDED" and error(r)["field"] == "oracle.paths"
        r = c.post("/environments", json=small(oracle={"paths": 100}, network={"units": 513}))
        assert r.status_code == 422 and error(r)["code"] == "LIMIT_EXCEEDED" and error(r)["field"] == "network.units"
        assert c.get("/environments/small").status_code == 404


@pytest.mark.parametrize("name", builtin_names())
def test_builtin_specs_are_within_the_default_caps(name: str) -> None:
    # An operator starts from a shipped spec: submitted as a user environment (under another name), it
    # must not be refused by the server's own default caps.
    from service.routes.environments import check_limits

    check_limits(builtin_spec(name), Settings())


def test_delete_user_environment_removes_its_folders(client: TestClient) -> None:
    assert client.post("/environments", json=SMALL).status_code == 201
    settings = settings_of(client)
    models, data = settings.models_dir / "small", dataset_path(settings.data_dir, "small").parent
    for folder in (models, data):
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "something").write_text("x")
    r = client.delete("/environments/small")
    assert r.status_code == 204 and r.content == b""
    assert not models.exists() and not data.exists()
    assert settings.user_envs_dir.exists()  # other users' environments live beside it
    assert client.get("/environments/small").status_code == 404
    assert "small" not in {e["name"] for e in client.get("/environments").json()["environments"]}


def test_delete_builtin_and_unknown(client: TestClient) -> None:
    r = client.delete("/environments/simple1")
    assert r.status_code == 403 and error(r)["code"] == "BUILTIN_ENVIRONMENT"
    r = client.delete("/environments/nope")
    assert r.status_code == 404 and error(r)["code"] == "UNKNOWN_ENVIRONMENT"
    r = client.get("/environments/nope")
    assert r.status_code == 404 and error(r)["code"] == "UNKNOWN_ENVIRONMENT"


def test_method_not_allowed_lists_every_method(client: TestClient) -> None:
    r = client.put("/environments")
    assert r.status_code == 405 and error(r)["code"] == "METHOD_NOT_ALLOWED"
    assert set(r.headers["allow"].split(", ")) == {"GET", "POST"}


def test_unparseable_body_is_a_validation_error(client: TestClient) -> None:
    r = client.post("/plan", content=b"\xff\xfe", headers={"content-type": "application/json"})
    assert r.status_code == 422 and error(r)["code"] == "VALIDATION_ERROR"
    # cut short: where the JSON breaks is a character offset, not a field (it was given as `field: "15"`)
    r = client.post("/plan", content=b'{"environment":', headers={"content-type": "application/json"})
    assert r.status_code == 422 and error(r)["code"] == "VALIDATION_ERROR" and "field" not in error(r)
    assert error(r)["message"].startswith("the body is not JSON") and "character 15" in error(r)["message"]


# --- planning --------------------------------------------------------------------------------------


def plan(client: TestClient, start: Any, goal: Any, env: str = "simple1", planner: str = "astar", **kw: Any) -> Any:
    return client.post("/plan", json={"environment": env, "start": start, "goal": goal, "planner": planner}, **kw)


def test_plan_astar(shared_client: TestClient) -> None:
    r = plan(shared_client, [5, 5], [95, 95])
    assert r.status_code == 200, r.text
    body = r.json()
    assert {"path", "success", "length", "planner", "stats", "timings"} <= set(body)
    assert body["success"] is True and body["planner"] == "astar" and body["length"] > 0
    assert body["path"][0] == pytest.approx([5, 5]) and body["path"][-1] == pytest.approx([95, 95])
    assert body["length"] >= (2 * 90**2) ** 0.5 - 1e-6


@pytest.mark.parametrize(
    ("start", "goal", "code"),
    [
        ([25, 25], [95, 95], "START_STATE_IN_COLLISION"),
        ([5, 5], [75, 75], "GOAL_STATE_IN_COLLISION"),
        ([5, 5, 5], [95, 95], "START_STATE_INVALID"),
        ([5, 5], [95], "GOAL_STATE_INVALID"),
        ([-1, 5], [95, 95], "START_STATE_INVALID"),
        ([5, 5], [95, 101], "GOAL_STATE_INVALID"),
    ],
)
def test_plan_bad_queries(shared_client: TestClient, start: Any, goal: Any, code: str) -> None:
    r = plan(shared_client, start, goal)
    assert r.status_code == 422, r.text
    assert error(r)["code"] == code


def test_plan_unknown_environment(shared_client: TestClient) -> None:
    r = plan(shared_client, [5, 5], [95, 95], env="nope")
    assert r.status_code == 404 and error(r)["code"] == "UNKNOWN_ENVIRONMENT"


def test_plan_oraclenet_without_model(shared_client: TestClient) -> None:
    r = plan(shared_client, [5, 5], [95, 95], planner="oraclenet")
    assert r.status_code == 409 and error(r)["code"] == "MODEL_NOT_TRAINED"


def test_plan_as_png(shared_client: TestClient) -> None:
    r = plan(shared_client, [5, 5], [95, 95], headers={"Accept": "image/png"})
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    assert r.content.startswith(PNG_MAGIC)


@pytest.mark.parametrize(("accept", "answer"), [
    ("image/png;q=0, application/json", "application/json"),  # q=0 refuses the type it names
    ("application/json;q=0.1, image/png", "image/png"),
    ("image/png;q=0.5, application/json;q=0.9", "application/json"),
    ("image/*, application/json;q=0.8", "image/png"),
    ("*/*", "application/json"),
    ("text/html,application/xhtml+xml,*/*;q=0.8", "application/json"),  # a browser's
    ("image/png, application/json", "image/png"),  # a tie: the first listed
    ("application/xml", 406),
    ("image/png;q=0", 406),
])
def test_plan_answers_in_the_type_accept_weighs_highest(shared_client: TestClient, accept: str, answer: Any) -> None:
    # Clients that weigh types (q=) got whichever was listed first, and one that takes neither got JSON.
    r = plan(shared_client, [5, 5], [95, 95], headers={"Accept": accept})
    if answer == 406:
        assert r.status_code == 406 and error(r)["code"] == "NOT_ACCEPTABLE"
    else:
        assert r.status_code == 200 and r.headers["content-type"].split(";")[0] == answer


def test_render(shared_client: TestClient) -> None:
    r = shared_client.get("/environments/simple1/render.png")
    assert r.status_code == 200 and r.headers["content-type"] == "image/png" and r.content.startswith(PNG_MAGIC)
    query = {"start": "5,5", "goal": "95,95", "planner": "astar"}
    r = shared_client.get("/environments/simple1/render.png", params=query)
    assert r.status_code == 200 and r.content.startswith(PNG_MAGIC)
    r = shared_client.get("/environments/simple1/render.png", params={"start": "5,5"})
    assert r.status_code == 422 and error(r)["field"] == "goal"
    r = shared_client.get("/environments/simple1/render.png", params={"start": "a,b", "goal": "95,95"})
    assert r.status_code == 422 and error(r)["code"] == "START_STATE_INVALID"


def _trained_builtin() -> tuple[str, Path] | None:
    models = ROOT / "models"
    for name in builtin_names():
        folder = models / name
        if (folder / "ACTIVE").is_file() and ModelStore(models).active_version(name) is not None:
            return name, folder
    return None


def test_plan_oraclenet_with_a_shipped_model(make_settings: Any) -> None:
    found = _trained_builtin()
    if found is None:
        pytest.skip("no trained built-in model in models/ (no models/<env>/ACTIVE): train one to run this")
    name, folder = found
    settings = make_settings()
    shutil.copytree(folder, settings.models_dir / name)
    checker = collision_checker(builtin_spec(name))
    rng = np.random.default_rng(0)
    with TestClient(create_app(settings)) as c:
        listed = {e["name"]: e for e in c.get("/environments").json()["environments"]}
        assert listed[name]["trained"] is True
        assert c.get(f"/environments/{name}").json()["trained"] is True
        for _ in range(20):  # a free start and goal that RRT-Connect connects
            start, goal = (random_free_points(checker, 2, rng)).tolist()
            if plan(c, start, goal, env=name, planner="rrtconnect").status_code == 200:
                break
        else:
            pytest.fail(f"no connected free start/goal found in {name}")
        r = plan(c, start, goal, env=name, planner="oraclenet")
        assert r.status_code == 200, r.text
        assert r.json()["success"] is True
        # answered as built (`service.responses`): already in the response model's own form
        assert PlanOut.model_validate(r.json()).model_dump(mode="json") == r.json()
        assert r.json()["path"][0] == pytest.approx(start) and r.json()["path"][-1] == pytest.approx(goal)


def test_new_model_version_becomes_active_without_restart(
    make_settings: Any, tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome
) -> None:
    settings = make_settings()
    raw = tiny_spec.model_dump(mode="json")
    store = ModelStore(settings.models_dir)
    with TestClient(create_app(settings)) as c:
        assert c.post("/environments", json=raw).status_code == 201
        first = store.save(tiny_spec.name, checkpoint.to_dict(tiny_spec, tiny_outcome))
        detail = c.get(f"/environments/{tiny_spec.name}").json()
        assert detail["trained"] is True and [m["active"] for m in detail["models"]] == [True]
        # An easy query, without fallback: the answer is the network's own.
        query = {"environment": tiny_spec.name, "start": [1.0, 1.0], "goal": [1.0, 10.0], "planner": "oraclenet",
                 "options": {"fallback": False}}
        r = c.post("/plan", json=query)
        assert r.status_code == 200, r.text
        assert r.json()["planner"] == "oraclenet" and r.json()["path"][-1] == pytest.approx(query["goal"])

        second = store.save(tiny_spec.name, checkpoint.to_dict(tiny_spec, tiny_outcome))
        assert second != first
        detail = c.get(f"/environments/{tiny_spec.name}").json()
        active = [m["version"] for m in detail["models"] if m["active"]]
        assert active == [second] and len(detail["models"]) == 2
        summary = {e["name"]: e for e in c.get("/environments").json()["environments"]}[tiny_spec.name]
        assert summary["active_version"] == second
        r = c.post("/plan", json=query)
        assert r.status_code == 200, r.text
        assert r.json()["planner"] == "oraclenet"
        registry = c.app.state.registry  # type: ignore[attr-defined]
        assert {cached.version for cached in registry._models.values()} == {second}


# --- auth and limits -------------------------------------------------------------------------------


def test_api_key(make_settings: Any) -> None:
    with TestClient(create_app(make_settings(api_key="k"))) as c:
        r = c.post("/environments", json=SMALL)
        assert r.status_code == 401 and error(r)["code"] == "UNAUTHORIZED"
        assert r.headers["www-authenticate"] == "Bearer"
        r = c.post("/environments", json=SMALL, headers={"Authorization": "Bearer wrong"})
        assert r.status_code == 401
        r = c.post("/environments", json=SMALL, headers={"Authorization": "Bearer k"})
        assert r.status_code == 201, r.text
        assert c.get("/environments").status_code == 200
        assert c.get("/environments/small").status_code == 200
        assert c.delete("/environments/small").status_code == 401
        assert c.delete("/environments/small", headers={"Authorization": "Bearer k"}).status_code == 204


def test_body_limit(make_settings: Any) -> None:
    with TestClient(create_app(make_settings(max_body_bytes=1_000))) as c:
        big = small(description="x" * 1_500)
        r = c.post("/environments", json=big)
        assert r.status_code == 413 and error(r)["code"] == "PAYLOAD_TOO_LARGE"

        def chunks() -> Iterator[bytes]:  # no Content-Length: the limit counts what arrives
            yield b'{"environment": "simple1", "start": [5, 5], "goal": [95, 95], '
            yield b'"planner": "astar", "pad": "' + b"x" * 2_000 + b'"}'

        r = c.post("/plan", content=chunks(), headers={"content-type": "application/json"})
        assert r.status_code == 413 and error(r)["code"] == "PAYLOAD_TOO_LARGE"
        assert c.post("/environments", json=SMALL).status_code == 201


# --- planning failures -----------------------------------------------------------------------------

# A closed square room: its inside is free, but no motion reaches it from outside.
ROOM = {
    **SMALL,
    "name": "room",
    "obstacles": [
        {"type": "box", "size": [8, 1, 2], "pose": {"xyz": [14, 10.5, 0]}},
        {"type": "box", "size": [8, 1, 2], "pose": {"xyz": [14, 17.5, 0]}},
        {"type": "box", "size": [1, 8, 2], "pose": {"xyz": [10.5, 14, 0]}},
        {"type": "box", "size": [1, 8, 2], "pose": {"xyz": [17.5, 14, 0]}},
    ],
}


def test_an_unreachable_goal_is_planning_failed_and_a_spent_budget_is_timed_out(client: TestClient) -> None:
    assert client.post("/environments", json=ROOM).status_code == 201
    query = {"environment": "room", "start": [3, 3], "goal": [14, 14]}
    r = client.post("/plan", json={**query, "planner": "astar"})
    # A request never builds a grid: a dataset job does (here, by hand).
    assert r.status_code == 409 and error(r)["code"] == "GRID_NOT_BUILT"
    cached_grid(parse_spec(ROOM), grid_path(client.app.state.settings.data_dir, "room"))  # type: ignore[attr-defined]
    r = client.post("/plan", json={**query, "planner": "astar"})
    assert r.status_code == 422 and error(r)["code"] == "PLANNING_FAILED"
    r = client.post("/plan", json={**query, "planner": "rrtconnect", "options": {"timeout_ms": 100}})
    assert r.status_code == 504 and error(r)["code"] == "TIMED_OUT"
    assert "100 ms" in error(r)["message"]


def test_names_of_the_data_layout_are_ordinary_environment_names(client: TestClient) -> None:
    for name in ("environments", "datasets", "redis"):
        assert client.post("/environments", json={**SMALL, "name": name}).status_code == 201
    assert client.delete("/environments/environments").status_code == 204
    names = {e["name"] for e in client.get("/environments").json()["environments"]}
    assert {"datasets", "redis"} <= names and "environments" not in names


def test_an_arm_environment_draws_its_workspace(client: TestClient) -> None:
    arm = yaml.safe_load((Path(__file__).parents[1] / "data" / "arm3.yaml").read_text())
    arm["name"] = "myarm"
    assert client.post("/environments", json=arm).status_code == 201
    r = client.get("/environments/myarm/render.png")
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    assert r.content.startswith(b"\x89PNG")


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"bounds": [[0, 1e308], [0, 100]]}, "bounds"),
        ({"bounds": [[0, 1e-300], [0, 100]]}, "bounds"),
        ({"obstacles": [{"type": "box", "size": [1e308, 1e308, 1e308]}]}, "obstacles"),
        ({"obstacles": [{"type": "box", "size": [1, 1, 1], "pose": {"xyz": [1e308, 0, 0]}}]}, "obstacles"),
        ({"robot": {"kind": "point", "radius": 1e308}}, "robot"),
        ({"obstacles": [{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "faces": [[0, 1, 2]]}]},
         "obstacles"),
        ({"obstacles": [{"type": "box", "size": [500, 500, 2], "pose": {"xyz": [50, 50, 0]}}]}, "obstacles"),
        ({"training": {"threads": 256}}, "training.threads"),
        ({"training": {"patience": 10**12}}, "training.patience"),
        ({"planner": {"rrtstar_time_s": 600}}, "planner.rrtstar_time_s"),
        ({"oracle": {"kind": "ompl", "paths": 50_000, "ompl_time_s": 60}}, "oracle.paths × oracle.ompl_time_s"),
    ],
)
def test_specs_that_ask_for_the_impossible_are_refused_before_any_work(
    client: TestClient, change: dict[str, Any], field: str
) -> None:
    raw = {**copy.deepcopy(SMALL), "name": "hostile", **change}
    r = client.post("/environments", json=raw)
    assert r.status_code == 422, r.text
    assert error(r)["code"] in ("INVALID_SPEC", "LIMIT_EXCEEDED", "VALIDATION_ERROR")
    assert field.split(".")[0] in (error(r).get("field") or "") + error(r)["message"]
