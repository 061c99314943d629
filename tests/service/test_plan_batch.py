"""`POST /plan/batch`: many queries in one request, each answered with its own plan or its own error."""

from __future__ import annotations

import shutil
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from oraclenet.builtins import builtin_spec
from oraclenet.imitation import nontrivial_queries
from oraclenet.robots import collision_checker
from service.app import create_app
from service.planning import run_plan_many
from service.schemas import PlanBatchOut
from tests.service.support import ROOT, error

ENV = "difficult3"


@pytest.fixture
def batch_client(make_settings: Any) -> Iterator[TestClient]:
    settings = make_settings(max_batch_queries=12)
    shutil.copytree(ROOT / "models" / ENV, settings.models_dir / ENV)
    with TestClient(create_app(settings)) as c:
        yield c


def _queries(n: int) -> list[tuple[list[float], list[float]]]:
    checker = collision_checker(builtin_spec(ENV))
    return [(s.tolist(), g.tolist()) for s, g in nontrivial_queries(checker, n, np.random.default_rng(11))]


def test_each_query_gets_its_own_answer_in_order(batch_client: TestClient) -> None:
    good = _queries(6)
    queries: list[dict[str, Any]] = [{"start": s, "goal": g, "seed": i} for i, (s, g) in enumerate(good)]
    queries.insert(2, {"start": [1.0], "goal": good[0][1]})  # the wrong number of values
    queries.insert(4, {"start": good[1][0], "goal": [1e6, 1e6]})  # outside the bounds
    r = batch_client.post("/plan/batch", json={"environment": ENV, "queries": queries})
    assert r.status_code == 200, r.text
    body = r.json()
    # answered as built, not through the response model: it must already be that model's own form
    assert PlanBatchOut.model_validate(body).model_dump(mode="json") == body
    results = body["results"]
    assert len(results) == len(queries)
    assert results[2] == {"ok": False, "plan": None, "error": results[2]["error"], "status": 422}
    assert results[2]["error"]["code"] == "START_STATE_INVALID"
    assert results[4]["error"]["code"] == "GOAL_STATE_INVALID" and results[4]["status"] == 422
    planned = [r for i, r in enumerate(results) if i not in (2, 4)]
    assert body["succeeded"] == len(planned) == 6
    for (s, g), item in zip(good, planned):
        assert item["ok"] and item["status"] == 200
        path = item["plan"]["path"]
        assert path[0] == pytest.approx(s) and path[-1] == pytest.approx(g)
        assert item["plan"]["stats"]["direct"] is False  # these queries need the network


def test_a_query_plans_the_same_alone_as_in_a_batch(batch_client: TestClient) -> None:
    # Each query repairs from its own seeded generator: its batch-mates do not change its plan.
    good = _queries(5)
    options = {"rewire": False}  # its shortcuts stop at a time budget, which a loaded machine can cut short
    batch = batch_client.post("/plan/batch", json={
        "environment": ENV, "options": options,
        "queries": [{"start": s, "goal": g, "seed": 40 + i} for i, (s, g) in enumerate(good)],
    }).json()["results"]
    for i, ((s, g), item) in enumerate(zip(good, batch)):
        alone = batch_client.post("/plan", json={"environment": ENV, "start": s, "goal": g,
                                                 "options": {**options, "seed": 40 + i}}).json()
        assert item["plan"]["stats"]["steps"] == alone["stats"]["steps"]
        assert item["plan"]["stats"]["repairs"] == alone["stats"]["repairs"]
        assert np.allclose(item["plan"]["path"], alone["path"]) or item["plan"]["stats"]["fallback"]


def test_too_many_queries_are_refused_before_any_planning(batch_client: TestClient) -> None:
    s, g = _queries(1)[0]
    r = batch_client.post("/plan/batch", json={"environment": ENV, "queries": [{"start": s, "goal": g}] * 13})
    assert r.status_code == 422 and error(r)["code"] == "LIMIT_EXCEEDED" and error(r)["field"] == "queries"


def test_unknown_environment_and_other_planners(batch_client: TestClient) -> None:
    s, g = _queries(1)[0]
    r = batch_client.post("/plan/batch", json={"environment": "nowhere", "queries": [{"start": s, "goal": g}]})
    assert r.status_code == 404 and error(r)["code"] == "UNKNOWN_ENVIRONMENT"
    r = batch_client.post("/plan/batch", json={"environment": ENV, "planner": "rrtconnect",
                                               "queries": [{"start": s, "goal": g, "seed": 1}]})
    assert r.status_code == 200 and r.json()["results"][0]["plan"]["planner"] == "rrtconnect"


def test_concurrent_plans_are_micro_batched_and_answered_as_alone(make_settings: Any) -> None:
    # One planning thread and a wide window: requests that arrive while it is busy share one plan_many.
    settings = make_settings(plan_threads=1, plan_batch_window_ms=20)
    shutil.copytree(ROOT / "models" / ENV, settings.models_dir / ENV)
    queries = _queries(16)
    # Without rewiring: its shortcuts stop at a time budget, which a loaded machine can cut short.
    bodies = [{"environment": ENV, "start": s, "goal": g, "options": {"seed": i, "fallback": False, "rewire": False}}
              for i, (s, g) in enumerate(queries)]
    bodies.append({"environment": ENV, "start": [-1e6, 0.0], "goal": queries[0][1]})
    with TestClient(create_app(settings)) as c:
        with ThreadPoolExecutor(len(bodies)) as pool:
            answers = list(pool.map(lambda b: c.post("/plan", json=b), bodies))
        batcher = c.app.state.batcher  # type: ignore[attr-defined]
        assert batcher.batched_requests == len(bodies)
        assert batcher.batches < len(bodies)  # some requests shared a batch
        assert answers[-1].status_code == 422 and error(answers[-1])["code"] == "START_STATE_INVALID"
        for body, answer in zip(bodies[:-1], answers[:-1]):
            assert answer.status_code == 200, answer.text
            alone = c.post("/plan/batch", json={"environment": ENV, "options": body["options"],
                                                "queries": [{"start": body["start"], "goal": body["goal"]}]})
            plan = alone.json()["results"][0]["plan"]
            assert answer.json()["stats"]["repairs"] == plan["stats"]["repairs"]
            # A micro-batch of over 12 branches steps through BLAS's float32 products, the lone query
            # through the compiled pass: the same steps to float32 rounding carried along the rollout
            # (up to 1.2e-4 of a unit measured here), not to numpy's default relative tolerance.
            assert np.allclose(answer.json()["path"], plan["path"], rtol=0, atol=1e-3)


def test_requests_queued_behind_a_busy_thread_share_its_next_batch(
    make_settings: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A 1 ms window, and requests 30 ms apart while the one planning thread is held: each arrives long
    # after the window that opened the batch, and still joins it, because the batch takes requests
    # until a thread is free to plan it (closed at the window's end, it would hold one request).
    settings = make_settings(plan_threads=1, plan_batch_window_ms=1)
    shutil.copytree(ROOT / "models" / ENV, settings.models_dir / ENV)
    release = threading.Event()
    sizes: list[int] = []

    def held(registry: Any, spec: Any, queries: list[Any], *args: Any, **kwargs: Any) -> Any:
        sizes.append(len(queries))
        if len(sizes) == 1:
            release.wait(30)
        return run_plan_many(registry, spec, queries, *args, **kwargs)

    monkeypatch.setattr("service.batching.run_plan_many", held)
    bodies = [{"environment": ENV, "start": s, "goal": g, "options": {"seed": i}}
              for i, (s, g) in enumerate(_queries(7))]
    with TestClient(create_app(settings)) as c, ThreadPoolExecutor(len(bodies)) as pool:
        first = pool.submit(c.post, "/plan", json=bodies[0])
        while not sizes:
            time.sleep(0.005)
        queued = []
        for body in bodies[1:]:
            queued.append(pool.submit(c.post, "/plan", json=body))
            time.sleep(0.03)
        batcher = c.app.state.batcher  # type: ignore[attr-defined]
        deadline = time.monotonic() + 30
        while batcher.waiting() < len(queued) and time.monotonic() < deadline:  # a loaded machine hands them slowly
            time.sleep(0.005)
        release.set()
        answers = [first.result()] + [f.result() for f in queued]
    assert [a.status_code for a in answers] == [200] * len(bodies)
    assert sizes == [1, len(bodies) - 1]


def test_a_slow_planner_does_not_hold_oraclenets_thread(make_settings: Any) -> None:
    # One thread in each lane: an RRT* request, which plans for its whole budget, is under way in the
    # other planners' lane while an OracleNet request comes in and is answered (sharing one lane, it
    # would wait behind RRT*).
    settings = make_settings(plan_threads=1, other_plan_threads=1)
    shutil.copytree(ROOT / "models" / ENV, settings.models_dir / ENV)
    (s, g), = _queries(1)
    budget_s = builtin_spec(ENV).planner.rrtstar_time_s
    with TestClient(create_app(settings)) as c, ThreadPoolExecutor(1) as pool:
        slow = pool.submit(c.post, "/plan", json={"environment": ENV, "start": s, "goal": g, "planner": "rrtstar"})
        limiters = c.app.state.plan_limiters  # type: ignore[attr-defined]
        deadline = time.monotonic() + budget_s / 2
        while not sum(lane.borrowed_tokens for lane in limiters.values()) and time.monotonic() < deadline:
            time.sleep(0.005)
        assert sum(lane.borrowed_tokens for lane in limiters.values()) == 1  # RRT* is planning
        answer = c.post("/plan", json={"environment": ENV, "start": s, "goal": g})
        assert answer.status_code == 200 and answer.json()["planner"] == "oraclenet"
        assert not slow.done()
        assert slow.result().status_code == 200
