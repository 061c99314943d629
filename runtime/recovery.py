"""Recovery of the queue after a crash: hand back the jobs no live worker runs, and move the retries a
dead scheduler left behind, in seconds rather than at rq's 10-minute maintenance. The launcher calls
these at start, when a worker dies, and every few seconds (`tend`).

A worker takes a job by moving its id from the queue onto rq's intermediate list; its work horse then
marks it started and takes it off that list. A worker or horse killed in between leaves the job
"queued" on the intermediate list, where nothing runs it (rq's maintenance fails it after minutes):
`requeue_taken` puts such jobs back at the head of the queue.

A job that ends moves the jobs waiting on it to rq's ready registry, then onto the queue, in two
steps: a horse or Redis killed in between leaves them "ready_to_enqueue", where nothing runs them
until rq's maintenance, ten minutes on (the likely cause of a CI chaos run whose one job of 153
did not end within 180 s): `enqueue_ready` puts them on the queue. And the jobs waiting on a job
that failed are canceled with the cause by its failure callback, which a Redis killed at that moment
never hears: `end_orphans` ends them."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Collection, Iterator
from datetime import UTC, datetime

import redis
from rq import Queue
from rq.exceptions import NoSuchJobError
from rq.job import Job, JobStatus
from rq.serializers import JSONSerializer

from runtime.queue import fetch, text

__all__ = ["end_orphans", "enqueue_ready", "recover", "requeue_taken", "tend"]

# Atomic: the id goes back onto the queue only if it is still on the intermediate list and its job still
# says queued (a horse that marked it started in the meantime keeps it).
_REQUEUE = """
if redis.call('HGET', KEYS[3], 'status') ~= 'queued' then return 0 end
if redis.call('LREM', KEYS[1], 1, ARGV[1]) == 0 then return 0 end
redis.call('LPUSH', KEYS[2], ARGV[1])
redis.call('HDEL', KEYS[4], ARGV[1])
return 1
"""


# How long a dependent may sit in rq's ready registry before a sweep enqueues it: the job that ended
# enqueues its dependents milliseconds after it moved them there.
READY_OVERDUE_S = 2.0

# How long after a job failed, was canceled or stopped the jobs still waiting on it count as forgotten:
# its failure callback ends them milliseconds after.
ORPHAN_AFTER_S = 5.0

# How long a sweep waits for a worker's cleaning of the registries (milliseconds, as a rule) before it
# takes the lock as one a killed worker left behind.
SWEEP_WAIT_S = 2.0


@contextlib.contextmanager
def _sweeping(connection: redis.Redis, queue_name: str) -> Iterator[None]:
    """rq's maintenance lock of the queue, which a worker holds while it cleans its registries (at its
    start, among others), held while jobs are handed back: two sweeps at once each handed back one
    abandoned job, which then ran twice (a launcher restarted while a training ran, 2026-12-24). A lock
    held past `SWEEP_WAIT_S` is a killed holder's (rq's own lasts 15 minutes) and is taken over."""
    key = Queue(queue_name, connection=connection, serializer=JSONSerializer).registry_cleaning_key
    deadline = time.monotonic() + SWEEP_WAIT_S
    while not connection.set(key, 1, nx=True, ex=60):
        if time.monotonic() >= deadline:
            connection.set(key, 1, ex=60)
            break
        time.sleep(0.02)
    try:
        yield
    finally:
        connection.delete(key)


def recover(
    connection: redis.Redis, queue_name: str, dead_workers: Collection[str] | None = None,
    running: Collection[str] = (),
) -> int:
    """Hand back the jobs that no live worker runs, as rq's own cleanup of abandoned jobs does (retried
    if it has retries left, else failed with its cause, and its dependents told), now rather than at
    rq's 10-minute maintenance. `dead_workers`: only the jobs those workers had started (a worker that
    died). None, at start: every started job but those of the `running` workers (a killed launcher's,
    adopted). Where none runs, a dead scheduler's lock goes too, so the new worker's scheduler moves
    due retries at once, and so do jobs a worker took but never started. Returns the jobs handed back."""
    with _sweeping(connection, queue_name):
        return _recover(connection, queue_name, dead_workers, running)


def _recover(
    connection: redis.Redis, queue_name: str, dead_workers: Collection[str] | None, running: Collection[str]
) -> int:
    from rq.registry import StartedJobRegistry
    from rq.scheduler import RQScheduler

    queue = Queue(queue_name, connection=connection, serializer=JSONSerializer)
    registry = StartedJobRegistry(queue=queue)
    expired: dict[str, float] = {}
    for raw in connection.zrange(registry.key, 0, -1):
        member = text(raw)
        if dead_workers is not None or running:
            try:
                job = Job.fetch(registry.parse_job_id(member), connection=connection, serializer=JSONSerializer)
            except NoSuchJobError:
                continue
            runs_on = job.worker_name not in dead_workers if dead_workers is not None else job.worker_name in running
            if runs_on:
                continue
        expired[member] = 0.0  # expired long ago: the cleanup below takes it
    if expired:
        connection.zadd(registry.key, dict(expired), xx=True)
        registry.cleanup(timestamp=1.0)
    if dead_workers is None and not running:
        connection.delete(RQScheduler.get_locking_key(queue_name))
        handed = requeue_taken(connection, queue_name, min_age_s=0.0) + enqueue_ready(connection, queue_name, 0.0)
        return len(expired) + handed
    return len(expired)


def requeue_taken(connection: redis.Redis, queue_name: str, min_age_s: float = 10.0) -> int:
    """Put back at the head of the queue the jobs a worker took off it but whose work horse never
    marked them started, once they have sat on the intermediate list `min_age_s` since this function
    first saw them there (a live worker forks and starts in milliseconds; 0 when no worker runs).
    Sightings live in a hash of our own, dropped as soon as a job leaves the list, so a job taken again
    later (a retry) starts afresh. Returns how many."""
    queue = Queue(queue_name, connection=connection, serializer=JSONSerializer)
    taken = queue.intermediate_queue
    seen = f"oraclenet:{queue_name}:taken-seen"
    script = connection.register_script(_REQUEUE)
    on_list = taken.get_job_ids()
    gone = set(map(text, connection.hkeys(seen))) - set(on_list)
    if gone:
        connection.hdel(seen, *gone)
    now = time.time()
    moved = 0
    for job_id in on_list:
        if min_age_s > 0:
            connection.hsetnx(seen, job_id, now)
            first = connection.hget(seen, job_id)
            if first is None or now - float(first) < min_age_s:
                continue
        keys = [taken.key, queue.key, Job.key_for(job_id), seen]
        moved += int(script(keys=keys, args=[job_id]))
    return moved


def enqueue_ready(connection: redis.Redis, queue_name: str, min_age_s: float = READY_OVERDUE_S) -> int:
    """Put on the queue the dependents that have sat in rq's ready registry for `min_age_s` or more
    (their dependencies met, their enqueue cut short), by rq's own enqueue of ready jobs, which
    enqueues each one once however many sweeps and workers race for it. Returns how many."""
    from rq.registry import ReadyJobRegistry

    queue = Queue(queue_name, connection=connection, serializer=JSONSerializer)
    registry = ReadyJobRegistry(queue=queue)
    due = [registry.parse_job_id(text(raw))
           for raw in connection.zrangebyscore(registry.key, 0, time.time() - min_age_s)]
    return len(registry.enqueue_jobs(due)) if due else 0


def end_orphans(connection: redis.Redis, queue_name: str, min_age_s: float = ORPHAN_AFTER_S) -> int:
    """Cancel, with the cause, the jobs that wait on a job that ended without success `min_age_s` ago
    or more (failed, canceled or stopped), or that is gone: rq runs a dependent only once its
    dependencies succeed, so they would wait forever. Returns how many waiting jobs it found so."""
    from rq.registry import DeferredJobRegistry

    from runtime.cancellation import end_waiting

    queue = Queue(queue_name, connection=connection, serializer=JSONSerializer)
    ended = 0
    for job_id in DeferredJobRegistry(queue=queue).get_job_ids():
        job = fetch(connection, job_id)
        if job is None or job.get_status(refresh=False) != JobStatus.DEFERRED:
            continue
        for dependency_id in job._dependency_ids:
            dependency = fetch(connection, dependency_id)
            status = None if dependency is None else dependency.get_status(refresh=False)
            if dependency is None:
                reason = f"the job it waited for is gone: {dependency_id}"
            elif status in _UNSUCCESSFUL and _ended_before(dependency, min_age_s):
                reason = f"a job it waited for ended {status.value}: {dependency_id}"
            else:
                continue
            end_waiting(connection, [job.id], reason)
            ended += 1
            break
    return ended


_UNSUCCESSFUL = (JobStatus.FAILED, JobStatus.CANCELED, JobStatus.STOPPED)


def _ended_before(job: Job, age_s: float) -> bool:
    ended = job.ended_at
    if ended is None:
        return True
    if ended.tzinfo is None:  # rq writes UTC
        ended = ended.replace(tzinfo=UTC)
    return (datetime.now(UTC) - ended).total_seconds() >= age_s


def _still_started(connection: redis.Redis, job_id: str) -> bool:
    try:
        job = Job.fetch(job_id, connection=connection, serializer=JSONSerializer)
    except NoSuchJobError:
        return False
    return job.get_status(refresh=False) == "started"


def tend(
    connection: redis.Redis, queue_name: str, running: Collection[str] = (), overdue_s: float = 3.0,
    intermediate_overdue_s: float = 10.0,
) -> dict[str, int]:
    """What rq's own maintenance would do in minutes, done in seconds (the launcher calls this every few):
    retries due more than `overdue_s` ago that no scheduler moved (its worker died holding the lock, or
    Redis restarted under it) are moved onto the queue, and started jobs whose worker is neither
    registered with rq nor among the `running` workers the caller knows are alive are handed back, and
    so are started jobs whose heartbeat expired, and jobs taken off the queue that no horse started
    within `intermediate_overdue_s`; dependents left ready but never enqueued (`enqueue_ready`), and
    waiting jobs whose dependency failed (`end_orphans`)."""
    with _sweeping(connection, queue_name):
        return _tend(connection, queue_name, running, overdue_s, intermediate_overdue_s)


def _tend(
    connection: redis.Redis, queue_name: str, running: Collection[str], overdue_s: float,
    intermediate_overdue_s: float,
) -> dict[str, int]:
    from rq import Worker
    from rq.registry import ScheduledJobRegistry, StartedJobRegistry
    from rq.scheduler import RQScheduler

    queue = Queue(queue_name, connection=connection, serializer=JSONSerializer)
    moved = 0
    due = ScheduledJobRegistry(queue=queue).get_jobs_to_schedule(int(time.time() - overdue_s))  # type: ignore[no-untyped-call]
    if due:
        connection.delete(RQScheduler.get_locking_key(queue_name))  # a live scheduler would have moved them
        scheduler = RQScheduler([queue_name], connection=connection, serializer=JSONSerializer)
        if scheduler.acquire_locks():  # type: ignore[no-untyped-call]
            scheduler.enqueue_scheduled_jobs()  # type: ignore[no-untyped-call]
            scheduler.release_locks()  # type: ignore[no-untyped-call]
            moved = len(due)
    registry = StartedJobRegistry(queue=queue)
    # Started jobs whose worker stopped beating their heartbeat (`runtime.worker.HEARTBEAT_S`): a worker
    # gone, or a job whose end a Redis restart rolled back (its append-only file keeps all but the last
    # second), so that it says started though no worker runs it. Retried (at the head) or failed.
    expired = registry.get_expired_job_ids(time.time())
    stale = sum(1 for job_id in expired if _still_started(connection, job_id))  # cleanup skips ended ones
    if expired:
        registry.cleanup()
    live = {w.name for w in Worker.all(connection=connection)} | set(running)
    orphans = set()
    for raw in connection.zrange(registry.key, 0, -1):
        member = text(raw)
        with contextlib.suppress(NoSuchJobError):
            job = Job.fetch(registry.parse_job_id(member), connection=connection, serializer=JSONSerializer)
            if job.worker_name and job.worker_name not in live:
                orphans.add(job.worker_name)
    handed = stale + (_recover(connection, queue_name, orphans, ()) if orphans else 0)
    handed += requeue_taken(connection, queue_name, min_age_s=intermediate_overdue_s)
    return {"moved": moved, "handed_back": handed, "ready": enqueue_ready(connection, queue_name),
            "orphans": end_orphans(connection, queue_name)}
