"""The worker entry point: run one rq worker on the service's queue (`python -m workers`, `oraclenet worker`).

The job functions are named by import path in `runtime.queue.FUNCTIONS`; the worker imports their module
once before it forks, so each job starts warm."""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys

from rq import Worker
from rq.job import Job
from rq.queue import Queue
from rq.serializers import JSONSerializer

from oraclenet.threads import limit_blas_threads
from runtime.processes import die_with_parent
from runtime.queue import FUNCTIONS, connect
from runtime.settings import get_settings

__all__ = ["HEARTBEAT_S", "ServiceWorker", "build_parser", "main"]

# How often a worker tells Redis its job still runs, and how long past a missed beat the job counts as
# abandoned (rq's defaults: 30 s, and 60 s more). A job whose worker vanished, or whose last state a
# Redis restart rolled back, is then handed back within seconds (`runtime.recovery.tend`), not minutes.
HEARTBEAT_S = 2
HEARTBEAT_GRACE_S = 5


class ServiceWorker(Worker):
    """rq's forking worker, with a heartbeat short enough that an abandoned job is seen in seconds, and
    work horses that die with their worker."""

    def main_work_horse(self, job: Job, queue: Queue) -> None:
        # rq puts the horse in a process group of its own, so a SIGKILL of the worker's group misses
        # it, and a parent-death signal does not survive the fork: a worker killed mid-job would leave
        # its horse running the job on, while the launcher hands the job back and it runs a second time.
        parent = os.getppid()
        die_with_parent(signal.SIGKILL)
        if os.getppid() != parent:  # the worker died before the signal was armed
            os._exit(1)
        super().main_work_horse(job, queue)

    def get_heartbeat_ttl(self, job: Job, working_time: float = 0.0) -> int:
        if job.timeout and job.timeout > 0:
            return int(min(job.timeout - working_time, self.job_monitoring_interval)) + HEARTBEAT_GRACE_S
        return int(self.job_monitoring_interval) + HEARTBEAT_GRACE_S


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m workers", description=__doc__)
    parser.add_argument("--url", help="Redis URL (default: the settings' REDIS_URL)")
    parser.add_argument("--queue", help="queue name (default: the settings' queue_name)")
    parser.add_argument("--burst", action="store_true", help="quit when the queue is empty")
    parser.add_argument("--name", help="the worker's name (default: rq's); the launcher names its workers")
    parser.add_argument("--standby", action="store_true",
                        help="import everything, then wait for the worker's name on stdin (the launcher's spare)")
    parser.add_argument("--log-level", default="INFO")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    settings = get_settings()
    url = args.url or settings.redis_url
    if not url:
        print("error: no Redis URL: set REDIS_URL or pass --url (or use `oraclenet up`)", file=sys.stderr)
        return 2

    import torch

    for module in sorted({path.rpartition(".")[0] for path in FUNCTIONS.values()}):
        importlib.import_module(module)  # once here, so that each forked job starts warm

    if settings.worker_torch_threads > 0:
        torch.set_num_threads(settings.worker_torch_threads)
    limit_blas_threads(settings.blas_threads)  # its benchmark jobs plan
    name = args.name
    if args.standby:  # warm now: wait until the launcher needs a worker
        from runtime.standby import spare_note, wait_for_name

        name = wait_for_name(spare_note(settings.data_dir), os.getpid(), sys.stdin.readline)
        if not name:
            return 0  # neither its launcher nor a next one needed it
    connection = connect(url, patient=True)  # a Redis restart is waited out, not a crash
    # The forking rq.Worker on purpose: each job runs in its own work horse process, so a training that
    # crashes, runs out of memory or is stopped dies alone, its memory goes back to the system, and the
    # worker takes the next job (SimpleWorker runs jobs in-process, and cannot run in a thread at all
    # because rq installs signal handlers, which only the main thread may do).
    worker = ServiceWorker(
        [args.queue or settings.queue_name], connection=connection, serializer=JSONSerializer, name=name,
        job_monitoring_interval=HEARTBEAT_S,
    )
    # The scheduler moves retries (Retry(interval=...)) back onto the queue when they are due.
    worker.work(burst=args.burst, with_scheduler=True, logging_level=args.log_level)
    return 0


if __name__ == "__main__":
    sys.exit(main())
