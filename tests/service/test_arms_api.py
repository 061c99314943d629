"""The arms through the HTTP API with their shipped models: joint-space plans, bad queries, drawings."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from oraclenet.builtins import builtin_spec
from oraclenet.planners import PlanOptions, PlanResult
from oraclenet.robots import collision_checker
from service.app import create_app
from tests.service.support import ROOT, IsolatedSettings
from tests.support import random_free_points

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
ARMS = ["arm3", "arm4", "arm6", "panda_shelf"]


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    root = tmp_path_factory.mktemp("arms")
    # The shipped models, read only: nothing here enqueues a job.
    settings = IsolatedSettings(data_dir=root / "data", models_dir=ROOT / "models", plan_threads=1)
    with TestClient(create_app(settings)) as c:
        yield c


def _query(name: str, seed: int = 0) -> tuple[list[float], list[float]]:
    """A free start and goal that no single straight motion joins."""
    checker, rng = collision_checker(builtin_spec(name)), np.random.default_rng(seed)
    while True:
        s, g = random_free_points(checker, 2, rng)
        if not checker.segment_is_free(s, g):
            return s.tolist(), g.tolist()


def _plan(client: TestClient, env: str, start: Any, goal: Any, **kw: Any) -> Any:
    return client.post("/plan", json={"environment": env, "start": start, "goal": goal}, **kw)


def _error(r: Any) -> dict[str, Any]:
    detail: dict[str, Any] = r.json()["error"]
    return detail


@pytest.mark.parametrize("name", ARMS)
def test_an_arm_plans_in_joint_space(client: TestClient, name: str) -> None:
    summary = next(e for e in client.get("/environments").json()["environments"] if e["name"] == name)
    assert summary["trained"] and summary["dof"] == builtin_spec(name).dof
    start, goal = _query(name)
    # Seeded: the 7-DOF arm's network needs the fallback on a few percent of hard queries (Table II), and
    # an unseeded repair walk would make this test fail on those draws, not when the network breaks.
    r = client.post("/plan", json={"environment": name, "start": start, "goal": goal, "options": {"seed": 0}})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["success"] and len(body["path"][0]) == len(start)
    # The network's own rollout planned it: not a straight line, not the fallback.
    assert body["planner"] == "oraclenet" and body["stats"]["steps"] > 0 and not body["stats"]["fallback"]
    assert body["path"][0] == pytest.approx(start) and body["path"][-1] == pytest.approx(goal)
    assert collision_checker(builtin_spec(name)).path_is_free(np.array(body["path"]))


@pytest.mark.parametrize("name", ARMS)
def test_bad_joint_queries_are_refused_with_their_code(client: TestClient, name: str) -> None:
    spec = builtin_spec(name)
    start, goal = _query(name, 1)
    r = _plan(client, name, start[:-1], goal)
    assert r.status_code == 422 and _error(r)["code"] == "START_STATE_INVALID"
    assert f"this c-space has {spec.dof}" in _error(r)["message"]
    beyond = list(goal)
    beyond[1] = spec.bounds[1][1] + 0.1  # past the second joint's upper limit
    r = _plan(client, name, start, beyond)
    assert r.status_code == 422 and _error(r)["code"] == "GOAL_STATE_INVALID"
    assert "axis 1" in _error(r)["message"] and "limits" in _error(r)["message"]
    checker = collision_checker(spec)
    rng = np.random.default_rng(2)
    blocked = next(q for q in checker.space.sample(rng, 500) if not checker.is_valid(q))
    r = _plan(client, name, blocked.tolist(), goal)
    assert r.status_code == 422 and _error(r)["code"] == "START_STATE_IN_COLLISION"


@pytest.mark.parametrize("name", ["arm3", "panda_shelf"])
def test_an_arm_plan_draws_as_png(client: TestClient, name: str) -> None:
    start, goal = _query(name, 3)
    r = _plan(client, name, start, goal, headers={"Accept": "image/png"})
    assert r.status_code == 200 and r.headers["content-type"] == "image/png" and r.content.startswith(PNG_MAGIC)
    r = client.get(f"/environments/{name}/render.png")
    assert r.status_code == 200 and r.content.startswith(PNG_MAGIC)


def test_an_operator_submits_a_urdf_arm_inline(make_settings: Any) -> None:
    raw = builtin_spec("panda_shelf").model_dump(mode="json")  # the URDF travels inline, as robot.urdf
    raw["name"] = "my-arm"
    with TestClient(create_app(make_settings())) as c:
        r = c.post("/environments", json=raw)
        assert r.status_code == 201, r.text  # an OMPL oracle is not held to the grid-size cap
        assert c.get("/environments/my-arm").json()["spec"]["robot"]["kind"] == "urdf"
        start, goal = _query("panda_shelf", 5)
        r = c.post("/plan", json={"environment": "my-arm", "start": start, "goal": goal, "planner": "rrtconnect"})
        assert r.status_code == 200 and r.json()["success"], r.text
        r = c.post("/plan", json={"environment": "my-arm", "start": start, "goal": goal})
        assert r.status_code == 409 and _error(r)["code"] == "MODEL_NOT_TRAINED"
        assert "`rrtconnect`" in _error(r)["message"]  # the planner it can use meanwhile: no job builds A*'s grid
        # A* never serves an OMPL oracle's environment, whatever jobs run: not "wait for a grid" (409)
        for route in ("/plan", "/plan/batch"):
            query = {"start": start, "goal": goal}
            asked = {"queries": [query]} if "batch" in route else query
            body = {"environment": "my-arm", "planner": "astar", **asked}
            r = c.post(route, json=body)
            assert r.status_code == 422 and _error(r)["code"] == "PLANNER_UNAVAILABLE"
            assert _error(r)["field"] == "planner"
        # what concerns every query of a batch fails the batch itself, as the contract says
        r = c.post("/plan/batch", json={"environment": "my-arm", "queries": [{"start": start, "goal": goal}]})
        assert r.status_code == 409 and _error(r)["code"] == "MODEL_NOT_TRAINED"
        bad = {**raw, "name": "bad-arm", "robot": {**raw["robot"], "tip_link": "no_such_link"}}
        r = c.post("/environments", json=bad)
        assert r.status_code == 422 and "no_such_link" in _error(r)["message"]
        r = c.post("/environments", json={**raw, "name": "file-arm", "robot": {"kind": "urdf", "file": "/etc/passwd"}})
        assert r.status_code == 422 and "file" in _error(r)["message"]  # nothing is read from disk


def _first_query_whose_plan(
    name: str, stream: int, options: PlanOptions, wanted: Callable[[PlanResult], bool]
) -> tuple[np.ndarray, np.ndarray, int, PlanResult]:
    """The first of 200 random queries of `name` that one straight motion does not solve and whose core
    plan (query i seeded with i, `options` otherwise) is `wanted`: its start, goal, seed and plan."""
    from dataclasses import replace

    from oraclenet.cli import load_environment

    env = load_environment(name, str(ROOT / "models"))
    rng = np.random.default_rng(stream)
    for seed in range(200):
        start, goal = random_free_points(env.checker, 2, rng)
        if env.checker.segment_is_free(start, goal):
            continue
        plan = env.planner("oraclenet").plan(start, goal, replace(options, seed=seed))
        if wanted(plan):
            return start, goal, seed, plan
    pytest.fail(f"no {name} query of 200 was planned as wanted")


def test_a_client_may_ask_for_other_routes(client: TestClient) -> None:
    # simple1 takes none unasked (its paths meet the length targets without them): a query whose
    # bidirectional path goes the long way round, asked for other routes, comes back shorter, from a
    # one-way rollout, and says so; unasked, it is the bidirectional one.
    assert not builtin_spec("simple1").planner.other_routes
    start, goal, seed, core = _first_query_whose_plan(
        "simple1", 2, PlanOptions(other_routes=True), lambda plan: plan.stats.route in ("from_start", "from_goal"))
    body = {"environment": "simple1", "start": start.tolist(), "goal": goal.tolist()}
    plain = client.post("/plan", json={**body, "options": {"seed": seed}}).json()
    other = client.post("/plan", json={**body, "options": {"seed": seed, "other_routes": True}}).json()
    assert (plain["stats"]["rollouts"], plain["stats"]["route"]) == (1, "bidirectional")
    assert (other["stats"]["rollouts"], other["stats"]["route"]) == (3, core.stats.route)
    assert other["length"] == pytest.approx(core.length) and other["length"] < plain["length"]


@pytest.mark.parametrize("name", ["difficult3", "arm3"])
def test_an_environment_takes_other_routes_unasked_and_a_request_may_refuse_them(client: TestClient,
                                                                                name: str) -> None:
    # difficult3's and arm3's specs turn them on (planner.other_routes): a request that says nothing
    # gets them, one that says false gets the bidirectional path alone.
    assert builtin_spec(name).planner.other_routes
    start, goal, seed, _ = _first_query_whose_plan(name, 4, PlanOptions(), lambda plan: plan.stats.rollouts == 3)
    body = {"environment": name, "start": start.tolist(), "goal": goal.tolist()}
    unasked = client.post("/plan", json={**body, "options": {"seed": seed}}).json()
    refused = client.post("/plan", json={**body, "options": {"seed": seed, "other_routes": False}}).json()
    assert unasked["stats"]["rollouts"] == 3
    assert (refused["stats"]["rollouts"], refused["stats"]["route"]) == (1, "bidirectional")
    assert unasked["length"] <= refused["length"]


def test_a_plan_its_deadline_ends_is_timed_out_however_early_it_stopped(client: TestClient) -> None:
    # The service read the elapsed time against 95% of the deadline, so a rollout that gave up at its
    # 1 ms deadline with a few µs to spare came back 422 PLANNING_FAILED, at random. The planner says
    # whether its deadline ended it.
    start = [0.07851998808859624, 2.149574373579954, 1.5331370730445544, 1.9676658048486848]
    goal = [6.283185307179586, -1.5472017422404916, -0.11332951689224613, -0.9882398013278815]
    body = {"environment": "arm4", "start": start, "goal": goal}
    codes = set()
    for seed in range(12):
        r = client.post("/plan", json={**body, "options": {"seed": seed, "timeout_ms": 1}})
        codes.add(r.status_code if r.status_code == 200 else (r.status_code, _error(r)["code"]))
    assert codes <= {200, (504, "TIMED_OUT")}, codes
    # with time to spare, a rollout that cannot connect in one step is a failure, not a timeout
    r = client.post("/plan", json={**body, "options": {"timeout_ms": 15, "max_steps": 1, "fallback": False}})
    assert r.status_code == 422 and _error(r)["code"] == "PLANNING_FAILED", r.json()
