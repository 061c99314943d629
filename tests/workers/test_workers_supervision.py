"""`oraclenet up` keeps its state and its children: jobs survive a stop and a restart, a worker killed
mid-job is restarted and its job handed back, and the embedded Redis is restarted if it dies."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path
from typing import Any

import psutil
import pytest

from runtime.adoption import end_leftovers, launcher_note, noted_workers
from tests.workers.test_workers_launcher import ROOT, _free_port

pytestmark = pytest.mark.skipif(not (ROOT / "models" / "simple1").is_dir(), reason="needs the shipped simple1 model")


def _call(method: str, url: str, body: dict[str, Any] | None = None) -> tuple[int, Any]:
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=10) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"null")


def _until(check: Callable[[], bool], timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if check():
                return
        except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
            pass
        time.sleep(0.2)
    pytest.fail(f"timed out waiting for {what}")


@contextmanager
def _up(
    tmp_path: Path, workers: int, port: int | None = None, folders: tuple[str, str] | None = None
) -> Iterator[tuple[str, subprocess.Popen[bytes]]]:
    """`oraclenet up` in tmp_path, its folders data/ and models/ there by environment variables, or
    given as `--data-dir` and `--models-dir` (relative to it) by `folders`."""
    port = port or _free_port()
    env = {k: v for k, v in os.environ.items()
           if k not in ("REDIS_URL", "ORACLENET_REDIS_URL", "ORACLENET_DATA_DIR", "ORACLENET_MODELS_DIR")}
    env.update(
        ORACLENET_WORKER_TORCH_THREADS="1", OMP_NUM_THREADS="1",
        PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
    )
    flags: list[str] = []
    if folders is None:
        env.update(ORACLENET_DATA_DIR=str(tmp_path / "data"), ORACLENET_MODELS_DIR=str(tmp_path / "models"))
    else:
        flags = ["--data-dir", folders[0], "--models-dir", folders[1]]
    data = tmp_path / (folders[0] if folders else "data")
    exe = shutil.which("oraclenet", path=os.path.dirname(sys.executable)) or "oraclenet"
    launcher = subprocess.Popen([exe, *flags, "up", "--port", str(port), "--workers", str(workers)], cwd=tmp_path,
                                env=env, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        _until(lambda: _call("GET", f"{base}/health")[0] == 200, 60, "the API")
        # An API a killed launcher left answers at once: this launcher is up once it notes itself.
        note = launcher_note(data)
        _until(lambda: json.loads(note.read_text())["pid"] == launcher.pid, 60, "the launcher")
        yield base, launcher
    finally:
        if launcher.poll() is None:
            launcher.send_signal(signal.SIGTERM)
            try:
                launcher.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(launcher.pid, signal.SIGKILL)
                launcher.wait()
                end_leftovers(data)


def _gone(process: psutil.Process) -> bool:
    """Ended: an orphan's zombie waits for init to reap it, and psutil's wait waits for that too."""
    try:
        return not process.is_running() or process.status() == psutil.STATUS_ZOMBIE
    except psutil.Error:
        return True


def _job(base: str, job_id: str) -> dict[str, Any]:
    status, body = _call("GET", f"{base}/jobs/{job_id}")
    assert status == 200, body
    return dict(body)


def _children(launcher: subprocess.Popen[bytes], marker: str) -> list[psutil.Process]:
    """The launcher's own children (not their forks: a worker's scheduler and work horse) whose command
    line holds `marker`."""
    found = []
    for p in psutil.Process(launcher.pid).children():
        try:
            if p.status() != psutil.STATUS_ZOMBIE and marker in " ".join(p.cmdline()):
                found.append(p)
        except psutil.Error:
            continue  # gone, or a zombie not reaped yet
    return found


def test_up_keeps_its_state_in_the_folders_its_flags_name_relative_or_not(tmp_path: Path) -> None:
    # `make run` is `oraclenet up` in the checkout, on the relative default folder `data`: the embedded
    # Redis never started there. And `--data-dir` / `--models-dir` reached neither the API nor the
    # workers, which wrote to ./data whatever the flags said.
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "mine" / "models" / "simple1")
    with _up(tmp_path, workers=0, folders=("mine/data", "mine/models")) as (base, _):
        status, body = _call("POST", f"{base}/plan", {"environment": "simple1", "start": [5, 5], "goal": [95, 95]})
        assert status == 200 and body["planner"] == "oraclenet", body  # the model of --models-dir
        assert (tmp_path / "mine" / "data" / "redis" / "redis.log").exists()
        assert not (tmp_path / "data").exists()


def test_jobs_survive_a_stop_and_a_restart(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "models" / "simple1")
    with _up(tmp_path, workers=1) as (base, _):
        status, done = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 2})
        assert status == 202, done
        _until(lambda: _job(base, done["id"])["status"] == "finished", 120, "the benchmark job")
    with _up(tmp_path, workers=0) as (base, _):
        assert _job(base, done["id"])["status"] == "finished"
        status, waiting = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 2})
        assert status == 202 and _job(base, waiting["id"])["status"] == "queued"
    with _up(tmp_path, workers=0) as (base, _):  # a second stop, a job queued just before it
        assert _job(base, done["id"])["status"] == "finished"
        assert _job(base, waiting["id"])["status"] == "queued"
    with _up(tmp_path, workers=1) as (base, _):  # and a worker takes it up
        _until(lambda: _job(base, waiting["id"])["status"] == "finished", 120, "the queued job")


def _workers(tmp_path: Path) -> set[int]:
    """The launcher's workers, as it notes them (its spare holds no job, and is not one)."""
    return set(noted_workers(tmp_path / "data"))


def test_a_killed_worker_is_replaced_by_the_warm_spare_and_its_job_retried(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "models" / "simple1")
    with _up(tmp_path, workers=1) as (base, launcher):
        def spares() -> list[psutil.Process]:
            return [p for p in _children(launcher, "-m workers --standby") if p.pid not in _workers(tmp_path)]

        _until(lambda: len(_workers(tmp_path)) == 1 and len(spares()) == 1, 60, "the worker and its spare")
        (spare,) = spares()
        (first,) = _workers(tmp_path)
        before = {p.pid for p in psutil.Process(first).children()}  # its scheduler
        status, job = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 400})
        assert status == 202, job
        _until(lambda: _job(base, job["id"])["status"] == "started", 60, "the job to start")
        (horse,) = [p for p in psutil.Process(first).children() if p.pid not in before]
        os.killpg(first, signal.SIGKILL)  # the worker's group, mid-job: rq's horse is in a group of its own
        # The horse dies with its worker, so the job does not run on there while its retry runs it again.
        _until(lambda: not horse.is_running() or horse.status() == psutil.STATUS_ZOMBIE, 10, "the horse to die")
        # The spare, already warm, takes the dead worker's place (no cold start), and a new spare follows.
        _until(lambda: _workers(tmp_path) == {spare.pid}, 30, "the spare to take over")
        _until(lambda: len(spares()) == 1 and spares()[0].pid != spare.pid, 60, "a new spare")
        _until(lambda: _job(base, job["id"])["status"] == "finished", 240, "the retried job")
        assert _call("GET", f"{base}/health")[0] == 200  # the API stayed up throughout


def test_a_dead_embedded_redis_is_restarted_with_its_state(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "models" / "simple1")
    with _up(tmp_path, workers=0) as (base, launcher):
        status, job = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 2})
        assert status == 202
        time.sleep(1.5)  # the append-only file is fsynced every second
        redis = _children(launcher, "redis-server")
        assert len(redis) == 1
        redis[0].kill()
        _until(lambda: any(p.pid != redis[0].pid for p in _children(launcher, "redis-server")), 30, "a new Redis")
        _until(lambda: _call("GET", f"{base}/jobs/{job['id']}")[0] == 200, 30, "the job, after the restart")
        assert _job(base, job["id"])["status"] == "queued"


def test_a_job_runs_on_through_a_redis_restart(tmp_path: Path) -> None:
    # A worker's client gave up on the first refused connection, so a Redis kill crashed every busy
    # worker and its job started over seconds later (benchmarks/chaos.md): it now waits Redis out.
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "models" / "simple1")
    with _up(tmp_path, workers=1) as (base, launcher):
        _until(lambda: len(_workers(tmp_path)) == 1, 60, "the worker")
        (worker,) = _workers(tmp_path)
        status, job = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 150})
        assert status == 202, job
        _until(lambda: _job(base, job["id"])["status"] == "started", 60, "the job to start")
        started_at = datetime.fromisoformat(_job(base, job["id"])["started_at"])
        (redis,) = _children(launcher, "redis-server")
        redis.kill()
        # Meanwhile the API answers 503 (it does not wait for Redis); the job waits it out.
        _until(lambda: _call("GET", f"{base}/jobs/{job['id']}")[1].get("status") == "finished", 240, "the job")
        # Not started again: rq writes started_at twice, in the worker and then in the work horse, a few
        # milliseconds apart; a retry would start seconds later.
        again = datetime.fromisoformat(_job(base, job["id"])["started_at"])
        assert abs((again - started_at).total_seconds()) < 1.0, (started_at, again)
        assert _workers(tmp_path) == {worker} and psutil.Process(worker).is_running()


def test_a_killed_launcher_leaves_plan_answering_and_the_next_one_adopts_the_api_and_redis(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "models" / "simple1")
    query = {"environment": "simple1", "start": [5, 5], "goal": [95, 95]}
    port = _free_port()
    try:
        _kill_then_adopt(tmp_path, port, query)
    finally:
        end_leftovers(tmp_path / "data")  # had the test failed before the second launcher stopped them


def _kill_then_adopt(tmp_path: Path, port: int, query: dict[str, Any]) -> None:
    with _up(tmp_path, workers=0, port=port) as (base, launcher):
        (api,) = _children(launcher, "uvicorn")
        (redis,) = _children(launcher, "redis-server")
        launcher.kill()  # SIGKILL: nothing of the launcher's own shutdown runs
        launcher.wait()
        assert _call("POST", f"{base}/plan", query)[0] == 200
        status, queued = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 2})
        assert status == 202, queued  # with no launcher, the jobs API still reaches its Redis
    with _up(tmp_path, workers=0, port=port) as (base, launcher):
        _until(lambda: _call("GET", f"{base}/ready")[0] == 200, 30, "the adopted Redis")
        # Adopted, not started again: the same processes, and none of the new launcher's own.
        assert api.is_running() and _children(launcher, "uvicorn") == []
        assert redis.is_running() and _children(launcher, "redis-server") == []
        assert _call("POST", f"{base}/plan", query)[0] == 200
        assert _job(base, queued["id"])["status"] == "queued"
    # Stopping the launcher that adopted them stops them too.
    _until(lambda: _gone(api) and _gone(redis), 10, "the adopted API and Redis to stop")


def test_a_killed_launchers_worker_finishes_its_job_and_the_next_launcher_adopts_it(tmp_path: Path) -> None:
    # A launcher kill used to take its workers with it: the jobs they ran were cut short and started
    # again 10-20 s later, once the next launcher's workers were up (benchmarks/chaos.md).
    shutil.copytree(ROOT / "models" / "simple1", tmp_path / "models" / "simple1")
    port = _free_port()
    try:
        with _up(tmp_path, workers=1, port=port) as (base, launcher):
            def spares() -> list[psutil.Process]:
                return [p for p in _children(launcher, "-m workers --standby") if p.pid not in _workers(tmp_path)]

            _until(lambda: len(_workers(tmp_path)) == 1 and len(spares()) == 1, 60, "the worker and its spare")
            (spare,) = spares()
            (worker,) = _workers(tmp_path)
            status, job = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 150})
            assert status == 202, job
            _until(lambda: _job(base, job["id"])["status"] == "started", 60, "the job to start")
            launcher.kill()
            launcher.wait()
            # With no launcher at all, the job runs on where it was and ends.
            _until(lambda: _job(base, job["id"])["status"] == "finished", 240, "the job, with no launcher")
            ran = _job(base, job["id"])
        assert psutil.Process(worker).is_running() and spare.is_running()
        with _up(tmp_path, workers=1, port=port) as (base, launcher):
            _until(lambda: _call("GET", f"{base}/ready")[0] == 200, 30, "the adopted Redis")
            assert _workers(tmp_path) == {worker}  # adopted as it was, its spare still a spare
            time.sleep(1.0)  # a round or two of supervision and queue tending
            assert _children(launcher, "-m workers") == []  # the new launcher started none
            assert _job(base, job["id"]) == ran  # not handed back nor run again
            status, second = _call("POST", f"{base}/environments/simple1/jobs", {"kind": "benchmark", "queries": 2})
            assert status == 202, second
            _until(lambda: _job(base, second["id"])["status"] == "finished", 120, "a job, on the adopted worker")
        # Stopping the launcher that adopted them stops them too.
        _until(lambda: _gone(psutil.Process(worker)) and _gone(spare), 30, "the adopted worker and spare to stop")
    finally:
        end_leftovers(tmp_path / "data")
