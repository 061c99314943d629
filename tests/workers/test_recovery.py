"""A job a worker took off the queue, but whose work horse never marked it started (the worker or horse
was killed in between), goes back onto the queue instead of sitting "queued" where nothing runs it."""

from __future__ import annotations

import time
import uuid
from datetime import UTC, datetime
from pathlib import Path

import pytest
import redis
from rq import Queue
from rq.job import Job, JobStatus
from rq.registry import StartedJobRegistry
from rq.serializers import JSONSerializer

from runtime.recovery import recover, requeue_taken, tend


def _taken(connection: redis.Redis) -> tuple[Queue, str]:
    """A fresh queue holding one job that a (then killed) worker moved onto the intermediate list."""
    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    job = queue.enqueue_call("workers.jobs.benchmark", args=("nowhere",))
    assert connection.lmove(queue.key, queue.intermediate_queue_key) is not None  # as rq's dequeue does
    assert queue.get_job_ids() == []
    return queue, job.id


def _started(connection: redis.Redis, worker: str, beat_due: float) -> tuple[Queue, Job, StartedJobRegistry]:
    """A fresh queue with one job (one retry left) that `worker` started, its heartbeat due at `beat_due`."""
    from runtime.queue import retry_policy
    from runtime.settings import Settings

    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    job = queue.enqueue_call("workers.jobs.benchmark", args=("a",), retry=retry_policy(Settings(job_retries=1)))
    assert connection.lrem(queue.key, 1, job.id) == 1
    job.worker_name = worker
    job.set_status(JobStatus.STARTED)
    job.save()
    registry = StartedJobRegistry(queue=queue)
    connection.zadd(registry.key, {f"{job.id}:run1": beat_due})
    return queue, job, registry


def test_a_taken_job_that_never_started_goes_back_to_the_queue(connection: redis.Redis) -> None:
    queue, job_id = _taken(connection)
    assert requeue_taken(connection, queue.name, min_age_s=10) == 0  # may be a live worker forking its horse
    seen = f"oraclenet:{queue.name}:taken-seen"
    connection.hset(seen, job_id, 1.0)  # first seen there long ago
    assert tend(connection, queue.name)["handed_back"] == 1
    assert queue.get_job_ids() == [job_id]
    assert queue.intermediate_queue.get_job_ids() == []
    assert not connection.hexists(seen, job_id)  # a later legitimate take starts with a clean slate


def test_a_job_that_left_the_list_is_forgotten_and_starts_afresh_when_taken_again(connection: redis.Redis) -> None:
    queue, job_id = _taken(connection)
    seen = f"oraclenet:{queue.name}:taken-seen"
    connection.hset(seen, job_id, 1.0)
    connection.lrem(queue.intermediate_queue_key, 1, job_id)  # its horse started it: off the list
    assert requeue_taken(connection, queue.name) == 0 and not connection.hexists(seen, job_id)
    connection.rpush(queue.intermediate_queue_key, job_id)  # taken again later, as a retry is
    assert requeue_taken(connection, queue.name) == 0  # a fresh sighting, not the old one
    assert queue.fetch_job(job_id).get_status() == JobStatus.QUEUED  # type: ignore[union-attr]


def test_a_restart_puts_every_taken_job_back_at_once(connection: redis.Redis) -> None:
    queue, job_id = _taken(connection)
    assert recover(connection, queue.name) == 1  # no worker runs yet: nothing is mid-fork
    assert queue.get_job_ids() == [job_id]


def test_a_job_its_horse_started_is_left_alone(connection: redis.Redis) -> None:
    queue, job_id = _taken(connection)
    job = queue.fetch_job(job_id)
    assert job is not None
    job.set_status(JobStatus.STARTED)
    assert requeue_taken(connection, queue.name, min_age_s=0) == 0
    assert queue.get_job_ids() == []


def test_a_job_cut_short_runs_again_ahead_of_the_backlog(connection: redis.Redis) -> None:
    # The retry of a job whose worker died must not wait behind every job queued since (the chaos run
    # saw one wait 97 s): it goes back at the head, with no delay, for the next free worker.
    from rq.registry import StartedJobRegistry

    from runtime.queue import retry_policy
    from runtime.settings import Settings

    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    cut = queue.enqueue_call("workers.jobs.benchmark", args=("a",), retry=retry_policy(Settings(job_retries=1)))
    backlog = [queue.enqueue_call("workers.jobs.benchmark", args=(f"b{i}",)).id for i in range(3)]
    assert connection.lrem(queue.key, 1, cut.id) == 1  # a worker named "gone" took it and started it
    cut.worker_name = "gone"
    cut.set_status(JobStatus.STARTED)
    cut.save()
    connection.zadd(StartedJobRegistry(queue=queue).key, {f"{cut.id}:run1": time.time() + 600})  # its execution
    assert recover(connection, queue.name, {"gone"}) == 1
    assert queue.get_job_ids() == [cut.id, *backlog]
    assert queue.fetch_job(cut.id).retries_left == 0  # type: ignore[union-attr]
    assert retry_policy(Settings(job_retries=0)) is None


def test_at_start_the_jobs_of_adopted_workers_run_on_and_the_others_are_handed_back(connection: redis.Redis) -> None:
    # A killed launcher's workers outlive it: the next launcher adopts some (their jobs run on, and
    # handing them back would run them twice) while the rest died with nobody to hand back their jobs.
    from rq.registry import StartedJobRegistry

    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    registry = StartedJobRegistry(queue=queue)
    jobs = {}
    for worker in ("adopted", "draining", "dead"):
        job = queue.enqueue_call("workers.jobs.benchmark", args=(worker,))
        assert connection.lrem(queue.key, 1, job.id) == 1
        job.worker_name = worker
        job.set_status(JobStatus.STARTED)
        job.save()
        connection.zadd(registry.key, {f"{job.id}:run1": time.time() + 600})
        jobs[worker] = job
    assert recover(connection, queue.name, running={"adopted", "draining"}) == 1
    assert queue.get_job_ids() == []  # no retries: the dead worker's job failed with its cause
    assert jobs["dead"].get_status(refresh=True) == JobStatus.FAILED
    assert {jobs[w].get_status(refresh=True) for w in ("adopted", "draining")} == {JobStatus.STARTED}


def test_a_started_job_whose_heartbeat_stopped_is_handed_back_though_its_worker_lives(
    connection: redis.Redis,
) -> None:
    # A Redis restart can roll a finished job back to "started" under a worker that lives on and runs
    # other work: only the missed heartbeat shows it, and it must not wait for rq's 10-minute maintenance.
    queue, job, registry = _started(connection, "alive", time.time() + 600)
    assert tend(connection, queue.name, running={"alive"})["handed_back"] == 0  # its heartbeat is due later
    connection.zadd(registry.key, {f"{job.id}:run1": time.time() - 1})  # the last beat's grace has run out
    assert tend(connection, queue.name, running={"alive"})["handed_back"] == 1
    assert queue.get_job_ids() == [job.id]


def test_a_lapsed_entry_of_a_job_that_already_ended_is_not_counted_as_handed_back(connection: redis.Redis) -> None:
    # rq's cleanup leaves a finished job be; the launcher's log line must not claim it handed one back.
    from rq.registry import StartedJobRegistry

    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    job = queue.enqueue_call("workers.jobs.benchmark", args=("a",))
    assert connection.lrem(queue.key, 1, job.id) == 1
    job.worker_name = "alive"
    job.set_status(JobStatus.FINISHED)
    job.save()
    connection.zadd(StartedJobRegistry(queue=queue).key, {f"{job.id}:run1": time.time() - 1})
    assert tend(connection, queue.name, running={"alive"})["handed_back"] == 0
    assert job.get_status(refresh=True) == JobStatus.FINISHED and queue.get_job_ids() == []


def test_the_embedded_redis_starts_in_a_relative_data_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # `make run` starts it in the default data folder, `data`, relative to where it runs: redis-server
    # moves into its folder before binding the socket, and a relative socket path then led nowhere.
    from runtime.processes import EmbeddedRedis

    monkeypatch.chdir(tmp_path)
    server = EmbeddedRedis(Path("data") / "redis")
    try:
        server.start(timeout_s=10.0)
        assert redis.Redis(unix_socket_path=str(server.socket)).ping()
        assert server.socket.is_absolute() and server.socket.parent == tmp_path / "data" / "redis"
    finally:
        server.stop()


def test_a_redis_that_dies_while_the_launcher_starts_is_started_again(tmp_path: Path) -> None:
    # The chaos run found a launcher gone for good: Redis killed between its start and the recovery of
    # the jobs its state held, and the launcher's start failed with it.
    from runtime.launcher import _start_and_recover
    from runtime.processes import EmbeddedRedis

    server = EmbeddedRedis(tmp_path / "redis")
    calls: list[bool] = []

    def recover_all() -> int:
        calls.append(server.alive())
        if len(calls) == 1:
            assert server.process is not None
            server.process.kill()  # dies under the first recovery
            server.process.wait()
            raise redis.ConnectionError("Connection closed by server.")
        return int(redis.Redis(unix_socket_path=str(server.socket)).ping())

    try:
        assert _start_and_recover(server, recover_all) == 1
        assert calls == [True, True] and server.alive()
    finally:
        server.stop()


def test_a_new_redis_waits_for_the_one_a_killed_launcher_left_shutting_down(tmp_path: Path) -> None:
    # CI found the next launcher's Redis unreachable: the left one, ending on its SIGTERM after its
    # launcher died, deleted the socket file that by then was the new server's.
    import os
    import signal
    import threading

    from runtime.processes import EmbeddedRedis

    left, new = EmbeddedRedis(tmp_path / "redis"), EmbeddedRedis(tmp_path / "redis")
    left.start()
    assert left.process is not None
    redis.Redis(unix_socket_path=str(left.socket)).set("kept", "1")
    os.kill(left.process.pid, signal.SIGSTOP)  # slow to end: its SIGTERM waits until it runs again
    os.kill(left.process.pid, signal.SIGTERM)
    threading.Timer(1.0, os.kill, (left.process.pid, signal.SIGCONT)).start()
    try:
        new.start()
        left.process.wait(10)
        fresh = redis.Redis(unix_socket_path=str(new.socket))  # a client that connects only now
        assert fresh.get("kept") == b"1"
    finally:
        new.stop()
        if left.process.poll() is None:
            left.process.kill()


def test_a_sweep_waits_for_a_worker_cleaning_its_registries_so_a_job_is_handed_back_once(
    connection: redis.Redis,
) -> None:
    # A launcher restarted while a training ran: its new worker's cleaning of the registries and the
    # launcher's sweep both handed the abandoned job back, and it ran twice. The sweep now waits for
    # the worker's cleaning (rq's maintenance lock), and then finds the job running again.
    import threading

    queue, job, registry = _started(connection, "stopped", time.time() - 1)  # its worker stopped beating
    assert queue.acquire_maintenance_lock()  # the new worker, cleaning its registries
    swept: list[dict[str, int]] = []
    sweep = threading.Thread(target=lambda: swept.append(tend(connection, queue.name, running={"new"})))
    sweep.start()
    time.sleep(0.3)
    assert not swept and queue.get_job_ids() == []  # waiting for the worker's cleaning
    registry.cleanup()  # the worker's cleaning hands the job back ...
    assert queue.get_job_ids() == [job.id]
    assert connection.lpop(queue.key) is not None  # ... and the worker takes it and runs it again
    job.worker_name = "new"
    job.set_status(JobStatus.STARTED)
    job.save()
    connection.zadd(registry.key, {f"{job.id}:run2": time.time() + 60})
    queue.release_maintenance_lock()  # type: ignore[no-untyped-call]
    sweep.join(10)
    assert swept == [{"moved": 0, "handed_back": 0, "ready": 0, "orphans": 0}]
    assert queue.get_job_ids() == [] and job.get_status(refresh=True) == JobStatus.STARTED


def _left_ready(connection: redis.Redis) -> tuple[Queue, Job]:
    """A fresh queue whose one job finished and whose dependent rq moved to its ready registry, but
    never onto the queue (the second of rq's two steps cut short)."""
    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    first = queue.enqueue_call("workers.jobs.benchmark", args=("a",))
    second = queue.enqueue_call("workers.jobs.benchmark", args=("b",), depends_on=first)
    assert connection.lrem(queue.key, 1, first.id) == 1
    first.set_status(JobStatus.FINISHED)
    assert queue.move_dependents_to_ready(first) == {queue.name: [second.id]}
    assert second.get_status(refresh=True) == JobStatus.READY_TO_ENQUEUE and queue.get_job_ids() == []
    return queue, second


def test_a_dependent_left_ready_when_its_enqueue_was_cut_short_goes_on_the_queue(connection: redis.Redis) -> None:
    # rq moves a finished job's dependents to its ready registry, then onto the queue: a horse or Redis
    # killed in between leaves a pipeline's next job "ready_to_enqueue" until rq's 10-minute maintenance
    # (the likely cause of the CI chaos run that saw one job of 153 not end within 180 s).
    from rq.registry import ReadyJobRegistry

    queue, second = _left_ready(connection)
    assert tend(connection, queue.name)["ready"] == 0  # its own enqueue may be a moment away
    connection.zadd(ReadyJobRegistry(queue=queue).key, {second.id: time.time() - 5})
    assert tend(connection, queue.name)["ready"] == 1
    assert queue.get_job_ids() == [second.id] and second.get_status(refresh=True) == JobStatus.QUEUED
    assert tend(connection, queue.name)["ready"] == 0  # once
    assert queue.get_job_ids() == [second.id]


def test_at_start_a_dependent_left_ready_goes_on_the_queue_at_once(connection: redis.Redis) -> None:
    queue, second = _left_ready(connection)
    assert recover(connection, queue.name) == 1  # no worker runs: none of them is about to enqueue it
    assert queue.get_job_ids() == [second.id]


def test_jobs_waiting_on_a_job_that_failed_unheard_end_with_the_cause(connection: redis.Redis) -> None:
    # A failed job's callback cancels the jobs waiting on it; with Redis killed as it failed, they would
    # wait forever, as would jobs whose dependency is gone.
    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    first = queue.enqueue_call("workers.jobs.benchmark", args=("a",))
    second = queue.enqueue_call("workers.jobs.benchmark", args=("b",), depends_on=first)
    third = queue.enqueue_call("workers.jobs.benchmark", args=("c",), depends_on=second)
    assert connection.lrem(queue.key, 1, first.id) == 1
    first.set_status(JobStatus.FAILED)
    connection.hset(first.key, "ended_at", "2026-01-01T00:00:00.000000Z")
    lone = queue.enqueue_call("workers.jobs.benchmark", args=("d",), depends_on=second)
    assert tend(connection, queue.name)["orphans"] == 1
    for job in (second, third, lone):
        assert job.get_status(refresh=True) == JobStatus.CANCELED
        error = job.get_meta(refresh=True)["error"]
        assert first.id in error and "failed" in error
    assert tend(connection, queue.name)["orphans"] == 0
    gone = queue.enqueue_call("workers.jobs.benchmark", args=("e",))
    waiting = queue.enqueue_call("workers.jobs.benchmark", args=("f",), depends_on=gone)
    connection.delete(gone.key)
    assert tend(connection, queue.name)["orphans"] == 1
    assert waiting.get_status(refresh=True) == JobStatus.CANCELED and "gone" in waiting.get_meta(refresh=True)["error"]


def test_jobs_waiting_on_a_job_that_failed_just_now_are_left_to_its_callback(connection: redis.Redis) -> None:
    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    first = queue.enqueue_call("workers.jobs.benchmark", args=("a",))
    second = queue.enqueue_call("workers.jobs.benchmark", args=("b",), depends_on=first)
    first.ended_at = datetime.now(UTC)
    first.set_status(JobStatus.FAILED)
    first.save()
    assert tend(connection, queue.name)["orphans"] == 0
    assert second.get_status(refresh=True) == JobStatus.DEFERRED
