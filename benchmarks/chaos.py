"""A chaos run: many small pipelines through `oraclenet up` (embedded Redis, 2 workers) while a job's
work horse, a worker, the embedded Redis or the launcher itself is killed (SIGKILL) at random moments,
with `/plan` traffic throughout.

    python benchmarks/chaos.py --seconds 180 --kills 50

Then it waits for every job to end and checks: none lost (every submitted job is still readable), each
ended finished, or failed or canceled with its cause; no environment holds two models made from the
same inputs (so none was trained twice into a new model, and ACTIVE never moved to a duplicate); every
stored model loads. Writes benchmarks/chaos.{json,md}; tests/workers/test_workers_chaos.py runs a short
form (40 s, 8 kills) in CI.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

import httpx
import psutil

from oraclenet.evaluation import machine
from runtime.adoption import end_leftovers, noted_workers
from runtime.processes import noted_redis
from runtime.queue import text

ROOT = Path(__file__).resolve().parent.parent
TARGETS = ("horse", "worker", "redis", "launcher")


def tiny_env(name: str, train_s: float | None = None) -> dict[str, Any]:
    """A spec that trains in a moment (3 epochs), or, given `train_s`, for that many seconds."""
    training: dict[str, Any] = {"epochs": 3, "max_minutes": 0.1, "threads": 1}
    if train_s is not None:
        training = {"epochs": 500, "patience": 500, "max_minutes": train_s / 60, "threads": 1}  # the caps
    return {
        "name": name, "bounds": [[0, 20], [0, 20]],
        "obstacles": [{"type": "box", "size": [2, 12, 2], "pose": {"xyz": [10, 8, 0]}}],
        "oracle": {"nodes_per_axis": 16, "paths": 200}, "network": {"layers": 1, "units": 16},
        "training": training, "planner": {"fallback_time_s": 0.3},
    }


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Service:
    """`oraclenet up` on a data folder that outlives it: started again after each launcher kill."""

    def __init__(self, data: Path, models: Path, port: int, workers: int = 2) -> None:
        self.data, self.models, self.port, self.workers_n = data, models, port, workers
        self.process: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        env = {k: v for k, v in os.environ.items() if k not in ("REDIS_URL", "ORACLENET_REDIS_URL")}
        env.update(ORACLENET_DATA_DIR=str(self.data), ORACLENET_MODELS_DIR=str(self.models),
                   ORACLENET_JOB_RETRIES="3", ORACLENET_WORKER_TORCH_THREADS="1",
                   OMP_NUM_THREADS="1", PYTHONPATH=str(ROOT))
        exe = shutil.which("oraclenet", path=os.path.dirname(sys.executable)) or "oraclenet"
        command = [exe, "up", "--port", str(self.port), "--workers", str(self.workers_n)]
        self.process = subprocess.Popen(command, env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL)

    def workers(self) -> list[psutil.Process]:
        """The launcher's workers, as it notes them (not its warm spare, which holds no job): its own
        children, or a killed launcher's that it adopted."""
        return self._running(noted_workers(self.data), "-m workers")

    def redis(self) -> list[psutil.Process]:
        noted = noted_redis(self.data / "redis")
        return self._running([noted[0]] if noted else [], "redis-server")

    @staticmethod
    def _running(pids: list[int], marker: str) -> list[psutil.Process]:
        out = []
        for pid in pids:
            try:
                p = psutil.Process(pid)
                if p.status() != psutil.STATUS_ZOMBIE and marker in " ".join(p.cmdline()):
                    out.append(p)
            except psutil.Error:
                continue
        return out

    def children(self, marker: str) -> list[psutil.Process]:
        """The current launcher's own children whose command line holds `marker`."""
        if self.process is None:
            return []
        try:
            return self._running([p.pid for p in psutil.Process(self.process.pid).children()], marker)
        except psutil.Error:
            return []

    def heartbeat(self, job_id: str) -> float | None:
        """When the worker running `job_id` last told Redis it still runs (rq's `last_heartbeat`, every
        `runtime.worker.HEARTBEAT_S`), as a Unix time; None where Redis or the beat is missing."""
        import redis
        from rq.utils import utcparse

        noted = noted_redis(self.data / "redis")
        if noted is None:
            return None
        client = redis.Redis(unix_socket_path=str(noted[1]), socket_timeout=1.0)
        try:
            raw = client.hget(f"rq:job:{job_id}", "last_heartbeat")
        except (redis.RedisError, OSError):
            return None
        finally:
            client.close()
        return utcparse(text(raw)).timestamp() if raw else None  # rq writes UTC, and parses it so

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
        end_leftovers(self.data)  # what a killed launcher left, had none adopted it


def kill(service: Service, target: str, rng: random.Random) -> bool:
    """SIGKILL one process of the kind `target`; False where none was running."""
    if target == "launcher":
        if service.process is None or service.process.poll() is not None:
            return False
        service.process.kill()  # its children go on; the next launcher adopts them
        service.process.wait()
        time.sleep(1.0)
        service.start()
        return True
    if target == "redis":
        found = service.redis()
    elif target == "worker":
        found = service.workers()
    else:  # a work horse: a worker's forked child running a job (not its scheduler)
        found = []
        for w in service.workers():
            try:
                found += [c for c in w.children() if "scheduler" not in " ".join(c.cmdline()).lower()]
            except psutil.Error:
                continue
    if not found:
        return False
    try:
        rng.choice(found).kill()
    except psutil.Error:
        return False
    return True


def chaos(seconds: float, kills: int, envs: int, targets: tuple[str, ...], seed: int = 0,
          settle_s: float = 240.0, train_s: float | None = None) -> dict[str, Any]:
    """With `train_s`, every pipeline asks for a dataset of its own size, so that its training has new
    inputs and runs `train_s` seconds (else a pipeline run again on the same inputs returns at once, its
    model made): the kills then find long jobs running."""
    rng = random.Random(seed)
    work = Path(tempfile.mkdtemp(prefix="oraclenet-chaos-"))
    models = work / "models"
    shutil.copytree(ROOT / "models" / "simple1", models / "simple1")
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    service = Service(work / "data", models, port)
    service.start()
    http = httpx.Client(base_url=base, timeout=10)

    def call(method: str, path: str, **kw: Any) -> httpx.Response | None:
        try:
            return http.request(method, path, **kw)
        except httpx.HTTPError:
            return None

    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and (r := call("GET", "/health")) is None:
        time.sleep(0.3)
    names = [f"chaos{i}" for i in range(envs)]
    for name in names:
        made = call("POST", "/environments", json=tiny_env(name, train_s))
        if made is None or made.status_code != 201:
            raise RuntimeError(f"the chaos environment {name} was refused: {made.text if made else 'no answer'}")
    submitted: dict[str, str] = {}  # job id -> environment
    plan_ok = plan_all = 0
    stop = threading.Event()

    def traffic() -> None:
        nonlocal plan_ok, plan_all
        with httpx.Client(base_url=base, timeout=5) as h:
            while not stop.is_set():
                plan_all += 1
                try:
                    r = h.post("/plan", json={"environment": "simple1", "start": [5, 5], "goal": [95, 95]})
                    plan_ok += r.status_code == 200
                except httpx.HTTPError:
                    pass
                time.sleep(0.02)

    planner = threading.Thread(target=traffic, daemon=True)
    planner.start()
    done_kills: list[dict[str, Any]] = []
    # Jobs running at a kill: (the kill's wall time, their start then), and the seconds from that kill to
    # their next start, for those that were started again (retried or handed back).
    # Per job: the kill that cut it (its time, its target, seconds into the run), its start then, and
    # the last kill since (its target, its time): later kills may delay the start again.
    watched: dict[str, _Watch] = {}
    restarted: dict[str, _Restart] = {}
    started = time.monotonic()
    next_kill = started + rng.uniform(1, 2 * seconds / max(kills, 1))
    while time.monotonic() - started < seconds:
        name = rng.choice(names)
        request: dict[str, Any] = {"kind": "pipeline"}
        if train_s is not None:
            request["paths"] = rng.randint(150, 600)
        r = call("POST", f"/environments/{name}/jobs", json=request)
        if r is not None and r.status_code == 202:
            for job in call("GET", "/jobs", params={"limit": 50}).json()["jobs"]:  # type: ignore[union-attr]
                if job["env"] == name:
                    submitted.setdefault(job["id"], name)
        if time.monotonic() >= next_kill and len(done_kills) < kills:
            running = {j["id"]: j["started_at"] for j in _jobs(call) if j["status"] == "started"}
            killed_at = time.time()
            # The drawn kind first; where none of it runs (no job between two), a worker or Redis, so
            # that every kill drawn lands and the launcher keeps its drawn share.
            drawn = rng.choice(targets)
            others = [t for t in ("worker", "redis") if t in targets and t != drawn]
            for target in [drawn, *rng.sample(others, len(others))]:
                if kill(service, target, rng):
                    done_kills.append({"target": target, "at_s": round(time.monotonic() - started, 1)})
                    at_s = done_kills[-1]["at_s"]
                    for job_id, at in running.items():  # each may have been cut short: when does it start again?
                        if job_id not in watched:
                            watched[job_id] = _Watch(killed_at, target, at_s, at, target, killed_at)
                    for entry in watched.values():  # waiting to start again: this kill may delay it too
                        entry.last_target, entry.last_kill = target, killed_at
                    break
            next_kill = time.monotonic() + rng.uniform(0.5, 2 * seconds / max(kills, 1))
        _restarts(call, watched, restarted, service.heartbeat)
        time.sleep(0.5)
    stop.set()
    planner.join()
    # Everything ends within the bound: finished, or failed or canceled with its cause.
    ended: dict[str, dict[str, Any]] = {}
    settle = time.monotonic() + settle_s
    while time.monotonic() < settle and len(ended) < len(submitted):
        for job_id in submitted:
            if job_id in ended:
                continue
            r = call("GET", f"/jobs/{job_id}")
            if r is not None and r.status_code == 200 and r.json()["status"] in ("finished", "failed", "canceled",
                                                                                    "stopped"):
                ended[job_id] = r.json()
        _restarts(call, watched, restarted, service.heartbeat)
        time.sleep(1.0)
    lost = [j for j in submitted if (r := call("GET", f"/jobs/{j}")) is not None and r.status_code == 404]
    unfinished = sorted(set(submitted) - set(ended) - set(lost))
    stuck = {}
    for job_id in unfinished:
        r = call("GET", f"/jobs/{job_id}")
        if r is not None and r.status_code == 200:
            v = r.json()
            stuck[job_id] = {k: v.get(k) for k in ("kind", "env", "status", "stage", "error", "depends_on")}
    no_cause = [j for j, v in ended.items() if v["status"] in ("failed", "stopped") and not v.get("error")]
    service.stop()
    http.close()
    duplicates, unloadable, versions = _models(models, names)
    shutil.rmtree(work, ignore_errors=True)
    return {
        "seconds": seconds, "kills": done_kills, "kill_count": len(done_kills), "jobs": len(submitted),
        "statuses": {s: sum(1 for v in ended.values() if v["status"] == s) for s in
                     ("finished", "failed", "canceled", "stopped")},
        "lost": lost, "unfinished": unfinished, "stuck": stuck, "failed_without_cause": no_cause,
        "duplicate_models": duplicates, "unloadable_models": unloadable, "model_versions": versions,
        "plan_availability": plan_ok / max(plan_all, 1), "plan_requests": plan_all,
        "restarted_after_kill_s": sorted(r.gap for r in restarted.values()),
        # [from the kill that cut it, from the last kill before it started again, that last kill's target,
        #  the cutting kill's target, seconds into the run of the cutting kill]
        "restarted_after": sorted(([round(r.gap, 2), round(r.from_last, 2), r.last_target, r.target, r.at_s]
                                   for r in restarted.values()), reverse=True),
        "restart_max_s": max((r.gap for r in restarted.values()), default=0.0),
        "restart_after_last_kill_max_s": max((r.from_last for r in restarted.values()), default=0.0),
        "restart_median_s": float(sorted(r.gap for r in restarted.values())[len(restarted) // 2])
        if restarted else 0.0,
    }


def _jobs(call: Any) -> list[dict[str, Any]]:
    # Deep enough to reach the jobs running behind the backlog of newer ones.
    r = call("GET", "/jobs", params={"limit": 500})
    return list(r.json()["jobs"]) if r is not None and r.status_code == 200 else []


# A heartbeat this long after a kill was written by a run the kill did not end (a dead horse's worker
# sees it die at once and beats no more for it).
_BEAT_MARGIN_S = 0.5


@dataclass
class _Watch:
    """A job running at a kill, until it is seen started again."""

    killed_at: float
    target: str
    at_s: float
    started_at: str | None
    last_target: str
    last_kill: float


@dataclass(frozen=True)
class _Restart:
    gap: float  # from the kill that cut it short to its next start
    target: str
    at_s: float
    last_target: str
    from_last: float  # from the last kill before that start


def _restarts(
    call: Any, watched: dict[str, _Watch], restarted: dict[str, _Restart], heartbeat: Callable[[str], float | None]
) -> None:
    """Of the jobs a kill may have cut short, those seen started again since: the seconds from the kill
    to that start (the job's own `started_at`). Jobs that ended without a new start drop out, and so do
    jobs whose run beat its heartbeat after the kill: that kill did not cut them (a launcher's does
    not), and the next kill that finds them running watches them again."""
    for job_id, w in list(watched.items()):
        r = call("GET", f"/jobs/{job_id}")
        if r is None or r.status_code != 200:
            continue
        job = r.json()
        beat = heartbeat(job_id) if job["status"] == "started" and job["started_at"] == w.started_at else None
        if beat is not None and beat > w.killed_at + _BEAT_MARGIN_S:
            del watched[job_id]
        elif job["started_at"] and job["started_at"] != w.started_at:
            again = datetime.fromisoformat(job["started_at"]).timestamp()
            if again >= w.killed_at:  # else it had started again before the kill: not the kill's doing
                restarted[job_id] = _Restart(again - w.killed_at, w.target, w.at_s, w.last_target, again - w.last_kill)
            del watched[job_id]
        elif job["status"] in ("finished", "failed", "canceled", "stopped"):
            del watched[job_id]


def _models(models: Path, names: list[str]) -> tuple[list[str], list[str], int]:
    """Models made twice from the same inputs (equal train keys within an environment), and any that
    does not load."""
    from oraclenet.learning import ModelStore, checkpoint

    store = ModelStore(models)
    duplicates, unloadable, count = [], [], 0
    for name in names:
        seen: dict[str, str] = {}
        for info in store.versions(name):
            count += 1
            key = info.get("train_key") or info.get("finetune_key")
            if key is not None and key in seen:
                duplicates.append(f"{name}: {seen[key]} and {info['version']}")
            if key is not None:
                seen[key] = info["version"]
            try:
                checkpoint.load(store.path(name, info["version"]))
            except Exception as e:  # noqa: BLE001 - reported, whatever it is
                unloadable.append(f"{name}/{info['version']}: {e}")
    return duplicates, unloadable, count


def _cut_by(result: dict[str, Any]) -> str:
    """How many of each kind of kill cut a job short, against how many of that kind there were."""
    kills = {t: sum(1 for k in result["kills"] if k["target"] == t) for t in TARGETS}
    cut = {t: sum(1 for r in result["restarted_after"] if r[3] == t) for t in TARGETS}
    return ", ".join(f"{cut[t]} by the {kills[t]} {t} kills" for t in TARGETS if kills[t])


def _restart_line(restart: list[Any]) -> str:
    gap, last, last_target, target, at_s = restart
    return f"{gap:.1f} s ({target} at {at_s:.0f} s) / {last:.1f} s ({last_target})"


def markdown(result: dict[str, Any]) -> str:
    """benchmarks/chaos.md, from a run's result (`chaos`, with its command)."""
    by_target = {t: sum(1 for k in result["kills"] if k["target"] == t) for t in TARGETS}
    counts = ", ".join(f"{k} {v}" for k, v in by_target.items())
    return (
        "# Chaos: kills during pipelines\n\n"
        f"`{result['command']}`: {result['kill_count']} SIGKILLs ({counts})"
        f" over {result['seconds']:.0f} s, {result['jobs']} jobs submitted. Machine: {result.get('machine', '?')}."
        "\n\n"
        f"- ended: {', '.join(f'{k} {v}' for k, v in result['statuses'].items())}\n"
        f"- lost: {len(result['lost'])}; not ended within the bound: {len(result['unfinished'])}; failed without a "
        f"cause: {len(result['failed_without_cause'])} (targets 0)\n"
        f"- models made twice from the same inputs: {len(result['duplicate_models'])}; models that do not load: "
        f"{len(result['unloadable_models'])} (of {result['model_versions']}; targets 0)\n"
        f"- jobs cut short by a kill and started again: {len(result['restarted_after_kill_s'])} "
        f"({_cut_by(result)}; the kill that cut a job is the first after which its run beat no heartbeat), the"
        f" slowest {result['restart_max_s']:.1f} s after the kill that cut it (target ≤ 10 s: "
        f"{'met' if result['restart_max_s'] <= 10 else 'missed'}), median {result['restart_median_s']:.1f} s; from"
        f" the last kill before each started again, at most {result['restart_after_last_kill_max_s']:.1f} s."
        " Each, from the kill that cut it (that kill, seconds into the run) / from the last kill before it started"
        f" again (that kill): {', '.join(_restart_line(r) for r in result['restarted_after']) or 'none'}\n"
        f"- `/plan` availability through the kills: {result['plan_availability']:.2%} of "
        f"{result['plan_requests']} requests (target ≥ 99.9%; a killed launcher leaves its API serving, and the "
        "next one adopts it)\n"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=180)
    parser.add_argument("--kills", type=int, default=50)
    parser.add_argument("--envs", type=int, default=4)
    parser.add_argument("--train-seconds", type=float, default=None,
                        help="each pipeline trains anew for this long (default: 3 epochs, reused when unchanged)")
    args = parser.parse_args()
    result = chaos(args.seconds, args.kills, args.envs, TARGETS, train_s=args.train_seconds)
    result["command"] = "python benchmarks/chaos.py " + " ".join(sys.argv[1:])
    result["machine"] = f"{machine()}, load at the end {os.getloadavg()[0]:.1f}"
    out = Path(__file__).resolve().parent
    (out / "chaos.json").write_text(json.dumps(result, indent=2) + "\n")
    ok = not (result["lost"] or result["unfinished"] or result["duplicate_models"] or result["unloadable_models"]
              or result["failed_without_cause"])
    (out / "chaos.md").write_text(markdown(result))
    print(json.dumps(result, indent=2))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
