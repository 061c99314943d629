"""A job a worker took off the queue, but whose work horse never marked it started (the worker or horse
was killed in between), goes back onto the queue instead of sitting "queued" where nothing runs it."""

from __future__ import annotations

import uuid

import redis
from rq import Queue
from rq.job import JobStatus
from rq.serializers import JSONSerializer

from runtime.recovery import recover, requeue_taken, tend


def _taken(connection: redis.Redis) -> tuple[Queue, str]:
    """A fresh queue holding one job that a (then killed) worker moved onto the intermediate list."""
    queue = Queue(f"oraclenet-recovery-{uuid.uuid4().hex[:8]}", connection=connection, serializer=JSONSerializer)
    job = queue.enqueue_call("workers.jobs.benchmark", args=("nowhere",))
    assert connection.lmove(queue.key, queue.intermediate_queue_key) is not None  # as rq's dequeue does
    assert queue.get_job_ids() == []
    return queue, job.id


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
