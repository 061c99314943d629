"""Cancelling jobs: one that waits is canceled, one that runs is stopped (its worker kills the work
horse), and the jobs waiting on it end with the cause."""

from __future__ import annotations

import contextlib
import time

import redis
from rq import Queue
from rq.command import send_stop_job_command
from rq.exceptions import InvalidJobOperation, NoSuchJobError
from rq.job import Job, JobStatus
from rq.serializers import JSONSerializer

from runtime.queue import ENDED, fetch, job_index, note_stop_asked, text

__all__ = ["cancel", "cancel_jobs_of", "end_dependents", "end_waiting", "forget"]


def cancel(connection: redis.Redis, job: Job) -> None:
    """Cancel a job that has not started (and its waiting dependents); stop a started one (its worker
    kills the work horse and marks it stopped, which this waits a moment for). A job that has already
    ended is left as it is. The other jobs its submission made end too (a pipeline's shards, merge and
    rounds: cancelling the handle a submission returned ends all of it, where its shards and merge ran
    on and held the environment against the next submission)."""
    _cancel_one(connection, job)
    request, env = job.meta.get("request"), job.meta.get("env")
    if isinstance(request, str) and isinstance(env, str):
        queue = Queue(job.origin, connection=connection, serializer=JSONSerializer)
        ids = [text(r) for r in connection.zrange(job_index(queue, env), 0, -1)]
        for other in Job.fetch_many(ids, connection=connection, serializer=JSONSerializer):
            if other is not None and other.id != job.id and other.meta.get("request") == request:
                _cancel_one(connection, other)


def _cancel_one(connection: redis.Redis, job: Job) -> None:
    for _ in range(50):
        status = job.get_status(refresh=True)
        if status in ENDED:
            return
        if status == JobStatus.STARTED:
            try:
                note_stop_asked(job)  # rq records no end of a stopped job
                send_stop_job_command(connection, job.id, serializer=JSONSerializer)
                end_dependents(connection, job, "the job it waited for was stopped")
            except InvalidJobOperation:  # started a moment ago: its worker is not recorded yet
                time.sleep(0.05)
                continue
            for _ in range(40):  # its worker stops it within milliseconds, as a rule
                if job.get_status(refresh=True) in ENDED:
                    break
                time.sleep(0.05)
            return
        try:
            dependents = job.dependent_ids
            job.cancel()
        except InvalidJobOperation:  # canceled meanwhile
            return
        for dependent_id in dependents:
            dependent = fetch(connection, dependent_id)
            if dependent is not None and dependent.get_status(refresh=True) == JobStatus.DEFERRED:
                _cancel_one(connection, dependent)
        return


def forget(queue: Queue, job: Job) -> None:
    """Cancel or stop `job` if it has not ended, then delete its record and its place in the index
    (its dependents, already ended by the cancel, keep theirs)."""
    connection = queue.connection
    if job.get_status(refresh=True) not in ENDED:
        cancel(connection, job)
    env = job.meta.get("env")
    with connection.pipeline() as p:
        p.zrem(job_index(queue), job.id)
        if isinstance(env, str):
            p.zrem(job_index(queue, env), job.id)
        p.execute()
    with contextlib.suppress(NoSuchJobError, InvalidJobOperation):
        job.delete(remove_from_queue=True)


def end_dependents(connection: redis.Redis, job: Job, reason: str) -> None:
    """Cancel the jobs still waiting on `job`, and the jobs waiting on those, with `reason` as their
    error: rq runs a dependent only after its dependencies succeed, so without this a pipeline's merge
    and train jobs would wait forever."""
    end_waiting(connection, list(job.dependent_ids), f"{reason}: {job.id}")


def end_waiting(connection: redis.Redis, job_ids: list[str], reason: str) -> None:
    """Cancel those of `job_ids` that still wait, and the jobs waiting on them, with `reason`."""
    for dependent_id in job_ids:
        dependent = fetch(connection, dependent_id)
        if dependent is None or dependent.get_status(refresh=True) != JobStatus.DEFERRED:
            continue
        below = list(dependent.dependent_ids)  # read before the cancel clears anything
        dependent.meta["error"] = reason
        dependent.meta["stage"] = "canceled"
        dependent.save_meta()  # type: ignore[no-untyped-call]
        with contextlib.suppress(InvalidJobOperation):
            dependent.cancel()
        end_waiting(connection, below, reason)


def cancel_jobs_of(connection: redis.Redis, queue: Queue, env: str) -> int:
    """Cancel or stop every job of `env` that has not ended (before the environment is deleted, so a
    training job cannot recreate its model folder). Returns how many."""
    count = 0
    ids = [text(r) for r in connection.zrange(job_index(queue, env), 0, -1)]
    for job in Job.fetch_many(ids, connection=connection, serializer=JSONSerializer):
        if job is not None and job.get_status(refresh=True) not in ENDED:
            _cancel_one(connection, job)  # every job of `env` is here: no submission's others to look up
            count += 1
    connection.delete(job_index(queue, env))
    return count
