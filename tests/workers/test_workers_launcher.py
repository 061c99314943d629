"""`oraclenet up` end to end: embedded Redis, a worker and the real API, then Ctrl-C stops them all."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import psutil
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _get(url: str) -> tuple[int, Any]:
    try:
        with urllib.request.urlopen(url, timeout=2) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, None


def _redis_servers_of(db_dir: Path) -> list[psutil.Process]:
    """The embedded redis-server, found by its working directory (the folder of its state), in case it
    outlived the launcher."""
    found = []
    for p in psutil.process_iter(["name"]):
        try:
            if "redis-server" in (p.info["name"] or "") and Path(p.cwd()) == db_dir:
                found.append(p)
        except (psutil.Error, OSError):
            continue
    return found


def _gone(p: psutil.Process) -> bool:
    try:
        return not p.is_running() or p.status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


@pytest.mark.skipif(not (ROOT / "service" / "app.py").exists(), reason="service/app.py is not written yet")
# Ctrl-C, and a closed terminal (SIGHUP), stop everything: only a launcher killed outright leaves its
# children running, for the next one to adopt. Ctrl-C does so too where the launcher was started with
# SIGINT ignored, as a shell's background job (`oraclenet up &` in a script) is.
@pytest.mark.parametrize(("api_processes", "stop", "sigint_ignored"),
                         [(1, signal.SIGINT, False), (2, signal.SIGINT, False), (1, signal.SIGHUP, False),
                          (1, signal.SIGINT, True)])
def test_up_serves_the_api_and_stops_everything_on_ctrl_c(
    tmp_path: Path, api_processes: int, stop: int, sigint_ignored: bool
) -> None:
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if k not in ("REDIS_URL", "ORACLENET_REDIS_URL")}
    env.update(
        ORACLENET_DATA_DIR=str(tmp_path / "data"),
        ORACLENET_MODELS_DIR=str(tmp_path / "models"),
        ORACLENET_WORKER_TORCH_THREADS="1",
        ORACLENET_API_PROCESSES=str(api_processes),
        OMP_NUM_THREADS="1",
        # Importable from any folder even where the editable install predates service/ and workers/.
        PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
    )
    exe = shutil.which("oraclenet", path=os.path.dirname(sys.executable)) or "oraclenet"
    launcher = subprocess.Popen(
        [exe, "up", "--port", str(port), "--workers", "1"], cwd=tmp_path, env=env, start_new_session=True,
        preexec_fn=(lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if sigint_ignored else None,
    )
    procs: list[psutil.Process] = []
    try:
        deadline = time.monotonic() + 60
        health: tuple[int, Any] = (0, None)
        while time.monotonic() < deadline:
            assert launcher.poll() is None, f"oraclenet up exited with {launcher.returncode}"
            try:
                health = _get(f"http://127.0.0.1:{port}/health")
                if health[0] == 200:
                    break
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            time.sleep(0.3)
        assert health[0] == 200 and health[1]["status"] == "ok", health
        status, ready = _get(f"http://127.0.0.1:{port}/ready")
        if status in (200, 503) and ready is not None:
            assert ready["redis"]["ok"], ready  # the API found the embedded Redis through REDIS_URL

        me = psutil.Process(launcher.pid)
        procs = me.children(recursive=True) + _redis_servers_of(tmp_path / "data" / "redis")
        cmdlines = [" ".join(p.cmdline()) for p in procs]
        assert any("-m workers" in c for c in cmdlines), cmdlines
        assert any("uvicorn" in c for c in cmdlines), cmdlines
        assert any("redis-server" in c for c in cmdlines), cmdlines
        (api,) = [p for p, c in zip(procs, cmdlines) if "uvicorn" in c]
        serving = [p for p in api.children() if "spawn_main" in " ".join(p.cmdline())]
        # One process serves itself; with more, uvicorn's manager forks that many, all stopped below.
        assert len(serving) == (api_processes if api_processes > 1 else 0), [p.cmdline() for p in serving]
        assert (tmp_path / "data" / "redis").is_dir()

        launcher.send_signal(stop)
        assert launcher.wait(15) == 0
        deadline = time.monotonic() + 10
        while not all(_gone(p) for p in procs) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert [p.pid for p in procs if not _gone(p)] == [], "children left behind"
    finally:
        if launcher.poll() is None:
            os.killpg(launcher.pid, signal.SIGKILL)
            launcher.wait()
        for p in procs + _redis_servers_of(tmp_path / "data" / "redis"):
            if not _gone(p):
                p.kill()


def test_the_launcher_starts_without_importing_torch_or_the_core() -> None:
    # After a crash the launcher is started again while jobs wait for its Redis and workers: importing
    # torch and the core's specs first cost it 4 s here (3.3 s of them before it even started Redis).
    code = ("import sys, oraclenet.cli, runtime.launcher, runtime.recovery, runtime.queue; "
            "print(sorted(m for m in ('torch', 'trimesh', 'oraclenet.spec', 'fcl') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"
