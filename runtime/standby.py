"""A warm spare worker. Starting a worker means importing torch and the core first: seconds on an idle
machine, 5 to 20 under load, and a job handed back by a dead worker waits for it when the other workers
are busy. The launcher therefore keeps one spare that has already imported everything and waits on its
stdin for a name; a dead worker's slot is filled by promoting the spare at once, and a new spare is
started behind it.

Like the workers, a spare outlives a launcher killed outright (`runtime.adoption`). Its stdin went with
that launcher, so it then waits a while for a name in a hand-over file (`handover`) beside its note
(`note`), and the next launcher on the same data folder adopts it as its spare, and names it there."""

from __future__ import annotations

import contextlib
import json
import logging
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from oraclenet import atomic
from runtime.processes import Adopted, alive, started_as

__all__ = ["ORPHAN_WAIT_S", "Standby", "handover", "spare_note", "wait_for_name"]

log = logging.getLogger("oraclenet.up")

ORPHAN_WAIT_S = 120.0  # how long a spare whose launcher died waits to be adopted, then exits


def spare_note(data_dir: Path) -> Path:
    """Where a launcher notes its spare (pid, Redis URL), for the next launcher to adopt it."""
    return data_dir / "run" / "spare.json"


def handover(note: Path, pid: int) -> Path:
    """The file beside the spare `note` through which a launcher names the spare `pid` it adopted (the
    spare's stdin went with the launcher that started it)."""
    return note.parent / f"spare-{pid}.name"


def wait_for_name(note: Path, pid: int, stdin_line: Callable[[], str], orphan_wait_s: float = ORPHAN_WAIT_S) -> str:
    """In the spare: its worker name, from its launcher (stdin), or, where that launcher died (its end of
    the pipe closed), from the launcher that adopts it (the hand-over file); "" if none came."""
    name = stdin_line().strip()
    if name:
        return name
    path = handover(note, pid)
    deadline = time.monotonic() + orphan_wait_s
    while time.monotonic() < deadline:
        with contextlib.suppress(FileNotFoundError):
            name = path.read_text().strip()
            path.unlink()
            return name
        time.sleep(0.05)
    return ""


class Standby:
    """At most one spare worker process, started by `start` (a `python -m workers --standby`), noted in
    `note` when given."""

    def __init__(self, start: Callable[[], subprocess.Popen[bytes]], note: Path | None = None) -> None:
        self._start = start
        self._note = note
        self.process: subprocess.Popen[bytes] | Adopted | None = None

    def refill(self) -> None:
        """Start a spare where none is waiting (none yet, or the last one died or was promoted)."""
        if self.process is not None and self.process.poll() is None:
            return
        try:
            self.process = self._start()
        except OSError as e:  # no spare this round: a dead worker is then started cold, as without one
            log.warning("the spare worker did not start: %s", e)
            self.process = None
            return
        if self._note is not None:
            self._note.parent.mkdir(parents=True, exist_ok=True)
            atomic.write_text(self._note, json.dumps({"pid": self.process.pid}))

    def adopt(self, redis_url: str) -> bool:
        """Take over the spare a killed launcher left waiting, if it waits for the same Redis. One that
        does not is stopped (it holds no job)."""
        if self._note is None:
            return False
        try:
            pid = int(json.loads(self._note.read_text())["pid"])
            cmdline, its_redis = started_as(pid)
        except (OSError, ValueError, KeyError, TypeError):
            return False
        if not alive(pid) or b"--standby" not in cmdline or b"workers" not in cmdline:
            return False  # gone, or the pid was reused
        spare = Adopted(pid)
        if its_redis != redis_url:
            log.warning("stopping the spare worker (pid %s) a previous launcher left for another Redis", pid)
            spare.terminate()
            return False
        log.info("adopted the spare worker (pid %s) a previous launcher left", pid)
        self.process = spare
        return True

    def promote(self, name: str) -> subprocess.Popen[bytes] | Adopted | None:
        """The spare, told to run as worker `name` (it goes on as soon as its imports are done), or None
        where no spare is alive. A promoted spare is the caller's to supervise; `refill` starts the next."""
        spare, self.process = self.process, None
        if spare is None or spare.poll() is not None:
            return None
        if self._note is not None:  # a worker now: the next launcher must not take it for a spare
            with contextlib.suppress(OSError):
                self._note.unlink()
        try:
            if isinstance(spare, Adopted):
                assert self._note is not None  # only a noted spare is ever adopted
                atomic.write_text(handover(self._note, spare.pid), f"{name}\n")
            else:
                if spare.stdin is None:
                    return None
                spare.stdin.write(f"{name}\n".encode())
                spare.stdin.close()
        except OSError:  # it died in between: start cold
            return None
        log.info("the spare worker (pid %s) takes over as %s", spare.pid, name)
        return spare

    def stop(self, timeout: float = 5.0) -> None:
        spare, self.process = self.process, None
        if self._note is not None:
            with contextlib.suppress(OSError):
                self._note.unlink()
        if spare is None or spare.poll() is not None:
            return
        spare.terminate()  # it is waiting for its name, holding no job
        try:
            spare.wait(timeout)
        except subprocess.TimeoutExpired:
            spare.kill()
            spare.wait()
