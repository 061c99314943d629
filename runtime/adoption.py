"""What a launcher leaves for the next one. Killed outright (SIGKILL, the OOM killer), a launcher runs
none of its shutdown, and its children go on: the API answering `/plan`, the embedded Redis, and the
workers with the jobs they run. It notes them under `data/run/` (the Redis under `data/redis/`), and
the next launcher on the same data folder adopts each one that still runs what it would have started,
so a launcher's death cuts no job short and runs none twice. What it would not have started (another
port, another Redis) it stops; a worker it stops has its jobs handed back by the launcher's recovery."""

from __future__ import annotations

import contextlib
import json
import logging
import os
import signal
from dataclasses import dataclass
from pathlib import Path

from oraclenet import atomic
from runtime.processes import Adopted, alive, kill_group, noted_redis, started_as

__all__ = [
    "API_MARKER", "LauncherRunning", "NotedWorker", "adopt_api", "adopt_workers", "api_note", "end_leftovers",
    "hold_folder", "launcher_note", "note_api", "note_launcher", "note_workers", "noted_workers", "workers_note",
]

log = logging.getLogger("oraclenet.up")

API_MARKER = b"service.app:create_app"  # the API's app factory, in its command line (`runtime.launcher`)
_WORKER_MARKER = b"workers"  # `python -m workers`


class LauncherRunning(RuntimeError):
    """Another launcher already runs on this data folder: two would each adopt and restart the same
    processes."""


def hold_folder(data_dir: Path) -> int:
    """Take the data folder for this launcher (an exclusive lock the kernel drops when the launcher
    dies, however it dies), or raise LauncherRunning. Returns the lock's file descriptor, held open."""
    import fcntl

    path = data_dir / "run" / "launcher.lock"
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)  # not inherited: children are started with close_fds
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise LauncherRunning(f"another `oraclenet up` runs on the data folder {data_dir}") from None
    return fd


def launcher_note(data_dir: Path) -> Path:
    """Where a launcher notes its pid once it has adopted or started every child (tests wait for it)."""
    return data_dir / "run" / "launcher.json"


def note_launcher(data_dir: Path) -> None:
    atomic.write_text(launcher_note(data_dir), json.dumps({"pid": os.getpid()}))


def api_note(data_dir: Path) -> Path:
    """Where a launcher notes its API (pid, host, port), for the next launcher to adopt it."""
    return data_dir / "run" / "api.json"


def note_api(path: Path, pid: int, host: str, port: int, processes: int) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic.write_text(path, json.dumps({"pid": pid, "host": host, "port": port, "processes": processes}))


def adopt_api(path: Path, host: str, port: int, redis_url: str, processes: int) -> Adopted | None:
    """The API a killed launcher left serving, if it serves what this launcher would start: the same
    command, host, port, processes and Redis. One that differs is stopped (SIGINT: uvicorn finishes the
    requests in flight), so this launcher's own can bind."""
    try:
        noted = json.loads(path.read_text())
        pid = int(noted["pid"])
        cmdline, its_redis = started_as(pid)
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if not alive(pid) or not any(API_MARKER in part for part in cmdline):
        return None  # gone, or the pid was reused by something else
    same = (noted.get("host"), noted.get("port"), noted.get("processes", 1)) == (host, port, processes)
    api = Adopted(pid)
    if same and its_redis == redis_url:
        log.info("adopted the API (pid %s) a previous launcher left serving", pid)
        return api
    log.warning("stopping the API (pid %s) a previous launcher left with other settings", pid)
    api.send_signal(signal.SIGINT)
    with contextlib.suppress(Exception):
        api.wait(8.0)
    if api.poll() is None:
        kill_group(pid)
    return None


@dataclass(frozen=True)
class NotedWorker:
    pid: int  # also its process group: a worker runs in a session of its own
    name: str  # its rq name: the jobs it started say it


def workers_note(data_dir: Path) -> Path:
    """Where a launcher notes its workers (pid and name; its warm spare is not among them)."""
    return data_dir / "run" / "workers.json"


def note_workers(path: Path, workers: list[NotedWorker]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic.write_text(path, json.dumps([{"pid": w.pid, "name": w.name} for w in workers]))


def _read_workers(data_dir: Path) -> list[NotedWorker]:
    try:
        entries = json.loads(workers_note(data_dir).read_text())
        return [NotedWorker(int(e["pid"]), str(e["name"])) for e in entries]
    except (OSError, ValueError, TypeError, KeyError):  # none yet, or not what a launcher writes
        return []


def noted_workers(data_dir: Path) -> list[int]:
    """The pids of the workers the launcher on `data_dir` last noted; [] if none."""
    return [w.pid for w in _read_workers(data_dir)]


def _is_worker(pid: int) -> tuple[bool, str]:
    """Whether `pid` runs a worker (not a reused pid, and not a zombie), and the Redis URL it uses."""
    try:
        cmdline, its_redis = started_as(pid)
    except OSError:
        return False, ""
    return alive(pid) and b"-m" in cmdline and _WORKER_MARKER in cmdline, its_redis


def adopt_workers(data_dir: Path, redis_url: str, wanted: int) -> tuple[list[NotedWorker], list[NotedWorker]]:
    """The workers a killed launcher left running on `redis_url` (at most `wanted`, in its order), which
    go on with their jobs, now this launcher's; and those told to stop after their job (rq's warm
    shutdown), being more than `wanted`: their jobs are not to be handed back either. A worker that
    uses another Redis is killed with its work horse (its jobs are handed back where it started them)."""
    kept: list[NotedWorker] = []
    draining: list[NotedWorker] = []
    for worker in _read_workers(data_dir):
        ours, its_redis = _is_worker(worker.pid)
        if not ours:
            continue
        if its_redis != redis_url:
            log.warning("ended the worker %s (pid %s) a previous launcher left on another Redis", worker.name,
                        worker.pid)
            kill_group(worker.pid)
        elif len(kept) < wanted:
            log.info("adopted the worker %s (pid %s) a previous launcher left", worker.name, worker.pid)
            kept.append(worker)
        else:
            log.info("stopping the worker %s (pid %s) a previous launcher left: more than wanted", worker.name,
                     worker.pid)
            with contextlib.suppress(ProcessLookupError):
                os.kill(worker.pid, signal.SIGTERM)
            draining.append(worker)
    return kept, draining


def end_leftovers(data_dir: Path) -> None:
    """SIGKILL what a killed launcher left running on `data_dir` (its API, workers, spare and embedded
    Redis), for tests and benchmarks that kill launchers and start none after."""
    from runtime.standby import spare_note

    pids: list[int] = []
    with contextlib.suppress(OSError, ValueError, KeyError, TypeError):
        pid = int(json.loads(api_note(data_dir).read_text())["pid"])
        if API_MARKER in Path(f"/proc/{pid}/cmdline").read_bytes():  # not a reused pid
            pids.append(pid)
    pids += [w.pid for w in _read_workers(data_dir) if _is_worker(w.pid)[0]]
    with contextlib.suppress(OSError, ValueError, KeyError, TypeError):
        pid = int(json.loads(spare_note(data_dir).read_text())["pid"])
        if _is_worker(pid)[0]:
            pids.append(pid)
    redis = noted_redis(data_dir / "redis")
    pids += [redis[0]] if redis is not None else []
    for pid in pids:
        kill_group(pid)
