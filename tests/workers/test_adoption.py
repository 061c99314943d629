"""What a killed launcher leaves, and what the next one takes over: only what it would have started
itself, never a process that merely reuses a noted pid, and never while another launcher holds the
data folder."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import psutil
import pytest

from runtime.adoption import LauncherRunning, NotedWorker, adopt_workers, hold_folder, note_workers, workers_note

MINE = "unix:///tmp/oraclenet-test-mine.sock"


def _gone(pid: int, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if psutil.Process(pid).status() == psutil.STATUS_ZOMBIE:
                return True
        except psutil.NoSuchProcess:
            return True
        time.sleep(0.02)
    return False


@pytest.fixture
def fake_worker() -> Iterator[subprocess.Popen[bytes]]:
    """A process whose command line reads as a worker's (`python ... -m workers`) on Redis MINE."""
    env = dict(os.environ, REDIS_URL=MINE)
    process = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)", "-m", "workers"], env=env,
                               start_new_session=True)
    time.sleep(0.3)  # its /proc entry shows the exec'd command line
    yield process
    process.kill()
    process.wait()


def test_a_second_launcher_cannot_take_a_held_folder_until_the_holder_dies(tmp_path: Path) -> None:
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from runtime.adoption import hold_folder; from pathlib import Path;"
         " hold_folder(Path(sys.argv[1])); print('held', flush=True); time.sleep(60)", str(tmp_path)],
        stdout=subprocess.PIPE,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == b"held"
        with pytest.raises(LauncherRunning):
            hold_folder(tmp_path)
    finally:
        holder.kill()  # SIGKILL: the lock goes with the process, no clean-up ran
        holder.wait()
    os.close(hold_folder(tmp_path))


def test_a_worker_on_the_same_redis_is_adopted_with_its_name(
    tmp_path: Path, fake_worker: subprocess.Popen[bytes]
) -> None:
    note_workers(workers_note(tmp_path), [NotedWorker(fake_worker.pid, "oraclenet-1-0")])
    assert adopt_workers(tmp_path, MINE, wanted=1) == ([NotedWorker(fake_worker.pid, "oraclenet-1-0")], [])
    assert fake_worker.poll() is None


def test_a_worker_on_another_redis_is_ended(tmp_path: Path, fake_worker: subprocess.Popen[bytes]) -> None:
    note_workers(workers_note(tmp_path), [NotedWorker(fake_worker.pid, "oraclenet-1-0")])
    assert adopt_workers(tmp_path, "unix:///tmp/another.sock", wanted=1) == ([], [])
    assert fake_worker.wait(5) == -signal.SIGKILL


def test_a_worker_beyond_those_wanted_is_told_to_stop(tmp_path: Path, fake_worker: subprocess.Popen[bytes]) -> None:
    note_workers(workers_note(tmp_path), [NotedWorker(fake_worker.pid, "oraclenet-1-0")])
    # rq's warm shutdown: a real worker finishes its job first, so the caller must not hand that job back
    assert adopt_workers(tmp_path, MINE, wanted=0) == ([], [NotedWorker(fake_worker.pid, "oraclenet-1-0")])
    assert fake_worker.wait(5) == -signal.SIGTERM


def test_a_noted_pid_that_now_runs_something_else_is_left_alone(tmp_path: Path) -> None:
    other = subprocess.Popen(["sleep", "30"])
    try:
        note_workers(workers_note(tmp_path), [NotedWorker(other.pid, "oraclenet-1-0"), NotedWorker(2**22 + 7, "x")])
        assert adopt_workers(tmp_path, MINE, wanted=2) == ([], [])
        assert not _gone(other.pid, timeout=0.5)
    finally:
        other.kill()
        other.wait()
