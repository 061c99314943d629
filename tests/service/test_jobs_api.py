"""What a REST client notices of jobs: submission, lookup, listing, cancelling, and refusals that reach
no queue."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from tests.service.support import error, queue_present, settings_of

# --- jobs ------------------------------------------------------------------------------------------

needs_queue = pytest.mark.skipif(not queue_present(), reason="workers/queue.py is not there yet")


@pytest.fixture
def jobs_client(make_settings: Any, redis_url: str, queue_name: str) -> Iterator[TestClient]:
    # No worker listens on `queue_name`: the jobs stay queued, and the session fixture deletes them.
    with TestClient(create_app(make_settings(redis_url=redis_url, queue_name=queue_name))) as c:
        yield c


def queue_length(client: TestClient) -> int:
    from runtime.queue import get_queue

    return int(get_queue(client.app.state.redis, settings_of(client)).count)  # type: ignore[attr-defined]


@needs_queue
def test_job_lifecycle(jobs_client: TestClient) -> None:
    before = queue_length(jobs_client)
    r = jobs_client.post("/environments/simple1/jobs", json={"kind": "train"})
    assert r.status_code == 202, r.text
    job = r.json()
    assert r.headers["location"] == f"/jobs/{job['id']}"
    assert job["kind"] == "train" and job["env"] == "simple1" and job["status"] == "queued"
    assert queue_length(jobs_client) == before + 1

    r = jobs_client.get(r.headers["location"])
    assert r.status_code == 200 and r.json()["status"] == "queued"
    ids = [j["id"] for j in jobs_client.get("/jobs").json()["jobs"]]
    assert job["id"] in ids

    r = jobs_client.post(f"/jobs/{job['id']}/cancel")
    assert r.status_code == 200, r.text
    assert r.json()["status"] == "canceled"
    assert jobs_client.get(f"/jobs/{job['id']}").json()["status"] == "canceled"
    assert queue_length(jobs_client) == before
    r = jobs_client.post(f"/jobs/{job['id']}/cancel")
    assert r.status_code == 409 and error(r)["code"] == "JOB_NOT_CANCELLABLE"
    # DELETE forgets it: it is gone from GET and from the list.
    assert jobs_client.delete(f"/jobs/{job['id']}").status_code == 204
    assert jobs_client.get(f"/jobs/{job['id']}").status_code == 404
    assert job["id"] not in [j["id"] for j in jobs_client.get("/jobs").json()["jobs"]]
    r = jobs_client.get("/jobs/no-such-job")
    assert r.status_code == 404 and error(r)["code"] == "UNKNOWN_JOB"


@needs_queue
def test_a_pipeline_ends_with_the_model_it_makes(jobs_client: TestClient) -> None:
    r = jobs_client.post("/environments/simple1/jobs", json={"kind": "pipeline", "paths": 100})
    assert r.status_code == 202, r.text
    last = r.json()
    chain = [last]  # back along the dependencies, to the first job
    while chain[-1]["depends_on"]:
        (previous,) = chain[-1]["depends_on"]
        chain.append(jobs_client.get(f"/jobs/{previous}").json())
    # simple1's spec aggregates 3 rounds after its first training (one shard each).
    rounds = ["collect", "finetune"] * 3
    assert [j["kind"] for j in reversed(chain)] == ["dataset_shard", "merge", "train", *rounds]
    jobs_client.delete(f"/jobs/{chain[-1]['id']}")
    assert jobs_client.get(f"/jobs/{last['id']}").json()["status"] == "canceled"  # everything waiting on it


@needs_queue
@pytest.mark.parametrize(
    ("env", "body", "status", "code"),
    [
        ("simple1", {"kind": "bake"}, 422, "VALIDATION_ERROR"),
        ("simple1", {"kind": "train", "extra": 1}, 422, "VALIDATION_ERROR"),
        ("simple1", {"kind": "dataset", "paths": 10**9}, 422, "LIMIT_EXCEEDED"),
        ("nope", {"kind": "train"}, 404, "UNKNOWN_ENVIRONMENT"),
    ],
)
def test_refused_jobs_reach_no_queue(
    jobs_client: TestClient, env: str, body: dict[str, Any], status: int, code: str
) -> None:
    before = queue_length(jobs_client)
    r = jobs_client.post(f"/environments/{env}/jobs", json=body)
    assert r.status_code == status and error(r)["code"] == code
    assert queue_length(jobs_client) == before


def test_jobs_without_redis(client: TestClient) -> None:
    for r in (
        client.post("/environments/simple1/jobs", json={"kind": "train"}),
        client.get("/jobs"),
        client.get("/jobs/abc"),
        client.delete("/jobs/abc"),
    ):
        assert r.status_code == 503 and error(r)["code"] == "QUEUE_UNAVAILABLE"


@needs_queue
def test_one_dataset_training_or_pipeline_per_environment_at_a_time(jobs_client: TestClient) -> None:
    first = jobs_client.post("/environments/simple2/jobs", json={"kind": "pipeline"})
    assert first.status_code == 202, first.text
    for kind in ("pipeline", "train", "dataset"):
        r = jobs_client.post("/environments/simple2/jobs", json={"kind": kind})
        assert r.status_code == 409 and error(r)["code"] == "JOB_CONFLICT", r.text
        assert first.json()["id"] in error(r)["message"] or r.headers["location"].startswith("/jobs/")
    # Another environment, and a read-only benchmark, are not held up.
    assert jobs_client.post("/environments/simple3/jobs", json={"kind": "train"}).status_code == 202
    # Once the pipeline is cancelled, the environment takes a new one.
    for job in jobs_client.get("/jobs", params={"limit": 500}).json()["jobs"]:
        if job["env"] in ("simple2", "simple3") and job["status"] in ("queued", "deferred"):
            jobs_client.delete(f"/jobs/{job['id']}")
    again = jobs_client.post("/environments/simple2/jobs", json={"kind": "train"})
    assert again.status_code == 202, again.text
    jobs_client.delete(f"/jobs/{again.json()['id']}")


@needs_queue
def test_jobs_page_newest_first_without_gaps(jobs_client: TestClient) -> None:
    made = []
    for env in ("difficult1", "difficult2", "difficult3", "difficult4", "arm3"):
        r = jobs_client.post(f"/environments/{env}/jobs", json={"kind": "train"})
        assert r.status_code == 202, r.text
        made.append(r.json()["id"])
    seen: list[str] = []
    before = None
    while True:
        page = jobs_client.get("/jobs", params={"limit": 2, **({"before": before} if before else {})}).json()
        seen += [j["id"] for j in page["jobs"]]
        before = page["next_before"]
        if before is None:
            break
    assert [i for i in seen if i in made] == made[::-1]
    assert len(seen) == len(set(seen))
    for job_id in made:
        jobs_client.delete(f"/jobs/{job_id}")


@needs_queue
def test_quotas_answer_429_with_retry_after(make_settings: Any, redis_url: str, queue_name: str) -> None:
    settings = make_settings(redis_url=redis_url, queue_name=queue_name + "-quota", max_pending_jobs=1,
                             max_user_environments=1)
    with TestClient(create_app(settings)) as c:
        assert c.post("/environments/simple1/jobs", json={"kind": "train"}).status_code == 202
        r = c.post("/environments/simple2/jobs", json={"kind": "train"})
        assert r.status_code == 429 and error(r)["code"] == "QUOTA_EXCEEDED" and int(r.headers["retry-after"]) > 0
        small = {"name": "q1", "bounds": [[0, 10], [0, 10]], "obstacles": []}
        assert c.post("/environments", json=small).status_code == 201
        r = c.post("/environments", json={**small, "name": "q2"})
        assert r.status_code == 429 and error(r)["code"] == "QUOTA_EXCEEDED" and int(r.headers["retry-after"]) > 0
        from tests.service.support import clean_queue

        clean_queue(redis_url, queue_name + "-quota")
