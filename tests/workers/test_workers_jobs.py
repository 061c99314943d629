"""Jobs end to end: real Redis, real worker processes, the tiny environment."""

from __future__ import annotations

import time
import uuid
from datetime import UTC, datetime
from typing import Any

import numpy as np
import pytest
from rq import Queue
from rq.job import Job, JobStatus
from rq.serializers import JSONSerializer

from oraclenet.environment import Environment
from oraclenet.imitation import improves
from oraclenet.learning import checkpoint
from oraclenet.learning.store import ModelStore
from runtime import queue as wq
from runtime.cancellation import cancel
from runtime.catalog import Catalog
from runtime.settings import Settings
from tests.workers.helpers import Submit, tiny_raw, wait_for, write_env


def test_pipeline_trains_a_model_that_plans(tiny_pipeline: dict[str, Any], settings: Settings) -> None:
    grid_view, shard_views = tiny_pipeline["grid"], tiny_pipeline["shards"]
    dataset_view, train_view = tiny_pipeline["dataset"], tiny_pipeline["train"]
    for view in (grid_view, *shard_views, dataset_view, train_view):
        assert view["status"] == "finished", view
        assert view["env"] == "tiny"
    assert [grid_view["kind"], *(v["kind"] for v in shard_views), dataset_view["kind"], train_view["kind"]] == [
        "grid",
        "dataset_shard",
        "dataset_shard",
        "merge",
        "train",
    ]
    # The shards wait for the grid only, so two workers run them side by side; the merge waits for both.
    assert all(v["depends_on"] == [grid_view["id"]] for v in shard_views)
    assert sorted(dataset_view["depends_on"]) == sorted(v["id"] for v in shard_views)
    assert train_view["depends_on"] == [dataset_view["id"]]
    assert [v["result"]["paths"] for v in shard_views] == [150, 150]
    assert dataset_view["result"]["paths"] == 300 and dataset_view["result"]["shards"] == 2
    assert not train_view["result"]["dataset_generated"]  # the dataset jobs made it
    version = train_view["result"]["version"]
    assert "history" not in train_view["result"]["metrics"]
    assert train_view["result"]["best_val_loss"] > 0
    for key in ("enqueued_at", "started_at", "ended_at"):
        assert isinstance(train_view[key], str)

    store = ModelStore(settings.models_dir)
    assert store.active_version("tiny") == version
    catalog = Catalog(settings)
    spec = catalog.get("tiny")
    model = checkpoint.load(store.active_path("tiny"), spec)
    assert model.meta["job_id"] == train_view["id"]
    result = Environment(spec, model).planner("oraclenet").plan(np.array([8.0, 2.0]), np.array([12.0, 2.0]))
    assert result.success
    assert catalog.dataset_path("tiny").exists()


def test_progress_is_reported(tiny_pipeline: dict[str, Any]) -> None:
    final = tiny_pipeline["train"]
    assert final["stage"] == "done" and final["progress"] == 1.0
    assert final["epoch"] == final["epochs"] == 2
    assert final["loss"] > 0 and final["val_loss"] > 0 and final["eta_s"] == 0.0
    progress = [v["progress"] for v in tiny_pipeline["seen"]]
    assert progress == sorted(progress)  # never backwards
    assert tiny_pipeline["dataset"]["stage"] == "done" and tiny_pipeline["dataset"]["progress"] == 1.0


def test_list_jobs_newest_first(tiny_pipeline: dict[str, Any], rq_queue: Any) -> None:
    dataset_job, train_job = tiny_pipeline["jobs"][0], tiny_pipeline["jobs"][-1]
    ids = [j.id for j in wq.list_jobs(rq_queue)[0]]
    assert dataset_job.id in ids and train_job.id in ids
    assert ids.index(train_job.id) < ids.index(dataset_job.id)
    assert len(wq.list_jobs(rq_queue, limit=1)[0]) == 1


def test_fetch_validates_ids(connection: Any, tiny_pipeline: dict[str, Any]) -> None:
    job = tiny_pipeline["jobs"][1]
    fetched = wq.fetch(connection, job.id)
    assert fetched is not None and fetched.id == job.id
    assert wq.fetch(connection, "0" * 32) is None
    assert wq.fetch(connection, "../../etc/passwd") is None
    assert wq.fetch(connection, "a:b") is None
    assert wq.fetch(connection, "x" * 1000) is None


def test_enqueue_refuses_unknown_kinds_and_parameters(rq_queue: Any, settings: Settings) -> None:
    with pytest.raises(ValueError, match="kind"):
        wq.enqueue(rq_queue, settings, "nonsense", "tiny", {})
    with pytest.raises(ValueError, match="epochs"):
        wq.enqueue(rq_queue, settings, "train", "tiny", {"epochs": 3})


def test_failures_show_their_cause(submit: Submit, settings: Settings) -> None:
    write_env(settings, tiny_raw("untrained"))
    (bench,) = submit("benchmark", "untrained", {"queries": 5})
    (unknown,) = submit("train", "no-such-env", {})
    view = wait_for(bench, timeout=60)
    assert view["status"] == "failed"
    assert "ModelNotTrained" in view["error"] and "untrained" in view["error"]
    assert "Traceback" in view["traceback"] and view["result"] is None
    view = wait_for(unknown, timeout=60)
    assert view["status"] == "failed"
    assert "UnknownEnvironment" in view["error"] and "no-such-env" in view["error"]


def test_benchmark_of_a_trained_model(tiny_pipeline: dict[str, Any], submit: Submit) -> None:
    (job,) = submit("benchmark", "tiny", {"queries": 3})
    view = wait_for(job, timeout=60)
    assert view["status"] == "finished", view["traceback"]
    row = view["result"]
    assert row["environment"] == "tiny" and row["queries"] == 3
    assert row["model_version"] == tiny_pipeline["train"]["result"]["version"]


def test_failed_train_leaves_the_active_model(
    tiny_pipeline: dict[str, Any], submit: Submit, settings: Settings
) -> None:
    store = ModelStore(settings.models_dir)
    before = store.active_version("tiny")
    assert before is not None
    path = Catalog(settings).dataset_path("tiny")
    good = path.read_bytes()
    try:
        path.write_bytes(good[: len(good) // 2])  # a truncated zip
        (job,) = submit("train", "tiny", {})
        view = wait_for(job, timeout=60)
    finally:
        path.write_bytes(good)
    assert view["status"] == "failed"
    assert "ArtifactError" in view["error"] and "unreadable" in view["error"]
    assert store.active_version("tiny") == before
    assert [v["version"] for v in store.versions("tiny")] == [before]


def test_cancel_queued_deferred_and_running_jobs(
    submit: Submit, settings: Settings, worker: Any, connection: Any
) -> None:
    long_training = {"epochs": 10000, "max_minutes": 5, "patience": 10000}
    write_env(settings, tiny_raw("slow", training=long_training))
    write_env(settings, tiny_raw("waiting"))
    (running,) = submit("train", "slow", {})
    (queued,) = submit("train", "slow", {})  # behind `running` on the session's one worker
    dataset_job, merge_job, train_job = submit("pipeline", "waiting", {})

    seen: list[dict[str, Any]] = []
    view = wait_for(running, {"started"}, timeout=60)
    deadline = time.monotonic() + 60
    while view["stage"] != "train" or view["epoch"] is None:  # really training, not still starting
        assert time.monotonic() < deadline, view
        time.sleep(0.1)
        view = wq.job_view(running)
    assert 0 < view["progress"] < 1 and view["loss"] is not None and view["eta_s"] is not None

    cancel(connection, queued)
    # The handle a pipeline's submission returns is its last job: cancelling it ends the whole chain
    # (its dataset and merge jobs ran on, and held the environment against the next submission).
    cancel(connection, train_job)
    assert wq.job_view(queued)["status"] == "canceled"
    assert wq.job_view(dataset_job)["status"] == "canceled"
    assert wq.job_view(merge_job)["status"] == "canceled"
    assert wq.job_view(train_job)["status"] == "canceled"
    assert wq.exclusive(wq.get_queue(connection, settings), "waiting", "dataset") is None

    t0 = time.monotonic()
    cancel(connection, running)
    stopped = wq.job_view(running)  # the cancel waits for the stop: the answer says what happened
    assert stopped["status"] == "stopped" and time.monotonic() - t0 < 5, stopped
    assert stopped["ended_at"] is not None and stopped["eta_s"] is None
    view = wait_for(running, {"stopped", "canceled", "failed", "finished"}, timeout=10, seen=seen)
    assert "stopped" in (view["error"] or "")

    # The worker survives and takes the next job; the canceled ones never ran.
    assert worker.poll() is None
    *_, after = submit("dataset", "tiny", {"paths": 20})
    assert wait_for(after, timeout=60)["status"] == "finished"
    assert worker.poll() is None
    for job in (queued, dataset_job, merge_job, train_job):
        view = wq.job_view(job)
        assert view["status"] == "canceled" and view["started_at"] is None, view
    assert not Catalog(settings).dataset_path("waiting").exists()
    assert ModelStore(settings.models_dir).active_version("slow") is None


def test_a_stopped_job_shows_its_end_though_its_horse_reported_progress_after_the_stop(connection: Any) -> None:
    # rq records no end of a stopped job, so its view shows when the stop was asked for. That time sat
    # in the job's meta, which the work horse writes whole from its own copy with each progress report:
    # a report just after the ask dropped it, and the stopped job showed no end (a CI run of the test
    # above).
    queue = Queue(f"oraclenet-stop-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    job = queue.enqueue_call("workers.jobs.benchmark", args=("nowhere",))
    try:
        horse = Job.fetch(job.id, connection=connection, serializer=JSONSerializer)  # the horse's copy
        wq.note_stop_asked(job)
        horse.meta["progress"] = 0.5
        horse.save_meta()  # type: ignore[no-untyped-call]
        job.set_status(JobStatus.STOPPED)
        view = wq.job_view(Job.fetch(job.id, connection=connection, serializer=JSONSerializer))
        assert view["status"] == "stopped" and view["progress"] == 0.5 and view["ended_at"] is not None
        assert abs((datetime.now(UTC) - datetime.fromisoformat(view["ended_at"])).total_seconds()) < 60
    finally:
        job.delete()
        queue.delete()


def test_a_failed_pipeline_dataset_ends_its_train_job_with_the_cause(submit: Submit, settings: Settings) -> None:
    # Every grid node blocked: the oracle finds no pair of free nodes, so the dataset job fails.
    walled = tiny_raw("walled")
    walled["obstacles"] = [{"type": "box", "size": [40, 40, 2], "pose": {"xyz": [10, 10, 0]}}]
    write_env(settings, walled)
    dataset_job, merge_job, train_job = submit("pipeline", "walled", {})
    assert wait_for(dataset_job)["status"] == "failed"
    train = wait_for(train_job, timeout=20)  # the Location a client polls: it must end, not wait forever
    assert train["status"] == "canceled" and wq.job_view(merge_job)["status"] == "canceled"
    assert dataset_job.id in train["error"] and "fewer than two free nodes" in train["error"]


def test_a_pipeline_with_an_aggregation_round_ends_with_the_fine_tuned_model(
    settings: Settings, submit: Submit
) -> None:
    rounds = {"rounds": 1, "queries": 20, "max_states": 40, "shards": 2, "finetune_minutes": 0.05, "eval_queries": 10}
    write_env(settings, tiny_raw("tinyagg", aggregation=rounds))
    jobs = submit("pipeline", "tinyagg", {})
    assert [j.meta["kind"] for j in jobs] == ["dataset_shard", "merge", "train", "collect", "collect", "finetune"]
    *_, train_job, first, second, last = jobs
    final = wait_for(last, timeout=240.0)
    assert final["status"] == "finished", final
    train_view, collects = wq.job_view(train_job), [wq.job_view(j) for j in (first, second)]
    # Both collect shards wait for the first model, and the fine-tune for both shards.
    assert all(v["depends_on"] == [train_view["id"]] for v in collects)
    assert sorted(final["depends_on"]) == sorted(v["id"] for v in collects)
    assert [v["result"]["shard"] for v in collects] == [0, 1]
    assert {v["result"]["model_version"] for v in collects} == {train_view["result"]["version"]}
    result = final["result"]
    assert result["from_version"] == train_view["result"]["version"]
    store = ModelStore(settings.models_dir)
    assert result["version"] != result["from_version"]
    # The fine-tuned model is active where it did no worse on the held-apart queries; else the first stays.
    assert result["active"] == improves(result["before"], result["after"])[0]
    assert store.active_version("tinyagg") == (result["version"] if result["active"] else result["from_version"])
    model = checkpoint.load(store.path("tinyagg", result["version"]), Catalog(settings).get("tinyagg"))
    (record,) = model.meta["aggregation"]
    assert record["round"] == 1 and record["from_version"] == result["from_version"]
    assert record["kept"] == result["active"]
    assert record["labelled_paths_this_round"] == sum(v["result"]["paths"] for v in collects)
    assert record["before"]["queries"] == record["after"]["queries"] == 10


def test_a_train_job_run_again_makes_no_second_model(
    tiny_pipeline: dict[str, Any], submit: Submit, settings: Settings
) -> None:
    # The same inputs (spec, dataset paths): the worker finds the model it made and changes nothing.
    store = ModelStore(settings.models_dir)
    (first,) = submit("train", "tiny", {})
    made = wait_for(first, timeout=60)
    assert made["status"] == "finished", made
    active, versions = store.active_version("tiny"), [v["version"] for v in store.versions("tiny")]
    (again,) = submit("train", "tiny", {})
    view = wait_for(again, timeout=60)
    assert view["status"] == "finished", view
    assert view["result"]["already_trained"] is True and view["result"]["version"] == made["result"]["version"]
    assert store.active_version("tiny") == active
    assert [v["version"] for v in store.versions("tiny")] == versions
