"""How soon a job cut short by a killed worker runs again: with the launcher's warm spare worker, and
without it (`ORACLENET_WORKER_STANDBY=false`: the replacement is started cold), side by side.

    python -m benchmarks.worker_restart --kills 6     # -> benchmarks/worker_restart.md, .json

One `oraclenet up --workers 1` per mode, so no other worker can take the job: each round starts a long
benchmark job, SIGKILLs the worker's process group mid-job, and times the kill to the job's next
`started_at`. The modes alternate, so that the machine's load weighs on both alike.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import statistics
import tempfile
import time
from datetime import datetime
from pathlib import Path
from typing import Any

import httpx

from benchmarks.chaos import Service, free_port

ROOT = Path(__file__).resolve().parents[1]


def _until(check: Any, timeout: float) -> Any:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            value = check()
            if value:
                return value
        except (httpx.HTTPError, OSError, ValueError):
            pass
        time.sleep(0.05)
    raise TimeoutError


class Launcher:
    def __init__(self, spare: bool) -> None:
        self.spare = spare
        self.work = Path(tempfile.mkdtemp(prefix="oraclenet-restart-"))
        models = self.work / "models"
        models.mkdir()
        os.symlink(ROOT / "models" / "simple1", models / "simple1")
        self.port = free_port()
        os.environ["ORACLENET_WORKER_STANDBY"] = "true" if spare else "false"
        self.service = Service(self.work / "data", models, self.port, workers=1)
        self.service.start()
        self.http = httpx.Client(base_url=f"http://127.0.0.1:{self.port}", timeout=10)
        _until(lambda: self.http.get("/health").status_code == 200, 90)

    def ready(self) -> bool:
        """One worker noted, and (with a spare) a spare that has had time to import everything."""
        workers = self.service.workers()
        if len(workers) != 1:
            return False
        if not self.spare:
            return True
        noted = {w.pid for w in workers}
        spares = [p for p in self.service.children("--standby") if p.pid not in noted]
        if not spares:
            return False
        # Warm: its imports done, it waits on its stdin and uses no more CPU.
        before = sum(spares[0].cpu_times()[:2])
        time.sleep(1.0)
        return bool(spares[0].status() == "sleeping" and sum(spares[0].cpu_times()[:2]) - before < 0.01)

    def round(self) -> float:
        _until(self.ready, 120)
        job = self.http.post("/environments/simple1/jobs", json={"kind": "benchmark", "queries": 2000}).json()
        started = _until(lambda: self.http.get(f"/jobs/{job['id']}").json()["started_at"], 120)
        time.sleep(1.0)
        (worker,) = self.service.workers()
        killed = time.time()
        os.killpg(worker.pid, signal.SIGKILL)
        again = _until(lambda: (s := self.http.get(f"/jobs/{job['id']}").json()["started_at"]) != started and s, 120)
        gap = datetime.fromisoformat(again).timestamp() - killed
        self.http.post(f"/jobs/{job['id']}/cancel")
        return gap

    def stop(self) -> None:
        self.http.close()
        self.service.stop()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--kills", type=int, default=6, help="kills per mode")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks")
    args = parser.parse_args()
    gaps: dict[str, list[float]] = {"spare": [], "cold": []}
    launchers = {"spare": Launcher(True), "cold": Launcher(False)}
    try:
        for _ in range(args.kills):
            for mode, launcher in launchers.items():
                gaps[mode].append(launcher.round())
                print(mode, f"{gaps[mode][-1]:.2f} s", flush=True)
    finally:
        for launcher in launchers.values():
            launcher.stop()
    load = os.getloadavg()
    median = {m: statistics.median(g) for m, g in gaps.items()}
    worst = {m: max(g) for m, g in gaps.items()}
    result: dict[str, Any] = {
        "command": f"python -m benchmarks.worker_restart --kills {args.kills}",
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, load {load[0]:.1f}",
        "gaps_s": gaps,
        "median_s": median,
        "max_s": worst,
    }
    (args.out / "worker_restart.json").write_text(json.dumps(result, indent=2) + "\n")
    rows = "\n".join(f"| {m} | {median[m]:.2f} | {worst[m]:.2f} | "
                     f"{', '.join(f'{g:.1f}' for g in gaps[m])} |" for m in gaps)
    ratio = median["cold"] / max(median["spare"], 1e-9)
    (args.out / "worker_restart.md").write_text(f"""# A killed worker's job, started again

`{result["command"]}` ({result["machine"]} at the end of the run). One `oraclenet up --workers 1` per
mode, the modes alternating; each round SIGKILLs the worker's process group 1 s into a long job and
times the kill to the job's next start (its `started_at`). `spare`: the launcher promotes its warm
spare worker (`runtime/standby.py`); `cold`: a new worker process is started and imports torch and the
core first (`ORACLENET_WORKER_STANDBY=false`, as before the spare).

| mode | median (s) | max (s) | each kill (s) |
|---|---|---|---|
{rows}

The spare takes the job up {ratio:.1f}× sooner at the median. Target (issue 11): every retry started
≤ 10 s after its failure.
""")
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
