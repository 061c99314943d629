from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Query, Response, status

from service.deps import Authorised, CatalogDep, QueueDep, RedisDep, SettingsDep
from service.errors import ApiError
from service.errors import ErrorCode as E
from service.examples import examples, json_content
from service.schemas import JobList, JobOut, JobRequest, errors, links

router = APIRouter(tags=["jobs"])

_FINAL = {"finished", "failed", "canceled", "stopped"}


def _out(job: Any) -> JobOut:
    from runtime.queue import job_view

    view = job_view(job)  # keys the worker side adds before JobOut has them must not turn into a 500
    return JobOut.model_validate({k: v for k, v in view.items() if k in JobOut.model_fields})


def _fetch(connection: Any, job_id: str) -> Any:
    from runtime.queue import fetch

    job = fetch(connection, job_id)
    if job is None:
        raise ApiError("UNKNOWN_JOB", f"no job with id {job_id!r}")
    return job


@router.post(
    "/environments/{name}/jobs",
    status_code=status.HTTP_202_ACCEPTED,
    response_model=JobOut,
    responses={
        202: {
            "content": json_content("job_deferred", "job_queued"),
            "links": links("job_id", "$response.body#/id", {
                "getJob": "poll the job (for a pipeline, its last stage) until it has ended",
                "cancelJob": "cancel it while it waits, or stop it while it runs",
                "deleteJob": "forget it",
            }),
        },
        **errors(
            E.UNAUTHORIZED, E.UNKNOWN_ENVIRONMENT, E.MODEL_NOT_TRAINED, E.JOB_CONFLICT, E.PAYLOAD_TOO_LARGE,
            E.VALIDATION_ERROR, E.LIMIT_EXCEEDED, E.QUOTA_EXCEEDED, E.QUEUE_UNAVAILABLE,
        ),
    },
    dependencies=[Authorised],
    operation_id="submitJob",
    summary="Queue dataset generation, training, a benchmark, or a pipeline (dataset then train)",
)
def submit_job(
    name: str,
    body: Annotated[JobRequest, Body(openapi_examples=examples("job_request_pipeline", "job_request_benchmark"))],
    catalog: CatalogDep,
    settings: SettingsDep,
    queue: QueueDep,
    response: Response,
) -> JobOut:
    """Queue work on an environment's rq workers. A `pipeline` runs the oracle's dataset (as shards),
    merges it, trains the network and runs the spec's data-aggregation rounds; the answer, and
    `Location`, are its last job, whose `depends_on` leads back through the others. One dataset,
    training or pipeline per environment at a time (409 `JOB_CONFLICT` names the running one).
    A finished job run again changes nothing: the same inputs never make a second model."""
    from runtime.queue import enqueue

    spec = catalog.get(name)  # 404 before anything reaches the queue
    if body.paths is not None and body.kind not in ("dataset", "pipeline"):
        raise ApiError("VALIDATION_ERROR", f"`paths` applies to dataset and pipeline jobs, not {body.kind}", "paths")
    if body.kind == "benchmark" and catalog.store.active_version(spec.name) is None:
        raise ApiError("MODEL_NOT_TRAINED", f"{name!r} has no trained model to benchmark; submit a pipeline first")
    if body.paths is not None and body.paths < spec.oracle.shards:
        raise ApiError(
            "VALIDATION_ERROR", f"paths is {body.paths}; {name!r} makes its dataset in {spec.oracle.shards} shards, "
            "so it needs at least that many", "paths",
        )
    if body.paths is not None and body.paths > settings.max_paths:
        raise ApiError("LIMIT_EXCEEDED", f"paths is {body.paths}; at most {settings.max_paths}", "paths")
    if body.queries > settings.max_benchmark_queries:
        raise ApiError(
            "LIMIT_EXCEEDED", f"queries is {body.queries}; at most {settings.max_benchmark_queries}", "queries"
        )
    from runtime.queue import exclusive, pending

    running = exclusive(queue, name, body.kind)
    if running is not None:
        raise ApiError("JOB_CONFLICT", f"{name!r} already has a dataset, training or pipeline under way (job "
                       f"{running}); wait for it or cancel it", "kind", headers={"Location": f"/jobs/{running}"})
    for scope, count, cap in (
        (f"environment {name!r}", pending(queue, name), settings.max_pending_jobs_per_env),
        ("the service", pending(queue), settings.max_pending_jobs),
    ):
        if count >= cap:
            raise ApiError("QUOTA_EXCEEDED", f"{scope} has {count} jobs not ended yet; at most {cap}",
                           headers={"Retry-After": str(settings.retry_after_s)})
    params: dict[str, Any] = {}
    if body.kind in ("dataset", "pipeline") and body.paths is not None:
        params["paths"] = body.paths
    if body.kind == "benchmark":
        params["queries"] = body.queries
    jobs = enqueue(queue, settings, body.kind, name, params, spec.oracle, spec.aggregation)
    last = jobs[-1]
    response.headers["Location"] = f"/jobs/{last.id}"
    return _out(last)


@router.get(
    "/jobs",
    response_model=JobList,
    responses={
        200: {"content": json_content("job_list")},
        **errors(E.VALIDATION_ERROR, E.QUEUE_UNAVAILABLE),
    },
    operation_id="listJobs",
    summary="Recent jobs, newest first",
)
def list_recent_jobs(
    queue: QueueDep,
    limit: Annotated[int, Query(ge=1, le=500)] = 50,
    before: Annotated[float | None, Query(description="the previous page's `next_before`", ge=0, le=1e11)] = None,
) -> JobList:
    """Jobs of every environment, newest first, `limit` a page; `next_before` fetches the next."""
    from runtime.queue import list_jobs

    jobs, cursor = list_jobs(queue, limit, before)
    return JobList(jobs=[_out(j) for j in jobs], next_before=cursor)


@router.get(
    "/jobs/{job_id}",
    response_model=JobOut,
    responses={
        200: {"content": json_content(
            "job_queued", "job_deferred", "job_started", "job_finished", "job_failed", "job_canceled",
        )},
        **errors(E.UNKNOWN_JOB, E.VALIDATION_ERROR, E.QUEUE_UNAVAILABLE),
    },
    operation_id="getJob",
    summary="Status, stage, progress, loss, ETA, result or error of a job",
)
def get_job(job_id: str, connection: RedisDep) -> JobOut:
    """A job as it stands: `deferred` while the jobs it depends on run, `queued`, `started` (with
    stage, progress, loss and ETA as it trains), then `finished` with its result, or `failed`,
    `canceled` or `stopped` with its cause in `error`."""
    return _out(_fetch(connection, job_id))


@router.post(
    "/jobs/{job_id}/cancel",
    response_model=JobOut,
    responses={
        200: {"content": json_content("job_canceled")},
        **errors(E.UNAUTHORIZED, E.UNKNOWN_JOB, E.JOB_NOT_CANCELLABLE, E.VALIDATION_ERROR, E.QUEUE_UNAVAILABLE),
    },
    dependencies=[Authorised],
    operation_id="cancelJob",
    summary="Cancel a queued job or stop a running one (it stays readable, as canceled or stopped)",
)
def cancel_job(job_id: str, connection: RedisDep) -> JobOut:
    """Cancel a job that waits, or stop one that runs; the jobs that depend on it end too, with the
    cause. A job that has already ended answers 409 `JOB_NOT_CANCELLABLE`."""
    from runtime.cancellation import cancel

    job = _fetch(connection, job_id)
    view = _out(job)
    if view.status in _FINAL:
        raise ApiError("JOB_NOT_CANCELLABLE", f"job {job_id} has already ended ({view.status})")
    cancel(connection, job)
    return _out(_fetch(connection, job_id))


@router.delete(
    "/jobs/{job_id}",
    status_code=status.HTTP_204_NO_CONTENT,
    response_class=Response,
    responses=errors(E.UNAUTHORIZED, E.UNKNOWN_JOB, E.VALIDATION_ERROR, E.QUEUE_UNAVAILABLE),
    dependencies=[Authorised],
    operation_id="deleteJob",
    summary="Forget a job: cancel or stop it if it has not ended, then delete its record (then 404)",
)
def delete_job(job_id: str, connection: RedisDep, queue: QueueDep) -> Response:
    """Cancel or stop the job if it has not ended, then delete its record: `getJob` answers 404 after."""
    from runtime.cancellation import forget

    forget(queue, _fetch(connection, job_id))
    return Response(status_code=status.HTTP_204_NO_CONTENT)
