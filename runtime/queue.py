"""The job queue as the API uses it: connect, enqueue, look up, list and view jobs (cancel them:
`runtime.cancellation`).

Jobs are serialised with JSON (never pickle): arguments are names and primitives, results are plain
JSON summaries, so nothing read back from Redis can execute code.
"""

from __future__ import annotations

import re
import time
import uuid
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

import redis
from rq import Callback, Queue, Retry
from rq.exceptions import InvalidJobOperation, NoSuchJobError
from rq.job import Job, JobStatus, validate_job_id
from rq.serializers import JSONSerializer

from runtime.settings import Settings

if TYPE_CHECKING:  # the launcher imports this module: not the core's specs (and their meshes) at its start
    from oraclenet.spec import AggregationSettings, OracleSettings

KINDS = ("dataset", "train", "benchmark", "pipeline")
# What runs: a "dataset" is a grid job (grid oracles only), one job per shard and a merge job; a
# "pipeline" is a dataset and then a train job.
FUNCTIONS = {
    "grid": "workers.jobs.grid",
    "dataset_shard": "workers.jobs.dataset_shard",
    "merge": "workers.jobs.merge",
    "train": "workers.jobs.train",
    "benchmark": "workers.jobs.benchmark",
    "collect": "workers.jobs.collect",
    "finetune": "workers.jobs.finetune",
}
# Jobs whose failure must end the jobs waiting on them (rq would leave those deferred forever).
_FEEDERS = frozenset({"grid", "dataset_shard", "merge", "collect", "train", "finetune"})
_WRITERS = _FEEDERS  # the job kinds that write an environment's dataset or models
# The keyword parameters each job function takes (besides `env`).
PARAMS: dict[str, frozenset[str]] = {
    "dataset": frozenset({"paths"}),
    "train": frozenset(),
    "benchmark": frozenset({"queries"}),
    "pipeline": frozenset({"paths"}),
}
MAX_JOB_ID = 64
# Every job the API enqueues, by enqueue time, in sorted sets named after the queue: one of all, one per
# environment (`job_index`). GET /jobs pages through it; deleting an environment finds all its jobs in it.
# Kinds that write an environment's dataset or models: one such request at a time per environment.
EXCLUSIVE = frozenset({"dataset", "train", "pipeline"})
# The statuses of a job that has ended.
ENDED = {JobStatus.FINISHED, JobStatus.FAILED, JobStatus.CANCELED, JobStatus.STOPPED}


# How long a worker's client keeps trying while Redis is away: 0.05, 0.1, ... 1 s apart, about 10 s in all.
# A killed embedded Redis is back in about a second; without retries (redis-py gives a client made from a
# URL none), the first refused connection crashed the worker, and its job started over seconds later.
PATIENT_RETRIES = 14


def connect(url: str, patient: bool = False) -> redis.Redis:
    """A client for `url`: redis://, rediss:// or unix:///path/to/socket (bytes, as rq needs). `patient`
    (the workers): commands wait out a Redis restart; otherwise (the API) they fail at once, and the
    caller answers 503."""
    options: dict[str, Any] = {}
    if patient:
        from redis.backoff import ExponentialBackoff
        from redis.retry import Retry

        options = {"retry": Retry(ExponentialBackoff(cap=1.0, base=0.05), PATIENT_RETRIES),
                   "retry_on_error": [redis.ConnectionError, redis.TimeoutError]}
    return redis.Redis.from_url(url, socket_connect_timeout=5, health_check_interval=30, **options)


def get_queue(connection: redis.Redis, settings: Settings) -> Queue:
    return Queue(settings.queue_name, connection=connection, serializer=JSONSerializer)


def enqueue(
    queue: Queue,
    settings: Settings,
    kind: str,
    env: str,
    params: dict[str, Any],
    oracle: OracleSettings | None = None,
    aggregation: AggregationSettings | None = None,
) -> list[Job]:
    """Enqueue a job of `kind` for environment `env`, whose spec has `oracle` settings. A "dataset" is
    one job per shard of `oracle.shards`, which any number of workers run side by side (after one grid
    job, for a sharded grid oracle), and a merge job that depends on all of them; a "pipeline" adds a
    train job that depends on the merge, then, for each of `aggregation.rounds`, its collect shards and
    the fine-tune that depends on them. Returns the jobs in the order they will run (the pipeline's last
    is its final model). Raises ValueError for an unknown kind or parameter."""
    from oraclenet.spec import OracleSettings

    oracle = oracle or OracleSettings()
    shards = oracle.shards
    grid = oracle.kind == "grid" and shards > 1
    if kind not in KINDS:
        raise ValueError(f"unknown job kind {kind!r} (expected one of {', '.join(KINDS)})")
    given = {k: v for k, v in params.items() if v is not None}
    unknown = set(given) - PARAMS[kind]
    if unknown:
        raise ValueError(f"a {kind} job takes no parameter(s) {', '.join(sorted(unknown))}")

    request = uuid.uuid4().hex  # the jobs of this submission, which a cancel ends together

    def one(job_kind: str, args: tuple[Any, ...], kwargs: dict[str, Any], depends_on: list[Any] | None = None) -> Job:
        label = f"{job_kind} {env}" + (f" {args[1]}/{shards}" if job_kind == "dataset_shard" else "")
        if job_kind in ("collect", "finetune"):
            label += f" round {args[1]}" + (f" {args[2]}/{args[3]}" if job_kind == "collect" else "")
        return queue.enqueue_call(
            FUNCTIONS[job_kind],
            args=args,
            kwargs=kwargs,
            timeout=settings.job_timeout_s,
            result_ttl=settings.result_ttl_s,
            failure_ttl=settings.failure_ttl_s,
            retry=retry_policy(settings),
            depends_on=depends_on or None,
            on_failure=Callback("workers.jobs.on_failure") if job_kind in _FEEDERS else None,
            meta={"kind": job_kind, "env": env, "stage": "queued", "progress": 0.0, "request": request},
            description=label,
        )

    if kind in ("dataset", "pipeline"):
        jobs: list[Job] = [one("grid", (env,), {})] if grid else []
        run = uuid.uuid4().hex[:16]  # this request's own folder of shards and labelled paths
        jobs += _dataset_and_training(one, kind, env, shards, {**given, "run": run}, aggregation, list(jobs))
    else:
        jobs = [one(kind, (env,), given)]
    now = time.time()
    index = {job.id: now + i * 1e-6 for i, job in enumerate(jobs)}  # in the order they were made
    with queue.connection.pipeline() as p:
        p.zadd(job_index(queue), dict(index))
        p.zadd(job_index(queue, env), dict(index))
        p.execute()
    return jobs


def retry_policy(settings: Settings) -> Retry | None:
    """How a job cut short (its process killed, or an exception) runs again: `job_retries` times, each
    retry at the head of the queue, so the next free worker takes it before the backlog. None where no
    retries are set: rq refuses Retry(max=0)."""
    if settings.job_retries <= 0:
        return None
    return Retry(max=settings.job_retries, interval=settings.retry_interval_s, enqueue_at_front=True)


def _dataset_and_training(
    one: Any, kind: str, env: str, shards: int, given: dict[str, Any], aggregation: AggregationSettings | None,
    after: list[Job],
) -> list[Job]:
    """The shard and merge jobs of a dataset (after the jobs `after`), and for a pipeline its training
    and aggregation rounds."""
    shard_jobs = [one("dataset_shard", (env, i, shards), given, depends_on=after) for i in range(shards)]
    jobs = [*shard_jobs, one("merge", (env, shards), given, depends_on=shard_jobs)]
    if kind == "pipeline":
        jobs.append(one("train", (env,), {}, depends_on=[jobs[-1]]))
        from oraclenet.spec import AggregationSettings

        rounds = aggregation or AggregationSettings()
        run = {"run": given["run"]}
        for k in range(1, rounds.rounds + 1):
            n = rounds.shards
            collects = [one("collect", (env, k, i, n), run, depends_on=[jobs[-1]]) for i in range(n)]
            jobs += [*collects, one("finetune", (env, k, n), run, depends_on=collects)]
    return jobs


def text(member: Any) -> str:
    """A member read back from Redis (bytes, as rq's connection returns them) as a string."""
    return member.decode() if isinstance(member, bytes) else str(member)


def job_index(queue: Queue, env: str | None = None) -> str:
    """The key of the queue's index of jobs (of `env`'s jobs, given one)."""
    return f"oraclenet:{queue.name}:jobs" + (f":{env}" if env is not None else "")


def exclusive(queue: Queue, env: str, kind: str) -> str | None:
    """The id of the unfinished job that keeps a `kind` request for `env` from starting (a dataset,
    training or pipeline already under way: they write the same files), else None."""
    if kind not in EXCLUSIVE:
        return None
    connection = queue.connection
    ids = [text(raw) for raw in connection.zrevrange(job_index(queue, env), 0, 199)]
    for job in Job.fetch_many(ids, connection=connection, serializer=JSONSerializer):  # one round trip
        if job is not None and job.meta.get("kind") in _WRITERS and job.get_status(refresh=False) not in ENDED:
            return str(job.id)
    return None


def pending(queue: Queue, env: str | None = None, newest: int = 1000) -> int:
    """Jobs not ended yet, of `env` or of all environments, among the `newest` indexed."""
    connection = queue.connection
    key = job_index(queue, env)
    ids = [text(r) for r in connection.zrevrange(key, 0, newest - 1)]
    jobs = [j for j in Job.fetch_many(ids, connection=connection, serializer=JSONSerializer) if j]
    return sum(1 for j in jobs if j.get_status(refresh=False) not in ENDED)


def fetch(connection: redis.Redis, job_id: str) -> Job | None:
    """The job with this id, or None if there is none (or the id is not a valid rq id)."""
    if not isinstance(job_id, str) or len(job_id) > MAX_JOB_ID:
        return None
    try:
        validate_job_id(job_id)
    except (TypeError, ValueError):
        return None
    try:
        return Job.fetch(job_id, connection=connection, serializer=JSONSerializer)
    except NoSuchJobError:
        return None


def list_jobs(queue: Queue, limit: int = 50, before: float | None = None) -> tuple[list[Job], float | None]:
    """Up to `limit` jobs, newest (by enqueue time) first, enqueued before `before` (a cursor: the
    previous page's last), read from the index without touching any other job; and the next cursor
    (None on the last page). Jobs whose records have expired leave the index as they are met."""
    connection = queue.connection
    index = job_index(queue)
    cursor = f"({before}" if before is not None else "+inf"
    out: list[Job] = []
    while len(out) < limit:
        rows: list[Any] = list(connection.zrevrangebyscore(index, cursor, "-inf", start=0, num=limit - len(out),
                                                           withscores=True))
        if not rows:
            return out, None
        ids = [text(r) for r, _ in rows]
        found = Job.fetch_many(ids, connection=connection, serializer=JSONSerializer)
        gone = [i for i, job in zip(ids, found) if job is None]
        if gone:
            connection.zrem(index, *gone)
        out += [job for job in found if job is not None]
        cursor = f"({rows[-1][1]}"
    last = connection.zscore(index, out[-1].id) if out else None
    more = last is not None and connection.zcount(index, "-inf", f"({last}") > 0
    return out, (float(last) if more and last is not None else None)


def _iso(moment: datetime | None) -> str | None:
    return moment.isoformat() if moment else None


# When a stop was asked for, as a field of the job's own hash beside rq's: rq records no end of a stopped
# job. Not in its meta, which the work horse's progress reports write whole from their own copy: a report
# just after the stop was asked for dropped it there, and the stopped job showed no end.
_STOP_ASKED = "oraclenet_stop_asked_at"


def note_stop_asked(job: Job) -> None:
    """Record now as when a stop of `job` was asked for (its `ended_at` once stopped)."""
    job.connection.hset(job.key, _STOP_ASKED, repr(time.time()))


def _stopped_at(job: Job) -> str | None:
    """When a stop of `job` was asked for (`note_stop_asked`), for a stopped job rq gives no end."""
    asked = job.connection.hget(job.key, _STOP_ASKED)
    return datetime.fromtimestamp(float(asked), tz=UTC).isoformat() if asked is not None else None


def job_view(job: Job) -> dict[str, Any]:
    """What the API shows of a job: status, progress fields from its meta, result or error."""
    status: JobStatus | None
    try:
        job.refresh()  # type: ignore[no-untyped-call]  # status, meta and timestamps as they are now
        status = job.get_status(refresh=False)
    except (InvalidJobOperation, NoSuchJobError):  # expired or deleted meanwhile
        status = None
    meta = dict(job.meta)
    status_text = status.value if isinstance(status, JobStatus) else (str(status) if status else "unknown")
    result: Any = None
    error: str | None = None
    traceback: str | None = None
    latest = job.latest_result()
    if latest is not None:
        if latest.type == latest.Type.SUCCESSFUL and status == JobStatus.FINISHED:
            result = _scrubbed(latest.return_value)
        elif latest.type in (latest.Type.FAILED, latest.Type.STOPPED, latest.Type.MAX_RETRIES_EXCEEDED):
            traceback = latest.exc_string
    if status in (JobStatus.FAILED, JobStatus.STOPPED) and traceback:
        lines = [line for line in traceback.strip().splitlines() if line.strip()]
        error = without_paths(lines[-1].strip()) if lines else None
    elif status == JobStatus.STOPPED:
        error = "stopped on request"
    elif status == JobStatus.CANCELED:
        error = meta.get("error") or "canceled before it ran"
    progress = meta.get("progress", 0.0)
    if status == JobStatus.FINISHED:
        progress = 1.0
    return {
        "id": job.id,
        "kind": meta.get("kind"),
        "env": meta.get("env"),
        "status": status_text,
        "stage": meta.get("stage"),
        "progress": progress,
        "loss": meta.get("loss"),
        "val_loss": meta.get("val_loss"),
        "epoch": meta.get("epoch"),
        "epochs": meta.get("epochs"),
        "eta_s": None if status in ENDED - {JobStatus.FINISHED} else meta.get("eta_s"),  # it will not end
        "message": meta.get("message"),
        "result": result,
        "error": error,
        "traceback": traceback,
        "enqueued_at": _iso(job.enqueued_at),
        "started_at": _iso(job.started_at),
        "ended_at": _iso(job.ended_at) if job.ended_at or status != JobStatus.STOPPED else _stopped_at(job),
        # Read from the job's own hash (the `dependency_ids` property reads a set that may be gone).
        "depends_on": list(job._dependency_ids),
    }


_PATH = re.compile(r"(?:/[\w.@+-]+)+/([\w.@+-]+)")


def _scrubbed(value: Any) -> Any:
    """A job's result with `without_paths` applied to every string in it (the files it wrote)."""
    if isinstance(value, str):
        return without_paths(value)
    if isinstance(value, dict):
        return {k: _scrubbed(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_scrubbed(v) for v in value]
    return value


def without_paths(text: str) -> str:
    """`text` with every absolute path cut to its last part: a job's cause, shown to any client, names
    no folder of this machine (the full traceback stays in the worker's log and the job's record)."""
    return _PATH.sub(r"\1", text)
